"""The command protocol over ROS: an :class:`~robot_pip_planner.app.links.ArmLink` on a
node's ``arm/move_command``, ``arm/state`` and ``arm/command_status`` topics.

:class:`RosArmLink` publishes commands (:data:`~.qos.COMMAND_QOS`), follows the arm's
state reports and command statuses into the trackers it was given, and watches the
arm's DDS liveliness and the graph (:class:`~.arm_watch.ArmWatch`): the planner node and
bag replay use it, and so do the executor's tests over DDS.  ``accept(msg)`` may refuse
a state report (the planner ignores reports of an arm of another kind), and
``on_report(changed)`` runs after each accepted one.  Its callbacks run in
``callback_group`` (one at a time, when it is mutually exclusive).  ``copies_to`` are
further command topics every command is published on as well: the planner sends a copy
on the arm's ``arm/planner/move_command``, a queue of its own that a flood of the shared
topic does not fill (the arm carries out whichever copy comes first,
:mod:`robot_pip_planner.ros.command_intake`).  ``schedule_topics`` (the shared one first,
then the copies) carry schedule commands as ``ScheduleCommand`` messages; without them a
link sends only ``MoveCommand``.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand, ScheduleCommand

from ..app.protocol import Command
from ..app.tracker import ArmTracker
from .arm_watch import ArmWatch
from .conversions import command_msg, report_from_msg, schedule_msg, status_from_msg
from .guard import callback
from .qos import COMMAND_QOS, PLANNER_ARM_STATE_QOS

__all__ = ["RosArmLink"]


class RosArmLink:
    """The arm behind ``node``'s relative topics ``arm/...`` (see the module docstring)."""

    def __init__(self, node: Node, trackers: Sequence[ArmTracker], *, callback_group: Any = None,
                 state_qos: QoSProfile = PLANNER_ARM_STATE_QOS,
                 accept: Callable[[ArmState], bool] = lambda _msg: True,
                 on_report: Callable[[bool], None] = lambda _changed: None,
                 topics: tuple[str, str, str] = ("arm/move_command", "arm/state", "arm/command_status"),
                 copies_to: tuple[str, ...] = (), schedule_topics: tuple[str, ...] = ()) -> None:
        self.node = node
        self.trackers = list(trackers)
        self._accept = accept
        self._on_report = on_report
        command, state, status = topics
        self._watch = ArmWatch(node, node.resolve_topic_name(state), node.resolve_topic_name(command))
        self._publisher = node.create_publisher(MoveCommand, command, COMMAND_QOS)
        self._copies = [node.create_publisher(MoveCommand, t, COMMAND_QOS) for t in copies_to]
        #: Schedule publishers: the copies first, then the shared topic (as ``send`` publishes).
        self._schedules = [node.create_publisher(ScheduleCommand, t, COMMAND_QOS) for t in schedule_topics[::-1]]
        node.create_subscription(ArmState, state, self._on_state, state_qos, callback_group=callback_group,
                                 event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness))
        node.create_subscription(CommandStatus, status, self._on_status, COMMAND_QOS,
                                 callback_group=callback_group)

    def get_logger(self) -> Any:
        """The node's logger (for the callback guards)."""
        return self.node.get_logger()

    @property
    def watch(self) -> ArmWatch:
        """The arm's liveliness and graph view."""
        return self._watch

    # ------------------------------------------------------------------ callbacks
    @callback("liveliness event")
    def _on_liveliness(self, info: Any) -> None:
        self._watch.on_liveliness(info)
        for t in self.trackers:
            t.notify()

    @callback("arm/state")
    def _on_state(self, msg: ArmState) -> None:
        if not self._accept(msg):
            return
        report = report_from_msg(msg)
        changed = [t.report(report) for t in self.trackers]
        self._on_report(any(changed))

    @callback("arm/command_status")
    def _on_status(self, msg: CommandStatus) -> None:
        status = status_from_msg(msg)
        for t in self.trackers:
            t.answer(status)

    # --------------------------------------------------------------- ArmLink
    @property
    def state_topic(self) -> str:
        return self._watch.state_topic

    @property
    def command_topic(self) -> str:
        return self._watch.command_topic

    def send(self, command: Command) -> None:
        if command.is_schedule and self._schedules:
            schedule = schedule_msg(command)
            schedule.header.stamp = self.node.get_clock().now().to_msg()
            for publisher in self._schedules:  # first the own queue, then the shared topic
                publisher.publish(schedule)
            return
        msg = command_msg(command)
        msg.header.stamp = self.node.get_clock().now().to_msg()
        for publisher in self._copies:  # first the own queue, then the shared topic
            publisher.publish(msg)
        self._publisher.publish(msg)

    def listening(self) -> bool:
        """Whether a subscription to the command topic (and the schedule topic, if any)
        matched (a command published before that would be lost)."""
        publishers = [self._publisher, *self._schedules[-1:]]
        return all(int(p.get_subscription_count()) > 0 for p in publishers)

    def all_listening(self) -> bool:
        """Whether every subscriber the graph lists on the command topic matched."""
        listed = self.node.count_subscribers(self.command_topic)
        return listed > 0 and int(self._publisher.get_subscription_count()) >= listed

    def alive(self) -> bool:
        return self._watch.alive

    def silent_for(self) -> float:
        return self._watch.silent_for()

    def problem(self) -> str | None:
        return self._watch.problem()

    def state_publishers(self) -> int:
        """Nodes publishing the state topic (live or not)."""
        return int(self.node.count_publishers(self.state_topic))
