"""The least time when moves take different durations: the earliest-start schedule of ``B``.

Going from state ``a`` to state ``b`` performs every element of the interval ``B``, the
ideal of ``b`` in the PIP ``P_a`` rerooted at ``a`` (section ``sec:optimization``).  Let
move ``x`` of ``B`` take ``d(x) > 0`` seconds.  The *earliest-start schedule* starts
every move when the last move below it in ``B`` ends and runs it at full speed:

    s(x) = max { e(y) : y covered by x in B }   (0 for a minimal x),    e(x) = s(x) + d(x).

**It is a legal motion.**  A point of ``X(P_a)`` (Definition ``def:cubePIP``) has one
coordinate per element: 1 on ``I - M``, the cube's coordinates on ``M``, 0 elsewhere, for
the cube ``C(I, M)`` holding it (``I`` a consistent order ideal, ``M`` a set of maximal
elements of ``I``).  At time ``t`` the schedule is at the point with ``x``'s coordinate
``(t - s(x)) / d(x)`` clipped to ``[0, 1]``.  Its started moves ``I(t) = {x : s(x) < t}``
form an order ideal of ``B`` (a move starts after everything below it has ended), hence
a consistent order ideal of ``P_a``; its moves in progress ``M(t) = {x : s(x) < t < e(x)}``
are maximal in ``I(t)`` (whatever lies above ``x`` starts after ``e(x)``).  So the point
lies in the cube ``C(I(t), M(t))``: the moves in progress at one instant are pairwise
incomparable, and with the moves done they span a cube of the state complex.

**It takes the least time.**  Done at full speed, move ``p``'s coordinate changes at
rate at most ``1 / d(p)``; along any motion from ``a`` to ``b`` it goes from 0 to 1 for
every ``p`` in ``B``, so it is strictly between 0 and 1 for at least ``d(p)`` seconds.
Two comparable elements are never strictly between 0 and 1 together (both would be in
``M``, an antichain).  So for a chain ``p_1 < ... < p_k`` of ``B`` these times are
disjoint, and every motion -- with partial moves, pauses, or detours outside ``B`` --
takes at least ``d(p_1) + ... + d(p_k)``.  By induction ``e(x)`` is the weight of the
heaviest chain of ``B`` ending at ``x``, so the schedule's length, ``max e(x)``, is the
heaviest chain: the least time, and a heaviest chain is a *critical chain*.  This is the
paper's proof that the normal cube path is fastest (section ``sec:optimization``,
"Minimizing time"), with weights.

**Equal durations.**  With ``d(x) = d`` for every ``x``, ``e(x)`` is ``d`` times the number
of elements of the longest chain ending at ``x``: ``x`` runs during ``[k-1, k] * d`` for
the step ``k`` of the normal cube path (Definition ``def:normal``) that performs it, as
the planner's ``time`` metric schedules it (computed here as ``k * d``, without sums).

**Step by step.**  The same plan executed as the normal cube path, one step after the
other, each step as long as its slowest move, takes the sum over the steps of their
longest durations: :attr:`Schedule.step_by_step_time`, at least :attr:`Schedule.length`.

The work is a few array operations per step of the normal cube path over the
covers of its elements: ``O(|B| + covers)`` in all, like the normal cube path itself.

Examples
--------
A chain ``0 < 1`` of 2 s and 1 s, and a lone move ``2`` of 2.5 s:

>>> import numpy as np
>>> from robot_pip_planner.poset.pip import PIP
>>> from robot_pip_planner.poset.intervals import interval
>>> B = interval(PIP(3, [(0, 1)]), set(), {0, 1, 2})
>>> s = least_time_schedule(B, np.array([2.0, 1.0, 2.5]))
>>> s.starts.tolist(), s.ends.tolist(), s.length, s.critical_chain.tolist()
([0.0, 2.0, 0.0], [2.0, 3.0, 2.5], 3.0, [0, 1])
>>> s.step_by_step_time, round(s.gain, 4)        # steps {0, 2} (2.5 s) then {1} (1 s)
(3.5, 1.1667)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from itertools import pairwise

import numpy as np

from ..errors import InvalidInputError
from ..poset.csr import from_pairs
from ..poset.intervals import Interval, cube_path_arrays

__all__ = ["Schedule", "least_time_schedule"]


@dataclass(frozen=True, eq=False)
class Schedule:
    """The earliest-start schedule of the moves of ``B`` (module docstring).

    Arrays are indexed by the positions of ``B`` (:attr:`Interval.elements` order):
    ``durations``, ``starts`` and ``ends`` in seconds.  ``order`` and ``bounds`` are the
    normal cube path (step ``k`` performs ``order[bounds[k]:bounds[k+1]]``), ``step_seconds``
    the length of each of its steps done one after the other (its slowest move).
    """

    durations: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    order: np.ndarray
    bounds: np.ndarray
    #: The least time: the heaviest chain of ``B``, the last end.
    length: float
    #: A heaviest chain of ``B``, bottom to top (positions); each starts when the one below ends.
    critical_chain: np.ndarray
    step_seconds: np.ndarray

    @property
    def num_moves(self) -> int:
        return len(self.durations)

    @property
    def num_steps(self) -> int:
        """``d(B)``, the steps of the normal cube path."""
        return len(self.bounds) - 1

    @cached_property
    def step_by_step_time(self) -> float:
        """Seconds of the normal cube path executed step by step, each step as long as
        its slowest move (exactly ``num_steps * d`` for equal durations ``d``)."""
        return math.fsum(self.step_seconds.tolist())

    @property
    def gain(self) -> float:
        """``step_by_step_time / length`` (1 for an empty plan)."""
        return self.step_by_step_time / self.length if self.length > 0 else 1.0

    @cached_property
    def critical(self) -> np.ndarray:
        """Per position: whether the move is on :attr:`critical_chain`."""
        mask = np.zeros(self.num_moves, dtype=bool)
        mask[self.critical_chain] = True
        return mask

    def by_start(self) -> np.ndarray:
        """The positions in order of start (ties: of position); with equal durations
        the order of the normal cube path."""
        out: np.ndarray = np.lexsort((np.arange(self.num_moves), self.starts))
        return out

    def in_progress(self, t: float) -> np.ndarray:
        """The positions of the moves running at time ``t`` (``start < t < end``)."""
        return np.flatnonzero((self.starts < t) & (t < self.ends))

    def done(self, t: float) -> np.ndarray:
        """The positions of the moves ended by time ``t``."""
        return np.flatnonzero(self.ends <= t)

    def event_times(self) -> np.ndarray:
        """Every start and end, sorted, once each: between two of them the moves in
        progress do not change."""
        return np.unique(np.concatenate([[0.0], self.starts, self.ends]))


def _check_durations(iv: Interval, durations: np.ndarray) -> np.ndarray:
    d = np.asarray(durations, dtype=np.float64)
    if d.shape != (len(iv),):
        raise InvalidInputError(f"durations for {d.size} moves, but B has {len(iv)}")
    if len(d) and not (np.all(np.isfinite(d)) and d.min() > 0):
        raise InvalidInputError("every move's duration must be a finite positive number of seconds")
    return d


def _ranked_covers(iv: Interval, order: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The lower covers of ``B`` renumbered by rank in ``order``: rows in rank order, so
    the covers of a step are one slice."""
    m = len(iv)
    rank = np.empty(m, dtype=np.int64)
    rank[order] = np.arange(m, dtype=np.int64)
    owners = rank[np.repeat(np.arange(m, dtype=np.int64), np.diff(iv.low_ptr))]
    return from_pairs(m, owners, rank[iv.low])


