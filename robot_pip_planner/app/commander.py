"""The commander's side of the command protocol: send a command and wait for its
answer (:func:`deliver`, the planner's: was it carried out?), and number one
commander's commands and run one step of a plan (:class:`Commander`).

A command is *answered* once the arm reports it as carried out (its state report names
the command's sequence number), answers ``DONE``, or rejects it.  A rejection as
``REJECTED_DUPLICATE`` says that a copy with the same commander and number was refused
while the original goes on, so :func:`deliver` keeps waiting for the original.  What was
heard of a number before it is sent is forgotten first: it was someone else's.

Anyone on the network can send commands in a commander's name.  A command accepted in
the planner's name with a huge sequence number (2**64 - 1) would leave every later number
of that name stale; so when the arm answers ``REJECTED_STALE`` to a number this commander
never used, :class:`Commander` takes a fresh identity — its name followed by ``~`` and a
random nonce that nobody can have used — and sends the step again, at most
:data:`MAX_RENEWALS` times a step: a planner recovers by itself within the step.

Examples
--------
>>> from robot_pip_planner.app.links import InProcessLink
>>> from robot_pip_planner.app.protocol import ArmReport, Code, Status
>>> from robot_pip_planner.app.tracker import ArmTracker
>>> class Arm:                       # carries out every command at once
...     def __init__(self, link): self.link = link
...     def handle(self, c):
...         self.link.publish_report(ArmReport("EN", c.sequence))
...         self.link.publish_status(Status(c.commander, c.sequence, Code.DONE, "ok", "EN"))
>>> link = InProcessLink(); link.connect(Arm(link))
>>> tracker = ArmTracker("EE", accepts=lambda who: who == "me"); link.attach(tracker)
>>> me = Commander("me", link, tracker, first_sequence=10)
>>> me.step("EE", [], "EN", 0.0, step_timeout=1.0) is None, me.last_sequence
(True, 11)
"""
from __future__ import annotations

import secrets
import time
from collections.abc import Callable, Sequence
from typing import NamedTuple

from ..models.moves import WireMove
from .links import ArmLink
from .protocol import Code, Command, Status
from .tracker import ArmTracker

__all__ = ["MAX_RENEWALS", "Commander", "Delivery", "addressed_to", "answer_timeout", "deliver", "renewed_name"]

#: Fresh identities a commander takes in one step after stale rejections before the step fails.
MAX_RENEWALS = 3

#: Hex digits of the random nonce of a renewed identity.
NONCE_DIGITS = 8


def addressed_to(base: str, commander: str) -> bool:
    """Whether ``commander`` is the commander ``base`` under one of its identities.

    >>> addressed_to("/p", "/p"), addressed_to("/p", "/p~1a2b3c4d"), addressed_to("/p", "/p2")
    (True, True, False)
    """
    return commander == base or commander.startswith(base + "~")


def renewed_name(base: str, nonce: str | None = None) -> str:
    """A fresh identity of the commander ``base``: ``base~nonce`` (random by default).

    >>> renewed_name("/robot1/robot_pip_planner", "1a2b3c4d")
    '/robot1/robot_pip_planner~1a2b3c4d'
    """
    return f"{base}~{nonce or secrets.token_hex(NONCE_DIGITS // 2)}"



class Delivery(NamedTuple):
    """How a command went: ``applied`` (the arm carried it out), else the rejection in
    ``status``, or neither (no answer in time: ``status`` is ``None``)."""

    applied: bool
    status: Status | None

    @property
    def answered(self) -> bool:
        return self.applied or self.status is not None


def answer_timeout(duration: float, margin: float) -> float:
    """Seconds to wait for the answer to a command of ``duration`` seconds: twice the
    duration (an arm may run slower than asked) plus ``margin``.

    >>> answer_timeout(2.5, 10.0)
    15.0
    """
    return 2.0 * max(0.0, duration) + margin


