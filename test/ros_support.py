"""Helpers of the ROS tests: node processes, an in-process rclpy client node, waiting.

:class:`NodeProcess` starts a node's real entry point as a separate process and tears
it down with terminate -> wait -> kill; :class:`RosClient` is an rclpy node in the
test process spun by a background executor; :func:`start_pair` starts a planner and a
simulated arm (optionally in a namespace) and waits until they serve.
"""
from __future__ import annotations

import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

#: Directory holding the venv's console scripts (planner_node, sim_arm_node, ...).
BIN_DIR = Path(sys.executable).parent


class NodeProcess:
    """A node started from its console entry point as a separate process.

    Output goes to a log file, shown by :meth:`output` (and in failure messages).
    """

    def __init__(self, argv: Sequence[str], log_path: Path,
                 env: dict[str, str] | None = None) -> None:
        self.argv = list(argv)
        self.log_path = log_path
        self._log = open(log_path, "wb")  # noqa: SIM115 - open while the process runs, closed by stop()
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


class ProcessGroup:
    """Starts node processes and stops them all (in reverse order) on :meth:`stop_all`."""

    def __init__(self, log_dir: Path) -> None:
        self.log_dir = log_dir
        self.started: list[NodeProcess] = []

    def __call__(self, entry_point: str | Sequence[str], *args: str,
                 env: dict[str, str] | None = None) -> NodeProcess:
        """Start ``entry_point`` (a console script of the venv, e.g. ``planner_node``,
        or a full argv list) with extra ``args`` (``"--ros-args", "-p", "links:=5"``)."""
        if isinstance(entry_point, str):
            argv = [str(BIN_DIR / entry_point)]
            name = entry_point
        else:
            argv = list(entry_point)
            name = Path(argv[-1]).stem
        argv += list(args)
        log = self.log_dir / f"{len(self.started):02d}-{name}.log"
        proc = NodeProcess(argv, log, env=env)
        self.started.append(proc)
        return proc

    def stop_all(self) -> None:
        for proc in reversed(self.started):
            proc.stop()
        self.started.clear()


class Received(list):
    """Messages received on a subscription (``.subscription``), oldest first."""

    subscription: Any = None


class RosClient:
    """An rclpy context and node in the test process, spun in a background thread
    (a :class:`~robot_pip_planner.ros.runtime.BackgroundNode`; rclpy is imported here,
    so that the tests without ROS can import this module)."""

    def __init__(self, name: str = "test_client") -> None:
        from robot_pip_planner.ros.runtime import BackgroundNode

        self._ros = BackgroundNode(name, threads=4)
        self.node = self._ros.node

    def close(self) -> None:
        self._ros.close()

    # -- helpers ---------------------------------------------------------------------
    def collect(self, msg_type: Any, topic: str, qos: Any = 10) -> Received:
        """Subscribe to ``topic`` and return the list the messages are appended to."""
        received = Received()
        received.subscription = self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def call(self, srv_type: Any, name: str, request: Any, timeout: float = 10.0, attempts: int = 1) -> Any:
        """Call a service (waiting for it first) and return the response.

        ``attempts > 1``: for a server that has only just started and an idempotent
        request.  Such a server may answer before it has discovered this client's reply
        reader, and that answer is lost: the request is sent again after ``timeout``."""
        client = self._client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout * attempts):
            raise TimeoutError(f"service {name} not available after {timeout * attempts} s")
        return retried(lambda: wait_future(client.call_async(request), timeout), attempts)

    def _client(self, srv_type: Any, name: str) -> Any:
        cache = self.__dict__.setdefault("_clients", {})
        key = (srv_type, name)
        if key not in cache:
            cache[key] = self.node.create_client(srv_type, name)
        return cache[key]


def retried(attempt: Callable[[], Any], attempts: int) -> Any:
    """``attempt()``, called again (at most ``attempts`` times in all) while it raises
    :class:`TimeoutError`."""
    for k in range(attempts):
        try:
            return attempt()
        except TimeoutError:
            if k == attempts - 1:
                raise
    raise ValueError("attempts must be at least 1")


def first_execution(ros: RosClient, pair: Pair, goal: str, attempts: int = 6, timeout: float = 5.0) -> Execution:
    """A goal sent to a just-started planner: sent again while its goal response is lost
    (see :meth:`RosClient.call`); only for goals whose repetition changes nothing."""
    assert action_client(ros, pair).wait_for_server(timeout_sec=20.0), pair.logs()
    return retried(lambda: Execution(ros, pair, goal, timeout=timeout), attempts)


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


@dataclass
class Pair:
    """A planner node and a simulated arm started together, maybe in a namespace."""

    ns: str
    planner: NodeProcess
    sim: NodeProcess
    states: list[Any] = field(default_factory=list)

    def topic(self, name: str) -> str:
        """Absolute name of a relative topic (``arm/state``)."""
        return f"{self.ns}/{name}"

    def planner_name(self, name: str) -> str:
        """Absolute name of a private planner name (``plan`` for ``~/plan``)."""
        return f"{self.ns}/robot_pip_planner/{name}"

    def logs(self) -> str:
        return (f"--- planner ---\n{self.planner.output()}\n"
                f"--- sim arm ---\n{self.sim.output()}")

    def check_alive(self) -> None:
        assert self.planner.alive() and self.sim.alive(), self.logs()

    def word(self) -> str | None:
        """The arm's last reported state word."""
        return self.states[-1].word if self.states else None


