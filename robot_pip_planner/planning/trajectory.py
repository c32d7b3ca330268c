"""A plan as a joint trajectory a controller can follow: times, positions and velocities
of the robot model's movable joints, as arrays (no ROS; :mod:`robot_pip_planner.ros.conversions`
fills a ``trajectory_msgs/JointTrajectory`` from them).

The arm goes through a plan as the motion model says
(:mod:`robot_pip_planner.models.motion`): with the metrics ``moves``, ``steps`` and
``time``, step ``k`` runs its moves together, each from fraction 0 to 1 during ``[k, k +
1] * move_duration``; with the metric ``euclidean`` the plan's time is its arc length
(:attr:`Plan.duration` for the whole geodesic) and each move of ``B`` runs evenly through
its interval, so between two breakpoints of the geodesic some moves are in progress, each
at its own pace (:func:`plan_segments`); with the metric ``time`` and durations
(:attr:`Plan.timed <robot_pip_planner.planning.planner.Plan.timed>`) each move runs from
its start to its end in the earliest-start schedule, and the stretches lie between any
two instants where a move starts or ends (the moves overlap as the simulated arm carries
out the schedule command).

Every segment is sampled at ``ceil(points_per_step * f)`` equal intervals of time, ``f``
the largest change of a move's fraction in it (``points_per_step`` for a whole step).
The joints about the diagonals move linearly in time (:mod:`robot_pip_planner.models.kinematics`),
so linear interpolation between the points is exact for every link but the last, and
with :data:`DEFAULT_POINTS_PER_STEP` = 12 it keeps every point of the arm within
:data:`INTERPOLATION_TOLERANCE` (1% of a link length) of the true motion, on any arm
(the worst, a corner switch under the last link, strays by 0.85%; tested on the plans
between all pairs of states of small arms of each kind).  Velocities are the derivatives
of the motion; where it has two (a state between two steps, a breakpoint where a move
starts or ends) the point carries their mean.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.planner import plan
>>> t = plan_trajectory(plan(make_arm("strip", 9), "home", "{1,4,7,9}", move_duration=0.5))
>>> len(t.times), float(t.times[12]), [j.name("joint") for j in t.joints][:3]
(121, 0.5, ['joint1_ne', 'joint2_ne', 'joint3_ne'])
>>> t.positions.shape == t.velocities.shape == (121, len(t.joints))
True
"""
from __future__ import annotations

import heapq
import math
from collections.abc import Iterator
from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError
from ..models.base import Feature, Move
from ..models.joint_motion import MovingChain
from ..models.kinematics import ChainJoint, movable_joints, rest_joint_values
from .euclidean import EuclideanPath
from .planner import Plan
from .timed import TimedPlan

__all__ = ["DEFAULT_POINTS_PER_STEP", "INTERPOLATION_TOLERANCE", "MAX_POINTS_PER_STEP", "Segment",
           "TrajectoryArrays", "check_points_per_step", "plan_segments", "plan_trajectory", "trajectory_points"]

#: Points per step of a trajectory when none is asked for: enough for linear
#: interpolation to stay within :data:`INTERPOLATION_TOLERANCE` of the motion.
DEFAULT_POINTS_PER_STEP = 12
#: Most points per step a trajectory may ask for.
MAX_POINTS_PER_STEP = 1000
#: What :data:`DEFAULT_POINTS_PER_STEP` guarantees: the distance, in link lengths, between
#: the arm moved by linearly interpolated joint values and the arm's true motion.
INTERPOLATION_TOLERANCE = 0.01


class Segment(NamedTuple):
    """A stretch of a plan's motion: the state ``word``, the moves in progress, each from
    fraction ``begin[i]`` to ``end[i]`` at a constant pace, from time ``t0`` to ``t1``."""

    word: str
    moves: tuple[Move, ...]
    begin: tuple[float, ...]
    end: tuple[float, ...]
    t0: float
    t1: float

    def intervals(self, points_per_step: int) -> int:
        """How many equal intervals of time the segment is sampled at."""
        return _intervals(points_per_step, max((abs(b - a) for a, b in zip(self.begin, self.end, strict=True)),
                                               default=0.0))


