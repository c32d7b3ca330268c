"""Quality-of-service profiles of the arm's topics, shared by both nodes and clients.

``STATE_QOS``    reliable, transient-local, depth 1: a late subscriber still gets the
                 current state (``arm/state``, the planner's ``~/state``, ``arm/markers``).
``COMMAND_QOS``  reliable, volatile: commands and their statuses are never dropped
                 between live peers, and never replayed to a late joiner.
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ["STATE_QOS", "COMMAND_QOS"]

STATE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=100,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
