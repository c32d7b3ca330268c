"""Replaying a bag's move commands into a live arm, optionally checking every state.

:func:`replay` publishes the recorded ``MoveCommand`` bytes on the bag's command topic
(or the same topic in another namespace) with their recorded relative timing divided by
the rate.  A command is never sent before the arm has answered the previous one: a slow
arm delays the rest of the replay instead of receiving a command it would reject as busy.

If no arm publishes its state within ``arm_wait`` seconds, a ``sim_arm_node`` is
started, configured from the bag's state at the first command (or, for a bag with only
commands, from the first command's ``expected_state`` and the ``arm``/``width``
options), with ``time_scale`` 1/rate; it is stopped at the end.

The replay is a commander of its own: every command goes out as commander
:data:`REPLAY_COMMANDER` (followed by ``:`` and the recorded commander, if the bag names
one; bags recorded before commands had commanders name none), with its recorded sequence
number, expected state, moves and duration.  Every command's final answer
(``arm/command_status``, code ``DONE`` or a rejection) is reported.  The arm's own
validation keeps the replay safe: a command replayed twice carries a sequence number
the arm has seen from that commander (stale), one into an arm in another state has the
wrong ``expected_state``, and both are rejected with the state left untouched.

With ``check``, the live arm's states are compared with the recorded ones - its state
before the first command, and its state after each command - and the replay stops at
the first divergence.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

from ..app.commander import Delivery, answer_timeout, deliver
from ..app.protocol import Code, Command
from ..app.tracker import ArmTracker
from ..errors import InvalidInputError
from ..models.base import format_vertical
from ..models.moves import WireMove
from .runtime import BackgroundNode, join_name
from ..rosbag.session import RecordedCommand, RecordedState, Session, load_session, state_from_msg

__all__ = ["ReplayResult", "replay", "DEFAULT_ARM_WAIT", "REPLAY_COMMANDER", "replay_commander"]

#: The commander a replay sends its commands as.
REPLAY_COMMANDER = "bag_replay"

#: Seconds to look for a running arm before starting one (discovery of another process
#: usually takes well under a second, but can take a few).
DEFAULT_ARM_WAIT = 3.0

#: Seconds to wait for the arm's answer beyond twice a command's duration.
ANSWER_MARGIN = 10.0

#: Seconds for a started arm to come up.
ARM_START_TIMEOUT = 30.0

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


class _Divergence(Exception):
    pass


class _Stop(Exception):
    pass


class _Live:
    """The replay's node: the command protocol's ROS link to the arm (its commands go
    out and are answered through :func:`~robot_pip_planner.app.commander.deliver`, as the
    planner's), and every state the arm reports, in order."""

    def __init__(self, command_topic: str, state_topic: str, status_topic: str) -> None:
        from .arm_link import RosArmLink
        from .qos import STATE_QOS

        self.states: list[RecordedState] = []
        self.lock = threading.Lock()  # the states are appended in the node's thread
        self.tracker = ArmTracker("", accepts=lambda who: who.startswith(REPLAY_COMMANDER))
        self.ros = BackgroundNode("bag_replay")
        self.link = RosArmLink(self.ros.node, [self.tracker], state_qos=STATE_QOS, accept=self._record,
                               topics=(command_topic, state_topic, status_topic))
        self.command_topic, self.state_topic = command_topic, state_topic

    def _record(self, msg: Any) -> bool:
        with self.lock:
            self.states.append(state_from_msg(time.time_ns(), msg))
        return True

    def send(self, cmd: RecordedCommand, timeout: float) -> Delivery:
        """Send the recorded command as the replay's commander and wait for its answer."""
        command = Command(replay_commander(cmd.commander), cmd.sequence, cmd.expected_state,
                          tuple(WireMove(tuple(links), a, b) for links, a, b in cmd.move_list), cmd.duration)
        return deliver(self.link, self.tracker, command, timeout)

    def wait(self, predicate: Callable[[], Any], timeout: float) -> bool:
        return self.tracker.wait(lambda: bool(predicate()), timeout)

    def arm_publishers(self) -> int:
        return self.link.state_publishers()

    def all_subscribers_matched(self) -> bool:
        """Has every subscriber the graph lists on the command topic matched us?"""
        return self.link.all_listening()

    def close(self) -> None:
        self.ros.close()


class _StartedArm:
    """A ``sim_arm_node`` process started for the replay, with its log in a temp dir."""

    def __init__(self, namespace: str, arm: str, links: int, width: int, word: str,
                 time_scale: float) -> None:
        self._dir = tempfile.TemporaryDirectory(prefix="pip_replay_")
        params = Path(self._dir.name) / "sim_arm.yaml"
        # A parameters file quotes the word, so that no word is read as a number or a boolean.
        params.write_text(
            "/**:\n  ros__parameters:\n"
            f"    arm: \"{arm}\"\n    links: {int(links)}\n    width: {int(width)}\n"
            f"    initial_state: \"{word}\"\n    time_scale: {float(time_scale)!r}\n",
            encoding="utf-8")
        self.log = Path(self._dir.name) / "sim_arm.log"
        argv = [sys.executable, "-m", "robot_pip_planner.ros.sim_arm_node", "--ros-args",
                "--params-file", str(params)]
        if namespace:
            argv += ["-r", f"__ns:={namespace}"]
        with open(self.log, "wb") as out:
            self.proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT,
                                         stdin=subprocess.DEVNULL)

    def check_alive(self) -> None:
        if self.proc.poll() is not None:
            text = self.log.read_text(errors="replace").strip()
            raise InvalidInputError(f"the simulated arm exited with status {self.proc.returncode}: "
                                    f"{text.splitlines()[-1] if text else 'no output'}")

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._dir.cleanup()


