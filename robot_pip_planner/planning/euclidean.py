"""The ``euclidean`` metric of a plan: the CAT(0) geodesic in the state complex.

The planner hands over the interval poset ``B`` (the moves from the start to the
goal, ordered by ``P_a``); :func:`euclidean_path` computes the geodesic through its
interval complex with :func:`robot_pip_planner.planning.geodesic.geodesic` and ties it back
to the arm: every move of ``B`` runs during an interval ``[start, end]`` of the path
parameter (the fraction of the Euclidean length), and every breakpoint is the state
of the moves already completed plus the moves in progress with their fractions.
It also measures the two cube paths the geodesic improves on: the normal cube path
(a step of ``k`` simultaneous moves has length ``sqrt(k)``) and a fewest-moves path
(``|B|`` single moves, length ``|B|``).

Examples
--------
>>> from robot_pip_planner.planning.planner import plan
>>> from robot_pip_planner.models.arms import make_arm
>>> p = plan(make_arm("strip", links=9), "home", "{1,4,7,9}", "euclidean")
>>> e = p.euclidean
>>> round(e.length, 6), round(e.normal_cube_length, 6), e.fewest_moves_length
(13.156232, 13.438793, 19.0)
>>> e.certified_gap <= 1e-9 * e.length
True
>>> first = e.schedule_json()[0]
>>> first["links"], first["from"], first["to"], first["start"], round(first["end"], 6)
([9], 'E', 'N', 0.0, 0.07601)
>>> e.base_states[-1] == p.goal, sum(e.vertices), len(e.times)
(True, 10, 11)
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..models.base import Move
from ..poset.intervals import Interval
from .course import ArmCourse, ListCourse, StatesView

__all__ = ["MAX_EUCLIDEAN_MOVES", "EuclideanPath", "euclidean_path"]

#: Most moves (elements of ``B``) of a plan with the Euclidean metric, checked before
#: the geodesic is computed; the solver's own work limits
#: (:data:`~robot_pip_planner.planning.geodesic.MAX_SOLVE_SECONDS`,
#: :data:`~robot_pip_planner.planning.geodesic.MAX_FACTOR_NONZEROS`) bound it below that.
MAX_EUCLIDEAN_MOVES = 250_000


@dataclass(frozen=True, eq=False)
class EuclideanPath:
    """The geodesic of a plan, with the moves of ``B`` in ``B``'s element order.

    ``starts[i]``, ``ends[i]``: the interval of the path parameter (fraction of
    :attr:`length`) during which ``moves[i]`` runs.  Breakpoint ``k`` is at parameter
    ``times[k]``; :meth:`progress` gives the fraction of every move done there;
    ``base_states[k]`` (computed when read) is the state with exactly the moves completed by then applied
    (so the point is ``base_states[k]`` plus the moves of :meth:`in_progress`);
    ``vertices[k]`` tells whether the breakpoint is a state (no move in progress).
    """

    length: float
    lower_bound: float
    certified_gap: float
    moves: tuple[Move, ...]
    starts: tuple[float, ...]
    ends: tuple[float, ...]
    times: tuple[float, ...]
    base_states: Sequence[str]
    vertices: tuple[bool, ...]
    normal_cube_length: float
    fewest_moves_length: float
    _starts: np.ndarray = field(repr=False, compare=False)
    _ends: np.ndarray = field(repr=False, compare=False)

    def progress_at(self, t: float) -> tuple[float, ...]:
        """Fraction done of every move at the path parameter ``t`` in ``[0, 1]``: each move
        runs evenly through its interval ``[start, end]``."""
        s, e = self._starts, self._ends
        return tuple(np.clip((float(t) - s) / (e - s), 0.0, 1.0).tolist())

    def progress(self, k: int) -> tuple[float, ...]:
        """Fraction done of every move at breakpoint ``k`` (0 at the first, 1 at the last)."""
        return self.progress_at(self.times[k])

    def in_progress(self, k: int) -> list[tuple[Move, float]]:
        """The moves partly done at breakpoint ``k``, with their fractions."""
        s, e, t = self._starts, self._ends, self.times[k]
        running = np.flatnonzero((s < t) & (t < e))
        frac = np.clip((t - s[running]) / (e[running] - s[running]), 0.0, 1.0)
        return [(self.moves[int(i)], float(f)) for i, f in zip(running, frac, strict=False) if 0.0 < f < 1.0]

    def schedule_json(self) -> list[dict[str, Any]]:
        """Every move ``{"links", "from", "to", "start", "end"}``, in order of start."""
        order = sorted(range(len(self.moves)), key=lambda i: (self.starts[i], self.ends[i]))
        return [{**self.moves[i].to_json(), "start": self.starts[i], "end": self.ends[i]} for i in order]

    def summary_lines(self) -> list[str]:
        """Text lines for the CLI: the geodesic against the two cube paths."""
        def vs(name: str, other: float) -> str:
            saved = 100.0 * (1.0 - self.length / other) if other > 0 else 0.0
            return f"  {name} {other:.9g} (the geodesic is {saved:.1f}% shorter)"

        return [
            f"Euclidean length: geodesic {self.length:.9g} (certified gap {self.certified_gap:.1e}; "
            f"{len(self.times)} breakpoints, {sum(self.vertices)} of them states)",
            vs("normal cube path", self.normal_cube_length),
            vs("fewest-moves path", self.fewest_moves_length),
        ]


def euclidean_path(
    iv: Interval,
    move_of: Callable[[int], Move],
    course_of: Callable[[np.ndarray, np.ndarray], ArmCourse | ListCourse],
    normal_layers: Sequence[Sequence[int]],
) -> EuclideanPath:
    """The geodesic through the interval poset ``iv`` of a plan.

    ``move_of`` turns an element of ``iv`` into the move it performs from ``start``'s
    side, ``course_of(order, bounds)`` is the course from ``start`` performing the
    elements (positions in ``iv``) in ``order`` cut at ``bounds`` (the planner's
    courses: its states are computed when read, here those of the breakpoints), and
    ``normal_layers`` is the normal cube path of ``iv`` (for its length).
    """
    from .geodesic import euclidean_length_of_steps, geodesic  # scipy only when asked for

    elements = list(iv.elements)
    if len(elements) > MAX_EUCLIDEAN_MOVES:
        raise InvalidInputError(f"the Euclidean metric for a plan of {len(elements)} moves; at most "
                                f"MAX_EUCLIDEAN_MOVES = {MAX_EUCLIDEAN_MOVES}")
    owners = np.repeat(np.arange(len(elements), dtype=np.int64), np.diff(iv.low_ptr))
    g = geodesic(len(elements), np.stack([np.asarray(iv.low, dtype=np.int64), owners], axis=1))
    moves = tuple(move_of(x) for x in elements)
    s, e, times = g.starts, g.ends, g.times
    # Breakpoint k lies in the cube of the moves with s < t_k < e over the state of
    # the moves with e <= t_k: apply those in order of completion (which respects B).
    by_end = np.argsort(e, kind="stable")
    done_by = np.searchsorted(e[by_end], times, side="right")  # moves with e <= t_k
    started = np.searchsorted(np.sort(s), times, side="left")  # moves with s < t_k
    vertices = tuple(bool(x) for x in started - done_by == 0)  # none with s < t_k < e
    return EuclideanPath(
        length=g.length,
        lower_bound=g.lower_bound,
        certified_gap=g.certified_gap,
        moves=moves,
        starts=tuple(float(x) for x in s),
        ends=tuple(float(x) for x in e),
        times=tuple(float(t) for t in times),
        base_states=StatesView(course_of(by_end, done_by)),
        vertices=vertices,
        normal_cube_length=euclidean_length_of_steps(normal_layers),
        fewest_moves_length=euclidean_length_of_steps([1] * len(elements)),
        _starts=s,
        _ends=e,
    )
