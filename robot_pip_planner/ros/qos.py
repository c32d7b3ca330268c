"""Quality-of-service profiles of the arm's topics, shared by both nodes and clients.

``STATE_QOS``      reliable, transient-local, depth 1: a late subscriber still gets the
                   current state (the planner's ``~/state``, ``arm/markers``; clients
                   subscribe to ``arm/state`` with it).
``ARM_STATE_QOS``  what the arm offers on ``arm/state``: ``STATE_QOS`` plus DDS
                   liveliness MANUAL_BY_TOPIC with a lease of :data:`ARM_LEASE` seconds;
                   the arm asserts it every :data:`ARM_ASSERT_PERIOD` seconds from its
                   executor, so a dead, disconnected or wedged arm loses it.
``PLANNER_ARM_STATE_QOS``  what the planner requests on ``arm/state``: ``STATE_QOS``
                   with a liveliness lease of :data:`PLANNER_LEASE` seconds.  DDS reports
                   liveliness changes only to a reader that requests a finite lease, and
                   only writers that offer one at most that long match it: an arm driver
                   must offer a lease of at most ``PLANNER_LEASE`` seconds.
``COMMAND_QOS``    reliable, volatile, keep-last :data:`COMMAND_DEPTH`: commands and
                   their statuses are not dropped between live peers that keep up,
                   and never replayed to a late joiner.
``SHARED_COMMAND_QOS``, ``PLANNER_COMMAND_QOS``  the arm's two command queues
                   (:mod:`robot_pip_planner.ros.command_intake`): ``COMMAND_QOS`` with
                   :data:`SHARED_COMMAND_DEPTH` and :data:`PLANNER_COMMAND_DEPTH`.  A
                   flood faster than the arm fills the keep-last queue, and DDS drops
                   its oldest commands, on that topic only.
``SERVICE_QOS``    the planner's services: reliable, volatile, a queue of
                   :data:`SERVICE_DEPTH` requests (rclpy's default keeps 10, and drops
                   requests of many clients calling at once).

>>> ARM_STATE_QOS.liveliness_lease_duration.nanoseconds / 1e9 <= PLANNER_LEASE
True
"""
from __future__ import annotations

from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

__all__ = [
                       "ARM_ASSERT_PERIOD",
                       "ARM_LEASE",
                       "ARM_STATE_QOS",
                       "COMMAND_DEPTH",
                       "COMMAND_QOS",
                       "PLANNER_ARM_STATE_QOS",
                       "PLANNER_COMMAND_DEPTH",
                       "PLANNER_COMMAND_QOS",
                       "PLANNER_LEASE",
                       "SERVICE_DEPTH",
                       "SERVICE_QOS",
                       "SHARED_COMMAND_DEPTH",
                       "SHARED_COMMAND_QOS",
                       "STATE_QOS",
]

#: Seconds of silence after which the arm's liveliness lapses.
ARM_LEASE = 1.0

#: Seconds between the arm's liveliness assertions.
ARM_ASSERT_PERIOD = 0.1

#: Longest liveliness lease (s) the planner accepts from an arm.
PLANNER_LEASE = 2.0

STATE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

ARM_STATE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
    liveliness=LivelinessPolicy.MANUAL_BY_TOPIC,
    liveliness_lease_duration=Duration(seconds=ARM_LEASE))

PLANNER_ARM_STATE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
    liveliness=LivelinessPolicy.AUTOMATIC,
    liveliness_lease_duration=Duration(seconds=PLANNER_LEASE))

#: Requests a service of the planner queues before it takes them.
SERVICE_DEPTH = 1000

SERVICE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=SERVICE_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

#: Messages a command or status topic's reader and writer keep (keep-last).
COMMAND_DEPTH = 100

#: Commands the arm's queue of the shared ``arm/move_command`` holds: enough for 50 to
#: 100 ms of a flood while the arm's thread waits for a core (with 100 it handled 10 to
#: 25 % fewer); in a flood faster than the arm, DDS drops the oldest.  A command there
#: waits at most for the queue ahead of it (1000 rejections, about 50 ms).
SHARED_COMMAND_DEPTH = 1000

#: Commands the arm's queue of the planner's own ``arm/planner/move_command`` holds
#: (the planner has one command out at a time).
PLANNER_COMMAND_DEPTH = 100

COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=COMMAND_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

SHARED_COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=SHARED_COMMAND_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

PLANNER_COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=PLANNER_COMMAND_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