def replay(path: str | Path, *, rate: float = 1.0, check: bool = False,
           namespace: str | None = None, arm_wait: float = DEFAULT_ARM_WAIT,
           arm: str | None = None, width: int | None = None,
           report: Callable[[str], None] = print,
           progress: Callable[[int, int], None] | None = None) -> ReplayResult:
    """Replay the bag at ``path`` into a live arm; see the module's description.

    ``namespace`` replays into another namespace than the recorded one; ``arm`` and
    ``width`` configure a started arm when the bag has no state to take them from.
    Lines for the user go to ``report``; ``progress(commands sent, commands)`` is called
    before each command and after the last one (for a progress display).  Raises
    :class:`~robot_pip_planner.errors.InvalidInputError` (a
    :class:`~robot_pip_planner.rosbag.bagfile.BagError` for the bag) before anything is
    published if the bag or the options are unusable.
    """
    if not (rate > 0 and rate < float("inf")):
        raise InvalidInputError(f"rate must be a positive number, got {rate}")
    if not arm_wait >= 0:
        raise InvalidInputError(f"arm wait must not be negative, got {arm_wait}")
    session = load_session(path)
    if check and not session.states:
        raise InvalidInputError(f"bag {session.path}: no {session.state_topic} messages to check against")
    ns = session.namespace if namespace is None else join_name(namespace, "").rstrip("/")
    topics = (f"{ns}/arm/move_command", f"{ns}/arm/state", f"{ns}/arm/command_status")
    live = _Live(*topics)
    started: _StartedArm | None = None
    try:
        # An arm already running answers at once with its (transient-local) state.
        if not live.wait(lambda: live.states, arm_wait) and live.arm_publishers() == 0:
            arm_name, links, arm_width, word = _arm_config(session, arm, width)
            started = _StartedArm(ns, arm_name, links, arm_width, word, time_scale=1.0 / rate)
            report(f"replay: no arm on {topics[1]}; started a simulated {arm_name} arm with "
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
        return _Replay(session, live, rate=rate, check=check, report=report,
                       started=started is not None, progress=progress).run()
    finally:
        live.close()
        if started is not None:
            started.stop()


def _arm_config(session: Session, arm: str | None, width: int | None) -> tuple[str, int, int, str]:
    """(arm, links, width, word) of an arm to start for the session."""
    from ..models.arms import make_arm
    from ..errors import PipPlannerError

    first = session.initial_state or (session.states[0] if session.states else None)
    word = session.initial_state.word if session.initial_state else session.commands[0].expected_state
    if first is not None:
        name, links, w = first.arm, first.links, first.width
        if arm is not None and arm != name:
            raise InvalidInputError(f"the bag records a {name} arm, not {arm}")
    else:
        name, links, w = arm or "strip", len(word), width or 0
    try:
        model = make_arm(name, links, w or None)
        word = model.parse_state(word)
    except PipPlannerError as exc:
        raise InvalidInputError(f"bag {session.path}: cannot configure an arm from it: {exc}") from None
    return name, links, model.width, word


class _Replay:
    def __init__(self, session: Session, live: _Live, *, rate: float, check: bool,
                 report: Callable[[str], None], started: bool,
                 progress: Callable[[int, int], None] | None = None) -> None:
        self.session, self.live, self.rate, self.check = session, live, rate, check
        self.report, self.started = report, started
        self.progress = progress or (lambda _sent, _total: None)
        self.accepted = self.rejected = self.unanswered = 0
        self.seen_states = 0  # live states compared so far
        self.first_sent: float | None = None  # monotonic times of the first and last command
        self.last_sent: float | None = None
        self.replayed: set[int] = set()

    def run(self) -> ReplayResult:
        s, live = self.session, self.live
        initial = live.states[0]
        self.report(f"replay: {len(s.commands)} commands from {s.path} on {live.command_topic} "
                    f"at rate {self.rate:g}; the arm is in {initial.describe()}")
        try:
            if self.check:
                self._check_initial()
            self._send_all()
            if self.check:
                self._check_rest()
        except _Divergence as exc:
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
                        f"{recorded:.2f} s; at rate {self.rate:g}: {recorded / self.rate:.2f} s)")
        summary += f": {self.accepted} accepted, {self.rejected} rejected"
        if self.unanswered:
            summary += f", {self.unanswered} unanswered"
        if final is not None:
            summary += f"; the arm is in {final.describe()}"
        self.report(summary)
        if self.check and divergence is None:
            rec = self.session.final_state
            self.report(f"check: {self.seen_states} states match the recording"
                        + (f"; final state {rec.describe()} as recorded" if rec else ""))
        return ReplayResult(status, self.accepted, self.rejected, self.unanswered, final,
                            divergence, self.started)

    # ------------------------------------------------------------------- sending
    def _send_all(self) -> None:
        s, live = self.session, self.live
        t_bag0 = s.commands[0].timestamp
        t0 = time.monotonic()
        for i, cmd in enumerate(s.commands):
            self.progress(i, len(s.commands))
            due = t0 + (cmd.timestamp - t_bag0) / 1e9 / self.rate
            delay = due - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            if self.started and live.arm_publishers() > 1:
                # a running arm was discovered only after ours started: never drive two
                raise _Stop(f"another arm appeared on {live.state_topic}; stopping before "
                            f"command {i + 1}")
            self.last_sent = time.monotonic()
            if self.first_sent is None:
                self.first_sent = self.last_sent
            self.replayed.add(cmd.sequence)
            # the arm answers one command before the next goes out
            done = live.send(cmd, answer_timeout(cmd.duration, ANSWER_MARGIN))
            self._count(i, cmd, done)
        self.progress(len(s.commands), len(s.commands))

    def _count(self, i: int, cmd: RecordedCommand, done: Delivery) -> None:
        """Report and count the answer to the ``i``-th command (checking it with ``check``)."""
        s = self.session
        head = f"command {i + 1:>{len(str(len(s.commands)))}}/{len(s.commands)} (sequence {cmd.sequence}, {cmd.moves})"
        if not done.answered:
            self.unanswered += 1
            self.report(f"{head}: no answer from the arm within {answer_timeout(cmd.duration, ANSWER_MARGIN):g} s")
            if self.check:
                raise _Divergence(f"command {cmd.sequence}: no answer from the live arm")
            return
        if done.applied:
            self.accepted += 1
            # the DONE status names the state; applied by the state report first, that report does
            status = done.status
            state = status.state if status is not None and status.code == Code.DONE else self.live.tracker.word
            self.report(f"{head}: accepted -> {state}")
        else:
            assert done.status is not None
            self.rejected += 1
            recorded = s.statuses.get(cmd.sequence)
            note = ""
            if recorded is not None:
                note = " (as recorded)" if not recorded.accepted else " (the recorded arm accepted it)"
            self.report(f"{head}: rejected: {done.status.message}{note}")
        if self.check:
            self._check_command(cmd.sequence, done.applied, "" if done.status is None else done.status.message)

    # ------------------------------------------------------------------ checking
    def _check_initial(self) -> None:
        rec = self.session.initial_state
        live = self.live.states[0]
        self.seen_states = 1
        if rec is None:
            first = self.session.commands[0].expected_state
            if live.word != first:
                raise _Divergence(f"the live arm is in {live.describe()}, the first recorded command "
                                  f"expects {first}")
            return
        if live.config() != rec.config():
            raise _Divergence(f"before the first command the live arm is a {_what(live)}, "
                              f"the recorded one a {_what(rec)}")

    def _check_command(self, seq: int, accepted: bool, message: str) -> None:
        rec = self.session.state_after(seq)
        if not accepted:
            if rec is not None:
                raise _Divergence(f"command {seq} was rejected by the live arm ({message}); the "
                                  f"recorded arm accepted it and reported {rec.describe()}")
            return
        live = self.live
        got = live.wait(lambda: any(x.last_command == seq for x in live.states[self.seen_states:]), 5.0)
        if not got:
            raise _Divergence(f"command {seq}: accepted, but the live arm reported no state for it")
        if rec is None:
            raise _Divergence(f"command {seq} was accepted by the live arm; the recorded arm did not "
                              "report a state for it")
        self._compare_new_states(upto=seq, expect=rec)

    def _compare_new_states(self, *, upto: int, expect: RecordedState) -> None:
        with self.live.lock:
            state = self.live.states[self.seen_states]
        self.seen_states += 1
        if state.last_command != upto:
            raise _Divergence(f"the live arm reported {state.describe()} after command "
                              f"{state.last_command}, which this replay did not send at that point")
        if state.config() != expect.config():
            raise _Divergence(f"after command {upto} the live arm is a {_what(state)}, "
                              f"the recorded one a {_what(expect)}")

    def _check_rest(self) -> None:
        time.sleep(0.05)  # a state published out of turn would show now
        with self.live.lock:
            extra = self.live.states[self.seen_states:]
        if extra:
            raise _Divergence(f"the live arm reported {extra[0].describe()} (last command "
                              f"{extra[0].last_command}) after the replay's last command")
        live_final = self.live.states[-1]
        rec_final = self.session.final_state
        if rec_final is not None and live_final.config() != rec_final.config():
            raise _Divergence(f"the live arm ends as a {_what(live_final)}, the recorded one as "
                              f"a {_what(rec_final)}")


def replay_commander(recorded: str) -> str:
    """The commander a recorded command is replayed as.

    >>> replay_commander(""), replay_commander("/robot_pip_planner")
    ('bag_replay', 'bag_replay:/robot_pip_planner')
    """
    return f"{REPLAY_COMMANDER}:{recorded}" if recorded else REPLAY_COMMANDER


def _what(s: RecordedState) -> str:
    return f"{s.arm} arm with {s.links} links in {s.word} {format_vertical(s.vertical)}"
