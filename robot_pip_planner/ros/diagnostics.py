"""Diagnostics of the nodes: ``diagnostic_msgs/DiagnosticArray`` on ``/diagnostics``.

Both nodes publish one :class:`DiagnosticStatus` every :data:`DIAGNOSTICS_PERIOD`
seconds on the absolute topic :data:`DIAGNOSTICS_TOPIC` (where ``rqt_robot_monitor``,
``diagnostic_aggregator`` and ``ros2 topic echo /diagnostics`` look), whatever the
node's namespace; the status ``name`` is the node's fully qualified name
(``/robot1/sim_arm``), so the nodes of several namespaces stay apart.

The arm (:func:`arm_status`): level OK, WARN after a rejected command, ERROR while it
cannot save its state; keys ``state``, ``activity`` (``idle`` or ``busy``), ``commands
accepted``, ``commands rejected``, ``rejections unanswered`` (beyond the answer budget),
``last command`` (its sequence number), ``last command result`` and ``state saved``.

The planner (:func:`planner_status`): level OK while a live arm reports, WARN before the
first report or when the arm's liveliness lapsed; keys ``arm state topic``, ``arm alive``,
``arm last report age (s)``, ``goals run``, ``goals succeeded``, ``goals aborted``,
``goals canceled``, ``plans``, ``last plan latency (s)``, ``max plan latency (s)``.

>>> from robot_pip_planner.app.protocol import Command
>>> from robot_pip_planner.app.simulated_arm import SimulatedArm
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = SimulatedArm(make_arm("strip", 9), "EEEEEEEEE", status=lambda s: None, report=lambda w, c: None)
>>> arm.handle(Command("me", 7, "NEEEEEEEE", (), 1.0))
>>> s = arm_status("/sim_arm", "strip arm, 9 links", arm)
>>> s.level == DiagnosticStatus.WARN, s.message
(True, "idle; last command 7 rejected: expected state 'NEEEEEEEE' is not the arm's state 'EEEEEEEEE'")
>>> values(s)["commands rejected"]
'1'
"""
from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.callback_groups import CallbackGroup
from rclpy.node import Node

from ..app.protocol import is_rejection
from ..app.simulated_arm import SimulatedArm
from ..text import bounded_message
from .guard import callback

__all__ = [
    "DIAGNOSTICS_DEPTH",
    "DIAGNOSTICS_PERIOD",
    "DIAGNOSTICS_TOPIC",
    "DiagnosticsPublisher",
    "PlannerCounters",
    "arm_status",
    "planner_status",
    "values",
]

#: The topic ROS tools read diagnostics from (absolute: the same in every namespace).
DIAGNOSTICS_TOPIC = "/diagnostics"

#: Seconds between two diagnostics of a node.
DIAGNOSTICS_PERIOD = 1.0

#: Depth of the ``/diagnostics`` publisher's history.
DIAGNOSTICS_DEPTH = 10


def _status(name: str, hardware_id: str, level: bytes, message: str,
            pairs: dict[str, object]) -> DiagnosticStatus:
    return DiagnosticStatus(level=level, name=name, hardware_id=hardware_id, message=bounded_message(message),
                            values=[KeyValue(key=k, value=str(v)) for k, v in pairs.items()])



def values(status: DiagnosticStatus) -> dict[str, str]:
    """The key/value pairs of ``status`` as a dict.

    >>> values(DiagnosticStatus(values=[KeyValue(key="a", value="1")]))
    {'a': '1'}
    """
    return {kv.key: kv.value for kv in status.values}


def arm_status(name: str, hardware_id: str, arm: SimulatedArm) -> DiagnosticStatus:
    """The simulated arm's status (see the module's docstring); ERROR while it cannot
    save its state, WARN after a rejected command."""
    activity = "busy" if arm.motion is not None else "idle"
    last = arm.last_answer
    message, level = activity, DiagnosticStatus.OK
    if last is not None and is_rejection(last.code):
        message = f"{activity}; last command {last.sequence} rejected: {last.message}"
        level = DiagnosticStatus.WARN
    if arm.persist_error is not None:
        message = f"cannot save the state ({arm.persist_error}): commands are refused"
        level = DiagnosticStatus.ERROR
    result = ("none" if last is None
              else "accepted" if not is_rejection(last.code) else f"rejected: {last.message}")
    return _status(name, hardware_id, level, message, {
        "state": arm.word, "activity": activity, "commands accepted": arm.accepted,
        "commands rejected": arm.rejected, "rejections unanswered": arm.unanswered,
        "last command": "none" if last is None else last.sequence,
        "last command result": bounded_message(result),
        "state saved": "yes" if arm.persist_error is None else f"no: {arm.persist_error}"})


