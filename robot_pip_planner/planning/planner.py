"""Plan optimal motions of an arm with its PIP (section ``sec:optimization``).

:func:`plan` reroots at the start (implicitly, through :func:`~robot_pip_planner.poset.intervals.interval`),
takes the ideal ``B`` of the goal, and returns a :class:`Plan` for one metric:

``moves``  fewest moves: a linear extension of ``B``, one move per step, ``|B|`` moves.
``steps``  fewest steps of simultaneous moves: the normal cube path, ``d(B)`` steps.
``time``   least time with partial moves allowed (the l-infinity metric): the same
           ``d(B)`` steps, as a timed schedule where each move of step ``k`` runs
           during ``[k-1, k] * move_duration``; with ``durations``
           (:mod:`robot_pip_planner.planning.durations`), the earliest-start schedule
           of moves of their own durations (:attr:`Plan.timed`,
           :mod:`robot_pip_planner.planning.timed`), the steps staying those of the
           normal cube path.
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
>>> from robot_pip_planner.planning.duration_forms import parse_durations
>>> t = plan(make_arm("strip", links=9), "home", "{1,4,7,9}", "time", durations=parse_durations("linear:2..1"))
>>> t.duration, t.timed.schedule.step_by_step_time, t.to_json()["schedule"][0]
(13.5, 14.5, {'links': [9], 'from': 'E', 'to': 'N', 'start': 0.0, 'end': 1.0})
"""
from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..models.base import AnyModel, Feature, Geometry, Move
from ..poset.intervals import Interval, count_linear_extensions, cube_path_arrays, normal_cube_path
from .course import ArmCourse, ListCourse, StatesView, StepsView
from .durations import Durations
from .euclidean import EuclideanPath, euclidean_path
from .timed import ScheduledMove, TimedPlan, timed_plan

__all__ = ["JSON_CHUNK_CHARS", "METRICS", "TIMED_METRIC", "Plan", "ScheduledMove", "check_metric", "plan", "plan_interval"]

#: The metrics :func:`plan` accepts.
METRICS: tuple[str, ...] = ("moves", "steps", "time", "euclidean")
#: The metric whose plans take ``durations``: the others count moves, steps or length.
TIMED_METRIC = "time"


