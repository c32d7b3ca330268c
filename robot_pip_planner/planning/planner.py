"""Plan optimal motions of an arm with its PIP (section ``sec:optimization``).

:func:`plan` reroots at the start (implicitly, through :func:`~robot_pip_planner.poset.intervals.interval`),
takes the ideal ``B`` of the goal, and returns a :class:`Plan` for one metric:

``moves``  fewest moves: a linear extension of ``B``, one move per step, ``|B|`` moves.
``steps``  fewest steps of simultaneous moves: the normal cube path, ``d(B)`` steps.
``time``   least time with partial moves allowed (the l-infinity metric): the same
           ``d(B)`` steps, as a timed schedule where each move of step ``k`` runs
           during ``[k-1, k] * move_duration``.
``euclidean``  the CAT(0) geodesic of the state complex (:mod:`robot_pip_planner.planning.euclidean`):
           ``euclidean_length`` and :attr:`Plan.euclidean`, every move with its interval
           of the path parameter; ``steps`` stay those of the normal cube path.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> p = plan(make_arm("strip", links=9), "home", "{1,4,7,9}")
>>> p.num_moves, p.num_steps, p.states[-1]
(19, 10, 'NEESEENES')
>>> [str(m) for m in p.steps[0]]
['links 9 E->N']
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..errors import InvalidInputError
from .euclidean import EuclideanPath, euclidean_path
from ..models.base import AnyModel, Move
from ..models.geometry import ArmGeometry
from ..poset.intervals import Interval, count_linear_extensions, interval, normal_cube_path

__all__ = ["Plan", "ScheduledMove", "plan", "plan_interval", "METRICS"]

#: The metrics :func:`plan` accepts.
METRICS: tuple[str, ...] = ("moves", "steps", "time", "euclidean")


class ScheduledMove(NamedTuple):
    """A move and the time interval (seconds) during which it runs."""

    move: Move
    start: float
    end: float


@dataclass(frozen=True)
class Plan:
    """An optimal plan from ``start`` to ``goal`` (direction words) for one metric."""

    arm: str
    links: int
    metric: str
    start: str
    goal: str
    move_duration: float
    num_moves: int
    num_steps: int
    steps: tuple[tuple[Move, ...], ...]
    states: tuple[str, ...]
    optimal_move_sequences: int | None
    euclidean_length: float | None = None
    #: The geodesic (metric ``euclidean`` only).
    euclidean: EuclideanPath | None = None
    #: The arm's grid (``None`` for a model without one).
    geometry: ArmGeometry | None = None

    @property
    def width(self) -> int | None:
        """The height of the arm's grid (``None`` without a grid)."""
        return None if self.geometry is None else self.geometry.width

    @property
    def duration(self) -> float:
        """Seconds the returned schedule takes: one ``move_duration`` per step."""
        return len(self.steps) * self.move_duration

    @property
    def times(self) -> list[float]:
        """Time (seconds from the start) at which each of :attr:`states` is reached."""
        return [k * self.move_duration for k in range(len(self.states))]

    @property
    def schedule(self) -> list[ScheduledMove]:
        """Every move with its time interval: step ``k`` runs during ``[k-1, k] * move_duration``."""
        d = self.move_duration
        return [ScheduledMove(m, k * d, (k + 1) * d) for k, step in enumerate(self.steps) for m in step]

    def to_json(self) -> dict:
        """The plan as the CLI's JSON object."""
        return {
            "arm": self.arm,
            "links": self.links,
            "width": self.width,
            "metric": self.metric,
            "start": self.start,
            "goal": self.goal,
            "num_moves": self.num_moves,
            "num_steps": self.num_steps,
            "duration": self.duration,
            "euclidean_length": self.euclidean_length,
            "optimal_move_sequences": self.optimal_move_sequences,
            "steps": [[m.to_json() for m in step] for step in self.steps],
            "states": list(self.states),
        } | ({} if self.euclidean is None else {"schedule": self.euclidean.schedule_json()})


def plan_interval(arm: AnyModel, start: str, goal: str) -> tuple[str, str, Interval]:
    """Parse ``start`` and ``goal`` and return their words and the poset ``B``."""
    a = arm.parse_state(start)
    b = arm.parse_state(goal)
    return a, b, interval(arm.pip, arm.ideal(a), arm.ideal(b))


def _check_options(metric: str, move_duration: float) -> None:
    if metric not in METRICS:
        raise InvalidInputError(f"unknown metric {metric!r} (choose from: {', '.join(METRICS)})")
    if isinstance(move_duration, bool) or not isinstance(move_duration, (int, float)) or not (
        math.isfinite(move_duration) and move_duration > 0
    ):
        raise InvalidInputError(f"move duration must be a positive number of seconds, got {move_duration!r}")


def plan(arm: AnyModel, start: str, goal: str, metric: str = "steps", *, move_duration: float = 1.0) -> Plan:
    """Plan an optimal motion of ``arm`` from ``start`` to ``goal`` for ``metric``.

    ``start`` and ``goal`` may be in any notation :meth:`Arm.parse_state` accepts.
    Raises :class:`~robot_pip_planner.errors.InvalidInputError` on a bad state, metric
    or duration.
    """
    _check_options(metric, move_duration)
    a, b, iv = plan_interval(arm, start, goal)
    normal = normal_cube_path(iv)
    layers = [[x] for step in normal for x in step] if metric == "moves" else normal

    def move_of(x: int) -> Move:
        m = arm.describe_element(x)
        return m.inverse() if x in iv.undo else m

    steps = tuple(tuple(move_of(x) for x in layer) for layer in layers)
    states = [a]
    for step in steps:
        states.append(arm.advance(states[-1], step))
    if states[-1] != b:  # pragma: no cover - would be a bug in the PIP
        raise AssertionError(f"plan ends in {states[-1]!r}, not the goal {b!r}")
    count = count_linear_extensions(iv)  # None when too many to count quickly
    euclid = euclidean_path(a, iv, move_of, arm.advance, normal) if metric == "euclidean" else None
    return Plan(
        arm=arm.name,
        links=arm.size,
        metric=metric,
        start=a,
        goal=b,
        move_duration=float(move_duration),
        num_moves=len(iv),
        num_steps=len(normal),
        steps=steps,
        states=tuple(states),
        optimal_move_sequences=count,
        euclidean_length=None if euclid is None else euclid.length,
        euclidean=euclid,
        geometry=arm.geometry,
    )