def start_pair(group: ProcessGroup, ros: RosClient, *, ns: str = "", arm: str = "strip",
               links: int = 9, time_scale: float = 1.0, move_duration: float = 0.02,
               planner_args: tuple[str, ...] = (), sim_args: tuple[str, ...] = (),
               initial_state: str | None = None, wait: bool = True) -> Pair:
    """Start ``sim_arm_node`` and ``planner_node`` and (unless ``wait`` is false) wait
    until both are serving."""
    from robot_pip_planner_interfaces.msg import ArmState

    from robot_pip_planner.ros.qos import STATE_QOS

    common = ["-p", f"arm:={arm}", "-p", f"links:={links}"]
    if ns:
        common += ["-r", f"__ns:={ns}"]
    sim_params = list(common) + ["-p", f"time_scale:={time_scale}"]
    if initial_state is not None:
        sim_params += ["-p", f"initial_state:={initial_state}"]
    sim = group("sim_arm_node", "--ros-args", *sim_params, *sim_args)
    planner = group("planner_node", "--ros-args", *common,
                    "-p", f"move_duration:={move_duration}", *planner_args)
    pair = Pair(ns, planner, sim)
    ros.node.create_subscription(ArmState, pair.topic("arm/state"), pair.states.append, STATE_QOS)
    if wait:
        wait_ready(ros, pair)
    return pair


def wait_ready(ros: RosClient, pair: Pair, timeout: float = 20.0) -> None:
    """Wait for the planner's plan service and the arm's first state, and make one
    plan call: a service is 'ready' once we see its server, but its answer is lost
    if the server has not discovered us yet, so retry until one answer arrives."""
    from robot_pip_planner_interfaces.srv import PlanPath

    client = ros._client(PlanPath, pair.planner_name("plan"))
    wait_until(lambda: pair.check_alive() or client.service_is_ready(), timeout,
               interval=0.05, what=f"{pair.planner_name('plan')}\n{pair.logs()}")
    wait_until(lambda: pair.check_alive() or pair.states, timeout, interval=0.05,
               what=f"{pair.topic('arm/state')}\n{pair.logs()}")
    wait_planner_follows(client, pair.check_alive, timeout)


def wait_planner_follows(client: Any, check: Callable[[], Any], timeout: float = 20.0) -> Any:
    """Call ``~/plan`` (``client``) until an answer arrives whose start is the state of a
    live arm (neither assumed nor stale); return that answer.  ``check`` raises if a
    node died."""
    from robot_pip_planner_interfaces.srv import PlanPath

    from robot_pip_planner.ros.demo_client import start_assumed

    deadline = time.monotonic() + timeout
    while True:
        try:
            answer = wait_future(client.call_async(PlanPath.Request(goal="home")), 2.0)
        except TimeoutError:
            answer = None
        if answer is not None and not start_assumed(answer.message):
            return answer
        check()
        if time.monotonic() > deadline:
            raise AssertionError(f"the planner does not follow a live arm: "
                                 f"{answer.message if answer else 'no answer'}")
        time.sleep(0.05)


def plan_request(ros: RosClient, pair: Pair, goal: str, start: str = "", metric: str = "") -> Any:
    """Call the pair's ``~/plan`` and return the response."""
    from robot_pip_planner_interfaces.srv import PlanPath

    return ros.call(PlanPath, pair.planner_name("plan"),
                    PlanPath.Request(start=start, goal=goal, metric=metric))


def action_client(ros: RosClient, pair: Pair) -> Any:
    """The test node's client of the pair's ``~/execute`` action (one per name)."""
    from robot_pip_planner_interfaces.action import ExecutePlan

    from robot_pip_planner.ros.action_client import SafeActionClient

    cache = ros.__dict__.setdefault("_action_clients", {})
    name = pair.planner_name("execute")
    if name not in cache:
        cache[name] = SafeActionClient(ros.node, ExecutePlan, name)
    return cache[name]


class Execution:
    """A goal sent to a pair's ``~/execute`` action, with its feedback."""

    def __init__(self, ros: RosClient, pair: Pair, goal: str, metric: str = "",
                 timeout: float = 15.0) -> None:
        from robot_pip_planner_interfaces.action import ExecutePlan

        client = action_client(ros, pair)
        assert client.wait_for_server(timeout_sec=timeout), pair.logs()
        self.feedback: list[Any] = []
        self.handle = wait_future(
            client.send_goal_async(ExecutePlan.Goal(goal=goal, metric=metric),
                                   feedback_callback=lambda m: self.feedback.append(m.feedback)),
            timeout)
        self.pair = pair

    def result(self, timeout: float = 30.0) -> tuple[int, Any]:
        """Wait for the end; return (goal status, result)."""
        answer = wait_future(self.handle.get_result_async(), timeout)
        return answer.status, answer.result

    def cancel(self, timeout: float = 10.0) -> Any:
        return wait_future(self.handle.cancel_goal_async(), timeout)
