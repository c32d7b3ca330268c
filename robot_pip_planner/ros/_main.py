"""Running a node: init, build, spin on a multi-threaded executor, shut down."""
from __future__ import annotations

import sys
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node

from ..errors import PipPlannerError

__all__ = ["run_node"]


def run_node(factory: Callable[[], Node], args: Sequence[str] | None = None, *,
             num_threads: int = 4) -> int:
    """Spin the node ``factory()`` builds until shutdown; return the exit status.

    A :class:`~robot_pip_planner.errors.PipPlannerError` while building the node (bad
    parameters) becomes one ``error: ...`` line on stderr and exit status 2.
    """
    rclpy.init(args=None if args is None else list(args))
    node = None
    try:
        try:
            node = factory()
        except PipPlannerError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        executor = MultiThreadedExecutor(num_threads=num_threads)
        executor.add_node(node)
        try:
            executor.spin()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            executor.shutdown(timeout_sec=1.0)
        return 0
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
