"""How the simulated arm takes its commands off DDS: one queue per command topic, each
drained in batches, copies of a command dropped, and the strings bounded before the
message is read further.

Each command topic (:data:`COMMAND_TOPICS`: the shared ``arm/move_command`` and the
planner's own ``arm/planner/move_command``; and for ``ScheduleCommand``,
:data:`SCHEDULE_TOPICS`: ``arm/schedule_command`` and ``arm/planner/schedule_command``)
has a subscription of its own, so a flood on
one topic fills only that topic's queue: the planner publishes every command on both and
the arm carries out whichever copy comes first (:class:`Copies` drops the other, when it
is the same command to the letter; a different command under the same commander and
number is handled as any other).  A subscription's callback takes up to
:data:`DRAIN_BATCH` more messages from its queue before it returns — rclpy's executor
costs far more per callback than a message costs to check — and every topic has its own
budget of answers to rejections (:class:`~robot_pip_planner.app.simulated_arm.AnswerBudget`).

A message whose commander, expected state or number of moves is too long is refused
before its moves are converted (:func:`~robot_pip_planner.app.arm_rules.check_sizes`; a
schedule's moves, starts and durations are bounded by
:data:`~robot_pip_planner.app.schedule_rules.MAX_SCHEDULE_MOVES`).
"""
from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from typing import Any

from robot_pip_planner_interfaces.msg import MoveCommand, ScheduleCommand

from ..app.arm_rules import Rejection, check_sizes
from ..app.protocol import Command
from ..app.schedule_rules import MAX_SCHEDULE_MOVES
from ..app.simulated_arm import AnswerBudget, SimulatedArm
from .conversions import command_from_msg

__all__ = ["COMMAND_TOPICS", "DRAIN_BATCH", "KEPT_COPIES", "PLANNER_COMMAND_TOPIC", "PLANNER_SCHEDULE_TOPIC",
           "SCHEDULE_TOPICS", "CommandIntake", "Copies"]

#: The planner's own command topic (relative), beside the shared ``arm/move_command``.
PLANNER_COMMAND_TOPIC = "arm/planner/move_command"

#: Every topic the arm takes commands from, each with a queue of its own.
COMMAND_TOPICS: tuple[str, ...] = ("arm/move_command", PLANNER_COMMAND_TOPIC)

#: The planner's own schedule topic (relative), beside the shared ``arm/schedule_command``.
PLANNER_SCHEDULE_TOPIC = "arm/planner/schedule_command"

#: Every topic the arm takes schedule commands (``ScheduleCommand``) from.
SCHEDULE_TOPICS: tuple[str, ...] = ("arm/schedule_command", PLANNER_SCHEDULE_TOPIC)

#: Messages a subscription's callback takes from its queue at most (the first included).
DRAIN_BATCH = 256

#: Commands remembered to recognise their copies on another topic.
KEPT_COPIES = 256


class Copies:
    """The last :data:`KEPT_COPIES` commands handled and the topic each came from, to drop
    their copies from the other topics (a command sent twice on one topic is answered
    twice, as the protocol says: the second time as a duplicate or stale).

    >>> c = Copies(); cmd = Command("p", 1, "E", (), 0.0)
    >>> c.seen(cmd, "a"), c.seen(cmd, "b"), c.seen(cmd, "a"), c.seen(cmd._replace(duration=1.0), "b")
    (False, True, False, False)
    """

    def __init__(self, keep: int = KEPT_COPIES) -> None:
        self._kept: OrderedDict[tuple[str, int], tuple[Command, str]] = OrderedDict()
        self._keep = keep

    def seen(self, command: Command, topic: str) -> bool:
        """Whether ``command`` is a copy, from ``topic``, of one handled from another
        topic; remembers it if not."""
        key = (command.commander, command.sequence)
        known = self._kept.get(key)
        if known is not None and known[0] == command and known[1] != topic:
            return True
        self._kept[key] = (command, topic)
        self._kept.move_to_end(key)
        while len(self._kept) > self._keep:
            self._kept.popitem(last=False)
        return False


class CommandIntake:
    """Feeds ``arm`` from one subscription of ``node`` per topic of :data:`COMMAND_TOPICS`
    (``make_budget()``: each topic's answer budget); callbacks run under ``arm.lock``."""

    def __init__(self, node: Any, arm: SimulatedArm, *, qos: Any, callback_group: Any = None,
                 make_budget: Callable[[], AnswerBudget] = AnswerBudget,
                 on_error: Callable[[str], None] = lambda _text: None) -> None:
        self.arm = arm
        self.copies = Copies()
        self.budgets: dict[str, AnswerBudget] = {}
        self._on_error = on_error
        self._subscriptions = []
        for msg_type, topic in [*((MoveCommand, t) for t in COMMAND_TOPICS),
                                *((ScheduleCommand, t) for t in SCHEDULE_TOPICS)]:
            budget = self.budgets[topic] = make_budget()
            holder: list[Any] = []
            sub = node.create_subscription(msg_type, topic, self._callback(holder, budget, topic), qos,
                                           callback_group=callback_group)
            holder.append(sub)
            self._subscriptions.append(sub)

    def _callback(self, holder: list[Any], budget: AnswerBudget, topic: str) -> Callable[[MoveCommand], None]:
        def on_message(msg: MoveCommand) -> None:
            self.take(msg, budget, topic)
            for _ in range(DRAIN_BATCH - 1):
                more = _take_one(holder[0])
                if more is None:
                    return
                self.take(more, budget, topic)
        return on_message

    def take(self, msg: MoveCommand, budget: AnswerBudget, topic: str) -> None:
        """One message: bounded, converted, handed to the arm (or dropped as a copy)."""
        arm = self.arm
        try:
            with arm.lock:
                try:
                    check_sizes(msg.commander, msg.expected_state, _length(msg), links=_most_moves(msg, arm),
                                state_chars=arm.model.max_state_chars)
                except Rejection as r:
                    arm.refuse(Command(str(msg.commander), int(msg.sequence), "", (), 0.0), r, budget)
                    return
                command = command_from_msg(msg)
                if not self.copies.seen(command, topic):
                    arm.handle(command, budget)
        except Exception as exc:
            self._on_error(f"command {int(msg.sequence)} failed: {exc!r}")


def _length(msg: Any) -> int:
    """The longest array of a command message (a schedule's starts and durations too)."""
    if isinstance(msg, ScheduleCommand):
        return max(len(msg.moves), len(msg.starts), len(msg.durations))
    return len(msg.moves)


def _most_moves(msg: Any, arm: SimulatedArm) -> int:
    """Most moves a command message may have: one per link, a schedule :data:`MAX_SCHEDULE_MOVES`."""
    return MAX_SCHEDULE_MOVES if isinstance(msg, ScheduleCommand) else arm.model.size


def _take_one(subscription: Any) -> MoveCommand | None:
    """The next message waiting in ``subscription``'s queue, or ``None``.  (What rclpy's
    executor does for one callback; taking a batch in one callback spares its overhead.)"""
    with subscription.handle:
        taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
    return None if taken is None else taken[0]
