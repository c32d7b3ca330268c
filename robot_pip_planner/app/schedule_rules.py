"""What an arm checks of a schedule command, and where its motion is at any instant,
without any transport.

A schedule command (:func:`~.protocol.schedule_command`, the ``ScheduleCommand``
message) gives every move its own start and duration.  The arm carries it out only if

* it has at most :data:`MAX_SCHEDULE_MOVES` moves (else ``REJECTED_MALFORMED``), and its
  times are one finite start ``>= 0`` and one finite duration ``> 0`` per move, every end
  within the arm's ``max_command_duration`` (:func:`check_schedule_times`);
* at every instant the moves in progress are legal on the state that the moves ended so
  far lead to, and pairwise commute there (:class:`Timeline`): then, with the moves done,
  they span a cube of the state complex (Definition ``def:cubePIP``) — the motion is a
  path in ``X(P)``.  The set of moves in progress grows only when a move starts, and a
  face of a cube is a cube, so it is enough to check at every start: the moves ended by
  then are applied (in order of end; a move may start the instant another ends, or up to
  :data:`START_TOLERANCE` before: times shifted by a sender round), and the
  new move must be legal there and commute with each move in progress (the checked
  :meth:`~robot_pip_planner.models.base.Model.apply` of the pair).  Pairs are enough:
  the state complex is CAT(0), so its links are flag (Gromov's link condition) and moves
  that pairwise commute at a state span a cube there; a move in progress stays legal as
  others end, since it commuted with each of them.  On an arm two moves on links at least
  two apart always commute, so a new move is checked with the moves in progress on its
  links or next to them only: one check of the model per move.

Otherwise it is rejected with ``REJECTED_BAD_SCHEDULE`` and nothing changes.  The
earliest-start schedule of a plan (:mod:`robot_pip_planner.planning.schedule`) always
passes: its moves in progress are an antichain of maximal elements of the ideal started.

On an arm, commuting moves turn disjoint links (a corner switch its two, an end flip the
last), and the motion model's pose with every move at its own fraction
(:func:`~robot_pip_planner.models.motion.arm_pose`) keeps every other link in place: a
corner switch turns about the line through the joints just outside its links, which no
other move in progress displaces.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.models.moves import WireMove
>>> arm = make_arm("strip", 3)
>>> flip, corner = arm.decode_move(WireMove((3,), "E", "N")), arm.decode_move(WireMove((2, 3), "EN", "NE"))
>>> line = Timeline(arm, "EEE", [flip, corner], (0.0, 1.0), (1.0, 2.0))
>>> line.target, line.length, line.change_times
('ENE', 3.0, [1.0, 3.0])
>>> word, running, fractions = line.at(2.0)
>>> word, [str(m) for m in running], fractions
('EEN', ['links 2,3 EN->NE'], [0.5])
>>> Timeline(arm, "EEE", [flip, corner], (0.0, 0.5), (1.0, 2.0))  # the corner before the flip ended
Traceback (most recent call last):
...
robot_pip_planner.app.arm_rules.Rejection: move 2 (links 2,3 EN->NE) at 0.5 s: move 'links 2,3 EN->NE' expects EN at links 2,3 but state 'EEE' has EE
"""
from __future__ import annotations

import bisect
import heapq
import math
from collections.abc import Callable, Sequence
from typing import Any

from ..errors import PipPlannerError
from ..models.base import AnyModel, Feature
from ..text import bounded_message
from .arm_rules import Rejection
from .protocol import Code

__all__ = ["MAX_SCHEDULE_MOVES", "START_TOLERANCE", "Timeline", "check_schedule_times"]

#: Most moves one schedule command may carry (a longer plan is sent in chunks): the arm
#: checks a command in about a millisecond per move on an arm of 500 links.
MAX_SCHEDULE_MOVES = 256

#: Seconds a move may start before a move it waits for ends (the rounding of times
#: shifted by a sender: a chunk of a schedule starts at 0).
START_TOLERANCE = 1e-9

#: Longest reason a schedule's rejection gives.
MAX_REASON_CHARS = 200


def _bad(why: str) -> Rejection:
    return Rejection(Code.REJECTED_BAD_SCHEDULE, why)


