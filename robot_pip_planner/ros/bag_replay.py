"""Replaying a bag's move commands into a live arm, optionally checking every state.

:func:`replay` publishes the recorded ``MoveCommand`` bytes on the bag's command topic
(or the same topic in another namespace) with their recorded relative timing divided by
the rate; a pause longer than ``max_gap`` seconds (after the rate) is cut to
``max_gap`` (:data:`DEFAULT_MAX_GAP`).  A command is never sent before the arm has
answered the previous one: a slow arm delays the rest of the replay instead of receiving
a command it would reject as busy.

If no arm publishes its state within ``arm_wait`` seconds, a ``sim_arm_node`` is
started (:mod:`.replay_arm`), with ``time_scale`` 1/rate; it is stopped at the end.

The replay is a commander of its own: every command goes out as commander
:func:`replay_commander` of the recorded one (:data:`REPLAY_COMMANDER`, ``:`` and the
recorded commander; bags recorded before commands had commanders name none), with its
recorded sequence number, expected state, moves and duration.  A commander the arm
could not name in its answer (longer than
:data:`~robot_pip_planner.app.arm_rules.MAX_COMMANDER_CHARS`) is cut and ends in a
digest of the whole, so every answer is matched to its command exactly.

Each command is counted by the arm's final answer to it, by its code alone: ``DONE`` is
*accepted*, a rejection code (``REJECTED_*``, whatever answer came before) *rejected*, and
no final answer within the wait *unanswered*; ``REJECTED_DUPLICATE`` is no final answer,
as it refuses someone else's copy while the replay's command goes on.  The wait is
bounded (:func:`answer_wait`), also for an infinite duration.
The arm's own validation keeps the replay safe: a command replayed twice carries a
sequence number the arm has seen from that commander (stale), one into an arm in another
state has the wrong ``expected_state``, and both are rejected with the state left
untouched.  Every line reported is at most :data:`MAX_LINE_CHARS` characters, with
control characters escaped.

With ``check``, the live arm's states are compared with the recorded ones - its state
before the first command, and its state after each command - and the replay stops at
the first divergence.
"""
from __future__ import annotations

import hashlib
import math
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

from rclpy.exceptions import InvalidTopicNameException
from rclpy.validate_full_topic_name import validate_full_topic_name

from ..app.arm_rules import MAX_COMMAND_DURATION_LIMIT, MAX_COMMANDER_CHARS
from ..app.commander import answer_timeout
from ..app.protocol import Code, Command, Status, is_rejection
from ..app.tracker import ArmTracker
from ..errors import InvalidInputError
from ..models.moves import WireMove
from ..rosbag.session import RecordedCommand, RecordedState, Session, load_session, state_from_msg
from ..text import excerpt
from .replay_arm import StartedArm, arm_config
from .replay_check import Divergence, ReplayCheck
from .runtime import BackgroundNode, join_name

__all__ = ["ANSWER_MARGIN", "COMMAND_BYTES_PER_SECOND", "DEFAULT_ARM_WAIT", "DEFAULT_MAX_GAP", "MAX_LINE_CHARS", "REPLAY_COMMANDER",
           "ReplayResult", "answer_wait", "one_line", "replay", "replay_commander"]

#: The commander a replay sends its commands as.
REPLAY_COMMANDER = "bag_replay"

#: Seconds to look for a running arm before starting one (discovery of another process
#: usually takes well under a second, but can take a few).
DEFAULT_ARM_WAIT = 3.0

#: Longest pause between two commands, in seconds of the replay (after the rate): a
#: longer recorded pause is cut to it.
DEFAULT_MAX_GAP = 10.0

#: Seconds to wait for the arm's answer beyond twice a command's motion.
ANSWER_MARGIN = 10.0

#: Bytes of a command an arm is assumed to take in per second at least: the answer to a
#: big command is awaited longer (a second more per megabyte).
COMMAND_BYTES_PER_SECOND = 1_000_000

#: Seconds for a started arm to come up.
ARM_START_TIMEOUT = 30.0

