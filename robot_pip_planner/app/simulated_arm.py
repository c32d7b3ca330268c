"""The arm's side of the command protocol, without any transport: a simulated arm that
checks every command on its own model and carries it out over time.

:meth:`SimulatedArm.handle` answers a :class:`~.protocol.Command` through its outlet:

* it is **rejected** — and nothing changes, not the state and not the commanders' numbers
  — when its strings or arrays are too long, it repeats the command being carried out
  (``REJECTED_DUPLICATE``: the original goes on), its number is not larger than the
  commander's last *accepted* one (``REJECTED_STALE``), the arm cannot save its state
  (``REJECTED_CANNOT_PERSIST``), the arm is busy, ``expected_state`` is not the arm's
  state, the duration is not finite or out of range, or the moves are not legal and
  pairwise commuting there (the model's checked ``apply``); a schedule (moves with
  their own starts and durations) when its times or its overlaps are not a legal motion
  (``REJECTED_BAD_SCHEDULE``, :mod:`~.schedule_rules`);
* otherwise it is **accepted**: the commander's number is recorded, the arm answers
  ``ACCEPTED`` and moves for ``duration * time_scale`` seconds, then reports its new
  state and answers ``DONE`` (at once ``DONE`` if that is 0).  A schedule's moves run
  at their own times (scaled by ``time_scale`` too); the arm reports its state (with the
  last command still the previous one) whenever moves end before the last, and
  :meth:`SimulatedArm.progress` tells where the motion is (the state of the moves ended,
  the moves in progress, each at its own fraction and rate).

Rejections are cheap: none is logged one by one (:class:`RejectionLog` sums them up),
and their answers are spent from a budget per source (:class:`AnswerBudget`, a token
bucket): a flood of bad commands gets as many answers as the budget allows and is
otherwise only counted, while accepted commands are always answered.

Persistence: the arm calls ``save(word, last_command)`` before it accepts a command
(its state now: so a disk that is full or read-only is found before the arm moves) and
after every completed command.  If a save fails, the arm keeps its state in memory, says
why in :attr:`SimulatedArm.persist_error`, and refuses every command with
``REJECTED_CANNOT_PERSIST`` until :meth:`SimulatedArm.retry_save` succeeds: no command is
accepted on a disk that cannot take its result, and a disk that fills up while the arm
moves costs the remembering of that one command until space is back (its ``DONE`` says
so), never silently.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.models.moves import WireMove
>>> answers = []
>>> arm = SimulatedArm(make_arm("strip", 3), "EEE", status=answers.append, report=lambda word, last: None)
>>> arm.handle(Command("me", 1, "EEE", (WireMove((3,), "E", "N"),), 0.0))
>>> arm.word, answers[-1].code == Code.DONE
('EEN', True)
>>> arm.handle(Command("me", 1, "EEN", (WireMove((3,), "N", "E"),), 0.0))
>>> answers[-1].code == Code.REJECTED_STALE, arm.word
(True, 'EEN')
"""
from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any, NamedTuple

from ..errors import PipPlannerError
from ..models.base import AnyModel, Feature
from ..text import bounded_message, excerpt
from .arm_rules import (
    DEFAULT_MAX_COMMAND_DURATION,
    MAX_COMMANDER_CHARS,
    Rejection,
    SequenceBook,
    check_duration,
    check_move_sizes,
    check_sizes,
)
from .protocol import Code, Command, Status
from .schedule_rules import MAX_SCHEDULE_MOVES, Timeline, check_schedule_times

__all__ = ["DEFAULT_ANSWERS_PER_SECOND", "IN_PROGRESS", "MAX_STATUS_CHARS", "AnswerBudget", "Motion",
           "Progress", "RejectionLog", "SimulatedArm"]

#: Longest answer message (the reasons quote at most 60 characters of input).
MAX_STATUS_CHARS = 240