class TrajectoryArrays(NamedTuple):
    """A trajectory: ``times`` (seconds from the start, ``P``), the movable ``joints`` of
    the robot model and their ``positions`` and ``velocities`` (``P x J``)."""

    joints: list[ChainJoint]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray


def check_points_per_step(points_per_step: int) -> int:
    """``points_per_step`` if it is an integer in ``1 .. MAX_POINTS_PER_STEP``."""
    if isinstance(points_per_step, bool) or not isinstance(points_per_step, int) or not (
            1 <= points_per_step <= MAX_POINTS_PER_STEP):
        raise InvalidInputError(f"points per step must be an integer from 1 to MAX_POINTS_PER_STEP = "
                                f"{MAX_POINTS_PER_STEP}, got {points_per_step!r}")
    return points_per_step


class _Spans(NamedTuple):
    """Moves' intervals of time (``starts``, ``ends``) and the instants between stretches."""

    starts: np.ndarray
    ends: np.ndarray
    times: np.ndarray


def _schedule_spans(timed: TimedPlan) -> _Spans:
    """The schedule's moves and every instant where one starts or ends."""
    s = timed.schedule
    return _Spans(s.starts, s.ends, np.unique(np.concatenate([s.starts, s.ends, [0.0]])))


def _stretches(e: EuclideanPath | _Spans) -> Iterator[tuple[int, list[int], float]]:
    """For every stretch ``k`` between two breakpoints of the geodesic: the moves running
    through it (``start <= times[k]``, ``end >= times[k + 1]``) and the shortest of their
    intervals, found by one sweep over the moves sorted by start and by end."""
    starts, ends, times = np.asarray(e.starts), np.asarray(e.ends), e.times
    by_start, by_end = np.argsort(starts, kind="stable").tolist(), np.argsort(ends, kind="stable").tolist()
    running: dict[int, None] = {}
    widths: list[tuple[float, int]] = []  # a heap of the running moves' intervals (stale ones skipped)
    i = j = 0
    for k in range(len(times) - 1):
        t0, t1 = times[k], times[k + 1]
        while j < len(by_end) and ends[by_end[j]] < t1:
            running.pop(by_end[j], None)
            j += 1
        while i < len(by_start) and starts[by_start[i]] <= t0:
            m = by_start[i]
            if ends[m] >= t1:
                running[m] = None
                heapq.heappush(widths, (float(ends[m] - starts[m]), m))
            i += 1
        while widths and widths[0][1] not in running:
            heapq.heappop(widths)
        yield k, list(running), widths[0][0] if widths else math.inf


def _timed_segments(timed: TimedPlan) -> Iterator[Segment]:
    """The stretches of a schedule: between two instants where a move starts or ends,
    the state of the moves ended and the moves running, each at its own pace."""
    spans = _schedule_spans(timed)
    durations = spans.ends - spans.starts
    by_end, ended, word = np.argsort(spans.ends, kind="stable").tolist(), 0, timed.start
    for k, running, _ in _stretches(spans):
        t0, t1 = float(spans.times[k]), float(spans.times[k + 1])
        while ended < len(by_end) and spans.ends[by_end[ended]] <= t0:  # in order of end: respects B
            word = timed.model.advance(word, [timed.move(by_end[ended])])
            ended += 1
        ids = np.array(running, dtype=int)
        begin, end = ((t - spans.starts[ids]) / durations[ids] for t in (t0, t1))
        yield Segment(word, tuple(timed.move(i) for i in running), tuple(np.clip(begin, 0.0, 1.0).tolist()),
                      tuple(np.clip(end, 0.0, 1.0).tolist()), t0, t1)


