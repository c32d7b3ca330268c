"""The moves of the plans between all pairs of states of small arms, as the segments the
arm goes through: a state and the moves in progress, each from a fraction to another.

For the metric steps, the plans between all pairs of states: every step, all its moves
from 0 to 1; for the metric euclidean, the plans from and to ``home`` (the geodesic's
solver makes every plan cost milliseconds): every stretch between two breakpoints, each
move in progress from its fraction at the first to that at the second.  Repeated
segments are kept once.
"""
from __future__ import annotations

from itertools import product
from typing import NamedTuple

from oracles.reference import GeometricArm

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan

__all__ = ["SMALL_ARMS", "Segment", "plan_segments", "reference", "small_arm"]

#: The small arms of each kind the issue names: (arm, links, width).
SMALL_ARMS = [("quadrant", 4, None), ("strip", 6, None), ("tunnel", 5, 2), ("tunnel", 4, 3)]


class Segment(NamedTuple):
    word: str
    moves: tuple
    begin: tuple[float, ...]
    end: tuple[float, ...]

    def fractions(self, t: float) -> list[float]:
        """Every move's fraction at ``t`` in ``[0, 1]`` of the segment."""
        return [a + t * (b - a) for a, b in zip(self.begin, self.end, strict=True)]


def small_arm(name, links, width):
    return make_arm(name, links, width)


def reference(arm) -> GeometricArm:
    """The geometric model of ``arm``: its grid and its directions."""
    return GeometricArm(arm.links, arm.width, "EN" if arm.name == "quadrant" else "ENS")


def plan_segments(arm, *, euclidean: bool = True, pairs=None) -> list[Segment]:
    """The segments of the plans between all pairs of states (or ``pairs``; for the
    euclidean metric only those from or to ``home``)."""
    states = reference(arm).states()
    found: dict[Segment, None] = {}
    for a, b in pairs if pairs is not None else product(states, states):
        if a == b:
            continue
        p = plan(arm, a, b, "steps")
        for k, step in enumerate(p.steps):
            found[Segment(p.states[k], tuple(step), (0.0,) * len(step), (1.0,) * len(step))] = None
        if not euclidean or arm.home not in (a, b):
            continue
        e = plan(arm, a, b, "euclidean").euclidean
        for k in range(len(e.times) - 1):
            t0, t1 = e.times[k], e.times[k + 1]
            running = [i for i, (s, f) in enumerate(zip(e.starts, e.ends, strict=True)) if s <= t0 and f >= t1]
            if not running:
                continue
            begin, end = e.progress_at(t0), e.progress_at(t1)
            found[Segment(e.base_states[k], tuple(e.moves[i] for i in running),
                          tuple(round(begin[i], 12) for i in running),
                          tuple(round(end[i], 12) for i in running))] = None
    return list(found)
