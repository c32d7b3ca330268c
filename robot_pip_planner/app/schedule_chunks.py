"""A least-time plan as schedule commands: its moves in chunks of at most
:data:`~.schedule_rules.MAX_SCHEDULE_MOVES`, each with its moves' own starts and
durations.

The executor sends a plan with durations (:attr:`Plan.timed
<robot_pip_planner.planning.planner.Plan.timed>`) as **one schedule command per chunk**:
a whole goal in one command when the schedule has at most ``max_moves`` moves (every
plan of an arm of up to 45 links), so that the arm overlaps the moves exactly as the
earliest-start schedule says and the goal takes the least time; longer schedules in
chunks, because a command's size is bounded (an arm checks all of a command before it
moves, and a lost command should cost little).  A chunk holds the next moves in order of
start, its times shifted so that it starts at 0; it is sent when the one before is done.
This is a legal motion: the moves of the chunks before are those started first, an
order ideal of ``B`` (a move starts after everything below it ended), so every move of
the chunk still starts once all below it are done, and the moves in progress at one
instant of the chunk were in progress together in the schedule.  A boundary costs the
time the moves started before it still run after it (its *overhang*, at most the
longest move), so each chunk ends, among its last ``max_moves / 2`` possible cuts, where
the overhang is least (the latest such cut).  When moves overlap densely (hundreds in
progress at once, as on arms of hundreds of links) every cut overhangs and chunks can
take longer than the plan's steps one by one: the executor then sends the steps.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.duration_forms import parse_durations
>>> from robot_pip_planner.planning.planner import plan
>>> p = plan(make_arm("strip", 9), "home", "{1,4,7,9}", "time", durations=parse_durations("linear:2..1"))
>>> whole, = schedule_chunks(p.timed)
>>> len(whole.moves), whole.before, whole.after, whole.length == p.duration
(19, 'EEEEEEEEE', 'NEESEENES', True)
>>> [(c.before, c.after, len(c.moves), c.length) for c in schedule_chunks(p.timed, max_moves=8)]
[('EEEEEEEEE', 'EEEENEESE', 7, 6.25), ('EEEENEESE', 'ENEESEENE', 8, 5.25), ('ENEESEENE', 'NEESEENES', 4, 2.375)]
"""
from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..planning.timed import TimedPlan
from .schedule_rules import MAX_SCHEDULE_MOVES

__all__ = ["ScheduleChunk", "schedule_chunks"]


class ScheduleChunk(NamedTuple):
    """Moves (the model's) from the state ``before`` to ``after``, move ``k`` from
    ``starts[k]`` for ``durations[k]`` seconds (the chunk starts at 0)."""

    before: str
    after: str
    moves: list[Any]
    starts: tuple[float, ...]
    durations: tuple[float, ...]

    @property
    def length(self) -> float:
        """Seconds the chunk takes."""
        return max((s + d for s, d in zip(self.starts, self.durations, strict=True)), default=0.0)


def schedule_chunks(timed: TimedPlan, *, max_moves: int = MAX_SCHEDULE_MOVES) -> list[ScheduleChunk]:
    """``timed``'s earliest-start schedule in chunks of at most ``max_moves`` moves (see
    the module docstring)."""
    s = timed.schedule
    order = s.by_start()
    out, word = [], timed.start
    for lo, hi in _cuts(s.starts[order], s.ends[order], max_moves):
        idx = order[lo:hi]
        starts = s.starts[idx] - float(s.starts[idx[0]])
        by_end = idx[np.argsort(s.ends[idx], kind="stable")]  # applied in order of end: respects B
        after = timed.model.advance(word, [timed.move(p) for p in by_end.tolist()])
        out.append(ScheduleChunk(word, after, [timed.move(p) for p in idx.tolist()], tuple(starts.tolist()),
                                 tuple(s.durations[idx].tolist())))
        word = after
    return out


def _cuts(starts: np.ndarray, ends: np.ndarray, max_moves: int) -> list[tuple[int, int]]:
    """The chunks ``[lo, hi)`` of moves in order of start (their ``starts`` and ``ends``):
    each at most ``max_moves`` long, cut where the overhang is least (module docstring)."""
    m = len(starts)
    overhang = np.zeros(m + 1)  # cutting before move k: how long the moves before run on
    overhang[1:m] = np.maximum(0.0, np.maximum.accumulate(ends)[:-1] - starts[1:])
    out, lo = [], 0
    while lo < m:
        if m - lo <= max_moves:
            hi = m
        else:
            window = np.arange(lo + max(1, max_moves // 2), lo + max_moves + 1)
            hi = int(window[len(window) - 1 - np.argmin(overhang[window][::-1])])
        out.append((lo, hi))
        lo = hi
    return out
