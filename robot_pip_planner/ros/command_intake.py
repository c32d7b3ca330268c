"""How the simulated arm takes its commands off DDS: one queue per command topic, each
drained in batches, read from its serialized bytes, copies of a command dropped.

Each command topic (:data:`COMMAND_TOPICS`: the shared ``arm/move_command`` and the
planner's own ``arm/planner/move_command``) has a subscription of its own, with a
keep-last queue of its own (:data:`~.qos.SHARED_COMMAND_DEPTH`,
:data:`~.qos.PLANNER_COMMAND_DEPTH`), so a flood on one topic fills only that topic's
queue: the planner publishes every command on both and the arm carries out whichever
copy comes first (:class:`Copies` drops the other, when it is the same command to the
letter; a different command under the same commander and number is handled as any
other).  A subscription's callback takes up to :data:`DRAIN_BATCH` more messages from
its queue before it returns — rclpy's executor costs far more per callback than a
message costs to check — and every topic has its own budget of answers to rejections
(:class:`~robot_pip_planner.app.simulated_arm.AnswerBudget`).

The subscriptions are raw: a message is read from its CDR bytes
(:func:`~.command_wire.read_command`, about 4 µs) rather than by rclpy (about 20 µs for
its Python message object), and its commander, expected state and number of moves are
bounded before its moves are read.  On this 2-core machine a rejected command then costs
the arm 10 to 20 µs of Python and 50 to 100 µs of CPU in all (with DDS's own threads;
an answer about 200 µs more), so one core handles 10 000 to 20 000 a second.  A flood
faster than the arm (here, where the arm gets a quarter to a half of a core: 2 500 to
13 000 a second) fills the shared queue and DDS drops its oldest messages — those of
the flood, and a command that someone else sends on the shared topic then
(``benchmarks/stress_ros.py``, the flood phase; figures with the load in the README).
The planner's own topic stays free unless it is flooded too; then its commands are
dropped with the flood's, its steps time out and it replans or aborts with the reason,
and it commands the arm again once the flood stops (``test/ros/test_flood.py``).

``ScheduleCommand`` (moves with their own starts and durations) comes the same way on
:data:`SCHEDULE_TOPICS` (``arm/schedule_command`` and the planner's own
``arm/planner/schedule_command``, the same queue depths), read by rclpy: its commander,
expected state and arrays are bounded before its moves are converted
(:func:`~robot_pip_planner.app.arm_rules.check_sizes`; a schedule's moves, starts and
durations by :data:`~robot_pip_planner.app.schedule_rules.MAX_SCHEDULE_MOVES`).

One executor thread serves every topic: a command of the planner waits at most for the
batch being taken from the shared topic (:data:`DRAIN_BATCH` messages of 50 to 100 µs:
13 to 26 ms).  Fairness per commander would not help: a commander's name is whatever the
sender writes, and a flood from 50 names is as cheap as from one.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rclpy.qos import QoSProfile
from robot_pip_planner_interfaces.msg import MoveCommand, ScheduleCommand

from ..app.arm_rules import Rejection, check_sizes
from ..app.protocol import Command
from ..app.schedule_rules import MAX_SCHEDULE_MOVES
from ..app.simulated_arm import AnswerBudget, SimulatedArm
from .command_wire import Unreadable, read_command
from .conversions import command_from_msg
from .qos import PLANNER_COMMAND_QOS, SHARED_COMMAND_QOS

__all__ = ["COMMAND_TOPICS", "DRAIN_BATCH", "KEPT_COPIES", "PLANNER_COMMAND_TOPIC", "PLANNER_SCHEDULE_TOPIC",
           "SCHEDULE_TOPICS", "CommandIntake", "Copies"]

#: The planner's own command topic (relative), beside the shared ``arm/move_command``.
PLANNER_COMMAND_TOPIC = "arm/planner/move_command"

#: Every topic the arm takes commands from, each with a queue of its own (its QoS).
COMMAND_TOPICS: dict[str, QoSProfile] = {"arm/move_command": SHARED_COMMAND_QOS,
                                         PLANNER_COMMAND_TOPIC: PLANNER_COMMAND_QOS}

#: The planner's own schedule topic (relative), beside the shared ``arm/schedule_command``.
PLANNER_SCHEDULE_TOPIC = "arm/planner/schedule_command"

#: Every topic the arm takes schedule commands (``ScheduleCommand``) from, with its QoS.
SCHEDULE_TOPICS: dict[str, QoSProfile] = {"arm/schedule_command": SHARED_COMMAND_QOS,
                                          PLANNER_SCHEDULE_TOPIC: PLANNER_COMMAND_QOS}

#: Messages a subscription's callback takes from its queue at most (the first included).
DRAIN_BATCH = 256

#: Commands remembered to recognise their copies on another topic.
KEPT_COPIES = 256


class Copies:
    """The last :data:`KEPT_COPIES` commands handled (at least; at most twice as many) and
    the topic each came from, to drop their copies from the other topics (a command sent
    twice on one topic is answered twice, as the protocol says: the second time as a
    duplicate or stale).  Two generations of plain dictionaries, the older dropped whole
    when the newer is full: a flood's commands cost two look-ups and a store each.

    >>> c = Copies(); cmd = Command("p", 1, "E", (), 0.0)
    >>> c.seen(cmd, "a"), c.seen(cmd, "b"), c.seen(cmd, "a"), c.seen(cmd._replace(duration=1.0), "b")
    (False, True, False, False)
    """

    def __init__(self, keep: int = KEPT_COPIES) -> None:
        self._new: dict[tuple[str, int], tuple[Command, str]] = {}
        self._old: dict[tuple[str, int], tuple[Command, str]] = {}
        self._keep = keep

    def seen(self, command: Command, topic: str) -> bool:
        """Whether ``command`` is a copy, from ``topic``, of one handled from another
        topic; remembers it if not."""
        key = (command.commander, command.sequence)
        known = self._new.get(key) or self._old.get(key)
        if known is not None and known[1] != topic and known[0] == command:
            return True
        self._new[key] = (command, topic)
        if len(self._new) >= self._keep:
            self._old, self._new = self._new, {}
        return False


class CommandIntake:
    """Feeds ``arm`` from one subscription of ``node`` per topic of :data:`COMMAND_TOPICS`
    (``make_budget()``: each topic's answer budget); callbacks run under ``arm.lock``."""

    def __init__(self, node: Any, arm: SimulatedArm, *, callback_group: Any = None,
                 make_budget: Callable[[], AnswerBudget] = AnswerBudget,
                 on_error: Callable[[str], None] = lambda _text: None) -> None:
        self.arm = arm
        self.copies = Copies()
        self.budgets: dict[str, AnswerBudget] = {}
        self._on_error = on_error
        self.subscriptions: list[Any] = []
        topics: list[tuple[Any, str, QoSProfile, Callable[[Any, AnswerBudget, str], None]]] = [
            (MoveCommand, topic, qos, self.take) for topic, qos in COMMAND_TOPICS.items()]
        topics += [(ScheduleCommand, topic, qos, self.take_schedule) for topic, qos in SCHEDULE_TOPICS.items()]
        for msg_type, topic, qos, take in topics:
            budget = self.budgets[topic] = make_budget()
            holder: list[Any] = []
            sub = node.create_subscription(msg_type, topic, self._callback(holder, budget, topic, take), qos,
                                           callback_group=callback_group, raw=msg_type is MoveCommand)
            holder.append(sub)
            self.subscriptions.append(sub)

    def _callback(self, holder: list[Any], budget: AnswerBudget, topic: str,
                  take: Callable[[Any, AnswerBudget, str], None]) -> Callable[[Any], None]:
        def on_message(data: Any) -> None:
            take(data, budget, topic)
            sub = holder[0]
            handle, msg_type, raw = sub.handle, sub.msg_type, sub.raw
            for _ in range(DRAIN_BATCH - 1):
                with handle:  # what rclpy's executor does for one callback, without its overhead
                    taken = handle.take_message(msg_type, raw)
                if taken is None:
                    return
                take(taken[0], budget, topic)
        return on_message

    def take(self, data: bytes, budget: AnswerBudget, topic: str) -> None:
        """One serialized message: read and bounded (:func:`~.command_wire.read_command`),
        handed to the arm (or dropped as a copy)."""
        arm = self.arm
        try:
            with arm.lock:
                try:
                    command = read_command(data, links=arm.model.size, state_chars=arm.model.max_state_chars)
                except Unreadable as r:
                    arm.refuse(Command(r.commander, r.sequence, "", (), 0.0), r, budget)
                    return
                if not self.copies.seen(command, topic):
                    arm.handle(command, budget)
        except Exception as exc:
            self._on_error(f"a command from {topic} failed: {exc!r}")

    def take_schedule(self, msg: ScheduleCommand, budget: AnswerBudget, topic: str) -> None:
        """One ``ScheduleCommand``: bounded, converted, handed to the arm (or dropped as a copy)."""
        arm = self.arm
        try:
            with arm.lock:
                try:
                    check_sizes(msg.commander, msg.expected_state,
                                max(len(msg.moves), len(msg.starts), len(msg.durations)),
                                links=MAX_SCHEDULE_MOVES, state_chars=arm.model.max_state_chars)
                except Rejection as r:
                    arm.refuse(Command(str(msg.commander), int(msg.sequence), "", (), 0.0), r, budget)
                    return
                command = command_from_msg(msg)
                if not self.copies.seen(command, topic):
                    arm.handle(command, budget)
        except Exception as exc:
            self._on_error(f"a schedule command from {topic} failed: {exc!r}")