#: Characters of a line the replay reports at most: more than a line with two states of
#: the largest arm (QR_2000: words of 2000 letters and vertical sets of up to 2000
#: numbers), so that only huge states (of a system, of a hostile bag) are cut.  What the
#: bag says otherwise is bounded on its own (its moves: ``MOVES_TEXT_CHARS``; quoted
#: strings: ``EXCERPT_CHARS``).
MAX_LINE_CHARS = 1 << 16

#: Hexadecimal digits of the digest that ends a cut commander.
DIGEST_CHARS = 16

EXIT_OK = 0
EXIT_FAILED = 1


class ReplayResult(NamedTuple):
    """How a replay went: its exit status, the commands accepted and rejected, the arm's
    final state and, with a check, the first divergence (``None``: none)."""

    status: int
    accepted: int
    rejected: int
    unanswered: int
    final_state: RecordedState | None
    divergence: str | None
    started_arm: bool


class _Stop(Exception):
    pass


def _is_final(code: int) -> bool:
    """Whether a status code ends the replay's command: ``DONE`` or a rejection, but not
    ``REJECTED_DUPLICATE``, which refuses a copy while the original goes on (the replay
    sends one copy of each command, and awaits its answer before the next)."""
    return code == Code.DONE or (is_rejection(code) and code != Code.REJECTED_DUPLICATE)


class _Answers(ArmTracker):
    """The replay's view of the arm: an :class:`ArmTracker` that also keeps the arm's
    first final answer to the one command awaited (:meth:`expect`), as the arm sent it."""

    def __init__(self) -> None:
        super().__init__("", accepts=lambda who: who.startswith(REPLAY_COMMANDER))
        self._lock = threading.Lock()
        self._awaited: tuple[str, int] | None = None
        self._final: Status | None = None

    def expect(self, commander: str, sequence: int) -> None:
        """Await the answer to ``(commander, sequence)`` (forgetting any other)."""
        with self._lock:
            self._awaited, self._final = (commander, sequence), None

    def final(self) -> Status | None:
        """The final answer to the awaited command, if it came."""
        with self._lock:
            return self._final

    def answer(self, status: Status) -> None:
        super().answer(status)
        if not _is_final(status.code):
            return
        with self._lock:
            if self._final is None and (status.commander, status.sequence) == self._awaited:
                self._final = status
        self.notify()


class _Live:
    """The replay's node: the command protocol's ROS link to the arm, its answers
    (:class:`_Answers`), and every state the arm reports, in order."""

    def __init__(self, command_topic: str, state_topic: str, status_topic: str) -> None:
        from .arm_link import RosArmLink
        from .qos import STATE_QOS

        self.states: list[RecordedState] = []
        self.lock = threading.Lock()  # the states are appended in the node's thread
        self.tracker = _Answers()
        self.ros = BackgroundNode("bag_replay")
        self.link = RosArmLink(self.ros.node, [self.tracker], state_qos=STATE_QOS, accept=self._record,
                               topics=(command_topic, state_topic, status_topic))
        self.command_topic, self.state_topic = command_topic, state_topic

    def _record(self, msg: Any) -> bool:
        with self.lock:
            self.states.append(state_from_msg(time.time_ns(), msg))
        return True

    def send(self, cmd: RecordedCommand, timeout: float) -> Status | None:
        """Send the recorded command as the replay's commander and wait (at most
        ``timeout`` seconds) for its final answer."""
        command = Command(replay_commander(cmd.commander), cmd.sequence, cmd.expected_state,
                          tuple(WireMove(links, a, b) for links, a, b in cmd.move_list), cmd.duration)
        self.tracker.expect(command.commander, command.sequence)
        self.link.send(command)
        self.tracker.wait(lambda: self.tracker.final() is not None, timeout)
        return self.tracker.final()

    def wait(self, predicate: Callable[[], Any], timeout: float) -> bool:
        return self.tracker.wait(lambda: bool(predicate()), timeout)

    def arm_publishers(self) -> int:
        return self.link.state_publishers()

    def all_subscribers_matched(self) -> bool:
        """Has every subscriber the graph lists on the command topic matched us?"""
        return self.link.all_listening()

    def close(self) -> None:
        self.ros.close()


