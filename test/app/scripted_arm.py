"""An arm for the executor's tests, written from the protocol's rules and the test's own
geometric model of the arms (``oracles/reference.py``), with scripted misbehaviour.

It answers commands the way the command protocol says an arm does — ``ACCEPTED`` then,
after the command's duration (times ``time_scale``), the state report and ``DONE``; a
command whose expected state, moves or number is wrong is rejected and changes nothing —
unless the script says otherwise for the k-th command it receives (1-based):

``silent``           no answer at all
``reject:CODE``      rejected with that code (a name of ``Code``), nothing changes
``disturb:WORD``     before handling it, something else moves the arm to WORD (reported)
``busy``             rejected as busy while a motion of ``busy_for`` seconds runs, then
                     the arm reports its (unchanged) state
``duplicate``        a copy of the command is rejected as a duplicate before it is done
``die``              the arm's liveliness lapses and it never answers
"""
from __future__ import annotations

import threading
import time

from oracles.reference import GeometricArm

from robot_pip_planner.app.protocol import ArmReport, Code, Command, Status


class ScriptedArm:
    """``link`` is where the arm speaks: an ``InProcessLink``, or a ROS node's publishers
    (``test/ros/scripted_arm_node.py``): anything with ``publish_status``,
    ``publish_report``, ``set_alive`` and ``connect``."""

    def __init__(self, link, model: GeometricArm, word: str, *,
                 script: dict[int, str] | None = None, time_scale: float = 0.0,
                 busy_for: float = 0.2) -> None:
        self.link, self.model, self.word = link, model, word
        self.script = dict(script or {})
        self.time_scale, self.busy_for = time_scale, busy_for
        self.received = 0
        self.last: dict[str, int] = {}
        self.last_command = 0
        self.lock = threading.Lock()
        self.statuses: list[Status] = []
        link.connect(self)

    def start(self) -> None:
        """Report the initial state (as an arm does when it starts)."""
        self.link.publish_report(ArmReport(self.word, self.last_command))

    def _say(self, c: Command, code: Code, message: str) -> None:
        status = Status(c.commander, c.sequence, int(code), message, self.word)
        self.statuses.append(status)
        self.link.publish_status(status)

    def handle(self, c: Command) -> None:
        with self.lock:
            self.received += 1
            action = self.script.get(self.received, "")
            if action == "silent":
                return
            if action == "die":
                self.link.set_alive(False)
                return
            if action.startswith("disturb:"):
                self.word = action.split(":", 1)[1]
                self.link.publish_report(ArmReport(self.word, self.last_command))
            if action.startswith("reject:"):
                self._say(c, Code[action.split(":", 1)[1]], "scripted rejection")
                return
            if action == "busy":
                self._say(c, Code.REJECTED_BUSY, "busy: scripted")
                threading.Timer(self.busy_for, lambda: self.link.publish_report(
                    ArmReport(self.word, self.last_command))).start()
                return
            target = self._check(c)
            if target is None:
                return
            self.last[c.commander] = c.sequence
            if action == "duplicate":
                self._say(c, Code.REJECTED_DUPLICATE, "duplicate: scripted copy")
        seconds = c.duration * self.time_scale
        if seconds > 0:
            self._say(c, Code.ACCEPTED, f"moving for {seconds:g} s")
            threading.Timer(seconds, self._finish, args=(c, target)).start()
        else:
            self._finish(c, target)

    def _check(self, c: Command) -> str | None:
        """The state the command leads to, or None after answering its rejection."""
        if c.sequence <= self.last.get(c.commander, -1):
            self._say(c, Code.REJECTED_STALE, "stale")
            return None
        if c.expected_state != self.word:
            self._say(c, Code.REJECTED_WRONG_STATE, f"the arm is in {self.word}")
            return None
        moves = [(frozenset(m.positions), self._after(m)) for m in c.moves]
        target = self.model.apply_set(self.word, moves) if moves else None
        legal = {links: new for links, new in self.model.single_moves(self.word)}
        if target is None or any(legal.get(links) != new for links, new in moves):
            self._say(c, Code.REJECTED_ILLEGAL_MOVE, "illegal")
            return None
        return target

    def _after(self, m) -> str:
        w = list(self.word)
        for i, d in zip(m.positions, m.after, strict=True):
            w[i - 1] = d
        return "".join(w)

    def _finish(self, c: Command, target: str) -> None:
        with self.lock:
            self.word, self.last_command = target, c.sequence
            self.link.publish_report(ArmReport(self.word, self.last_command))
            self._say(c, Code.DONE, "ok")


def wait_until(predicate, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.01)
    return predicate()
