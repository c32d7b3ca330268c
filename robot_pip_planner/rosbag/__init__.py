"""rosbag2 bags of the planner and the arm: recording, inspecting, replaying.

The bags are standard rosbag2 bags (metadata version 9, storage mcap or sqlite3) written
and read with ``rosbags``, so ``ros2 bag`` and other rosbag2 tools read them too.

``typestore``  message types of the package's topics (custom ones from their .msg text)
``bagfile``    :class:`BagWriter` (atomic: a bag appears only when complete),
               :func:`bag_info`, :func:`read_bag`, :class:`BagError`
``session``    the commands, states and statuses of one namespace in a bag
Recording and replaying need rclpy and live in :mod:`robot_pip_planner.ros.bag_recorder`
and :mod:`robot_pip_planner.ros.bag_replay`; nothing here imports rclpy.
"""
from __future__ import annotations

from .bagfile import STORAGES, BagError, BagInfo, BagMessage, BagTopic, BagWriter, bag_info, read_bag
from .session import Session, load_session
from .typestore import PACKAGE_TOPICS, TopicSpec, package_typestore, typestore_for

__all__ = [
    "PACKAGE_TOPICS",
    "STORAGES",
    "BagError",
    "BagInfo",
    "BagMessage",
    "BagTopic",
    "BagWriter",
    "Session",
    "TopicSpec",
    "bag_info",
    "load_session",
    "package_typestore",
    "read_bag",
    "typestore_for",
]
