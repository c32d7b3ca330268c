"""A least-time plan of a model: the moves of ``B``, their durations and the earliest-start
schedule (:mod:`robot_pip_planner.planning.schedule`), tied back to the model's moves.

:func:`plan_least_time` is what a front end calls: two states in any notation, a
:class:`~robot_pip_planner.planning.durations.Durations` (default: every move
``move_duration`` seconds), and it returns a :class:`TimedPlan` with every move's start
and end, the least time, a critical chain and the time of the same plan executed step by
step.  :meth:`TimedPlan.at` tells where the motion is at any instant (the state of the
moves done, and the moves in progress with their fractions), for an executor or a
picture.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.duration_forms import parse_durations
>>> arm = make_arm("strip", links=9)
>>> tp = plan_least_time(arm, "home", "{1,4,7,9}", parse_durations("linear:2..1*kind:corner=1,flip=0.5"))
>>> s = tp.schedule
>>> s.num_moves, s.num_steps, round(s.length, 4), round(s.step_by_step_time, 4), round(s.gain, 3)
(19, 10, 13.0, 13.5, 1.038)
>>> tp.schedule_json()[0]
{'links': [9], 'from': 'E', 'to': 'N', 'start': 0.0, 'end': 0.5}
>>> word, running = tp.at(3.0)
>>> word, [(str(m), round(f, 3)) for m, f in running]
('EEEEEENEE', [('links 6,7 EN->NE', 0.091), ('links 9 E->S', 0.25)])
>>> tp.summary_lines()[0]
'least time 13 s (a critical chain of 9 moves); step by step 13.5 s (10 steps, each as long as its slowest move): 1.04x'
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ..models.base import AnyModel, ModelMove
from ..models.moves import MoveArrays, MoveTable
from ..poset.intervals import Interval
from .durations import Durations, move_durations, uniform_durations
from .schedule import Schedule, least_time_schedule

__all__ = ["JSON_CHUNK_MOVES", "ScheduleRow", "ScheduledMove", "TimedPlan", "plan_least_time", "timed_plan"]

#: Moves gathered into one piece of JSON text by :meth:`TimedPlan.iter_schedule_json`
#: (and into one chunk of :meth:`TimedPlan.iter_rows`).
JSON_CHUNK_MOVES = 4096


class ScheduledMove(NamedTuple):
    """A move and the time interval (seconds) during which it runs."""

    move: Any
    start: float
    end: float


class ScheduleRow(NamedTuple):
    """A move of a schedule as text (``render(move)``), its interval and whether it is on
    the critical chain (:meth:`TimedPlan.iter_rows`)."""

    text: str
    start: float
    end: float
    critical: bool


@dataclass(frozen=True, eq=False)
class TimedPlan:
    """A plan from ``start`` to ``goal`` (words) of the model titled ``title``, with the
    earliest-start :attr:`schedule` of its moves (indexed by the positions of
    :attr:`interval`); :meth:`move` gives the model's move at a position, from the start's
    side (an undone element as its inverse)."""

    title: str
    start: str
    goal: str
    durations: Durations
    interval: Interval
    schedule: Schedule
    #: The moves by position: arrays for an arm, the model's move objects otherwise.
    moves: MoveTable | list[ModelMove]
    model: AnyModel

    def move(self, p: int) -> Any:
        """The move at position ``p``."""
        if isinstance(self.moves, list):  # (arrays are NamedTuples: not tested as sequences)
            return self.moves[p]
        return self.moves.move(p)

    def scheduled_moves(self) -> Iterator[ScheduledMove]:
        """Every move with its interval of time, in order of start."""
        s = self.schedule
        for p in s.by_start().tolist():
            yield ScheduledMove(self.move(p), float(s.starts[p]), float(s.ends[p]))

    def schedule_json(self) -> list[dict[str, Any]]:
        """Every move as ``{..the move's JSON.., "start", "end"}`` in order of start (the
        keys of the Euclidean metric's ``schedule``)."""
        return [{**m.move.to_json(), "start": m.start, "end": m.end} for m in self.scheduled_moves()]

    def _texts(self, positions: np.ndarray, render: Callable[[Any], str], cache: dict[int, str]) -> list[str]:
        """``render`` of the moves at ``positions``; ``cache`` maps the keys of the moves
        rendered so far (:meth:`~robot_pip_planner.models.moves.MoveTable.keys`: equal keys,
        equal moves) to their texts."""
        if isinstance(self.moves, list):
            return [render(self.moves[p]) for p in positions.tolist()]
        out = []
        for p, key in zip(positions.tolist(), self.moves.take(positions).keys().tolist(), strict=True):
            text = cache.get(key)
            if text is None:
                text = cache[key] = render(self.moves.move(p))
            out.append(text)
        return out

    def iter_rows(self, render: Callable[[Any], str], *, chunk: int | None = None) -> Iterator[list[ScheduleRow]]:
        """Every move in order of start as a :class:`ScheduleRow`, in lists of ``chunk``
        moves (default :data:`JSON_CHUNK_MOVES`); ``render`` is called once per distinct
        move when the moves are arrays (an arm, a PIP file), so that plans of millions of
        moves are written in seconds, and the work beyond the schedule is one chunk's."""
        s = self.schedule
        order = s.by_start()
        cache: dict[int, str] = {}
        size = chunk or JSON_CHUNK_MOVES
        for lo in range(0, len(order), size):
            idx = order[lo:lo + size]
            yield [ScheduleRow(*row) for row in zip(self._texts(idx, render, cache), s.starts[idx].tolist(),
                                                     s.ends[idx].tolist(), s.critical[idx].tolist(), strict=True)]

    def iter_schedule_json(self) -> Iterator[str]:
        """The JSON text of :meth:`schedule_json`, piece by piece (for plans of millions of
        moves); the pieces join to what ``json.dumps`` writes."""
        yield "["
        sep = ""
        for rows in self.iter_rows(lambda m: json.dumps(m.to_json())[:-1]):  # the move's object, unclosed
            # a float's repr is its JSON (json.dumps writes float.__repr__; the schedule is finite)
            yield sep + ", ".join(f'{r.text}, "start": {r.start!r}, "end": {r.end!r}}}' for r in rows)
            sep = ", "
        yield "]"

    def critical_indices(self) -> list[int]:
        """The critical chain as indices into :meth:`schedule_json` (bottom to top)."""
        where = np.empty(self.schedule.num_moves, dtype=np.int64)
        where[self.schedule.by_start()] = np.arange(self.schedule.num_moves)
        out: list[int] = where[self.schedule.critical_chain].tolist()
        return out

    def summary_json(self) -> dict[str, Any]:
        """The schedule's figures: ``durations`` (text form), ``least_time``,
        ``step_by_step_time``, ``gain`` and ``critical_chain`` (indices into the schedule)."""
        s = self.schedule
        return {"durations": str(self.durations), "least_time": s.length, "step_by_step_time": s.step_by_step_time,
                "gain": s.gain, "critical_chain": self.critical_indices()}

    def at(self, t: float) -> tuple[str, list[tuple[Any, float]]]:
        """The motion at time ``t``: the state with the moves ended by ``t`` applied, and the
        moves in progress with the fraction of each done (``O(|B|)`` per call)."""
        s = self.schedule
        done = s.done(t)
        done = done[np.argsort(s.ends[done], kind="stable")]  # in order of end: respects B
        word = self.model.advance(self.start, [self.move(p) for p in done.tolist()])
        running = [(self.move(p), float((t - s.starts[p]) / s.durations[p])) for p in s.in_progress(t).tolist()]
        return word, running

    def summary_lines(self) -> list[str]:
        """Text lines for people: the least time against step by step."""
        s = self.schedule
        return [f"least time {s.length:.6g} s (a critical chain of {len(s.critical_chain)} moves); step by step "
                f"{s.step_by_step_time:.6g} s ({s.num_steps} steps, each as long as its slowest move): {s.gain:.3g}x"]


def _moves(model: AnyModel, iv: Interval, arrays: MoveTable | None) -> MoveTable | list[ModelMove]:
    """The moves by position of ``iv``, from the start's side (``arrays``: the model's
    move arrays of ``iv``, or ``None`` for a model without)."""
    if arrays is not None:
        return arrays.inverted(iv.undo_mask)
    undo = iv.undo_mask.tolist()
    return [m.inverse() if u else m for m, u in zip((model.describe_element(x) for x in iv.elements), undo, strict=True)]


def timed_plan(model: AnyModel, start: str, goal: str, iv: Interval, durations: Durations, *,
               layers: tuple[np.ndarray, np.ndarray] | None = None) -> TimedPlan:
    """The :class:`TimedPlan` of ``iv``, the interval between the words ``start`` and
    ``goal`` of ``model`` (``layers``: its normal cube path if already computed)."""
    arrays = model.move_arrays(iv)
    seconds = move_durations(model, iv, durations, arrays=arrays if isinstance(arrays, MoveArrays) else None)
    return TimedPlan(title=model.title, start=start, goal=goal, durations=durations, interval=iv,
                     schedule=least_time_schedule(iv, seconds, layers=layers), moves=_moves(model, iv, arrays),
                     model=model)


def plan_least_time(model: AnyModel, start: str, goal: str, durations: Durations | None = None, *,
                    move_duration: float = 1.0) -> TimedPlan:
    """The least-time plan of ``model`` from ``start`` to ``goal`` (any notation the model
    parses) with ``durations`` (default: every move ``move_duration`` seconds)."""
    d = uniform_durations(move_duration) if durations is None else durations
    a, b = model.parse_state(start), model.parse_state(goal)
    return timed_plan(model, a, b, model.interval_between(a, b), d)
