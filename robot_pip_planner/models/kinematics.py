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

*During moves* the values are the closed-form inverse of the chain (``atan2`` and
``asin``) at the pose of the motion model, on the branch nearest to the rest values
interpolated by the moves' fractions; they are continuous in the fractions and meet the
rest values of the next state.  :func:`joint_rates` gives their time derivatives and
:func:`chain_pose` the forward kinematics.

Examples
--------
>>> [name for name, _ in chain_axes(2)]
['ne', 'nw', 'roll', 'pitch', 'yaw']
>>> np.round(rest_joint_values("NE") / math.pi, 12) + 0.0
array([-1. ,  0. ,  0. ,  0. ,  0.5])
>>> from robot_pip_planner.models.base import Move
>>> half = joint_values("EEN", [Move((2, 3), "EN", "NE")], 0.5)
>>> bool(np.allclose(chain_pose(half).points, arm_pose("EEN", [Move((2, 3), "EN", "NE")], 0.5).points))
True
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .base import Geometry
from .geometry import HEIGHT, STEP, MoveLike, move_fractions
from .motion import ArmPose, MoveMotion, arm_pose, move_motions, rotation, turned_over

__all__ = [
    "AXIS_VECTORS",
    "DIAGONAL_AXES",
    "LAST_AXES",
    "PITCH_LIMIT",
    "YAW_LIMIT",
    "ChainJoint",
    "chain_axes",
    "chain_pose",
    "joint_limits",
    "joint_names",
    "joint_rates",
    "joint_values",
    "movable_joints",
    "moved_joints",
    "relative_rotations",
    "rest_joint_values",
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


def _diagonal_rest(before: str, here: str) -> tuple[float, float]:
    """``ne``, ``nw`` at rest of a joint between links facing ``before`` and ``here``."""
    pair = before + here
    return (-math.pi * pair.count("N"), -math.pi * pair.count("S"))


def _last_rest(word: str) -> tuple[float, float, float]:
    """``roll``, ``pitch``, ``yaw`` of the last joint of ``word`` at rest."""
    n = len(word)
    height = sum(HEIGHT[d] for d in word[: max(0, n - 2)])
    before = word[-2] if n > 1 else "E"
    sign = -1.0 if turned_over(word)[-1] else 1.0
    return (math.pi * height, 0.0, sign * (_ANGLE[word[-1]] - _ANGLE[before]) + 0.0)


def rest_joint_values(word: str) -> np.ndarray:
    """The ``2n + 1`` values of the chain at the state ``word`` at rest (the formulas of
    the module docstring)."""
    pairs = [_diagonal_rest(word[i - 1] if i else "E", word[i]) for i in range(len(word) - 1)]
    return np.array([v for pair in pairs for v in pair] + list(_last_rest(word)), dtype=float)


def relative_rotations(frames: np.ndarray) -> np.ndarray:
    """Every link's orientation in the frame of the link before it (the base's is the
    identity): ``frames[i - 1]^T frames[i]``."""
    before = np.concatenate([np.eye(3)[None], frames[:-1]])
    out: np.ndarray = np.einsum("nji,njk->nik", before, frames)
    return out


def _inverse(m: np.ndarray, last: bool) -> list[float]:
    """The joint values of one joint (``last``: roll, pitch, yaw; else ne, nw) whose
    relative rotation is ``m``, on the ``atan2`` branches."""
    if last:
        return [math.atan2(-m[1, 2], m[2, 2]), math.asin(max(-1.0, min(1.0, m[0, 2]))),
                math.atan2(-m[0, 1], m[0, 0])]
    turned, back = m @ _NW, m.T @ _NE  # Rot(ne, a) nw, and Rot(nw, -b) ne
    return [math.atan2(float(_Z @ turned), float(_NW @ turned)), math.atan2(float(_Z @ back), float(_NE @ back))]


def _slots(j: int, n: int) -> list[int]:
    """The positions in the chain's values of joint ``j`` (0-based)."""
    return [2 * j, 2 * j + 1] if j < n - 1 else [2 * j, 2 * j + 1, 2 * j + 2]


def moved_joints(motions: Sequence[MoveMotion], links: int) -> list[int]:
    """The 0-based joints whose values the moves change: those between a moving link and
    a link that does not move with it (a corner's two links turn together)."""
    moving = {i: k for k, m in enumerate(motions) for i in m.links}
    return [j for j in range(links) if (j - 1 in moving or j in moving) and moving.get(j - 1) != moving.get(j, -1)]


def _reference(word: str, moves: Sequence[MoveLike], fractions: Sequence[float], rest: np.ndarray) -> np.ndarray:
    """The rest values plus every move's change of them, times its fraction."""
    ref = rest.copy()
    for m, f in zip(moves, fractions, strict=True):
        after = list(word)
        for i, d in zip(m.links, m.to_dirs, strict=True):
            after[i - 1] = d
        ref += f * (rest_joint_values("".join(after)) - rest)
    return ref


def joint_values(word: str, moves: Sequence[MoveLike] = (), fraction: float | Sequence[float] = 0.0) -> np.ndarray:
    """The ``2n + 1`` values of the chain at ``word`` with ``moves`` done to ``fraction``
    (one number, or one per move): the inverse of the chain at the pose of
    :func:`~robot_pip_planner.models.motion.arm_pose`, on the branch of the continuous
    motion from the rest values of ``word``.

    >>> from robot_pip_planner.models.base import Move
    >>> q = joint_values("EE", [Move((2,), "E", "N")], 0.5)
    >>> bool(np.allclose(q, [0.0, 0.0, 0.0, 0.0, math.pi / 4]))
    True
    """
    fractions = move_fractions(moves, fraction)
    n = len(word)
    values = rest_joint_values(word)
    joints = moved_joints(move_motions(word, moves), n)
    if not joints:
        return values
    rel = relative_rotations(arm_pose(word, moves, fractions).frames)
    ref = _reference(word, moves, fractions, values)
    for j in joints:
        slots = _slots(j, n)
        raw = np.array(_inverse(rel[j], j == n - 1))
        turns = [0, 1] if j < n - 1 else [0, 2]  # the atan2 values; the pitch is an asin
        near = raw[turns] + 2.0 * math.pi * np.round((ref[slots][turns] - raw[turns]) / (2.0 * math.pi))
        raw[turns] = near
        values[slots] = raw
    return values


def joint_rates(word: str, moves: Sequence[MoveLike], fraction: float | Sequence[float],
                rates: float | Sequence[float]) -> np.ndarray:
    """The time derivatives of :func:`joint_values` when every move's fraction grows at
    its rate (per second; one number for all, or one per move).

    >>> from robot_pip_planner.models.base import Move
    >>> bool(np.allclose(joint_rates("EE", [Move((2,), "E", "N")], 0.3, 2.0), [0, 0, 0, 0, math.pi]))
    True
    """
    fractions = move_fractions(moves, fraction)
    per = [float(rates)] * len(fractions) if isinstance(rates, (int, float)) else [float(r) for r in rates]
    motions, n = move_motions(word, moves), len(word)
    out = np.zeros(2 * n + 1)
    frames = arm_pose(word, moves, fractions).frames
    spin = np.zeros((n + 1, 3))  # the angular velocity of every link (index 0: the base)
    for motion, rate in zip(motions, per, strict=True):
        for i in motion.links:
            spin[i + 1] = rate * motion.angle * motion.axis
    q = joint_values(word, moves, fractions)
    for j in moved_joints(motions, n):
        omega = (frames[j - 1] if j else np.eye(3)).T @ (spin[j + 1] - spin[j])  # in the frame before the joint
        s = _slots(j, n)
        if j < n - 1:  # omega = a' ne + b' Rot(ne, a) nw, two perpendicular axes
            out[s] = [omega @ _NE, omega @ (rotation(_NE, q[s[0]]) @ _NW)]
            continue
        c1, s1, c2, s2 = math.cos(q[s[0]]), math.sin(q[s[0]]), math.cos(q[s[1]]), math.sin(q[s[1]])
        yaw = (c1 * omega[2] - s1 * omega[1]) / c2
        out[s] = [omega[0] - yaw * s2, c1 * omega[1] + s1 * omega[2], yaw]
    return out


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


def joint_names(prefix: str, geometry: Geometry) -> list[str]:
    """The names of the movable joints (:func:`movable_joints`), ``<prefix><i>_<axis>``.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> joint_names("j", ArmGeometry(3, 1))
    ['j1_ne', 'j2_ne', 'j3_roll', 'j3_pitch', 'j3_yaw']
    """
    return [j.name(prefix) for j in movable_joints(geometry)]
