"""The simulated arm a bag replay starts when no arm runs in its namespace.

:func:`arm_config` takes the arm (kind, links, width, state) from the bag's state at the
first command, or, for a bag with only commands, from the first command's
``expected_state`` and the ``arm``/``width`` options; :class:`StartedArm` runs a
``sim_arm_node`` process configured so (through a parameters file, in which the state
word is quoted) with its log in a temporary directory, and stops it.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from ..errors import InvalidInputError, PipPlannerError
from ..models.arms import make_arm
from ..rosbag.session import Session
from ..text import excerpt

__all__ = ["StartedArm", "arm_config"]


def arm_config(session: Session, arm: str | None, width: int | None) -> tuple[str, int, int, str]:
    """(arm, links, width, word) of an arm to start for the session."""
    first = session.initial_state or (session.states[0] if session.states else None)
    word = session.initial_state.word if session.initial_state else session.commands[0].expected_state
    if first is not None:
        name, links, w = first.arm, first.links, first.width
        if arm is not None and arm != name:
            raise InvalidInputError(f"the bag records a {excerpt(name)} arm, not {excerpt(arm)}")
    else:
        name, links, w = arm or "strip", len(word), width or 0
    try:
        model = make_arm(name, links, w or None)
        word = model.parse_state(word)
    except PipPlannerError as exc:
        raise InvalidInputError(f"bag {session.path}: cannot configure an arm from it: {exc}") from None
    return name, links, model.width, word


class StartedArm:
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
