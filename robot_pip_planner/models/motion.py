"""The arm in space: the pose of every link, at rest and during moves.

This is the one motion model of the package: the robot model's joint values
(:mod:`robot_pip_planner.models.kinematics`), the planner's trajectories, the simulated
arm's ``joint_states``, its markers and the 3D pictures all read poses from here.
Lengths are in grid units (a link is 1 long), the base sits at the origin, the arm's
plane is ``z = 0`` and ``+z`` is up, out of the plane.

*A link's pose* is its first joint (the point it turns about) and its frame: ``x``
along the link, ``z`` the normal of its top face, ``y = z x x``.  At rest every link
lies in the plane, from joint ``i - 1`` to joint ``i``, with its top face up (``z =
+z``) or *turned over* (``z = -z``): a corner switch turns its two links over, and an
end flip does not.  Which links are turned over is a function of the state
(:func:`turned_over`): the state complex is CAT(0), so every loop of moves is made of
squares of commuting moves, which turn every link over twice or not at all; from
``home`` (nothing turned over) a link ``i < n`` has been turned over an odd number of
times exactly when it is vertical, and the last link when an odd number of the others
are vertical.

*Moves* (a step's moves, or the moves in progress at a point of the state complex,
each with its own fraction ``f`` in ``[0, 1]``):

* a corner switch of links ``i, i+1`` turns both links rigidly by ``pi f`` about the
  axis through joints ``i - 1`` and ``i + 1`` (the diagonal of their unit square), the
  middle joint passing over the plane, on the ``+z`` side (:data:`FLIP_SIDE`); at
  ``f = 1`` the two links lie on the other two sides of the square, turned over;
* an end flip turns the last link by ``90 f`` degrees in the plane about joint ``n - 1``,
  the short way;
* every other link stays where it is.

Every joint that is not the middle joint of a corner switch or the tip of an end flip
keeps its lattice point.  The shadow of a pose on the plane is the plane geometry of
:func:`robot_pip_planner.models.geometry.link_vectors`.

Examples
--------
Half-way through switching the corner ``EN`` of links 1, 2, the middle joint is
``sqrt(2)/2`` above the centre of the square:

>>> from robot_pip_planner.models.base import Move
>>> pose = arm_pose("EN", [Move((1, 2), "EN", "NE")], 0.5)
>>> [round(float(c), 6) + 0.0 for c in pose.points[1]]
[0.5, 0.5, 0.707107]
>>> turned_over("EN"), turned_over("NE")
((False, False), (True, True))
>>> [round(float(c), 9) + 0.0 for c in arm_pose("EN", [Move((1, 2), "EN", "NE")], 1.0).frames[0][:, 2]]
[0.0, 0.0, -1.0]
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import NamedTuple

import numpy as np

from .geometry import HEIGHT, STEP, MoveLike, check_move, move_fractions

__all__ = [
    "FLIP_SIDE",
    "UP",
    "ArmPose",
    "MoveMotion",
    "arm_pose",
    "move_motions",
    "rest_frames",
    "rest_pose",
    "rotation",
    "turned_over",
]

#: The side of the plane a corner switch's middle joint passes: ``+1``, over it (``z > 0``).
FLIP_SIDE = 1.0

#: The plane's normal, ``+z``.
UP = np.array([0.0, 0.0, 1.0])


class ArmPose(NamedTuple):
    """Where an arm of ``n`` links is: ``points`` (``(n + 1) x 3``: the base, every joint
    and the tip) and ``frames`` (``n x 3 x 3``: the orientation of every link, its
    columns the link's ``x``, ``y`` and ``z`` axes), in grid units."""

    points: np.ndarray
    frames: np.ndarray


class MoveMotion(NamedTuple):
    """A move as a rigid motion: the links it turns (0-based), the point its axis passes
    through, the unit axis (turning counter-clockwise about it) and the whole angle."""

    links: tuple[int, ...]
    pivot: np.ndarray
    axis: np.ndarray
    angle: float


def rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation by ``angle`` about the unit vector ``axis`` (Rodrigues' formula).

    >>> np.round(rotation(UP, math.pi / 2) @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])
    """
    k = np.asarray(axis, dtype=float)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    out: np.ndarray = np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * (cross @ cross)
    return out


def turned_over(word: str) -> tuple[bool, ...]:
    """Which links of the state ``word`` lie turned over (top face down; see the module
    docstring): link ``i < n`` when it is vertical, link ``n`` when an odd number of
    links ``1 .. n-1`` are.

    >>> turned_over("NEESEENES")
    (True, False, False, True, False, False, True, False, True)
    """
    vertical = [d != "E" for d in word[:-1]]
    return (*vertical, sum(vertical) % 2 == 1) if word else ()


#: Unit vector of each direction, in space.
_DIRECTION = {d: np.array([dx, dy, 0.0]) for d, (dx, dy) in STEP.items()}


def rest_frames(word: str) -> np.ndarray:
    """The ``n x 3 x 3`` frames of the links of ``word`` at rest.

    >>> rest_frames("N")[0].tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    n = len(word)
    x = np.array([_DIRECTION[d] for d in word]).reshape(n, 3)
    z = np.where(np.array(turned_over(word), dtype=bool)[:, None], -UP, UP).reshape(n, 3)
    return np.stack([x, np.cross(z, x), z], axis=2)


def rest_pose(word: str) -> ArmPose:
    """The pose of ``word`` at rest: every joint on its lattice point, in the plane."""
    points = np.zeros((len(word) + 1, 3))
    points[1:, :2] = np.cumsum(np.array([STEP[d] for d in word], dtype=float).reshape(len(word), 2), axis=0)
    return ArmPose(points, rest_frames(word))


def move_motions(word: str, moves: Iterable[MoveLike]) -> list[MoveMotion]:
    """The rigid motion of every move (checked to fit ``word``: a corner switch or an
    end flip; raises :class:`~robot_pip_planner.errors.IllegalMoveError` otherwise).

    >>> from robot_pip_planner.models.base import Move
    >>> m, = move_motions("EN", [Move((2,), "N", "E")])
    >>> m.links, m.pivot.tolist(), m.axis.tolist(), m.angle == math.pi / 2
    ((1,), [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], True)
    """
    points = rest_pose(word).points
    out = []
    for m in moves:
        check_move(word, m)
        if len(m.links) == 2:
            i = m.links[0]  # links i, i+1 (1-based) turn about joints i-1 and i+1
            a, c = points[i - 1], points[i + 1]
            axis = (c - a) / math.sqrt(2.0)
            # the sense that lifts the middle joint to the FLIP_SIDE of the plane
            r = points[i] - (a + c) / 2
            sense = math.copysign(1.0, float(axis[0] * r[1] - axis[1] * r[0]) * FLIP_SIDE)  # (axis x r) . z
            out.append(MoveMotion((i - 1, i), a, sense * axis, math.pi))
        else:
            i = m.links[0]
            turn = STEP[m.from_dirs][0] * HEIGHT[m.to_dirs] - HEIGHT[m.from_dirs] * STEP[m.to_dirs][0]
            out.append(MoveMotion((i - 1,), points[i - 1], turn * UP + 0.0, math.pi / 2))
    return out


def arm_pose(word: str, moves: Sequence[MoveLike] = (), fraction: float | Sequence[float] = 0.0) -> ArmPose:
    """The pose of ``word`` with ``moves`` done to ``fraction`` (one number for all, or
    one per move): the moves are legal in ``word``, on disjoint links, and span a cube.
    Raises :class:`~robot_pip_planner.errors.InvalidInputError` for a fraction outside
    ``[0, 1]`` or a move that does not fit.

    >>> from robot_pip_planner.models.base import Move
    >>> pose = arm_pose("EE", [Move((2,), "E", "N")], 1.0)
    >>> np.round(pose.points, 12).tolist()[-1]
    [1.0, 1.0, 0.0]
    """
    fractions = move_fractions(moves, fraction)
    pose = rest_pose(word)
    points, frames = pose.points, pose.frames
    for motion, f in zip(move_motions(word, moves), fractions, strict=True):
        turn = rotation(motion.axis, motion.angle * f)
        for i in motion.links:
            frames[i] = turn @ frames[i]
        moving = motion.links[0] + 1  # a corner's middle joint, or the tip
        points[moving] = motion.pivot + turn @ (points[moving] - motion.pivot)
    return ArmPose(points, frames)