#: Answers to rejected commands a source gets per second at most (beyond them the
#: rejections are only counted); and as many at once.  An answer costs the arm far more
#: than a rejection (about 200 µs of CPU with a subscriber in another process, on a
#: loaded 2-core machine, against 50 µs): at 1000 a second a flood cut the arm's rate
#: to a quarter (``benchmarks/stress_ros.py``).
DEFAULT_ANSWERS_PER_SECOND = 200.0

#: The end of the answer rejecting a duplicate of the command being carried out: the
#: original goes on (so its sender keeps waiting for it).
IN_PROGRESS = "it is the command being carried out"


class AnswerBudget:
    """A token bucket: ``rate`` answers a second, at most ``rate`` at once.

    >>> b = AnswerBudget(2.0, clock=lambda: 0.0)
    >>> b.spend(), b.spend(), b.spend()
    (True, True, False)
    """

    def __init__(self, rate: float = DEFAULT_ANSWERS_PER_SECOND, *, clock: Callable[[], float] = time.monotonic) -> None:
        self.rate = float(rate)
        self._clock = clock
        self._tokens = self.rate
        self._at = clock()

    def spend(self) -> bool:
        """Take one answer from the budget; ``False`` if none is left."""
        now = self._clock()
        self._tokens = min(self.rate, self._tokens + (now - self._at) * self.rate)
        self._at = now
        if self._tokens < 1.0:
            return False
        self._tokens -= 1.0
        return True


@dataclass
class RejectionLog:
    """Rejections counted by code since the last summary (:meth:`summary`)."""

    counts: Counter[str] = field(default_factory=Counter)
    last: str = ""

    def add(self, code: Code, why: str) -> None:
        self.counts[code.name] += 1
        self.last = why

    def summary(self) -> str | None:
        """One line for the log (``None`` if there was no rejection), and a fresh start."""
        if not self.counts:
            return None
        total = sum(self.counts.values())
        kinds = ", ".join(f"{n} {name.removeprefix('REJECTED_').lower()}" for name, n in self.counts.most_common())
        line = f"rejected {total} command{'s' if total != 1 else ''} ({kinds}); the last: {self.last}"
        self.counts.clear()
        return bounded_message(line)


class Motion(NamedTuple):
    """A command being carried out: from ``start`` to ``target`` by ``moves`` (the
    model's), from ``t0`` (the arm's clock) for ``seconds``; a schedule's ``timeline``
    (its times stretched to ``seconds``)."""

    commander: str
    sequence: int
    start: str
    target: str
    moves: list[Any]
    t0: float
    seconds: float
    timeline: Timeline | None = None


class Progress(NamedTuple):
    """Where the arm's motion is: the state ``word`` of the moves ended, the ``moves`` in
    progress, the ``fractions`` done and the ``rates`` (per second) of each."""

    word: str
    moves: list[Any]
    fractions: list[float]
    rates: list[float]


