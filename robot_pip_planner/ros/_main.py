"""Running a node: init, build, spin on an executor, shut down."""
from __future__ import annotations

import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import Executor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from ..errors import PipPlannerError
from ..text import bounded_message

__all__ = ["ServedNode", "run_node"]

#: Seconds between checks for a stop signal while spinning.
POLL = 0.1


class ServedNode(Node):
    """A node :func:`run_node` serves: on a stop signal it calls :meth:`close`, then
    spins on while :attr:`busy` (a second at most).  Both do nothing by default."""

    def close(self) -> None:
        """Wake whatever waits in the node's coroutines so that it can stop."""

    @property
    def busy(self) -> bool:
        """Whether work woken by :meth:`close` is still finishing."""
        return False


def run_node(factory: Callable[[], ServedNode], args: Sequence[str] | None = None, *,
             executor: Callable[[], Executor] = SingleThreadedExecutor) -> int:
    """Spin the node ``factory()`` builds on ``executor()`` until SIGINT or SIGTERM;
    return the exit status.

    A :class:`~robot_pip_planner.errors.PipPlannerError` while building the node (bad
    parameters) becomes one ``error: ...`` line on stderr and exit status 2.

    The nodes do their waiting in coroutines, so one thread can serve everything (and a
    service answers about 15 % sooner than on rclpy's multi-threaded executor); the
    planner spins a multi-threaded one so that sending a large response holds up
    nothing else.  The signals are handled
    here rather than by rclpy (whose handlers occasionally missed one): the executor
    spins in short slices and stops at the next one after a signal.  The node's
    :meth:`~ServedNode.close` is called first so that waiting coroutines end.

    The nodes' callbacks catch their own errors (:mod:`robot_pip_planner.ros.guard`);
    an exception that still escapes one is logged and the node spins on.
    """
    stop = threading.Event()
    rclpy.init(args=None if args is None else list(args),
               signal_handler_options=SignalHandlerOptions.NO)
    previous = {sig: signal.signal(sig, lambda *_: stop.set())
                for sig in (signal.SIGINT, signal.SIGTERM)}
    node: ServedNode | None = None
    try:
        try:
            node = factory()
        except PipPlannerError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        spinner = executor()
        spinner.add_node(node)
        try:
            while not stop.is_set() and rclpy.ok():
                _spin_once(spinner, node)
            node.close()  # let waiting coroutines finish their goals
            deadline = time.monotonic() + 1.0
            while time.monotonic() < deadline and rclpy.ok() and node.busy:
                spinner.spin_once(timeout_sec=0.05)
        except KeyboardInterrupt:
            pass
        finally:
            spinner.shutdown(timeout_sec=1.0)
        return 0
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _spin_once(executor: Executor, node: Node) -> None:
    """One slice of spinning; an escaping callback error is logged, not fatal."""
    try:
        executor.spin_once(timeout_sec=POLL)
    except Exception as exc:  # noqa: BLE001 - a node must outlive any one callback
        if rclpy.ok():
            node.get_logger().error(f"callback failed: {bounded_message(f'{type(exc).__name__}: {exc}')}")