def deliver(link: ArmLink, tracker: ArmTracker, command: Command, timeout: float, *,
            stop: Callable[[], bool] = lambda: False) -> Delivery:
    """Send ``command`` and wait (at most ``timeout`` seconds, or until ``stop()``) until
    it is answered; see the module docstring."""
    who, seq = command.commander, command.sequence
    tracker.forget(who, seq)
    link.send(command)

    def answered() -> bool:
        status = tracker.status(who, seq)
        return tracker.applied(seq) or (status is not None and status.code != Code.ACCEPTED)

    def applied() -> bool:
        status = tracker.status(who, seq)
        return tracker.applied(seq) or (status is not None and status.code == Code.DONE)

    tracker.wait(lambda: answered() or stop(), timeout)
    status = tracker.status(who, seq)
    if not applied() and status is not None and status.code == Code.REJECTED_DUPLICATE:
        tracker.wait(lambda: applied() or stop(), timeout)  # a copy was refused; the original goes on
    if applied():
        return Delivery(True, tracker.status(who, seq))
    status = tracker.status(who, seq)
    return Delivery(False, status if status is not None and status.is_rejection else None)


class Commander:
    """One commander's numbered commands to the arm behind ``link``, whose answers it
    hears through ``tracker`` (which the transport feeds and which keeps this
    commander's answers).  Sequence numbers start above ``first_sequence`` (default:
    microseconds of the wall clock, so that they increase across restarts)."""

    def __init__(self, name: str, link: ArmLink, tracker: ArmTracker, *,
                 first_sequence: int | None = None, warn: Callable[[str], None] = lambda _text: None) -> None:
        #: The commander's own name; :attr:`name` is the identity it sends as now.
        self.base = name
        self.name = name
        self.link = link
        self.tracker = tracker
        self.last_sequence = time.time_ns() // 1000 if first_sequence is None else first_sequence
        self.warn = warn
        #: Fresh identities taken so far.
        self.renewals = 0

    def accepts(self, commander: str) -> bool:
        """Whether a status is addressed to this commander (under any identity it took)."""
        return addressed_to(self.base, commander)

    def _renew(self, seq: int) -> None:
        old, self.name = self.name, renewed_name(self.base)
        self.renewals += 1
        self.warn(f"command {seq} as {old} was stale: the arm has heard larger numbers in that name "
                  f"(someone else used it); continuing as {self.name}")

    def step(self, before: str, moves: Sequence[WireMove], after: str, duration: float, *,
             step_timeout: float, stop: Callable[[], bool] = lambda: False,
             timing: tuple[tuple[float, ...], tuple[float, ...]] | None = None) -> str | None:
        """Carry out one step from ``before`` to ``after``; return why it failed, or
        ``None``.  Waits up to ``step_timeout`` seconds for an arm to listen, and
        :func:`answer_timeout` for the answer; every wait ends early when ``stop()``.
        With ``timing`` (the moves' starts and durations) the step is a schedule command
        of ``duration`` seconds (its length)."""
        tracker = self.tracker
        if not tracker.wait(lambda: self.link.listening() or stop(), step_timeout) or not self.link.listening():
            if tracker.closed:
                return "the planner is shutting down"
            return f"no arm subscribed to {self.link.command_topic}"
        timeout = answer_timeout(duration, step_timeout)
        for renewal in range(MAX_RENEWALS + 1):
            self.last_sequence += 1
            seq = self.last_sequence
            starts, durations = (None, None) if timing is None else timing
            command = Command(self.name, seq, before, tuple(moves), float(duration), starts, durations)
            done = deliver(self.link, tracker, command, timeout, stop=stop)
            stale = not done.applied and done.status is not None and done.status.code == Code.REJECTED_STALE
            if not stale or renewal == MAX_RENEWALS:
                break
            self._renew(seq)
        if not done.answered:
            if tracker.closed:
                return "the planner is shutting down"
            return f"command {seq}: no answer from the arm within {timeout:g} s"
        if not done.applied:
            status = done.status
            assert status is not None  # answered, not applied: a rejection
            if status.code == Code.REJECTED_BUSY:  # let the arm finish what it is doing first
                reports = tracker.reports
                tracker.wait(lambda: tracker.reports > reports or stop(), timeout)
            return f"command {seq} rejected by the arm: {status.message}"
        if not tracker.wait(lambda: tracker.last_command == seq or tracker.word == after or stop(), timeout):
            return f"command {seq}: the arm answered, but reported no state for it within {timeout:g} s"
        if tracker.word != after:
            return f"command {seq}: the arm reports {tracker.word}, the plan expected {after}"
        return None
