"""Recording topics into a rosbag2 bag, like ``ros2 bag record``.

:class:`Recording` subscribes (``raw=True``: the exact bytes received are stored) to the
package's topics in a namespace, or to the topics it is given, and writes each message
with its receive timestamp from the middleware.  A topic's connection is added with the
QoS profiles its publishers offer, as the graph reports them.  Topics whose type is not
one of the package's are subscribed once a publisher shows their type on the graph.

:meth:`Recording.stop` finishes the bag; until then it lives in a hidden directory next
to the output (see :class:`~robot_pip_planner.rosbag.bagfile.BagWriter`).
"""
from __future__ import annotations

import functools
import queue
import threading
import time
from collections.abc import Iterable
from pathlib import Path
from types import TracebackType
from typing import Any, Literal, NamedTuple

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.topic_endpoint_info import TopicEndpointInfo
from rosbags.interfaces import Qos

from ..errors import InvalidInputError
from ..rosbag.bagfile import BagWriter
from ..rosbag.typestore import PACKAGE_TOPICS, package_typestore, typestore_for
from .runtime import BackgroundNode, join_name, message_class, to_bag_qos

__all__ = ["Recording", "RecordingSummary", "default_topics"]

#: The storages a bag is written in (:data:`~robot_pip_planner.rosbag.bagfile.STORAGES`).
Storage = Literal["mcap", "sqlite3"]

#: Depth of the recorder's subscriptions (it takes messages at once; this only absorbs bursts).
DEPTH = 1000

#: Seconds between looks at the graph for topics whose type is not known yet.
DISCOVERY_PERIOD = 0.2


class RecordingSummary(NamedTuple):
    """What a finished recording wrote."""

    path: Path
    counts: dict[str, int]
    seconds: float

    @property
    def message_count(self) -> int:
        return sum(self.counts.values())


def default_topics(namespace: str = "") -> list[str]:
    """The package's topics (see :data:`PACKAGE_TOPICS`) in ``namespace``."""
    return [join_name(namespace, spec.name) for spec in PACKAGE_TOPICS]


def _known_type(topic: str, namespace: str) -> tuple[str, bool] | None:
    """(type, latched) of a package topic in ``namespace``, or ``None``."""
    for spec in PACKAGE_TOPICS:
        if topic == join_name(namespace, spec.name):
            return spec.msgtype, spec.latched
    return None


class _BagThread:
    """Owns the :class:`BagWriter` in a thread of its own and writes what it is handed.

    The sqlite3 storage may only be used from the thread that opened it, and the
    subscriptions' callbacks run in the executor's thread; this thread also keeps file
    writes out of the callbacks.  The first error is kept and raised by :meth:`finish`.
    """

    def __init__(self, output: str | Path, storage: Storage, typestore: Any) -> None:
        self._queue: queue.SimpleQueue[tuple[str, tuple[Any, ...]]] = queue.SimpleQueue()
        self._ready = threading.Event()
        self.error: BaseException | None = None
        self.path: Path | None = None
        self._thread = threading.Thread(target=self._run, args=(output, storage, typestore),
                                        name="bag-writer", daemon=True)
        self._thread.start()
        self._ready.wait()
        if self.error is not None:
            raise self.error

    def add_topic(self, topic: str, msgtype: str, qos: list[Qos]) -> None:
        self._queue.put(("add", (topic, msgtype, qos)))

    def write(self, topic: str, stamp: int, data: bytes) -> None:
        self._queue.put(("write", (topic, stamp, data)))

    def _run(self, output: str | Path, storage: Storage, typestore: Any) -> None:
        try:
            writer = BagWriter(output, storage=storage, typestore=typestore)
        except BaseException as exc:  # handed to the constructor's caller
            self.error = exc
            self._ready.set()
            return
        self._ready.set()
        while True:
            kind, args = self._queue.get()
            if kind in ("close", "abort"):
                break
            if self.error is not None:
                continue
            try:
                if kind == "add":
                    writer.add_topic(*args)
                else:
                    writer.write(*args)
            except Exception as exc:
                self.error = exc
        if kind == "close" and self.error is None:
            try:
                self.path = writer.close()
                return
            except Exception as exc:
                self.error = exc
        writer.abort()

    def finish(self) -> Path:
        """Write everything handed so far, then close the bag; its path."""
        self._queue.put(("close", ()))
        self._thread.join()
        if self.error is not None or self.path is None:
            raise InvalidInputError(f"recording failed, bag discarded: {self.error}") from self.error
        return self.path

    def discard(self) -> None:
        """Stop writing and discard the bag."""
        self._queue.put(("abort", ()))
        self._thread.join()


