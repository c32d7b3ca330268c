"""What the planner knows of the arm's life: DDS liveliness on ``arm/state`` and the graph.

The arm offers liveliness on ``arm/state`` (:data:`~robot_pip_planner.ros.qos.ARM_STATE_QOS`);
the planner's subscription reports every change (:meth:`ArmWatch.on_liveliness`), so a
killed, disconnected or wedged arm is noticed one lease after it falls silent.  The
graph tells how many arms listen on the command topic: an *arm* is a node that
publishes the state topic, and arms whose liveliness lapsed (a killed process stays in
the graph until DDS forgets its participant) are not counted.

:meth:`ArmWatch.problem` says why a goal cannot run now (no live arm, or several on
one topic), or ``None``.

>>> text_count(2, "arm")
'2 arms'
"""
from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from rclpy.node import Node

__all__ = ["ArmWatch", "text_count"]


def text_count(n: int, noun: str) -> str:
    """``'1 arm'``, ``'2 arms'``."""
    return f"{n} {noun}" + ("" if n == 1 else "s")


class ArmWatch:
    """Liveliness and graph view of the arm behind ``state_topic`` / ``command_topic``
    (absolute names) for ``node``."""

    def __init__(self, node: Node, state_topic: str, command_topic: str,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._node = node
        self.state_topic = state_topic
        self.command_topic = command_topic
        self._clock = clock
        self.alive_count = 0  #: live publishers of the state topic
        self.not_alive_count = 0  #: matched publishers whose liveliness lapsed
        self.lost_at: float | None = None  #: when the last live arm was lost
        self.changes = 0  #: liveliness changes seen

    def on_liveliness(self, info: Any) -> None:
        """Liveliness-changed event of the planner's ``arm/state`` subscription
        (``info``: rclpy's ``QoSLivelinessChangedInfo``, counts ``alive_count`` and
        ``not_alive_count``)."""
        was_alive = self.alive_count > 0
        self.alive_count = int(info.alive_count)
        self.not_alive_count = int(info.not_alive_count)
        self.changes += 1
        if self.alive_count > 0:
            self.lost_at = None
        elif was_alive or self.lost_at is None:
            self.lost_at = self._clock()
        log = self._node.get_logger()
        if self.alive_count == 0 and was_alive:
            log.warning(f"the arm on {self.state_topic} is not alive")
        elif self.alive_count > 0 and not was_alive:
            log.info(f"{text_count(self.alive_count, 'arm')} alive on {self.state_topic}")

    @property
    def alive(self) -> bool:
        """Whether some arm on the state topic is alive."""
        return self.alive_count > 0

    def silent_for(self) -> float:
        """Seconds since the last live arm was lost (0 while one is alive, and before
        any liveliness change was seen)."""
        if self.alive_count > 0 or self.lost_at is None:
            return 0.0
        return self._clock() - self.lost_at

    def arms_on_command_topic(self) -> int:
        """Subscriptions to the command topic by nodes that publish the state topic,
        less the arms whose liveliness lapsed."""
        node = self._node
        publishers = {(i.node_namespace, i.node_name)
                      for i in node.get_publishers_info_by_topic(self.state_topic)}
        listening = sum(1 for i in node.get_subscriptions_info_by_topic(self.command_topic)
                        if (i.node_namespace, i.node_name) in publishers)
        return max(0, listening - self.not_alive_count)

    def no_arm(self) -> str:
        """What :meth:`problem` says while no arm is alive."""
        return f"no arm is alive on {self.state_topic}"

    def problem(self) -> str | None:
        """Why a goal cannot be executed now, or ``None``."""
        if self.alive_count == 0:
            return self.no_arm()
        if self.alive_count > 1:
            return (f"{text_count(self.alive_count, 'arm')} publish {self.state_topic}; "
                    "expected exactly one")
        listening = self.arms_on_command_topic()
        if listening > 1:
            return (f"{text_count(listening, 'arm')} subscribe to {self.command_topic}; "
                    "expected exactly one")
        return None
