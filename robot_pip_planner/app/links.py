"""How a commander reaches an arm: the :class:`ArmLink` protocol, and an arm in the
same process (:class:`InProcessLink`).

An :class:`ArmLink` sends :class:`~robot_pip_planner.app.protocol.Command` s and says
whether an arm listens, whether it is alive (and for how long it has not been), and why
no arm can be commanded now; what the arm says comes back through the
:class:`~robot_pip_planner.app.tracker.ArmTracker` s the transport feeds.  The ROS
transport is :class:`robot_pip_planner.ros.arm_link.RosArmLink` (topics, DDS
liveliness, the graph); :class:`InProcessLink` hands commands to an arm object in the
same process (a simulated or scripted arm), so the executor runs without DDS.

Examples
--------
>>> from robot_pip_planner.app.protocol import ArmReport, Code, Command, Status
>>> from robot_pip_planner.app.tracker import ArmTracker
>>> class EchoArm:                       # answers every command DONE, at once
...     def __init__(self, link): self.link = link
...     def handle(self, c):
...         self.link.publish_status(Status(c.commander, c.sequence, Code.DONE, "ok", "EN"))
>>> link = InProcessLink()
>>> link.connect(EchoArm(link))
>>> t = ArmTracker("EE", accepts=lambda who: True)
>>> link.attach(t)
>>> link.send(Command("me", 1, "EE", (), 0.0))
>>> t.status("me", 1).code == Code.DONE
True
"""
from __future__ import annotations

import time
from typing import Protocol

from ..errors import InvalidInputError
from .protocol import ArmReport, Command, Status
from .tracker import ArmTracker

__all__ = ["ArmLink", "ArmEndpoint", "InProcessLink", "IN_PROCESS_TOPIC"]

#: What an in-process link calls the arm's state and command "topics" in messages.
IN_PROCESS_TOPIC = "in-process arm"


class ArmLink(Protocol):
    """A transport to one arm (see the module docstring)."""

    @property
    def state_topic(self) -> str:
        """Where the arm reports its state (named in messages)."""
        ...

    @property
    def command_topic(self) -> str:
        """Where commands go (named in messages)."""
        ...

    def send(self, command: Command) -> None:
        """Send a command (its answer comes back through the trackers)."""
        ...

    def listening(self) -> bool:
        """Whether an arm listens, so that a command sent now is not lost."""
        ...

    def alive(self) -> bool:
        """Whether an arm is alive (its liveliness holds)."""
        ...

    def silent_for(self) -> float:
        """Seconds since the last live arm was lost (0 while one is alive)."""
        ...

    def problem(self) -> str | None:
        """Why no arm can be commanded now (none alive, several), or ``None``."""
        ...


class ArmEndpoint(Protocol):
    """An arm in the same process: it handles commands and answers through the link's
    :meth:`InProcessLink.publish_status` and :meth:`InProcessLink.publish_report`."""

    def handle(self, command: Command) -> None: ...


class InProcessLink:
    """An :class:`ArmLink` to an arm object of the same process (see the module
    docstring).  :meth:`set_alive` plays the arm's liveliness for tests."""

    def __init__(self) -> None:
        self._arm: ArmEndpoint | None = None
        self._trackers: list[ArmTracker] = []
        self._alive = True
        self._lost_at: float | None = None
        self.sent: list[Command] = []  #: every command sent, in order

    @property
    def state_topic(self) -> str:
        return IN_PROCESS_TOPIC

    @property
    def command_topic(self) -> str:
        return IN_PROCESS_TOPIC

    def connect(self, arm: ArmEndpoint) -> None:
        """The arm that receives the commands."""
        self._arm = arm

    def attach(self, tracker: ArmTracker) -> None:
        """A tracker fed with everything the arm says."""
        self._trackers.append(tracker)

    # ------------------------------------------------------------------ the arm's side
    def publish_status(self, status: Status) -> None:
        for t in self._trackers:
            t.answer(status)

    def publish_report(self, report: ArmReport) -> None:
        for t in self._trackers:
            t.report(report)

    def set_alive(self, alive: bool) -> None:
        """Make the arm's liveliness hold or lapse."""
        if not alive and self._alive:
            self._lost_at = time.monotonic()
        self._alive = alive
        for t in self._trackers:
            t.notify()

    # ------------------------------------------------------------ the commander's side
    def send(self, command: Command) -> None:
        if self._arm is None:
            raise InvalidInputError("no arm is connected to this link")
        self.sent.append(command)
        if self._alive:
            self._arm.handle(command)

    def listening(self) -> bool:
        return self._arm is not None and self._alive

    def alive(self) -> bool:
        return self._alive

    def silent_for(self) -> float:
        return 0.0 if self._alive or self._lost_at is None else time.monotonic() - self._lost_at

    def problem(self) -> str | None:
        return None if self._alive and self._arm is not None else f"no arm is alive on {self.state_topic}"
