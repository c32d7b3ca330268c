"""Forward kinematics of a URDF, written from the URDF specification alone.

A joint's pose in its parent link is ``Trans(origin.xyz) Rot(origin.rpy)``, and a
revolute joint then turns by its angle about its ``axis`` (Rodrigues' formula); link
poses compose from the root.  The model is read by urdf_parser_py (the ROS project's
parser, from PyPI), nothing of robot_pip_planner.
"""
from __future__ import annotations

import math

import numpy as np
from urdf_parser_py.urdf import URDF

__all__ = ["forward_kinematics", "parse", "rotation"]


def parse(text: str) -> URDF:
    """The robot model of a URDF text."""
    return URDF.from_xml_string(text.encode())


def rotation(rpy, axis=(0.0, 0.0, 1.0), angle=0.0) -> np.ndarray:
    """R(rpy) (fixed axes x, y, z: Rz Ry Rx) times a rotation by ``angle`` about ``axis``."""
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    rodrigues = np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross
    return rz @ ry @ rx @ rodrigues


def forward_kinematics(robot: URDF, angles: dict[str, float]) -> dict[str, np.ndarray]:
    """The 4x4 pose in the root frame of every link, walking the tree from the root."""
    poses = {robot.get_root(): np.eye(4)}
    children: dict[str, list] = {}
    for j in robot.joints:
        children.setdefault(j.parent, []).append(j)
    stack = [robot.get_root()]
    while stack:
        parent = stack.pop()
        for j in children.get(parent, []):
            origin = j.origin
            t = np.eye(4)
            xyz = origin.xyz if origin is not None else [0, 0, 0]
            rpy = origin.rpy if origin is not None else [0, 0, 0]
            q = angles[j.name] if j.type == "revolute" else 0.0
            t[:3, :3] = rotation(rpy, j.axis or (1.0, 0.0, 0.0), q)
            t[:3, 3] = xyz
            poses[j.child] = poses[parent] @ t
            stack.append(j.child)
    return poses
