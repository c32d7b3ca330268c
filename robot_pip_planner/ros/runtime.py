"""rclpy helpers: a node spun in a background thread (the recorder, the replay, the
demo's client and the tests' client), message classes by type name, and QoS
conversions to ``rosbags``."""
from __future__ import annotations

import importlib
import threading
from typing import Any

import rclpy
from rclpy.context import Context
from rclpy.executors import Executor, ExternalShutdownException, MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

from ..errors import InvalidInputError

__all__ = ["BackgroundNode", "join_name", "message_class", "to_bag_qos"]


class BackgroundNode:
    """An rclpy node in a context of its own (in ``namespace``, if given), spun in a
    daemon thread by an executor of ``threads`` threads (one: a single-threaded
    executor).  Signals are left to the caller (rclpy installs no handlers)."""

    def __init__(self, name: str, *, namespace: str | None = None, threads: int = 1) -> None:
        self.context = Context()
        rclpy.init(args=[], context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        try:
            self.node: Node = rclpy.create_node(name, namespace=namespace, context=self.context,
                                                start_parameter_services=False)
        except BaseException:
            self.context.try_shutdown()
            raise
        self.error: Exception | None = None  #: what stopped the executor, if not close()
        self._closing = False
        self.executor: Executor = (SingleThreadedExecutor(context=self.context) if threads == 1
                                   else MultiThreadedExecutor(num_threads=threads, context=self.context))
        self.executor.add_node(self.node)
        self._thread: threading.Thread | None = threading.Thread(target=self._spin, name=f"{name}-spin",
                                                                 daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except ExternalShutdownException:
            pass
        except Exception as exc:  # a callback failed; shutdown races end here too
            if not self._closing:
                self.error = exc
                self.node.get_logger().error(f"stopped: {exc!r}")

    def close(self) -> None:
        """Stop spinning and destroy the node (idempotent)."""
        if self._thread is None:
            return
        self._closing = True
        self.executor.shutdown(timeout_sec=2.0)
        self._thread.join(timeout=2.0)
        self._thread = None
        self.node.destroy_node()
        self.context.try_shutdown()


def message_class(msgtype: str) -> Any:
    """The generated Python class of ``pkg/msg/Name``."""
    parts = msgtype.split("/")
    if len(parts) != 3:
        raise InvalidInputError(f"message type {msgtype!r} is not of the form package/msg/Name")
    pkg, kind, name = parts
    try:
        return getattr(importlib.import_module(f"{pkg}.{kind}"), name)
    except (ImportError, AttributeError):
        raise InvalidInputError(f"message type {msgtype} is not installed "
                                f"(cannot import {name} from {pkg}.{kind})") from None


def _time(duration: Any) -> QosTime:
    sec, nsec = divmod(int(duration.nanoseconds), 1_000_000_000)
    return QosTime(sec, nsec)


def to_bag_qos(profile: QoSProfile) -> Qos:
    """The ``rosbags`` QoS of an rclpy profile (the enums share their values with rmw)."""
    return Qos(
        history=QosHistory(int(profile.history)),
        depth=int(profile.depth),
        reliability=QosReliability(int(profile.reliability)),
        durability=QosDurability(int(profile.durability)),
        deadline=_time(profile.deadline),
        lifespan=_time(profile.lifespan),
        liveliness=QosLiveliness(int(profile.liveliness)),
        liveliness_lease_duration=_time(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )


def join_name(namespace: str, name: str) -> str:
    """``name`` made absolute in ``namespace`` (an absolute ``name`` is kept)."""
    if name.startswith("/"):
        return name
    ns = namespace.strip("/")
    return f"/{ns}/{name}" if ns else f"/{name}"