@dataclass(frozen=True)
class Plan:
    """An optimal plan from ``start`` to ``goal`` (direction words) for one metric.

    :attr:`steps` and :attr:`states` are read-only sequences computed on demand from
    the plan's arrays (:mod:`robot_pip_planner.planning.course`): indexing, slicing,
    ``len`` and iteration never build the whole list; :meth:`state` computes one state.
    """

    #: The model's :attr:`~robot_pip_planner.models.base.Model.name` (the ``arm`` of the JSON).
    model_name: str
    #: The model's :attr:`~robot_pip_planner.models.base.Model.size`: letters of a state
    #: word, counted in :attr:`size_unit`.
    size: int
    metric: str
    start: str
    goal: str
    move_duration: float
    num_moves: int
    num_steps: int
    optimal_move_sequences: int | None
    #: The plan's moves as arrays, read by :attr:`steps` and :attr:`states`.
    course: ArmCourse | ListCourse = field(repr=False)
    euclidean_length: float | None = None
    #: The geodesic (metric ``euclidean`` only).
    euclidean: EuclideanPath | None = None
    #: The arm's grid (``None`` for a model without one).
    geometry: Geometry | None = None
    #: What :attr:`size` counts (``links``, ``vertices``, ``elements``): its JSON key.
    size_unit: str = "links"
    #: The model's :attr:`~robot_pip_planner.models.base.Model.width` (``None``: no grid).
    width: int | None = None
    #: What the model can do besides planning.
    features: Feature = Feature.NONE
    #: A state as JSON (the model's ``state_json``; default: the state's text).
    state_json: Callable[[str], object] | None = field(default=None, repr=False, compare=False)
    #: The earliest-start schedule with the moves' own durations (metric ``time`` with
    #: ``durations`` only; :attr:`steps` stay the normal cube path's).
    timed: TimedPlan | None = field(default=None, repr=False, compare=False)

    @property
    def steps(self) -> StepsView:
        """The steps, each a tuple of simultaneous moves."""
        return StepsView(self.course)

    @property
    def states(self) -> StatesView:
        """The start, then the state after each step."""
        return StatesView(self.course)

    def state(self, k: int) -> str:
        """The state after ``k`` steps (``k = -1``: the goal)."""
        word: str = self.states[k]
        return word

    @property
    def duration(self) -> float:
        """Seconds the returned schedule takes: one ``move_duration`` per step (with
        :attr:`timed`: the least time, the length of its schedule)."""
        if self.timed is not None:
            return self.timed.schedule.length
        return len(self.steps) * self.move_duration

    @property
    def times(self) -> list[float]:
        """Time (seconds from the start) at which each of :attr:`states` is reached when
        the steps are executed one after the other (with :attr:`timed`: each step as long
        as its slowest move)."""
        if self.timed is not None:
            return [0.0, *np.cumsum(self.timed.schedule.step_seconds).tolist()]
        return [k * self.move_duration for k in range(len(self.states))]

    @property
    def schedule(self) -> list[ScheduledMove]:
        """Every move with its time interval: step ``k`` runs during ``[k-1, k] * move_duration``
        (with :attr:`timed`: the earliest-start schedule, in order of start)."""
        if self.timed is not None:
            return list(self.timed.scheduled_moves())
        d = self.move_duration
        return [ScheduledMove(m, k * d, (k + 1) * d) for k, step in enumerate(self.steps) for m in step]

    def to_json(self) -> dict[str, Any]:
        """The plan as the CLI's JSON object."""
        out: dict[str, Any] = json.loads("".join(self.iter_json()))
        return out

    def iter_json(self, *, states: bool = True) -> Iterator[str]:
        """The JSON text of :meth:`to_json`, piece by piece (``states=False``: without
        the key ``states``); pieces join to the bytes ``json.dumps`` writes."""
        course = self.course
        js = self.state_json or str
        head = ({"arm": self.model_name, self.size_unit: self.size} | {k: getattr(self, k) for k in _HEAD_KEYS}
                | {"start": js(self.start), "goal": js(self.goal)})
        yield json.dumps(head, allow_nan=False)[:-1] + ', "steps": ['
        yield from _joined(course.iter_step_json())
        yield "]"
        if states:
            yield ', "states": ['
            yield from _joined(json.dumps(js(w)) for w in course.iter_states())
            yield "]"
        if self.euclidean is not None:
            yield ', "schedule": ' + json.dumps(self.euclidean.schedule_json(), allow_nan=False)
        if self.timed is not None:
            yield ", " + json.dumps(self.timed.summary_json(), allow_nan=False)[1:-1] + ', "schedule": '
            yield from self.timed.iter_schedule_json()
        yield "}"


#: The keys of :meth:`Plan.to_json` after ``arm`` and the size, before ``steps``, in order.
_HEAD_KEYS = ("width", "metric", "start", "goal", "num_moves", "num_steps", "duration",
              "euclidean_length", "optimal_move_sequences")

#: Pieces of JSON text gathered before :meth:`Plan.iter_json` hands them out.
_CHUNK = 4096
#: Characters after which :meth:`Plan.iter_json` hands out what it gathered, however few
#: pieces (a step of QR_2000 may hold a thousand moves): what writing a plan holds at once.
JSON_CHUNK_CHARS = 1 << 20


def _joined(items: Iterator[str]) -> Iterator[str]:
    """``", ".join(items)`` in chunks of :data:`_CHUNK` items or about
    :data:`JSON_CHUNK_CHARS` characters, whichever comes first."""
    buf: list[str] = []
    size, sep = 0, ""
    for item in items:
        buf.append(item)
        size += len(item)
        if len(buf) == _CHUNK or size >= JSON_CHUNK_CHARS:
            yield sep + ", ".join(buf)
            buf, size, sep = [], 0, ", "
    if buf:
        yield sep + ", ".join(buf)


def plan_interval(arm: AnyModel, start: str, goal: str) -> tuple[str, str, Interval]:
    """Parse ``start`` and ``goal`` and return their words and the poset ``B``."""
    a = arm.parse_state(start)
    b = arm.parse_state(goal)
    return a, b, arm.interval_between(a, b)