class SimulatedArm:
    """A simulated arm of ``model`` in state ``word`` (see the module docstring).
    ``status(Status)`` and ``report(word, last_command)`` carry what the arm says;
    ``save(word, last_command)`` persists a completed command (may raise ``OSError``);
    ``schedule(seconds, function)`` runs ``function`` later (default: a thread timer)."""

    def __init__(self, model: AnyModel, word: str, *, status: Callable[[Status], None],
                 report: Callable[[str, int], None], last_command: int = 0,
                 save: Callable[[str, int], None] | None = None,
                 schedule: Callable[[float, Callable[[], None]], Any] | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.model = model
        self.word = word
        self.last_command = last_command
        self.time_scale = 1.0
        self.max_duration = DEFAULT_MAX_COMMAND_DURATION
        self.motion: Motion | None = None
        self.persist_error: str | None = None
        self.book = SequenceBook()
        self.rejections = RejectionLog()
        self.accepted = self.rejected = self.unanswered = 0
        self.last_answer: Status | None = None
        self.lock = threading.RLock()
        self._status, self._report, self._save = status, report, save
        self._schedule = schedule or _thread_timer
        self._clock = clock
        #: An arm's moves turn one or two links with a letter each; a system's are bounded like states.
        grid = Feature.GRID in model.features
        self._move_links = 2 if grid else model.size
        self._move_chars = 2 if grid else model.max_state_chars

    # ------------------------------------------------------------------ commands
    def handle(self, command: Command, budget: AnswerBudget | None = None) -> None:
        """Answer ``command`` (see the module docstring); a rejection's answer is spent
        from ``budget`` (none: always answered)."""
        with self.lock:
            try:
                target, moves, timeline = self._check(command)
            except Rejection as r:
                self._reject(command, r.code, r.why, budget)
                return
            except Exception as exc:
                self._reject(command, Code.REJECTED_INTERNAL, f"internal error: {excerpt(str(exc))}", None)
                return
            self.book.record(command.commander, command.sequence)
            seconds = command.duration * self.time_scale
            if seconds <= 0.0:
                self._finish(command, target)
                return
            motion = Motion(command.commander, command.sequence, self.word, target, moves, self._clock(), seconds,
                            timeline)
            self.motion = motion
            self._answer(command, Code.ACCEPTED, f"accepted: moving for {seconds:g} s")
            if timeline is not None:
                self._report_changes(motion, timeline, seconds / timeline.length)
            self._schedule(seconds, lambda: self._finish_later(command, target))

    def _report_changes(self, motion: Motion, timeline: Timeline, scale: float) -> None:
        """Report the state whenever moves of ``motion``'s schedule end (but the last time)."""
        reported = [motion.start]
        for t in timeline.change_times[:-1]:
            self._schedule(t * scale, partial(self._report_change, motion, t, scale, reported))

    def _report_change(self, motion: Motion, t: float, scale: float, reported: list[str]) -> None:
        """The state of ``motion`` now (not before ``t``), unless ``reported`` last: the
        reports follow the schedule in order, however late their timers fire."""
        with self.lock:
            if self.motion is not motion or motion.timeline is None:
                return
            word = motion.timeline.state_at(max(t, (self._clock() - motion.t0) / scale))
            if word != reported[-1]:
                reported.append(word)
                self._report(word, self.last_command)

    def _check(self, c: Command) -> tuple[str, list[Any], Timeline | None]:
        """The state and the model's moves ``c`` leads to; :class:`Rejection` if none."""
        check_sizes(c.commander, c.expected_state, len(c.moves),
                    links=MAX_SCHEDULE_MOVES if c.is_schedule else self.model.size,
                    state_chars=self.model.max_state_chars)
        check_move_sizes(c.moves, move_links=self._move_links, move_chars=self._move_chars)
        running = self.motion
        if running is not None and (running.commander, running.sequence) == (c.commander, c.sequence):
            raise Rejection(Code.REJECTED_DUPLICATE, f"duplicate sequence number {c.sequence}: ignored ({IN_PROGRESS})")
        self.book.check(c.commander, c.sequence)
        if self.persist_error is not None and not self.retry_save():
            raise Rejection(Code.REJECTED_CANNOT_PERSIST, f"the arm cannot save its state: {self.persist_error}")
        if running is not None:
            raise Rejection(Code.REJECTED_BUSY, f"busy: still carrying out command {running.sequence}")
        if c.expected_state != self.word:
            raise Rejection(Code.REJECTED_WRONG_STATE, f"expected state {excerpt(c.expected_state)} is "
                                                       f"not the arm's state {excerpt(self.word)}")
        if c.is_schedule:
            check_schedule_times(c.starts, c.durations, len(c.moves), self.max_duration)
        else:
            check_duration(c.duration, self.max_duration)
        if not c.moves:
            raise Rejection(Code.REJECTED_ILLEGAL_MOVE, "the command has no moves")
        try:
            moves = [self.model.decode_move(m) for m in c.moves]
            target = "" if c.is_schedule else self.model.apply(self.word, moves)
        except PipPlannerError as exc:
            raise Rejection(Code.REJECTED_ILLEGAL_MOVE, bounded_message(str(exc), MAX_STATUS_CHARS)) from None
        timeline = Timeline(self.model, self.word, moves, c.starts or (), c.durations or ()) if c.is_schedule else None
        if timeline is not None:
            target = timeline.target
        self._persist()  # the disk can take a state now, or nothing moves
        if self.persist_error is not None:
            raise Rejection(Code.REJECTED_CANNOT_PERSIST, f"the arm cannot save its state: {self.persist_error}")
        return target, moves, timeline

    def _finish_later(self, command: Command, target: str) -> None:
        with self.lock:
            try:
                self._finish(command, target)
            except Exception as exc:
                self.motion = None
                self._answer(command, Code.REJECTED_INTERNAL, f"internal error: {excerpt(str(exc))}")

    def _finish(self, command: Command, target: str) -> None:
        self.word, self.last_command, self.motion = target, command.sequence, None
        self._persist()
        self._report(self.word, self.last_command)
        note = "" if self.persist_error is None else f" (but the state could not be saved: {self.persist_error})"
        self._answer(command, Code.DONE, "ok" + note)

    # -------------------------------------------------------------- persistence
    def _persist(self) -> None:
        if self._save is None:
            return
        try:
            self._save(self.word, self.last_command)
            self.persist_error = None
        except OSError as exc:
            self.persist_error = exc.strerror or type(exc).__name__

    def retry_save(self) -> bool:
        """Try to save the state again; whether the arm can persist now."""
        with self.lock:
            if self.persist_error is not None:
                self._persist()
            return self.persist_error is None

    # -------------------------------------------------------------------- answers
    def refuse(self, command: Command, rejection: Rejection, budget: AnswerBudget | None = None) -> None:
        """Answer ``command`` with ``rejection`` found before it was read further (its
        strings too long to look at): nothing changes."""
        with self.lock:
            self._reject(command, rejection.code, rejection.why, budget)

    def _reject(self, c: Command, code: Code, why: str, budget: AnswerBudget | None) -> None:
        self.rejected += 1
        self.rejections.add(code, why)
        if budget is None or budget.spend():
            self._answer(c, code, why)
        else:
            self.unanswered += 1

    def _answer(self, c: Command, code: Code, message: str) -> None:
        who = c.commander if len(c.commander) <= MAX_COMMANDER_CHARS else ""  # too long to echo
        status = Status(who, c.sequence, int(code), bounded_message(message, MAX_STATUS_CHARS), self.word)
        if code == Code.DONE:
            self.accepted += 1
        if code != Code.ACCEPTED:
            self.last_answer = status
        self._status(status)

    def fraction(self) -> float:
        """How far the motion in progress is (0 when none)."""
        m = self.motion
        return 0.0 if m is None else min(1.0, (self._clock() - m.t0) / m.seconds)

    def progress(self) -> Progress:
        """Where the motion is now (at rest: the state, no moves); a schedule's moves
        each at their own fraction."""
        m = self.motion
        if m is None:
            return Progress(self.word, [], [], [])
        if m.timeline is None:
            return Progress(m.start, m.moves, [self.fraction()] * len(m.moves), [1.0 / m.seconds] * len(m.moves))
        scale = m.seconds / m.timeline.length  # real seconds per schedule second
        t = (self._clock() - m.t0) / scale
        word, moves, fractions = m.timeline.at(t)
        return Progress(word, moves, fractions, [r / scale for r in m.timeline.rates_at(t)])


def _thread_timer(seconds: float, function: Callable[[], None]) -> threading.Timer:
    timer = threading.Timer(seconds, function)
    timer.daemon = True
    timer.start()
    return timer
