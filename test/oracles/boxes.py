"""Oriented boxes and their overlap by the separating axis theorem, written from the
theorem alone (nothing of robot_pip_planner).

A box is its centre, its rotation (columns: its axes) and its half sizes.  Two convex
boxes are apart exactly when some axis separates their projections: one of the six face
normals, or one of the nine cross products of an edge of each.  :func:`penetration` is
the least overlap of the projections over these axes, so it is positive exactly when the
boxes share interior points (and then at least that deep along every axis).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["Box", "corners", "penetration", "urdf_boxes"]


class Box(NamedTuple):
    centre: np.ndarray
    axes: np.ndarray
    half: np.ndarray


def penetration(a: Box, b: Box) -> float:
    """How deep ``a`` and ``b`` overlap (``<= 0``: they are apart, or touch).  Boxes
    farther apart than their circumscribed spheres are apart at once."""
    gap = b.centre - a.centre
    reach = float(np.linalg.norm(a.half) + np.linalg.norm(b.half))
    if np.linalg.norm(gap) > reach:
        return reach - float(np.linalg.norm(gap))
    u, v = np.repeat(a.axes.T, 3, axis=0), np.tile(b.axes.T, (3, 1))  # every edge of a with every edge of b
    crosses = u[:, [1, 2, 0]] * v[:, [2, 0, 1]] - u[:, [2, 0, 1]] * v[:, [1, 2, 0]]
    axes = np.vstack([a.axes.T, b.axes.T, crosses])
    norms = np.linalg.norm(axes, axis=1)
    axes = axes[norms > 1e-9] / norms[norms > 1e-9, None]  # parallel edges: the face normals decide
    radii = np.abs(axes @ a.axes) @ a.half + np.abs(axes @ b.axes) @ b.half
    return float(np.min(radii - np.abs(axes @ gap)))


def urdf_boxes(robot, link: str, pose: np.ndarray) -> list[Box]:
    """The collision boxes of ``link`` placed by its 4x4 ``pose`` (the collision's
    origin has no rotation in these models, which the test checks)."""
    out = []
    for col in robot.link_map[link].collisions:
        assert list(col.origin.rpy) == [0.0, 0.0, 0.0]
        centre = pose[:3, :3] @ np.array(col.origin.xyz) + pose[:3, 3]
        out.append(Box(centre, pose[:3, :3], np.array(col.geometry.size) / 2))
    return out


def corners(box: Box) -> np.ndarray:
    """The 8 corners of ``box``."""
    signs = np.array([(i, j, k) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    return box.centre + (signs * box.half) @ box.axes.T
