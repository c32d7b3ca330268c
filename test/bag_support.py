"""Small bags of a strip arm (EEE -> EEN -> ENE -> NEE) written without ROS, for tests."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from robot_pip_planner.rosbag.bagfile import BagWriter
from robot_pip_planner.rosbag.session import MOVE_COMMAND
from robot_pip_planner.rosbag.typestore import INTERFACES, package_typestore

STORAGES = ("mcap", "sqlite3")


def commands(ts, n=3):
    """A command, status and state per step of the strip arm EEE -> EEN -> ENE -> NEE."""
    words = ["EEE", "EEN", "ENE", "NEE"]
    types = ts.types
    Move = types[f"{INTERFACES}/msg/Move"]
    Header = types["std_msgs/msg/Header"]
    Time = types["builtin_interfaces/msg/Time"]
    out = []
    t = 1_700_000_000_000_000_000
    for k in range(n):
        links = [3] if k == 0 else [3 - k, 4 - k]
        frm, to = ("E", "N") if k == 0 else ("EN", "NE")
        cmd = types[MOVE_COMMAND](
            header=Header(stamp=Time(sec=0, nanosec=0), frame_id=""), commander="test", sequence=100 + k,
            expected_state=words[k],
            moves=[Move(links=np.array(links, dtype=np.uint32), from_directions=frm, to_directions=to)],
            duration=0.1)
        state = types[f"{INTERFACES}/msg/ArmState"](
            header=Header(stamp=Time(sec=0, nanosec=0), frame_id="world"), arm="strip", links=3,
            width=1, word=words[k + 1], vertical=np.array([3 - k], dtype=np.uint32),
            last_command=100 + k)
        out.append((t + k * 200_000_000, "/arm/move_command", MOVE_COMMAND, cmd))
        out.append((t + k * 200_000_000 + 100_000_000, "/arm/state", f"{INTERFACES}/msg/ArmState", state))
    return out


def write_bag(path: Path, storage: str) -> list:
    """Write the bag of :func:`commands` at ``path``; return its messages."""
    ts = package_typestore()
    msgs = commands(ts)
    with BagWriter(path, storage=storage, typestore=ts) as bag:
        for _t, topic, msgtype, _m in msgs:
            if not bag.has_topic(topic):
                bag.add_topic(topic, msgtype)
        for t, topic, msgtype, m in msgs:
            bag.write(topic, t, ts.serialize_cdr(m, msgtype))
    return msgs