@dataclass
class PlannerCounters:
    """The planner's goals and plans (plans are counted from worker threads)."""

    goals_run: int = 0
    succeeded: int = 0
    aborted: int = 0
    canceled: int = 0
    plans: int = 0
    last_latency: float | None = None
    max_latency: float = 0.0
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False, compare=False)

    def goal_ended(self, how: str) -> None:
        """Count a goal that ended ``how`` (``succeed``, ``abort`` or ``canceled``).

        >>> c = PlannerCounters(); c.goal_ended("abort"); (c.goals_run, c.aborted)
        (1, 1)
        """
        self.goals_run += 1
        if how == "succeed":
            self.succeeded += 1
        elif how == "abort":
            self.aborted += 1
        else:
            self.canceled += 1

    def plan_done(self, seconds: float) -> None:
        """Count one plan computed in ``seconds``."""
        with self._lock:
            self.plans += 1
            self.last_latency = seconds
            self.max_latency = max(self.max_latency, seconds)


def planner_status(name: str, hardware_id: str, *, arm_topic: str, arm_alive: bool,
                   report_age: float | None, counters: PlannerCounters) -> DiagnosticStatus:
    """The planner's status; ``report_age`` is the seconds since the arm's last state
    (``None``: no state yet).

    >>> s = planner_status("/robot_pip_planner", "strip arm, 9 links", arm_topic="/arm/state",
    ...                    arm_alive=False, report_age=None, counters=PlannerCounters())
    >>> s.message, values(s)["arm last report age (s)"]
    ('no state from the arm on /arm/state yet', 'never')
    """
    if report_age is None:
        level, message = DiagnosticStatus.WARN, f"no state from the arm on {arm_topic} yet"
    elif not arm_alive:
        level = DiagnosticStatus.WARN
        message = f"the arm on {arm_topic} is not alive (last report {report_age:.1f} s ago)"
    else:
        level, message = DiagnosticStatus.OK, f"following the arm on {arm_topic}"
    c = counters
    return _status(name, hardware_id, level, message, {
        "arm state topic": arm_topic, "arm alive": "yes" if arm_alive else "no",
        "arm last report age (s)": "never" if report_age is None else f"{report_age:.3f}",
        "goals run": c.goals_run, "goals succeeded": c.succeeded, "goals aborted": c.aborted,
        "goals canceled": c.canceled, "plans": c.plans,
        "last plan latency (s)": "none" if c.last_latency is None else f"{c.last_latency:.6f}",
        "max plan latency (s)": f"{c.max_latency:.6f}"})


class DiagnosticsPublisher:
    """Publishes ``status()`` on :data:`DIAGNOSTICS_TOPIC` every :data:`DIAGNOSTICS_PERIOD`
    seconds from ``node``'s executor (in ``callback_group``)."""

    def __init__(self, node: Node, status: Callable[[], DiagnosticStatus], *,
                 period: float = DIAGNOSTICS_PERIOD, callback_group: CallbackGroup | None = None) -> None:
        self._node = node
        self._build = status
        self._pub = node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, DIAGNOSTICS_DEPTH)
        node.create_timer(period, self._publish, callback_group=callback_group)

    def get_logger(self) -> Any:
        """The node's logger (for :func:`~robot_pip_planner.ros.guard.callback`)."""
        return self._node.get_logger()

    @callback("/diagnostics")
    def _publish(self) -> None:
        msg = DiagnosticArray(status=[self._build()])
        msg.header.stamp = self._node.get_clock().now().to_msg()
        self._pub.publish(msg)
