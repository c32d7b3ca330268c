"""Shared fixtures of the test suite.

Every test session gets its own ``ROS_DOMAIN_ID`` from the domain coordinator (held
for the whole session, so two test runs on one machine never see each other) and
keeps discovery on this host.  Node processes started by tests inherit both.

:class:`NodeProcess` starts a node's real entry point as a separate process and tears
it down with terminate -> wait -> kill; :class:`RosSession` is an rclpy node in the
test process spun by a background executor, with helpers to wait for messages and
call services.
"""
from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

#: Directory holding the venv's console scripts (planner_node, sim_arm_node, ...).
BIN_DIR = Path(sys.executable).parent


@pytest.fixture(scope="session", autouse=True)
def ros_domain(tmp_path_factory: pytest.TempPathFactory) -> Iterator[int]:
    """Reserve a ROS_DOMAIN_ID for this test session and keep DDS on localhost."""
    from domain_coordinator import domain_id

    saved = {k: os.environ.get(k) for k in
             ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOG_DIR")}
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ["ROS_LOG_DIR"] = str(tmp_path_factory.mktemp("ros_log"))
        try:
            yield did
        finally:
            for key, value in saved.items():
                if value is None:
                    os.environ.pop(key, None)
                else:
                    os.environ[key] = value


class NodeProcess:
    """A node started from its console entry point as a separate process.

    Output goes to a log file, shown by :meth:`output` (and in failure messages).
    """

    def __init__(self, argv: Sequence[str], log_path: Path,
                 env: dict[str, str] | None = None) -> None:
        self.argv = list(argv)
        self.log_path = log_path
        self._log = open(log_path, "wb")
        self.proc = subprocess.Popen(
            self.argv, stdout=self._log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, env=env)

    def output(self) -> str:
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stop(self, timeout: float = 5.0) -> int:
        """Terminate, wait, then kill; return the exit status."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout)
        self._log.close()
        return self.proc.returncode


@pytest.fixture
def node_processes(tmp_path: Path) -> Iterator[Callable[..., NodeProcess]]:
    """Factory ``start(entry_point, *args)`` of node processes, all stopped at teardown.

    ``entry_point`` is a console script of the venv (``planner_node``) or a full argv
    list.  Extra ``args`` are appended (``"--ros-args", "-p", "links:=5"``).
    """
    started: list[NodeProcess] = []

    def start(entry_point: str | Sequence[str], *args: str,
              env: dict[str, str] | None = None) -> NodeProcess:
        if isinstance(entry_point, str):
            argv = [str(BIN_DIR / entry_point)]
        else:
            argv = list(entry_point)
        argv += list(args)
        name = Path(argv[0]).name if isinstance(entry_point, str) else "proc"
        log = tmp_path / f"{len(started):02d}-{name}.log"
        proc = NodeProcess(argv, log, env=env)
        started.append(proc)
        return proc

    yield start
    for proc in reversed(started):
        proc.stop()


class RosSession:
    """An rclpy context and node in the test process, spun in a background thread."""

    def __init__(self, name: str = "test_client") -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import MultiThreadedExecutor

        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = MultiThreadedExecutor(num_threads=4, context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        from rclpy.executors import ExternalShutdownException

        try:
            self.executor.spin()
        except (ExternalShutdownException, Exception):  # pragma: no cover - shutdown race
            pass

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        self.context.try_shutdown()
        self._thread.join(timeout=2.0)

    # -- helpers ---------------------------------------------------------------------
    def collect(self, msg_type: Any, topic: str, qos: Any = 10) -> list[Any]:
        """Subscribe to ``topic`` and return the list the messages are appended to."""
        received: list[Any] = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def call(self, srv_type: Any, name: str, request: Any, timeout: float = 10.0) -> Any:
        """Call a service (waiting for it first) and return the response."""
        client = self._client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"service {name} not available after {timeout} s")
        future = client.call_async(request)
        return wait_future(future, timeout)

    def _client(self, srv_type: Any, name: str) -> Any:
        cache = self.__dict__.setdefault("_clients", {})
        key = (srv_type, name)
        if key not in cache:
            cache[key] = self.node.create_client(srv_type, name)
        return cache[key]


def wait_future(future: Any, timeout: float = 10.0) -> Any:
    """Wait for an rclpy future completed by another thread's executor."""
    done = threading.Event()
    future.add_done_callback(lambda _f: done.set())
    if not done.wait(timeout):
        raise TimeoutError(f"no answer after {timeout} s")
    return future.result()


def wait_until(predicate: Callable[[], Any], timeout: float = 10.0,
               interval: float = 0.02, what: str = "condition") -> Any:
    """Poll ``predicate`` until it returns something truthy; return that value."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


@pytest.fixture(scope="session")
def ros(ros_domain: int) -> Iterator[RosSession]:
    """One rclpy node in the test process for the whole session."""
    session = RosSession()
    yield session
    session.close()
