"""The robot model's chain of revolute joints, its values for a pose, and back.

Joint ``i`` sits at the end of link ``i - 1`` (joint 1 on the base) and turns link ``i``
relative to link ``i - 1`` (the base's frame for joint 1).  Every move turns links
rigidly about axes that lie, in the frame of the link before the joint, along one of
its two diagonals ``x + y`` and ``-x + y`` (corner switches) or along ``z`` (end flips,
the last joint only), so the chain is (:func:`chain_axes`):

* joint ``i < n``: ``<prefix>i_ne`` about the diagonal ``(x + y)/sqrt 2`` of link
  ``i - 1``'s frame, then ``<prefix>i_nw`` about the diagonal ``(-x + y)/sqrt 2`` of
  the frame it turned; link ``i``'s frame is
  ``Rot(ne, a) Rot(nw, b)`` in link ``i - 1``'s.  The two axes stay perpendicular, so
  the pair is never singular, and every corner switch turns one of them at a constant
  rate: during a move these joints move linearly in time;
* the last joint ``n``: ``<prefix>n_roll`` about ``x`` (along link ``n - 1``), then
  ``<prefix>n_pitch`` about the new ``y``, then ``<prefix>n_yaw`` about the new ``z``,
  link ``n``'s frame is ``Rx Ry Rz``; it is singular only at ``pitch = +-pi/2``, and no
  move tilts it beyond :data:`PITCH_LIMIT` ``= pi/4``.  (It has to turn about ``z`` for
  the end flip too: a chain of three joints about the diagonals and ``z`` would be
  singular half-way through a corner switch, where one of them turns by ``pi/2``.)

Joints that no state or move of the arm turns (:func:`joint_limits` gives them the
bounds ``[0, 0]``) are left out of the robot model and of ``joint_states``
(:func:`movable_joints`).  A state's values (:func:`joint_values`) are the ``2n + 1``
values of the whole chain, in order.

*Values at rest* are those the continuous motion of
:mod:`robot_pip_planner.models.motion` reaches from ``home`` (all zero).  They depend on
the state only, not on the moves that led there: the state complex is CAT(0), hence
simply connected, and no move comes near a singular pose.  With ``N_i`` and ``S_i`` the
number of links facing ``N`` and ``S`` among links ``i - 1`` and ``i`` (the base faces
``E``):

* ``ne_i = -pi N_i`` and ``nw_i = -pi S_i`` (a vertical link is a half-turn about a
  diagonal);
* ``roll_n = pi h`` with ``h`` the height of joint ``n - 2`` (the last link's roll winds
  as the links before it switch corners under it), ``pitch_n = 0``, ``yaw_n = (-1)^t
  (a_n - a_{n-1})`` with ``a`` the direction's angle (``E = 0``, ``N = pi/2``,
  ``S = -pi/2``) and ``t`` whether link ``n`` is turned over.

:func:`joint_inverse` gives a joint's values for its relative rotation in closed form
(``atan2`` and ``asin``), :func:`joint_rate_inverse` its rates for an angular velocity,
:func:`chain_pose` the forward kinematics; the values during moves are
:mod:`robot_pip_planner.models.joint_motion`'s.

Examples
--------
>>> [name for name, _ in chain_axes(2)]
['ne', 'nw', 'roll', 'pitch', 'yaw']
>>> np.round(rest_joint_values("NE") / math.pi, 12) + 0.0
array([-1. ,  0. ,  0. ,  0. ,  0.5])
>>> from robot_pip_planner.models.motion import rest_pose
>>> bool(np.allclose(chain_pose(rest_joint_values("NES")).points, rest_pose("NES").points))
True
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .base import Geometry
from .geometry import HEIGHT, STEP
from .motion import ArmPose, rotation

__all__ = [
    "AXIS_VECTORS",
    "DIAGONAL_AXES",
    "LAST_AXES",
    "PITCH_LIMIT",
    "YAW_LIMIT",
    "ChainJoint",
    "chain_axes",
    "chain_pose",
    "diagonal_rest",
    "joint_inverse",
    "joint_limits",
    "joint_names",
    "joint_rate_inverse",
    "joint_rest",
    "joint_slots",
    "movable_joints",
    "relative_rotations",
    "rest_joint_values",
    "state_positions",
]

#: The two joints of joint ``i < n``, in the order of the chain.
DIAGONAL_AXES = ("ne", "nw")
#: The three joints of the last joint.
LAST_AXES = ("roll", "pitch", "yaw")
#: Each joint's axis in the frame it turns.
AXIS_VECTORS = {"ne": (math.sqrt(0.5), math.sqrt(0.5), 0.0), "nw": (-math.sqrt(0.5), math.sqrt(0.5), 0.0),
                "roll": (1.0, 0.0, 0.0), "pitch": (0.0, 1.0, 0.0), "yaw": (0.0, 0.0, 1.0)}
#: The most a move tilts the last link out of the plane of the link before it.
PITCH_LIMIT = math.pi / 4
#: The most the last link turns about the normal of the link before it.
YAW_LIMIT = math.pi / 2

#: The angle of each direction.
_ANGLE = {d: math.atan2(dy, dx) for d, (dx, dy) in STEP.items()}
_NE, _NW = (np.array(AXIS_VECTORS[a]) for a in DIAGONAL_AXES)
_Z = np.array([0.0, 0.0, 1.0])


class ChainJoint(NamedTuple):
    """A movable joint of the robot model: its place in the chain's values, the joint
    (1-based) it belongs to, its axis name and its bounds (radians)."""

    slot: int
    joint: int
    axis: str
    lower: float
    upper: float

    def name(self, prefix: str) -> str:
        """``<prefix><joint>_<axis>``, its name in the robot model and ``joint_states``."""
        return f"{prefix}{self.joint}_{self.axis}"


def chain_axes(links: int) -> list[tuple[str, int]]:
    """The whole chain of an arm of ``links`` links: ``(axis, joint)`` in order."""
    return [(a, i) for i in range(1, links) for a in DIAGONAL_AXES] + [(a, links) for a in LAST_AXES]


def joint_slots(j: int, links: int) -> list[int]:
    """The positions in the chain's values of the 0-based joint ``j`` of an arm of
    ``links`` links (two, or three for the last joint)."""
    return [2 * j, 2 * j + 1] if j < links - 1 else [2 * j, 2 * j + 1, 2 * j + 2]


def diagonal_rest(before: str, here: str) -> list[float]:
    """The rest values ``ne``, ``nw`` of a joint between links facing ``before`` and ``here``
    (not the last joint).

    >>> [v / math.pi for v in diagonal_rest("N", "N")], [v / math.pi for v in diagonal_rest("E", "S")]
    ([-2.0, 0.0], [0.0, -1.0])
    """
    pair = before + here
    return [-math.pi * pair.count("N") + 0.0, -math.pi * pair.count("S") + 0.0]


def joint_rest(letters: Sequence[str], j: int, height: float | None = None) -> list[float]:
    """The rest values of the 0-based joint ``j`` of the state spelt by ``letters``
    (``height``: that of joint ``n - 2``, for the last joint, if known)."""
    n = len(letters)
    before = letters[j - 1] if j else "E"
    if j < n - 1:
        return diagonal_rest(before, letters[j])
    if height is None:
        height = sum(HEIGHT[d] for d in letters[: max(0, n - 2)])
    turned = sum(d != "E" for d in letters[:-1]) % 2 == 1
    return [math.pi * height, 0.0, (-1.0 if turned else 1.0) * (_ANGLE[letters[-1]] - _ANGLE[before]) + 0.0]


def rest_joint_values(word: str) -> np.ndarray:
    """The ``2n + 1`` values of the chain at the state ``word`` at rest (the formulas of
    the module docstring)."""
    n = len(word)
    letters = np.frombuffer(word.encode(), dtype=np.uint8)[: max(0, n - 1)]
    north, south = (np.asarray(letters == ord(d), dtype=float) for d in "NS")
    pairs = np.stack([north + np.concatenate([[0.0], north[:-1]]), south + np.concatenate([[0.0], south[:-1]])], axis=1)
    out: np.ndarray = np.concatenate([-math.pi * pairs.ravel(), joint_rest(word, n - 1)]) + 0.0
    return out


def relative_rotations(frames: np.ndarray) -> np.ndarray:
    """Every link's orientation in the frame of the link before it (the base's is the
    identity): ``frames[i - 1]^T frames[i]``."""
    before = np.concatenate([np.eye(3)[None], frames[:-1]])
    out: np.ndarray = np.einsum("nji,njk->nik", before, frames)
    return out


def joint_inverse(m: np.ndarray, last: bool) -> np.ndarray:
    """The values of joints (``last``: roll, pitch, yaw; else ne, nw) whose relative
    rotations are ``m`` (``... x 3 x 3``), in closed form on the ``atan2`` branches in
    ``(-pi, pi]``: ``Rot(ne, a) Rot(nw, b)`` turns ``nw`` into ``cos a nw + sin a z`` and
    its transpose ``ne`` into ``cos b ne + sin b z``.

    >>> bool(np.allclose(joint_inverse(rotation(_NE, -1.0) @ rotation(_NW, 0.5), last=False), [-1.0, 0.5]))
    True
    """
    m = np.asarray(m, dtype=float)
    if last:
        return np.stack([np.arctan2(-m[..., 1, 2], m[..., 2, 2]), np.arcsin(np.clip(m[..., 0, 2], -1.0, 1.0)),
                         np.arctan2(-m[..., 0, 1], m[..., 0, 0])], axis=-1)
    turned, back = m @ _NW, np.swapaxes(m, -1, -2) @ _NE
    return np.stack([np.arctan2(turned[..., 2], turned @ _NW), np.arctan2(back[..., 2], back @ _NE)], axis=-1)


def joint_rate_inverse(omega: np.ndarray, values: np.ndarray, last: bool) -> np.ndarray:
    """The rates of joints' values (at ``values``, ``... x 2`` or ``... x 3``) that turn
    the links after them at the angular velocities ``omega`` (``... x 3``, in the frames
    of the links before them), in closed form: the diagonal axes ``ne`` and ``Rot(ne,
    a) nw`` are perpendicular, and the last joint's ``cos(pitch) >= cos(pi/4)``.

    >>> joint_rate_inverse(np.array([0.0, 0.0, 2.0]), np.zeros(3), last=True).tolist()
    [0.0, 0.0, 2.0]
    """
    omega, values = np.asarray(omega, dtype=float), np.asarray(values, dtype=float)
    if not last:
        a = values[..., 0]
        return np.stack([omega @ _NE, np.cos(a) * (omega @ _NW) + np.sin(a) * omega[..., 2]], axis=-1)
    c1, s1, c2, s2 = np.cos(values[..., 0]), np.sin(values[..., 0]), np.cos(values[..., 1]), np.sin(values[..., 1])
    yaw = (c1 * omega[..., 2] - s1 * omega[..., 1]) / c2
    return np.stack([omega[..., 0] - yaw * s2, c1 * omega[..., 1] + s1 * omega[..., 2], yaw], axis=-1)


def chain_pose(values: np.ndarray) -> ArmPose:
    """The forward kinematics of the chain: the pose of the arm at the chain's ``2n + 1``
    values (grid units; every link 1 long along its ``x`` axis)."""
    q = np.asarray(values, dtype=float).ravel()
    n = (len(q) - 1) // 2
    frames = np.empty((n, 3, 3))
    points = np.zeros((n + 1, 3))
    frame = np.eye(3)
    for k, (axis, joint) in enumerate(chain_axes(n)):
        frame = frame @ rotation(np.array(AXIS_VECTORS[axis]), float(q[k]))
        if axis in ("nw", "yaw"):  # the joint's last turn: the frame is link ``joint``'s
            frames[joint - 1] = frame
            points[joint] = points[joint - 1] + frame[:, 0]
    return ArmPose(points, frames)


def joint_limits(geometry: Geometry) -> np.ndarray:
    """The ``(2n + 1) x 2`` bounds ``(lower, upper)`` of the chain's values: their range
    over every state and every move of an arm of ``geometry`` (tested to be admitted, and
    the diagonal joints' and the roll's reached, on small arms of each kind).

    ``ne_i`` reaches ``-2 pi`` where links ``i - 1, i`` can both face ``N`` (a grid at
    least 2 high, ``i >= 2``), else ``-pi``; ``nw_i`` is ``-2 pi`` where they can both face
    ``S`` (``i >= 5``: ``NNESS``), ``-pi`` where one can (``i >= 3``: ``NES``), else
    ``0``; the last roll is ``pi`` times the greatest height of joint ``n - 2``.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> (joint_limits(ArmGeometry(3, 1)) / math.pi).tolist()
    [[-1.0, 0.0], [0.0, 0.0], [-1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [-0.25, 0.25], [-0.5, 0.5]]
    """
    n, width, down = geometry.links, geometry.width, "S" in geometry.directions
    out = []
    for i in range(1, n):
        ne = 2 if width >= 2 and i >= 2 else 1
        nw = 2 if down and width >= 2 and i >= 5 else (1 if down and i >= 3 else 0)
        out += [(-math.pi * ne, 0.0), (-math.pi * nw + 0.0, 0.0)]
    high = max(0, min(width, n - 2))
    tilt = PITCH_LIMIT if n >= 3 else 0.0
    out += [(0.0, math.pi * high), (-tilt, tilt), (-YAW_LIMIT, YAW_LIMIT)]
    return np.array(out)


def movable_joints(geometry: Geometry) -> list[ChainJoint]:
    """The joints of the chain that some move of the arm turns (bounds not ``[0, 0]``),
    in order: the robot model's revolute joints and the names of ``joint_states``."""
    return [ChainJoint(k, joint, axis, float(lo), float(hi))
            for k, ((axis, joint), (lo, hi)) in enumerate(zip(chain_axes(geometry.links), joint_limits(geometry),
                                                              strict=True)) if hi > lo]


def state_positions(word: str, geometry: Geometry) -> np.ndarray:
    """The values of the movable joints (:func:`movable_joints`) at the state ``word``:
    what ``joint_states`` carries at rest.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> (state_positions("NE", ArmGeometry(2, 1)) / math.pi).tolist()
    [-1.0, 0.5]
    """
    out: np.ndarray = rest_joint_values(word)[[j.slot for j in movable_joints(geometry)]]
    return out


def joint_names(prefix: str, geometry: Geometry) -> list[str]:
    """The names of the movable joints (:func:`movable_joints`), ``<prefix><i>_<axis>``.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> joint_names("j", ArmGeometry(3, 1))
    ['j1_ne', 'j2_ne', 'j3_roll', 'j3_pitch', 'j3_yaw']
    """
    return [j.name(prefix) for j in movable_joints(geometry)]