class Recording:
    """Record ``topics`` (default: the package's, in ``namespace``) into a bag at ``output``.

    Starts at once; call :meth:`stop` to finish the bag (or use it as a context manager).
    Raises :class:`~robot_pip_planner.errors.InvalidInputError` if ``output`` exists or
    a topic name or storage is invalid.
    """

    def __init__(self, output: str | Path, *, topics: Iterable[str] | None = None,
                 namespace: str = "", storage: Storage = "mcap",
                 node_name: str = "bag_recorder") -> None:
        names = default_topics(namespace) if topics is None else [join_name(namespace, t) for t in topics]
        if not names:
            raise InvalidInputError("no topics to record")
        for name in names:
            if not name.strip("/") or " " in name or "//" in name:
                raise InvalidInputError(f"invalid topic name {name!r}")
        self._namespace = namespace
        self._lock = threading.Lock()
        self._types: dict[str, str] = {}
        self._pending: list[str] = []
        self._failed: dict[str, str] = {}
        self._subs: dict[str, Any] = {}
        self._latched: set[str] = set()  # topics subscribed transient-local
        self._closed = False
        self._t0 = time.monotonic()
        self._last = self._t0  # when the last message other than joint_states arrived
        self._counts: dict[str, int] = {}  # topics added to the bag, with their messages
        self._typestore = package_typestore()
        self._bag = _BagThread(output, storage, self._typestore)
        try:
            self._ros = BackgroundNode(node_name)
        except BaseException:
            self._bag.discard()
            raise
        node = self._ros.node
        self.topics = list(dict.fromkeys(names))
        for name in self.topics:
            known = _known_type(name, namespace)
            if known is None:
                self._pending.append(name)
            else:
                self._subscribe(name, known[0], _qos(latched=known[1]))
        if self._pending:
            self._timer = node.create_timer(DISCOVERY_PERIOD, self._discover)

    # ------------------------------------------------------------ subscriptions
    def _subscribe(self, topic: str, msgtype: str, qos: QoSProfile) -> None:
        cls = message_class(msgtype)
        self._types[topic] = msgtype
        if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL:
            self._latched.add(topic)
        # (data, info): rclpy passes the message info to a callback of two parameters
        self._subs[topic] = self._ros.node.create_subscription(
            cls, topic, functools.partial(self._on_message, topic), qos, raw=True)

    def _discover(self) -> None:
        with self._lock:
            if self._pending and not self._closed:
                self._discover_locked()

    def _discover_locked(self) -> None:
        graph = dict(self._ros.node.get_topic_names_and_types())
        for topic in list(self._pending):
            types = graph.get(topic)
            if not types:
                continue
            self._pending.remove(topic)
            msgtype = types[0]
            try:
                typestore_for([msgtype], self._typestore)
                infos = self._ros.node.get_publishers_info_by_topic(topic)
                self._subscribe(topic, msgtype, _adapted_qos(infos))
            except InvalidInputError as exc:
                self._failed[topic] = str(exc)
                self._ros.node.get_logger().error(f"not recording {topic}: {exc}")

    def _on_message(self, topic: str, data: bytes, info: dict[str, Any]) -> None:
        stamp = info.get("received_timestamp") or time.time_ns()
        with self._lock:
            if self._closed:
                return
            if topic not in self._counts:
                self._add_topic(topic)
            self._bag.write(topic, stamp, data)
            self._counts[topic] += 1
            if not topic.endswith("/joint_states"):
                self._last = time.monotonic()

    def _add_topic(self, topic: str) -> None:
        infos = self._ros.node.get_publishers_info_by_topic(topic)
        self._bag.add_topic(topic, self._types[topic], [to_bag_qos(i.qos_profile) for i in infos])
        self._counts[topic] = 0

    # ------------------------------------------------------------------- status
    def matched(self) -> dict[str, int]:
        """Publishers each subscribed topic is connected to."""
        return {topic: sub.get_publisher_count() for topic, sub in list(self._subs.items())}

    def wait_for_publishers(self, timeout: float, topics: Iterable[str] | None = None) -> bool:
        """Wait until every topic (default: all to record) is connected both ways.

        Our side is connected once a subscription has matched a publisher.  The
        publisher's side cannot be seen from here; a message received on a
        transient-local topic proves it, and since a participant learns of our
        subscriptions in the order we created them, over a reliable channel, it then
        knows the earlier ones too.  So the transient-local topics among ``topics`` must
        also have delivered a message (the package's topics are ordered for this).
        """
        want = self.topics if topics is None else [join_name(self._namespace, t) for t in topics]
        deadline = time.monotonic() + timeout
        while True:
            matched = self.matched()
            with self._lock:
                latched_ok = all(self._counts.get(t, 0) > 0 for t in want if t in self._latched)
            if latched_ok and all(matched.get(t, 0) > 0 for t in want):
                return True
            if time.monotonic() > deadline:
                return False
            time.sleep(0.02)

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        with self._lock:
            return sum(self._counts.values())

    @property
    def failed(self) -> dict[str, str]:
        """Topics that cannot be recorded, with the reason."""
        return dict(self._failed)

    # --------------------------------------------------------------------- stop
    def stop(self, *, settle: float = 0.0) -> RecordingSummary:
        """Stop receiving, finish the bag and move it into place.

        With ``settle``, first wait (at most ten times as long) until no message other
        than ``joint_states`` has arrived for ``settle`` seconds, so that the answers to
        the last command are in the bag.
        """
        deadline = time.monotonic() + 10 * settle
        while settle > 0 and time.monotonic() < deadline:
            quiet = time.monotonic() - self._last
            if quiet >= settle:
                break
            time.sleep(settle - quiet)
        with self._lock:
            self._closed = True
            # Topics subscribed but silent are listed too (as ros2 bag does), with the
            # QoS of their publishers, if any.
            for topic in self._types:
                if topic not in self._counts:
                    self._add_topic(topic)
            counts = dict(self._counts)
        self._ros.close()
        path = self._bag.finish()
        return RecordingSummary(path, counts, time.monotonic() - self._t0)

    def abort(self) -> None:
        """Stop and discard the bag."""
        with self._lock:
            self._closed = True
        self._ros.close()
        self._bag.discard()

    def __enter__(self) -> Recording:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if exc_type is None:
            self.stop()
        else:
            self.abort()


def _qos(*, latched: bool, reliable: bool = True) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=DEPTH,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def _adapted_qos(infos: list[TopicEndpointInfo]) -> QoSProfile:
    """A profile compatible with every publisher (as ``ros2 bag record`` picks one):
    transient-local only if all publishers are, reliable only if all are."""
    profiles = [i.qos_profile for i in infos]
    latched = bool(profiles) and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in profiles)
    reliable = all(p.reliability == ReliabilityPolicy.RELIABLE for p in profiles)
    return _qos(latched=latched, reliable=reliable)