def check_metric(metric: str, *, shown: str | None = None) -> str:
    """``metric`` if it is one of :data:`METRICS`, else an :class:`InvalidInputError`
    quoting it as ``shown`` (default: its ``repr``).

    >>> check_metric("time")
    'time'
    """
    if metric not in METRICS:
        raise InvalidInputError(f"unknown metric {shown or repr(metric)} (choose from: {', '.join(METRICS)})")
    return metric


def _check_options(metric: str, move_duration: float, durations: Durations | None) -> None:
    check_metric(metric)
    if isinstance(move_duration, bool) or not isinstance(move_duration, (int, float)) or not (
        math.isfinite(move_duration) and move_duration > 0
    ):
        raise InvalidInputError(f"move duration must be a positive number of seconds, got {move_duration!r}")
    if durations is not None and metric != TIMED_METRIC:
        raise InvalidInputError(f"durations time the moves of the least-time schedule: they go with the metric "
                                f"{TIMED_METRIC}, not {metric} (which does not depend on how long moves take)")


def plan(arm: AnyModel, start: str, goal: str, metric: str = "steps", *, move_duration: float = 1.0,
         durations: Durations | None = None) -> Plan:
    """Plan an optimal motion of ``arm`` from ``start`` to ``goal`` for ``metric``.

    ``start`` and ``goal`` may be in any notation :meth:`Arm.parse_state` accepts.
    ``durations`` (metric ``time`` only) gives every move its own duration instead of
    ``move_duration``: the plan is then the earliest-start schedule (:attr:`Plan.timed`).
    Raises :class:`~robot_pip_planner.errors.InvalidInputError` on a bad state, metric
    or duration.
    """
    _check_options(metric, move_duration, durations)
    a, b, iv = plan_interval(arm, start, goal)
    order, bounds = cube_path_arrays(iv)
    num_steps = len(bounds) - 1
    if metric == "moves":
        bounds = np.arange(len(order) + 1, dtype=np.int64)
    course = _course(arm, a, iv, order, bounds)
    if course.state(course.num_steps) != b:  # pragma: no cover - would be a bug in the PIP
        raise AssertionError(f"plan ends in {course.state(course.num_steps)!r}, not the goal {b!r}")
    count = count_linear_extensions(iv)  # None when too many to count quickly
    timed = None if durations is None else timed_plan(arm, a, b, iv, durations, layers=(order, bounds))
    euclid = None
    if metric == "euclidean":
        normal = normal_cube_path(iv)
        euclid = euclidean_path(iv, _move_of(arm, iv), lambda o, k: _course(arm, a, iv, o, k), normal)
    return Plan(
        model_name=arm.name,
        size=arm.size,
        size_unit=arm.size_unit,
        metric=metric,
        start=a,
        goal=b,
        move_duration=float(move_duration),
        num_moves=len(iv),
        num_steps=num_steps,
        optimal_move_sequences=count,
        euclidean_length=None if euclid is None else euclid.length,
        euclidean=euclid,
        geometry=arm.geometry,
        width=arm.width,
        features=arm.features,
        course=course,
        state_json=arm.state_json,
        timed=timed,
    )


def _move_of(arm: AnyModel, iv: Interval) -> Callable[[int], Move]:
    """The move of element ``x`` of ``B`` from the start's side (undone if in ``I_a``)."""
    undo = iv.undo

    def move_of(x: int) -> Move:
        m: Move = arm.describe_element(x)
        return m.inverse() if x in undo else m

    return move_of


def _course(arm: AnyModel, start: str, iv: Interval, order: np.ndarray, bounds: np.ndarray) -> ArmCourse | ListCourse:
    """The plan's moves in ``order`` cut at ``bounds``: arrays for an arm, objects otherwise."""
    arrays = arm.move_arrays(iv) if iv.ids is not None or iv.data is not None else None
    if arrays is not None:
        return ArmCourse(start, arrays.take(order).inverted(iv.undo_mask[order]), bounds)
    move_of = _move_of(arm, iv)
    el = iv.elements
    return ListCourse(start, [move_of(el[p]) for p in order.tolist()], bounds, arm.advance)
