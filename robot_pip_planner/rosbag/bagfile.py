"""Reading and writing rosbag2 bags (storage mcap or sqlite3) with ``rosbags``.

:class:`BagWriter` writes a bag into a hidden directory next to the target and moves it
into place only when it is complete, so an interrupted or killed recording never leaves
a truncated bag behind.  :func:`bag_info` summarises a bag from its metadata;
:func:`read_bag` reads and decodes every message (with the type definitions stored in
the bag itself, so custom types need no installed package).  Every problem with a bag
(missing, not a bag, corrupted) raises :class:`BagError`, whose message names the path.

No rclpy here: this module only needs ``rosbags``.

Examples
--------
>>> import tempfile
>>> from pathlib import Path, PurePath
>>> from robot_pip_planner.rosbag.typestore import package_typestore
>>> ts = package_typestore()
>>> msg = ts.types["robot_pip_planner_interfaces/msg/CommandStatus"](
...     sequence=7, commander="doc", accepted=True, code=2, message="ok", state="NE")
>>> out = Path(tempfile.mkdtemp()) / "example"
>>> with BagWriter(out, storage="mcap", typestore=ts) as bag:
...     bag.add_topic("/arm/command_status", "robot_pip_planner_interfaces/msg/CommandStatus")
...     bag.write("/arm/command_status", 1_000_000_000, ts.serialize_cdr(
...         msg, "robot_pip_planner_interfaces/msg/CommandStatus"))
>>> [t.count for t in bag_info(out).topics]
[1]
>>> read_bag(out)[0].msg.state
'NE'
"""
from __future__ import annotations

import errno
import os
import shutil
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path, PurePath
from types import TracebackType
from typing import Any, Literal, NamedTuple

from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.interfaces import Connection, ConnectionExtRosbag2, Qos
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer, WriterError
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

from ..errors import InvalidInputError
from ..inputs import load_yaml, read_text
from .typestore import typestore_for

__all__ = [
    "STORAGES",
    "BagError",
    "BagInfo",
    "BagMessage",
    "BagTopic",
    "BagWriter",
    "bag_info",
    "read_bag",
]

#: Storage plugins ``bag record`` can write.
STORAGES: dict[str, StoragePlugin] = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}

#: What reading a damaged bag raises: ``rosbags`` reports some damage as ReaderError,
#: but its parsers meet garbage with whatever Python raises (struct.error, OverflowError,
#: MemoryError for a garbage length, ...), so everything is caught at this edge.
_DAMAGE = (Exception,)


class BagError(InvalidInputError):
    """A bag is missing, is not a rosbag2 bag, or is damaged."""


@dataclass(frozen=True)
class BagTopic:
    """One topic of a bag."""

    name: str
    msgtype: str
    count: int
    serialization_format: str
    offered_qos_profiles: tuple[Qos, ...]


class BagInfo(NamedTuple):
    """A bag's summary, as ``ros2 bag info`` shows it."""

    path: Path
    storage: str
    files: tuple[tuple[str, int], ...]  #: (name, size in bytes) of each storage file
    start_ns: int
    end_ns: int
    message_count: int
    topics: tuple[BagTopic, ...]
    ros_distro: str
    #: Where ``metadata.yaml`` disagrees with the storage (the counts and times above
    #: are the storage's).
    disagreements: tuple[str, ...] = ()

    @property
    def duration_ns(self) -> int:
        return max(0, self.end_ns - self.start_ns) if self.message_count else 0

    @property
    def size(self) -> int:
        return sum(size for _name, size in self.files)


class BagMessage(NamedTuple):
    """One recorded message: topic, type, receive time (ns since the epoch), the exact
    serialized bytes, and the decoded message (a ``rosbags`` dataclass)."""

    topic: str
    msgtype: str
    timestamp: int
    rawdata: bytes
    msg: Any


def _check_bag_dir(path: Path) -> dict[str, Any]:
    """Check that ``path`` is a bag directory; return its metadata, read with the
    bounds of :mod:`robot_pip_planner.inputs` (before ``rosbags`` parses it)."""
    if not path.exists():
        raise BagError(f"bag {path}: no such file or directory")
    if not path.is_dir():
        raise BagError(f"bag {path}: not a rosbag2 bag (a bag is a directory with metadata.yaml)")
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"bag {path}: metadata.yaml is missing")
    try:
        meta = load_yaml(read_text(path / "metadata.yaml", "metadata file"), "metadata.yaml")
    except InvalidInputError as exc:
        raise BagError(f"bag {path}: cannot be read ({exc})") from None
    info = meta.get("rosbag2_bagfile_information") if isinstance(meta, dict) else None
    if not isinstance(info, dict):
        raise BagError(f"bag {path}: cannot be read (metadata.yaml has no rosbag2_bagfile_information)")
    return info