def plan_segments(plan: Plan) -> Iterator[Segment]:
    """The stretches of ``plan``'s motion, in order (see the module docstring)."""
    if plan.timed is not None:
        yield from _timed_segments(plan.timed)
        return
    e = plan.euclidean
    if e is None:
        d = plan.move_duration
        for k, (word, step) in enumerate(zip(plan.states, plan.steps, strict=False)):
            yield Segment(word, tuple(step), (0.0,) * len(step), (1.0,) * len(step), k * d, (k + 1) * d)
        return
    starts, ends = np.asarray(e.starts), np.asarray(e.ends)
    for k, running, _ in _stretches(e):
        t0, t1 = e.times[k], e.times[k + 1]
        ids = np.array(running, dtype=int)
        begin, end = (np.clip((t - starts[ids]) / (ends[ids] - starts[ids]), 0.0, 1.0) for t in (t0, t1))
        yield Segment(e.base_states[k], tuple(e.moves[i] for i in running), tuple(begin.tolist()),
                      tuple(end.tolist()), t0 * plan.duration, t1 * plan.duration)


def trajectory_points(plan: Plan, points_per_step: int = DEFAULT_POINTS_PER_STEP) -> int:
    """How many points :func:`plan_trajectory` gives ``plan``, counted without building
    them (nor, for the euclidean metric, the stretches' states)."""
    check_points_per_step(points_per_step)
    e: EuclideanPath | _Spans | None = plan.euclidean if plan.timed is None else _schedule_spans(plan.timed)
    if e is None:
        return 1 + len(plan.steps) * points_per_step
    return 1 + sum(_intervals(points_per_step, (e.times[k + 1] - e.times[k]) / shortest)
                   for k, _, shortest in _stretches(e))


def _intervals(points_per_step: int, change: float) -> int:
    """The equal intervals a stretch is sampled at when its fastest move's fraction
    changes by ``change``."""
    return max(1, math.ceil(points_per_step * change - 1e-9))


def _sample(segment: Segment, points_per_step: int, slots: np.ndarray) -> tuple[np.ndarray, ...]:
    """Times, positions and velocities of ``segment``'s samples (both ends included)."""
    n = segment.intervals(points_per_step)
    chain = MovingChain(segment.word, segment.moves)
    begin, end = np.array(segment.begin), np.array(segment.end)
    span = segment.t1 - segment.t0
    rates = ((end - begin) / span).tolist() if span > 0 else [0.0] * len(begin)
    shares = np.linspace(0.0, 1.0, n + 1)
    fractions = np.clip(begin + shares[:, None] * (end - begin), 0.0, 1.0).reshape(n + 1, len(begin))
    positions = chain.values_at(fractions)[:, slots]
    velocities = chain.rates_at(fractions, rates)[:, slots]
    return segment.t0 + shares * span, positions, velocities


def plan_trajectory(plan: Plan, *, points_per_step: int = DEFAULT_POINTS_PER_STEP) -> TrajectoryArrays:
    """The joint trajectory of ``plan`` (see the module docstring).  Raises
    :class:`~robot_pip_planner.errors.InvalidInputError` for a plan without arm geometry
    or a ``points_per_step`` outside ``1 .. MAX_POINTS_PER_STEP``."""
    check_points_per_step(points_per_step)
    if Feature.JOINTS not in plan.features or plan.geometry is None:
        raise InvalidInputError("a plan without joints (no arm geometry) has no joint trajectory")
    joints = movable_joints(plan.geometry)
    slots = np.array([j.slot for j in joints], dtype=int)
    times, positions, velocities = [np.zeros(1)], [np.zeros((0, len(slots)))], [np.zeros((0, len(slots)))]
    last = None
    for segment in plan_segments(plan):
        t, q, v = _sample(segment, points_per_step, slots)
        if last is None:
            times[0], positions[0], velocities[0] = t[:1], q[:1], v[:1]
        else:
            velocities[-1][-1] = (last + v[0]) / 2  # the motion's two derivatives there
        times.append(t[1:])
        positions.append(q[1:])
        velocities.append(v[1:])
        last = v[-1]
    if last is None:  # no move: the start, at rest
        positions[0] = rest_joint_values(plan.start)[slots][None]
        velocities[0] = np.zeros((1, len(slots)))
    return TrajectoryArrays(joints, np.concatenate(times), np.vstack(positions), np.vstack(velocities))