def _earliest_starts(iv: Interval, d: np.ndarray, order: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """``s`` by rank in ``order``, step by step: the lower covers of a step's moves lie in
    earlier steps, so one maximum per move over a slice of ended moves."""
    ptr, low = _ranked_covers(iv, order)
    dr = d[order]
    start = np.zeros(len(d))
    end = dr.copy()
    b = bounds.tolist()
    for lo, hi in pairwise(b[1:]):
        c0 = int(ptr[lo])
        s = np.maximum.reduceat(end[low[c0:int(ptr[hi])]], ptr[lo:hi] - c0)
        start[lo:hi] = s
        end[lo:hi] = s + dr[lo:hi]
    return start


def _critical_chain(iv: Interval, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """A heaviest chain: from a last move down, each time a lower cover ending exactly
    when the move starts (the one of smallest position)."""
    if not len(starts):
        return np.zeros(0, dtype=np.int64)
    x = int(np.argmax(ends))
    chain = [x]
    while starts[x] > 0:
        below = iv.low[iv.low_ptr[x]:iv.low_ptr[x + 1]]
        x = int(below[ends[below] == starts[x]].min())
        chain.append(x)
    return np.array(chain[::-1], dtype=np.int64)


def least_time_schedule(iv: Interval, durations: np.ndarray, *,
                        layers: tuple[np.ndarray, np.ndarray] | None = None) -> Schedule:
    """The earliest-start schedule of ``B = iv`` with ``durations[p]`` seconds for the move
    at position ``p`` (module docstring).  ``layers``: the normal cube path ``(order,
    bounds)`` of ``iv`` if already computed (:func:`~robot_pip_planner.poset.intervals.cube_path_arrays`).
    An :class:`InvalidInputError` for durations of another length, not finite and
    positive, or whose sums overflow."""
    d = _check_durations(iv, durations)
    order, bounds = cube_path_arrays(iv) if layers is None else layers
    step_of = np.repeat(np.arange(len(bounds) - 1, dtype=np.int64), np.diff(bounds))
    starts = np.empty(len(d))
    ends = np.empty(len(d))
    with np.errstate(over="ignore"):  # an overflow is refused below
        if len(d) and np.all(d == d[0]):  # the normal cube path's own times, k * d
            starts[order] = step_of * d[0]
            ends[order] = (step_of + 1) * d[0]
        elif len(d):
            starts[order] = _earliest_starts(iv, d, order, bounds)
            ends[:] = starts + d
    length = float(ends.max()) if len(d) else 0.0
    if not math.isfinite(length):
        raise InvalidInputError(f"the schedule of {len(d)} moves takes longer than any number of seconds")
    steps = np.maximum.reduceat(d[order], bounds[:-1]) if len(d) else np.zeros(0)
    return Schedule(durations=d, starts=starts, ends=ends, order=order, bounds=bounds, length=length,
                    critical_chain=_critical_chain(iv, starts, ends), step_seconds=steps)