def _damaged(path: Path, exc: BaseException) -> BagError:
    if isinstance(exc, BagError):
        return exc
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    if not isinstance(exc, (ReaderError, AnyReaderError)):
        text = f"{type(exc).__name__}: {text}" if text else type(exc).__name__
    return BagError(f"bag {path}: cannot be read ({text})")


def bag_info(path: str | Path) -> BagInfo:
    """Summarise the bag at ``path`` (a rosbag2 directory) from what its storage holds;
    :attr:`BagInfo.disagreements` says where the metadata claims otherwise."""
    path = Path(path)
    meta = _check_bag_dir(path)
    try:
        with Reader(path) as reader:
            # (the reader has checked the metadata and opened every storage file)
            counts = dict.fromkeys((c.id for c in reader.connections), 0)
            first = last = None
            for conn, timestamp, _raw in reader.messages():
                counts[conn.id] += 1
                first = timestamp if first is None else min(first, timestamp)
                last = timestamp if last is None else max(last, timestamp)
            topics = tuple(
                _topic(c, counts[c.id]) for c in sorted(reader.connections, key=lambda c: c.topic))
            listed = {c.topic: c.msgcount for c in reader.connections}
            names = [PurePath(name).name for name in meta["relative_file_paths"]]
            files = tuple((name, (path / name).stat().st_size) for name in names)
            count = sum(counts.values())
            info = BagInfo(path=path, storage=str(meta["storage_identifier"]), files=files,
                           start_ns=first or 0, end_ns=last or 0, message_count=count, topics=topics,
                           ros_distro=str(reader.ros_distro or ""))
            return info._replace(disagreements=_disagreements(info, listed, reader.message_count,
                                                              reader.start_time, reader.end_time - 1))
    except _DAMAGE as exc:
        raise _damaged(path, exc) from None


def _topic(c: Connection, count: int) -> BagTopic:
    """The topic of connection ``c`` (``count`` messages): a rosbag2 reader's connections
    carry the rosbag2 extension."""
    ext = c.ext
    if not isinstance(ext, ConnectionExtRosbag2):
        raise BagError(f"topic {c.topic} is not a rosbag2 connection")
    return BagTopic(c.topic, c.msgtype, count, ext.serialization_format, tuple(ext.offered_qos_profiles))


def _disagreements(info: BagInfo, listed: dict[str, int], count: int, start: int, end: int) -> tuple[str, ...]:
    """What the metadata says differently from the storage."""
    out = [f"{t.name}: the metadata lists {listed[t.name]} messages, the storage holds {t.count}"
           for t in info.topics if listed[t.name] != t.count]
    if count != info.message_count:
        out.append(f"the metadata lists {count} messages in all, the storage holds {info.message_count}")
    if info.message_count and (start, end) != (info.start_ns, info.end_ns):
        out.append(f"the metadata gives the messages the times {start}..{end} ns, the storage "
                   f"{info.start_ns}..{info.end_ns} ns")
    return tuple(out)


def read_bag(path: str | Path, topics: Iterable[str] | None = None,
             msgtypes: Iterable[str] | None = None) -> list[BagMessage]:
    """Every message of the bag at ``path`` (or only those of ``topics``, and of
    ``msgtypes``), decoded, in the order of their timestamps.

    Decoding everything up front means a damaged bag is reported before anything is
    done with its messages.
    """
    path = Path(path)
    _check_bag_dir(path)
    wanted = None if topics is None else set(topics)
    types = None if msgtypes is None else set(msgtypes)
    out: list[BagMessage] = []
    try:
        with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
            conns = [c for c in reader.connections
                     if (wanted is None or c.topic in wanted) and (types is None or c.msgtype in types)]
            counts = dict.fromkeys((c.id for c in conns), 0)
            for conn, timestamp, raw in reader.messages(connections=conns):
                data = bytes(raw)
                out.append(BagMessage(conn.topic, conn.msgtype, int(timestamp), data,
                                      reader.deserialize(data, conn.msgtype)))
                counts[conn.id] += 1
            # A damaged storage file can lose records silently: compare with the metadata.
            listed = {c.id: c for c in reader.connections}
            for cid, n in counts.items():
                want = _listed_count(path, listed[cid].topic)
                if want is not None and n != want:
                    raise BagError(f"bag {path}: {listed[cid].topic} has {n} readable messages, "
                                   f"the metadata lists {want} (the storage file is damaged)")
    except _DAMAGE as exc:
        raise _damaged(path, exc) from None
    out.sort(key=lambda m: m.timestamp)
    return out