def replay(path: str | Path, *, rate: float = 1.0, check: bool = False,
           namespace: str | None = None, arm_wait: float = DEFAULT_ARM_WAIT,
           max_gap: float = DEFAULT_MAX_GAP, arm: str | None = None, width: int | None = None,
           report: Callable[[str], None] = print,
           progress: Callable[[int, int], None] | None = None) -> ReplayResult:
    """Replay the bag at ``path`` into a live arm; see the module's description.

    ``namespace`` replays into another namespace than the recorded one; ``arm`` and
    ``width`` configure a started arm when the bag has no state to take them from.
    Lines for the user go to ``report`` (each :func:`one_line`); ``progress(commands
    sent, commands)`` is called before each command and after the last one (for a
    progress display).  Raises :class:`~robot_pip_planner.errors.InvalidInputError` (a
    :class:`~robot_pip_planner.rosbag.bagfile.BagError` for the bag) before anything is
    published if the bag or the options are unusable.
    """
    if not (rate > 0 and rate < float("inf")):
        raise InvalidInputError(f"rate must be a positive number, got {rate}")
    if not arm_wait >= 0:
        raise InvalidInputError(f"arm wait must not be negative, got {arm_wait}")
    if not max_gap >= 0:
        raise InvalidInputError(f"the longest pause must not be negative, got {max_gap}")

    def say(line: str) -> None:
        report(one_line(line))

    session = load_session(path)
    if check and not session.states:
        raise InvalidInputError(f"bag {session.path}: no {session.state_topic} messages to check against")
    ns = session.namespace if namespace is None else join_name(namespace, "").rstrip("/")
    topics = (f"{ns}/arm/move_command", f"{ns}/arm/state", f"{ns}/arm/command_status")
    for topic in topics:
        _check_topic(topic, "the bag's namespace" if namespace is None else "--namespace")
    live = _Live(*topics)
    started: StartedArm | None = None
    try:
        # An arm already running answers at once with its (transient-local) state.
        if not live.wait(lambda: live.states, arm_wait) and live.arm_publishers() == 0:
            arm_name, links, arm_width, word = arm_config(session, arm, width)
            started = StartedArm(ns, arm_name, links, arm_width, word, time_scale=1.0 / rate)
            say(f"replay: no arm on {topics[1]}; started a simulated {arm_name} arm with "
                f"{links} links in state {word}")
        deadline = time.monotonic() + ARM_START_TIMEOUT
        while not live.wait(lambda: live.states and live.all_subscribers_matched(), 0.1):
            if started is not None:
                started.check_alive()
            if time.monotonic() > deadline:
                raise InvalidInputError(f"no arm answered on {topics[1]} within {ARM_START_TIMEOUT:g} s")
        if live.arm_publishers() > 1:
            raise InvalidInputError(f"{live.arm_publishers()} arms publish on {topics[1]}; "
                                    "replay needs exactly one")
        return _Replay(session, live, rate=rate, check=check, report=say, max_gap=max_gap,
                       started=started is not None, progress=progress).run()
    finally:
        live.close()
        if started is not None:
            started.stop()


def _check_topic(topic: str, what: str) -> None:
    """Refuse a topic name ROS would refuse (rclpy raises on it)."""
    try:
        validate_full_topic_name(topic)
    except InvalidTopicNameException as exc:
        why = str(exc).splitlines()[0].removeprefix("Invalid topic name: ").rstrip(":")
        raise InvalidInputError(f"{what} makes the topic {excerpt(topic)}, which is not a ROS topic "
                                f"name ({why})") from None


