"""A commander's view of one arm: its last reported state and the answers to the
commander's own commands, fed by whatever carries the messages.

The transport (a ROS subscription, an in-process arm) calls :meth:`ArmTracker.report`
for every state report and :meth:`ArmTracker.answer` for every command status; a
commander's thread waits in :meth:`ArmTracker.wait` until a condition on them holds.
Only the answers to commanders that ``accepts`` admits are kept (the planner: its own
name; a bag replay: its replay commanders), at most :data:`KEPT_ANSWERS` of them, and
the sequence numbers the arm reported as applied, at most as many.

Examples
--------
>>> from robot_pip_planner.app.protocol import ArmReport, Code, Status
>>> t = ArmTracker("EE", accepts=lambda who: who == "me")
>>> t.report(ArmReport("EN", 5))
True
>>> t.word, t.reported, t.applied(5)
('EN', True, True)
>>> t.answer(Status("someone", 6, Code.DONE, "ok", "EN")); t.status("someone", 6) is None
True
>>> t.wait(lambda: t.word == "EN", timeout=0.1)
True
"""
from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

from .protocol import ArmReport, Status

__all__ = ["ArmTracker", "KEPT_ANSWERS", "WAIT_SLICE"]

#: Answers (and applied sequence numbers) kept; the oldest are forgotten first.
KEPT_ANSWERS = 1000

#: Seconds a waiting thread sleeps at most before it checks its condition again (so
#: that conditions on time, such as an arm lost for a while, are noticed).
WAIT_SLICE = 0.05


class ArmTracker:
    """The last state an arm reported and the answers to the accepted commanders'
    commands (see the module docstring); ``word`` is the state assumed until the arm
    reports."""

    def __init__(self, word: str, *, accepts: Callable[[str], bool],
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._cond = threading.Condition()
        self._accepts = accepts
        self._clock = clock
        self.word = word
        #: Whether the arm has reported a state yet.
        self.reported = False
        #: State reports received.
        self.reports = 0
        #: The last command the arm reported as carried out (0: none).
        self.last_command = 0
        #: ``clock()`` at the last report.
        self.report_time = 0.0
        #: Set by :meth:`close`: every wait returns at once.
        self.closed = False
        self._applied: OrderedDict[int, None] = OrderedDict()
        self._answers: OrderedDict[tuple[str, int], Status] = OrderedDict()

    # ------------------------------------------------------------- the transport
    def report(self, report: ArmReport) -> bool:
        """A state report of the arm; returns whether the state changed (or is the first)."""
        with self._cond:
            changed = report.word != self.word or not self.reported
            self.word = report.word
            self.reported = True
            self.reports += 1
            self.last_command = report.last_command
            self.report_time = self._clock()
            self._applied[report.last_command] = None
            self._applied.move_to_end(report.last_command)
            _bound(self._applied)
            self._cond.notify_all()
        return changed

    def answer(self, status: Status) -> None:
        """A command status; kept if its commander is accepted.  A rejection never
        replaces an earlier acceptance of the same number: the arm took that command,
        and the rejection is of a copy of it (someone else's, or a repeat)."""
        if not self._accepts(status.commander):
            return
        key = (status.commander, status.sequence)
        with self._cond:
            known = self._answers.get(key)
            if known is not None and not known.is_rejection and status.is_rejection:
                return
            self._answers[key] = status
            self._answers.move_to_end(key)
            _bound(self._answers)
            self._cond.notify_all()

    def notify(self) -> None:
        """Wake the waiting threads: something else they may wait for changed (the
        arm's liveliness, a cancel request)."""
        with self._cond:
            self._cond.notify_all()

    def close(self) -> None:
        """End every wait, now and later (the commander is shutting down)."""
        with self._cond:
            self.closed = True
            self._cond.notify_all()

    # ------------------------------------------------------------- the commander
    def forget(self, commander: str, sequence: int) -> None:
        """Drop what was heard of ``sequence`` before it is sent: it was about someone
        else's command (a replay or another client may use any numbers)."""
        with self._cond:
            self._answers.pop((commander, sequence), None)
            self._applied.pop(sequence, None)

    def applied(self, sequence: int) -> bool:
        """Whether the arm reported ``sequence`` as its last carried out command."""
        with self._cond:
            return sequence in self._applied

    def status(self, commander: str, sequence: int) -> Status | None:
        """The latest kept answer to ``(commander, sequence)``."""
        with self._cond:
            return self._answers.get((commander, sequence))

    def silent_for(self) -> float | None:
        """Seconds since the last report (``None``: no report yet)."""
        return self._clock() - self.report_time if self.reported else None

    def wait(self, predicate: Callable[[], bool], timeout: float) -> bool:
        """Wait until ``predicate()`` holds, ``timeout`` seconds pass or the tracker is
        closed; return whether it holds.  The predicate is checked on every report,
        answer and :meth:`notify`, and every :data:`WAIT_SLICE` seconds."""
        deadline = self._clock() + max(0.0, timeout)
        with self._cond:
            while True:
                if predicate():
                    return True
                left = deadline - self._clock()
                if self.closed or left <= 0:
                    return predicate()
                self._cond.wait(min(left, WAIT_SLICE))


def _bound(entries: OrderedDict[Any, Any]) -> None:
    """Forget the oldest entries beyond :data:`KEPT_ANSWERS`."""
    while len(entries) > KEPT_ANSWERS:
        entries.popitem(last=False)