def _listed_count(path: Path, topic: str) -> int | None:
    """The message count ``metadata.yaml`` gives for ``topic``."""
    for entry in _check_bag_dir(path)["topics_with_message_count"]:
        if entry["topic_metadata"]["name"] == topic:
            return int(entry["message_count"])
    return None


class BagWriter:
    """Writes a rosbag2 bag (metadata version 9, Jazzy's) at ``path``, atomically.

    Messages go to ``<hidden temporary directory next to path>/<name>``; :meth:`close`
    finishes the bag (storage index, ``metadata.yaml``) and then renames it to ``path``.
    :meth:`abort`, or an exception inside ``with``, discards it.  Topics are added with
    :meth:`add_topic` before their first message; their definitions and RIHS01 hashes
    come from ``typestore`` (custom types: see :func:`typestore_for`).
    """

    def __init__(self, path: str | Path, *, storage: Literal["mcap", "sqlite3"] = "mcap",
                 typestore: Typestore | None = None) -> None:
        self.path = Path(path)
        if storage not in STORAGES:
            raise InvalidInputError(f"unknown storage {storage!r} (choose from: {', '.join(STORAGES)})")
        if os.path.lexists(self.path):
            what = " (a symlink)" if self.path.is_symlink() else ""
            raise InvalidInputError(f"{self.path} exists already{what}, not overwriting")
        parent = self.path.parent
        if not parent.is_dir():
            raise InvalidInputError(f"cannot write {self.path}: {parent} is not a directory")
        self.storage = storage
        self.typestore = typestore
        try:
            self._tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".recording",
                                              dir=parent))
        except OSError as exc:
            raise InvalidInputError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self._writer: Writer | None = None
        try:
            self._writer = Writer(self._tmp / self.path.name, version=Writer.VERSION_LATEST,
                                  storage_plugin=STORAGES[storage])
            self._writer.open()
        except (WriterError, OSError) as exc:
            self._discard()
            raise InvalidInputError(f"cannot write {self.path}: {exc}") from None
        self._connections: dict[str, Connection] = {}
        self.counts: dict[str, int] = {}

    # -- writing ---------------------------------------------------------------------
    def has_topic(self, topic: str) -> bool:
        return topic in self._connections

    def add_topic(self, topic: str, msgtype: str, qos: Sequence[Qos] = ()) -> None:
        """Declare ``topic`` of type ``msgtype``, offered with the QoS profiles ``qos``."""
        writer = self._open_writer()
        if topic in self._connections:
            raise InvalidInputError(f"topic {topic} was added twice")
        ts = self.typestore if self.typestore is not None else typestore_for([msgtype])
        if msgtype not in ts.fielddefs:
            typestore_for([msgtype], ts)
        self._connections[topic] = writer.add_connection(
            topic, msgtype, typestore=ts, offered_qos_profiles=list(qos))
        self.counts[topic] = 0

    def write(self, topic: str, timestamp: int, data: bytes | memoryview) -> None:
        """Write one serialized message received at ``timestamp`` (ns since the epoch)."""
        writer = self._open_writer()
        conn = self._connections.get(topic)
        if conn is None:
            raise InvalidInputError(f"topic {topic} was not added before its first message")
        writer.write(conn, int(timestamp), data)
        self.counts[topic] += 1

    def _open_writer(self) -> Writer:
        if self._writer is None:
            raise InvalidInputError(f"bag {self.path} is already closed")
        return self._writer

    # -- finishing -------------------------------------------------------------------
    def close(self) -> Path:
        """Finish the bag and move it to :attr:`path`; return the path."""
        writer = self._open_writer()
        self._writer = None
        try:
            writer.close()
            if self.path.exists():
                raise InvalidInputError(f"{self.path} appeared while recording, not overwriting; "
                                        f"the recording is in {self._tmp}")
            if os.path.lexists(self.path):  # e.g. a symlink made meanwhile: not followed
                raise OSError(errno.EEXIST, "it appeared while recording")
            (self._tmp / self.path.name).rename(self.path)
        except (WriterError, OSError) as exc:
            self._discard()
            strerror = exc.strerror if isinstance(exc, OSError) else None
            raise InvalidInputError(f"cannot write {self.path}: {strerror or exc}") from None
        self._tmp.rmdir()
        return self.path

    def abort(self) -> None:
        """Discard the bag."""
        writer, self._writer = self._writer, None
        if writer is not None:
            try:
                writer.abort()
            finally:
                self._discard()

    def _discard(self) -> None:
        shutil.rmtree(self._tmp, ignore_errors=True)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()