class _Replay:
    def __init__(self, session: Session, live: _Live, *, rate: float, check: bool,
                 report: Callable[[str], None], started: bool, max_gap: float = DEFAULT_MAX_GAP,
                 progress: Callable[[int, int], None] | None = None) -> None:
        self.session, self.live, self.rate = session, live, rate
        self.report, self.started, self.max_gap = report, started, max_gap
        self.progress = progress or (lambda _sent, _total: None)
        self.accepted = self.rejected = self.unanswered = 0
        self.checker = ReplayCheck(session, live) if check else None
        self.first_sent: float | None = None  # monotonic times of the first and last command
        self.last_sent: float | None = None
        self.planned = 0.0  # seconds from the first command to the last one sent, as scheduled
        self.cut = 0  # pauses cut to max_gap

    def run(self) -> ReplayResult:
        s, live = self.session, self.live
        initial = live.states[0]
        self.report(f"replay: {len(s.commands)} commands from {s.path} on {live.command_topic} "
                    f"at rate {self.rate:g}; the arm is in {initial.describe()}")
        try:
            if self.checker is not None:
                self.checker.initial()
            self._send_all()
            if self.checker is not None:
                self.checker.rest()
        except Divergence as exc:
            self.report(f"divergence: {exc}")
            return self._result(EXIT_FAILED, str(exc))
        except _Stop as exc:
            self.report(f"error: {exc}")
            return self._result(EXIT_FAILED, None)
        status = EXIT_OK if self.rejected == 0 and self.unanswered == 0 else EXIT_FAILED
        return self._result(status, None)

    def _result(self, status: int, divergence: str | None) -> ReplayResult:
        with self.live.lock:
            final = self.live.states[-1] if self.live.states else None
        sent = self.accepted + self.rejected + self.unanswered
        summary = f"replayed {sent} of {len(self.session.commands)} commands"
        if sent > 1 and self.first_sent is not None and self.last_sent is not None:
            cmds = self.session.commands
            recorded = (cmds[sent - 1].timestamp - cmds[0].timestamp) / 1e9
            summary += (f" over {self.last_sent - self.first_sent:.2f} s (recorded over "
                        f"{recorded:.2f} s; at rate {self.rate:g}: {recorded / self.rate:.2f} s")
            if self.cut:
                summary += (f"; {self.cut} pause{'s' if self.cut > 1 else ''} cut to {self.max_gap:g} s: "
                            f"{self.planned:.2f} s")
            summary += ")"
        summary += f": {self.accepted} accepted, {self.rejected} rejected"
        if self.unanswered:
            summary += f", {self.unanswered} unanswered"
        if final is not None:
            summary += f"; the arm is in {final.describe()}"
        self.report(summary)
        if self.checker is not None and divergence is None:
            rec = self.session.final_state
            self.report(f"check: {self.checker.seen} states match the recording"
                        + (f"; final state {rec.describe()} as recorded" if rec else ""))
        return ReplayResult(status, self.accepted, self.rejected, self.unanswered, final,
                            divergence, self.started)

    # ------------------------------------------------------------------- sending
    def _send_all(self) -> None:
        s, live = self.session, self.live
        total = len(s.commands)
        t0 = time.monotonic()
        for i, cmd in enumerate(s.commands):
            self.progress(i, total)
            if i:
                self._schedule(i, s.commands[i - 1], cmd)
            delay = t0 + self.planned - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            if self.started and live.arm_publishers() > 1:
                # a running arm was discovered only after ours started: never drive two
                raise _Stop(f"another arm appeared on {live.state_topic}; stopping before "
                            f"command {i + 1}")
            self.last_sent = time.monotonic()
            if self.first_sent is None:
                self.first_sent = self.last_sent
            # the arm answers one command before the next goes out
            timeout = answer_wait(cmd.duration, len(cmd.rawdata), 1.0 / self.rate if self.started else 1.0)
            self._count(i, cmd, live.send(cmd, timeout), timeout)
        self.progress(total, total)

    def _schedule(self, i: int, before: RecordedCommand, cmd: RecordedCommand) -> None:
        """Plan command ``i`` after ``before``: their recorded pause over the rate, at most
        :attr:`max_gap` seconds (saying so when it is cut)."""
        pause = max(0, cmd.timestamp - before.timestamp) / 1e9 / self.rate
        if pause > self.max_gap:
            self.cut += 1
            if self.cut == 1:
                self.report(f"command {i + 1}: the recorded pause of {pause * self.rate:.2f} s before it "
                            f"({pause:.2f} s at rate {self.rate:g}) is cut to {self.max_gap:g} s, as is "
                            "every longer pause after it")
            pause = self.max_gap
        self.planned += pause


    def _count(self, i: int, cmd: RecordedCommand, answer: Status | None, timeout: float) -> None:
        """Report and count the arm's ``answer`` to the ``i``-th command (checking it with
        ``check``)."""
        s = self.session
        head = f"command {i + 1:>{len(str(len(s.commands)))}}/{len(s.commands)} (sequence {cmd.sequence}, {cmd.moves})"
        if answer is None:
            self.unanswered += 1
            self.report(f"{head}: no answer from the arm within {timeout:.1f} s")
            if self.checker is not None:
                raise Divergence(f"command {cmd.sequence}: no answer from the live arm")
            return
        accepted = answer.code == Code.DONE
        if accepted:
            self.accepted += 1
            self.report(f"{head}: accepted -> {answer.state}")
        else:
            self.rejected += 1
            recorded = s.answer_to(cmd)
            note = ""
            if recorded is not None:
                note = " (as recorded)" if not recorded.accepted else " (the recorded arm accepted it)"
            self.report(f"{head}: rejected: {answer.message}{note}")
        if self.checker is not None:
            self.checker.command(cmd, accepted, answer.message)


