"""Message types of the package's topics, as a ``rosbags`` typestore.

The standard types (std_msgs, sensor_msgs, visualization_msgs, ...) come with
``rosbags``' Jazzy store; the custom ones of ``robot_pip_planner_interfaces`` (and of
any other package a recorded topic uses) are registered from their ``.msg`` text, found
in the installed ``share/<package>/msg`` directories.  Their RIHS01 hashes then equal
the ones of the real build, and a bag written with this store carries the full message
definitions, so any rosbag2 tool can decode the custom types.

No rclpy here: this module only needs ``rosbags``.
"""
from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import NamedTuple

from rosbags.interfaces import Nodetype
from rosbags.interfaces.typing import Fielddefs, Typesdict
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from ..errors import InvalidInputError

__all__ = [
    "INTERFACES",
    "PACKAGE_TOPICS",
    "TopicSpec",
    "find_msg_file",
    "package_typestore",
    "typestore_for",
]

#: The package of the custom interfaces.
INTERFACES = "robot_pip_planner_interfaces"


class TopicSpec(NamedTuple):
    """A topic the package uses: its name relative to the pair's namespace, its type,
    and whether its publisher is transient-local (a late subscriber gets the last one)."""

    name: str
    msgtype: str
    latched: bool


#: The topics ``bag record`` records by default, relative to the namespace.  Each node's
#: last transient-local topic comes after its volatile ones (the planner's ``state`` after
#: ``arm/move_command``, the arm's ``arm/markers`` after ``arm/command_status``): the
#: recorder subscribes in this order and relies on it to know when it is connected (see
#: :meth:`robot_pip_planner.ros.bag_recorder.Recording.wait_for_publishers`).
PACKAGE_TOPICS: tuple[TopicSpec, ...] = (
    TopicSpec("arm/move_command", f"{INTERFACES}/msg/MoveCommand", False),
    TopicSpec("arm/state", f"{INTERFACES}/msg/ArmState", True),
    TopicSpec("arm/command_status", f"{INTERFACES}/msg/CommandStatus", False),
    TopicSpec("joint_states", "sensor_msgs/msg/JointState", False),
    TopicSpec("robot_pip_planner/state", f"{INTERFACES}/msg/ArmState", True),
    TopicSpec("arm/markers", "visualization_msgs/msg/MarkerArray", True),
)


def _share_dirs() -> Iterator[Path]:
    """Directories that may hold ``<package>/msg/*.msg``, most specific first."""
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            yield Path(prefix) / "share"
    yield Path(sys.prefix) / "share"
    # A source checkout: the interfaces package sits next to the Python package.
    yield Path(__file__).resolve().parents[2]


def find_msg_file(msgtype: str) -> Path | None:
    """The ``.msg`` file of ``pkg/msg/Name``, or ``None`` if no share directory has it."""
    pkg, kind, name = _split(msgtype)
    for share in _share_dirs():
        path = share / pkg / kind / f"{name}.msg"
        if path.is_file():
            return path
    return None


def _split(msgtype: str) -> tuple[str, str, str]:
    parts = msgtype.split("/")
    if len(parts) != 3 or not all(parts):
        raise InvalidInputError(f"message type {msgtype!r} is not of the form package/msg/Name")
    return parts[0], parts[1], parts[2]


def typestore_for(msgtypes: Iterable[str], store: Typestore | None = None) -> Typestore:
    """A Jazzy typestore (or ``store``) that knows every type of ``msgtypes``.

    Types unknown to the store are registered from their ``.msg`` files, with the types
    they use, recursively.  Raises :class:`InvalidInputError` naming a type whose
    definition cannot be found.
    """
    ts = store if store is not None else get_typestore(Stores.ROS2_JAZZY)
    todo = [t for t in msgtypes if t not in ts.fielddefs]
    found: Typesdict = {}
    while todo:
        msgtype = todo.pop()
        if msgtype in found or msgtype in ts.fielddefs:
            continue
        path = find_msg_file(msgtype)
        if path is None:
            raise InvalidInputError(
                f"no message definition for {msgtype}: {_split(msgtype)[2]}.msg is in no "
                f"share/{_split(msgtype)[0]}/{_split(msgtype)[1]} directory (is the package "
                "installed, and AMENT_PREFIX_PATH set?)")
        types = get_types_from_msg(path.read_text(encoding="utf-8"), msgtype)
        found.update(types)
        for _name, (_consts, fields) in types.items():
            todo.extend(_nested(fields))
    if found:
        ts.register(found)
    return ts


def _nested(fields: Fielddefs) -> Iterator[str]:
    """Names of the message types that the fields of a parsed definition use."""
    for _fname, desc in fields:
        node_type, arg = desc
        if node_type == Nodetype.NAME:
            yield str(arg)
        elif node_type in (Nodetype.ARRAY, Nodetype.SEQUENCE) and arg[0][0] == Nodetype.NAME:
            yield str(arg[0][1])  # (element type, size)


_PACKAGE_STORE: Typestore | None = None


def package_typestore() -> Typestore:
    """The typestore of every type in :data:`PACKAGE_TOPICS` (built once)."""
    global _PACKAGE_STORE
    if _PACKAGE_STORE is None:
        _PACKAGE_STORE = typestore_for(t.msgtype for t in PACKAGE_TOPICS)
    return _PACKAGE_STORE