def check_schedule_times(starts: Sequence[float] | None, durations: Sequence[float] | None, moves: int,
                         limit: float) -> None:
    """``REJECTED_BAD_SCHEDULE`` unless each of the ``moves`` has a finite start ``>= 0``
    and a finite duration ``> 0`` ending by ``limit`` seconds.  (More than
    :data:`MAX_SCHEDULE_MOVES` moves, starts or durations are ``REJECTED_MALFORMED``,
    found before: :func:`~.arm_rules.check_sizes`.)

    >>> check_schedule_times((0.0, 1.0), (1.0,), 2, 60.0)
    Traceback (most recent call last):
    ...
    robot_pip_planner.app.arm_rules.Rejection: a schedule needs one start and one duration per move: 2 moves, 2 starts, 1 durations
    >>> check_schedule_times((0.0, 59.5), (1.0, 1.0), 2, 60.0)
    Traceback (most recent call last):
    ...
    robot_pip_planner.app.arm_rules.Rejection: move 2 ends at 60.5 s, after max_command_duration = 60 s
    """
    s, d = tuple(starts or ()), tuple(durations or ())
    if not len(s) == len(d) == moves:
        raise _bad(f"a schedule needs one start and one duration per move: {moves} moves, {len(s)} starts, "
                   f"{len(d)} durations")
    for k, (a, b) in enumerate(zip(s, d, strict=True), 1):
        if not (math.isfinite(a) and a >= 0.0):
            raise _bad(f"move {k} starts at {a:g} s: a start is a finite number of seconds >= 0")
        if not (math.isfinite(b) and b > 0.0):
            raise _bad(f"move {k} takes {b:g} s: a duration is a finite number of seconds > 0")
        if a + b > limit:
            raise _bad(f"move {k} ends at {a + b:g} s, after max_command_duration = {limit:g} s")


class Timeline:
    """The moves of a schedule (the model's ``moves`` from the state ``word``, move
    ``k`` from ``starts[k]`` for ``durations[k]`` seconds), checked as the module
    docstring says (a :class:`~.arm_rules.Rejection` if they are not a legal motion), and
    where the motion is at any instant.  Times are checked by :func:`check_schedule_times`
    first."""

    def __init__(self, model: AnyModel, word: str, moves: Sequence[Any], starts: Sequence[float],
                 durations: Sequence[float]) -> None:
        self.model, self.word, self.moves = model, word, list(moves)
        self.starts = [float(s) for s in starts]
        self.durations = [float(d) for d in durations]
        self.ends = [s + d for s, d in zip(self.starts, self.durations, strict=True)]
        #: The distinct times at which moves end, and the state after each.
        self.change_times: list[float] = []
        self._words: list[str] = [word]
        self.target = self._sweep()
        self.length = max(self.ends, default=0.0)

    def _ended(self, word: str, ends: list[tuple[float, int]], until: float) -> str:
        """``word`` with the moves of the heap ``ends`` that end by ``until`` applied (in
        order of end), each distinct end time recorded with its state."""
        while ends and ends[0][0] <= until:
            t, k = heapq.heappop(ends)
            word = self.model.advance(word, [self.moves[k]])
            if self.change_times and self.change_times[-1] == t:
                self._words[-1] = word
            else:
                self.change_times.append(t)
                self._words.append(word)
        return word

    def _sweep(self) -> str:
        """Check every start (see the module docstring); the state at the end."""
        word = self.word
        ends: list[tuple[float, int]] = []
        running: set[int] = set()
        near = self._near()
        for k in sorted(range(len(self.moves)), key=self.starts.__getitem__):
            now = self.starts[k] + START_TOLERANCE
            word = self._ended(word, ends, now)
            running = {j for j in running if self.ends[j] > now}
            try:
                self.model.apply(word, [self.moves[k]])
                for j in sorted(running):
                    if near(k, j):
                        self.model.apply(word, [self.moves[j], self.moves[k]])
            except PipPlannerError as exc:
                raise _bad(bounded_message(f"move {k + 1} ({self.moves[k]}) at {self.starts[k]:g} s: {exc}",
                                           MAX_REASON_CHARS)) from None
            heapq.heappush(ends, (self.ends[k], k))
            running.add(k)
        return self._ended(word, ends, math.inf)

    def _near(self) -> Callable[[int, int], bool]:
        """Whether two moves (by index) may not commute: on an arm, moves on links less
        than two apart; on any other model, every pair."""
        if Feature.GRID not in self.model.features:
            return lambda _a, _b: True
        spans = [(min(m.links), max(m.links)) for m in self.moves]
        return lambda a, b: spans[a][0] <= spans[b][1] + 1 and spans[b][0] <= spans[a][1] + 1

    def state_at(self, t: float) -> str:
        """The state the moves ended by ``t`` lead to."""
        return self._words[bisect.bisect_right(self.change_times, t)]

    def at(self, t: float) -> tuple[str, list[Any], list[float]]:
        """The motion at ``t`` seconds (clipped to the schedule): the state of the moves
        ended, the moves in progress and the fraction of each done."""
        t = min(max(t, 0.0), self.length)
        running = self._running(t)
        return (self.state_at(t + START_TOLERANCE), [self.moves[k] for k in running],
                [max(0.0, (t - self.starts[k]) / self.durations[k]) for k in running])

    def _running(self, t: float) -> list[int]:
        """The moves in progress at ``t`` (as :meth:`state_at` ``t + START_TOLERANCE`` sees them)."""
        now = t + START_TOLERANCE
        return [k for k, (s, e) in enumerate(zip(self.starts, self.ends, strict=True)) if s <= now < e]

    def rates_at(self, t: float) -> list[float]:
        """Per second, how fast the fraction of each move in progress at ``t`` grows (the
        moves of :meth:`at`)."""
        return [1.0 / self.durations[k] for k in self._running(min(max(t, 0.0), self.length))]