def answer_wait(duration: float, size: int, time_scale: float = 1.0) -> float:
    """Seconds to wait for the final answer to a command of ``duration`` seconds and
    ``size`` bytes sent to an arm of ``time_scale``: twice its motion plus
    :data:`ANSWER_MARGIN` and a second per :data:`COMMAND_BYTES_PER_SECOND` bytes; a
    duration the arm must refuse (not finite, negative, above
    :data:`~robot_pip_planner.app.arm_rules.MAX_COMMAND_DURATION_LIMIT`) has no motion.

    >>> answer_wait(2.5, 100), answer_wait(float("inf"), 3_000_000), answer_wait(1e308, 0)
    (15.0001, 13.0, 10.0)
    """
    motion = duration if math.isfinite(duration) and 0.0 <= duration <= MAX_COMMAND_DURATION_LIMIT else 0.0
    return answer_timeout(motion * time_scale, ANSWER_MARGIN + size / COMMAND_BYTES_PER_SECOND)


def replay_commander(recorded: str) -> str:
    """The commander a recorded command is replayed as: :data:`REPLAY_COMMANDER`, ``:``
    and the recorded one.  If that is longer than ``MAX_COMMANDER_CHARS`` (the arm names
    no longer commander in its answers), its beginning, ``~`` and a digest of the whole
    recorded commander, ``MAX_COMMANDER_CHARS`` characters in all: distinct commanders
    stay distinct, and one commander is always replayed as the same.

    >>> replay_commander(""), replay_commander("/robot_pip_planner")
    ('bag_replay', 'bag_replay:/robot_pip_planner')
    >>> long = replay_commander("c" * 300)
    >>> len(long), long[-17:]
    (256, '~b9defaed1cf0009e')
    """
    name = f"{REPLAY_COMMANDER}:{recorded}" if recorded else REPLAY_COMMANDER
    if len(name) <= MAX_COMMANDER_CHARS:
        return name
    digest = hashlib.sha256(recorded.encode("utf-8")).hexdigest()[:DIGEST_CHARS]
    return f"{name[:MAX_COMMANDER_CHARS - DIGEST_CHARS - 1]}~{digest}"


def one_line(text: str, limit: int = MAX_LINE_CHARS) -> str:
    """``text`` as one line of at most ``limit`` characters: control characters (a
    newline, a terminal's escape) escaped, and cut with ``...``.

    >>> one_line("a\\nb\\x1b[2J"), one_line("x" * 50, limit=10)
    ('a\\\\nb\\\\x1b[2J', 'xxxxxxx...')
    """
    cut = len(text) > limit
    text = text[:limit]
    if not text.isprintable():
        text = "".join(ch if ch.isprintable() else ascii(ch)[1:-1] for ch in text)
    if cut or len(text) > limit:
        text = text[:limit - 3] + "..."
    return text
