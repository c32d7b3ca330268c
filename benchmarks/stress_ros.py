"""Stress of the two nodes: 10,000 PlanPath/GetPip requests, 10,000 MoveCommands and
4 clients x 200 concurrent plans, with the nodes' memory before and after.

Starts ``sim_arm_node`` (strip arm, 9 links, ``time_scale`` 0) and ``planner_node`` in a
namespace of their own, then

1. ``--requests`` (default 10,000) seeded ``~/plan`` and ``~/get_pip`` requests, random and
   adversarial strings (``test/fuzz_inputs.py``), 8 outstanding at a time;
2. ``--commands`` (default 10,000) MoveCommands straight to the arm: legal steps from its
   state (the planner's moves), wrong expected states, illegal and empty moves, negative,
   huge and non-finite durations, repeated and stale sequence numbers; each waits for its
   ``arm/command_status``;
3. ``--clients`` (4) client nodes, each firing ``--burst`` (200) plans at once;
4. a flood of ``--flood-seconds`` (25) s: a separate process
   (``test/ros/flood_publisher.py``) publishes commands the arm rejects on the shared
   ``arm/move_command`` as fast as it can, from 50 commanders, while goals home <->
   ``{1,4,7,9}`` run one after another; before it, 4 such goals on the quiet arm.
   It prints the publisher's rate, the rate the arm handled (its ``/diagnostics``
   counters), the rejections answered and unanswered, the arm's CPU time per command,
   and the goals' times and replans before and during the flood (``--flood-only``:
   this phase alone).

It prints per phase the answers by kind, p50 / p99 / max latency and the resident memory
(VmRSS) of both nodes before and after, and fails if a node died or an answer was lost.

    .venv/bin/python benchmarks/stress_ros.py [--requests N] [--commands N] [--seed S]
"""
from __future__ import annotations

import argparse
import math
import os
import random
import re
import subprocess
import sys
import threading
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "test"))

from fuzz_inputs import metric_text, state_text  # noqa: E402

from benchmarks.bench_ros_service import percentile, stop_process  # noqa: E402
from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.planning.planner import plan  # noqa: E402

ARM = make_arm("strip", 9)
#: The goal (from home, and back) run before and during the flood phase.
FLOOD_GOAL = "{1,4,7,9}"
FLOOD_STEPS = len(plan(ARM, ARM.parse_state("home"), FLOOD_GOAL).steps)
IN_FLIGHT = 8
STATUS_TIMEOUT = 10.0
NS = f"/stress_{os.getpid()}"


def rss_mb(pid: int) -> float:
    """Resident memory of process ``pid`` in MB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return math.nan


class Client:
    """An rclpy node in a context of its own, spun by a thread."""

    def __init__(self, name: str) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor

        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def service(self, srv_type, name: str):
        from rclpy.qos import QoSProfile

        client = self.node.create_client(srv_type, name, qos_profile=QoSProfile(depth=1000))
        if not client.wait_for_service(timeout_sec=30):
            raise RuntimeError(f"{name} did not appear")
        return client

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.context.try_shutdown()


def ready(client) -> None:
    """Call ``~/plan`` until an answer arrives (answers to a client the server has not
    discovered yet are lost) and the planner hears the arm."""
    from robot_pip_planner_interfaces.srv import PlanPath

    from robot_pip_planner.ros.demo_client import start_assumed

    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        done = threading.Event()
        future = client.call_async(PlanPath.Request(goal="home"))
        future.add_done_callback(lambda _f, done=done: done.set())
        if done.wait(2.0) and not start_assumed(future.result().message):
            return
        time.sleep(0.1)
    raise RuntimeError("the planner does not answer, or does not hear the arm")


def timed_calls(client, requests, in_flight: int) -> tuple[list, list[float]]:
    """Call ``client`` with every request, ``in_flight`` outstanding; answers and ms."""
    answers: list = [None] * len(requests)
    times = [math.nan] * len(requests)
    slots = threading.Semaphore(in_flight)
    done = threading.Semaphore(0)

    def finished(k: int, t0: float, future) -> None:
        times[k] = (time.perf_counter() - t0) * 1e3
        answers[k] = future.result()
        slots.release()
        done.release()

    for k, request in enumerate(requests):
        slots.acquire()
        t0 = time.perf_counter()
        client.call_async(request).add_done_callback(lambda f, k=k, t0=t0: finished(k, t0, f))
    for _ in requests:
        if not done.acquire(timeout=60):
            raise RuntimeError("an answer was lost")
    return answers, times


def phase_requests(client: Client, n: int, rng: random.Random) -> tuple[Counter, list[float]]:
    from robot_pip_planner_interfaces.srv import GetPip, PlanPath

    states = sorted({ARM.random_state(rng) for _ in range(200)} | {ARM.home})
    plan_client = client.service(PlanPath, f"{NS}/robot_pip_planner/plan")
    pip_client = client.service(GetPip, f"{NS}/robot_pip_planner/get_pip")
    plans = [PlanPath.Request(start=state_text(rng, states), goal=state_text(rng, states),
                              metric=metric_text(rng, states)) for _ in range(n * 3 // 4)]
    pips = [GetPip.Request(root=state_text(rng, states)) for _ in range(n - len(plans))]
    counts: Counter = Counter()
    all_times: list[float] = []
    for srv, reqs in (("plan", plans), ("get_pip", pips)):
        answers, times = timed_calls(plan_client if srv == "plan" else pip_client, reqs, IN_FLIGHT)
        counts.update(f"{srv} {'ok' if a.success else 'refused'}" for a in answers)
        counts.update(f"{srv} internal error" for a in answers if "internal error" in a.message)
        all_times += times
    return counts, all_times


def _command(rng: random.Random, word: str, seq: int):
    """A random MoveCommand from state ``word``: legal (half the time) or not."""
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    from robot_pip_planner.ros.conversions import move_to_msg

    goal = ARM.random_state(rng)
    steps = plan(ARM, word, goal).steps if goal != word else []
    moves = [move_to_msg(m, ARM) for m in steps[0]] if steps else []
    cmd = MoveCommand(sequence=seq, expected_state=word, moves=moves, duration=0.0)
    kind = rng.randrange(10)
    if kind == 5:
        cmd.expected_state = rng.choice([ARM.random_state(rng), "", "X" * 1000])
    elif kind == 6:
        cmd.moves = [Move(links=[rng.randrange(0, 12) for _ in range(rng.randrange(0, 4))],
                          from_directions=rng.choice(["E", "NE", "Q", ""]),
                          to_directions=rng.choice(["N", "EN", "", "SS"]))
                     for _ in range(rng.randrange(0, 6))]
    elif kind == 7:
        cmd.duration = rng.choice([-1.0, math.inf, -math.inf, math.nan, 1e300, 1e10])
    elif kind == 8:
        cmd.sequence = max(1, seq - rng.randrange(1, 50))  # stale or repeated
    elif kind == 9:
        cmd.moves = []
    return cmd


def phase_commands(client: Client, n: int, rng: random.Random) -> tuple[Counter, list[float]]:
    from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand

    from robot_pip_planner.ros.qos import COMMAND_QOS, STATE_QOS

    node = client.node
    cond = threading.Condition()
    statuses: dict[int, object] = {}
    states: list = []

    def on_status(msg) -> None:
        with cond:
            statuses[int(msg.sequence)] = msg
            cond.notify_all()

    node.create_subscription(CommandStatus, f"{NS}/arm/command_status", on_status, COMMAND_QOS)
    node.create_subscription(ArmState, f"{NS}/arm/state", states.append, STATE_QOS)
    pub = node.create_publisher(MoveCommand, f"{NS}/arm/move_command", COMMAND_QOS)
    deadline = time.monotonic() + 30
    while (pub.get_subscription_count() < 1 or not states) and time.monotonic() < deadline:
        time.sleep(0.05)  # until the arm listens and its state is here
    word = states[-1].word
    seq = time.time_ns() // 1000
    counts: Counter = Counter()
    times: list[float] = []
    for _ in range(n):
        seq += 1
        cmd = _command(rng, word, seq)
        with cond:
            statuses.pop(int(cmd.sequence), None)
        t0 = time.perf_counter()
        pub.publish(cmd)
        with cond:
            if not cond.wait_for(lambda cmd=cmd: int(cmd.sequence) in statuses, timeout=STATUS_TIMEOUT):
                raise RuntimeError(f"no status for command {cmd.sequence}")
            status = statuses[int(cmd.sequence)]
        times.append((time.perf_counter() - t0) * 1e3)
        counts["accepted" if status.accepted else "rejected"] += 1
        word = status.state or word
        if not ARM.is_legal(word):
            raise RuntimeError(f"the arm reports an illegal state {word!r}")
    return counts, times


def phase_bursts(clients: int, burst: int, rng: random.Random) -> tuple[Counter, list[float]]:
    from robot_pip_planner_interfaces.srv import PlanPath

    nodes = [Client(f"stress_burst_{k}") for k in range(clients)]
    counts: Counter = Counter()
    times: list[float] = []
    lock = threading.Lock()
    try:
        services = [c.service(PlanPath, f"{NS}/robot_pip_planner/plan") for c in nodes]
        for s in services:
            ready(s)
        batches = [[PlanPath.Request(start=ARM.random_state(rng), goal=ARM.random_state(rng))
                    for _ in range(burst)] for _ in nodes]

        def fire(s, batch) -> None:
            answers, t = timed_calls(s, batch, burst)
            with lock:
                counts.update("plan ok" if a.success else "plan refused" for a in answers)
                times.extend(t)

        threads = [threading.Thread(target=fire, args=(s, b)) for s, b in zip(services, batches, strict=True)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        for c in nodes:
            c.close()
    return counts, times


class ArmCounters:
    """The sim arm's latest counters from ``/diagnostics``."""

    def __init__(self, client: Client) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        from robot_pip_planner.ros.diagnostics import DIAGNOSTICS_TOPIC, values

        self.latest: dict[str, str] = {}
        self.fresh = threading.Event()

        def on_array(msg) -> None:
            for status in msg.status:
                if status.name == f"{NS}/sim_arm":
                    self.latest = values(status)
                    self.fresh.set()

        client.node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_array, 10)

    def now(self) -> tuple[int, int]:
        """(commands rejected, rejections unanswered), from a report newer than this call."""
        self.fresh.clear()
        if not self.fresh.wait(10):
            raise RuntimeError("no diagnostics from the arm")
        return int(self.latest["commands rejected"]), int(self.latest["rejections unanswered"])


def timed_goals(client: Client, until, least: int) -> tuple[list[float], list[int], list[str]]:
    """Goals home <-> FLOOD_GOAL through the planner's ``~/execute``, at least ``least``
    and on while ``until()``: their seconds, replans and failures."""
    from rclpy.action import ActionClient
    from robot_pip_planner_interfaces.action import ExecutePlan

    action = ActionClient(client.node, ExecutePlan, f"{NS}/robot_pip_planner/execute")
    if not action.wait_for_server(timeout_sec=30):
        raise RuntimeError("no ~/execute")
    seconds: list[float] = []
    replans: list[int] = []
    failures: list[str] = []
    while len(seconds) < least or until():
        goal = (FLOOD_GOAL, "home")[len(seconds) % 2]
        done = threading.Event()
        answer: list = []

        def accepted(future, done=done, answer=answer) -> None:
            answer.append(future.result().get_result_async())
            answer[0].add_done_callback(lambda _f: done.set())

        t0 = time.monotonic()
        action.send_goal_async(ExecutePlan.Goal(goal=goal)).add_done_callback(accepted)
        if not done.wait(120):
            raise RuntimeError("a goal did not end within 120 s")
        result = answer[0].result().result
        seconds.append(time.monotonic() - t0)
        found = re.search(r"\((\d+) replans\)", result.message)
        replans.append(int(found.group(1)) if found else 0)
        if not result.success:
            failures.append(result.message)
    return seconds, replans, failures


def cpu_seconds(pid: int) -> float:
    """User and system CPU time of process ``pid`` so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def measured(counters: ArmCounters, arm_pid: int, run) -> tuple[tuple[int, int, float, float], object]:
    """``run()`` and, over it, the arm's (rejections, unanswered, CPU s, wall s); and what ``run`` returned."""
    rejected0, unanswered0 = counters.now()
    cpu0, t0 = cpu_seconds(arm_pid), time.monotonic()
    result = run()
    took, cpu = time.monotonic() - t0, cpu_seconds(arm_pid) - cpu0
    rejected1, unanswered1 = counters.now()
    return (rejected1 - rejected0, unanswered1 - unanswered0, cpu, took), result


def phase_flood(client: Client, seconds: float, arm_pid: int) -> None:
    """A flood of ``seconds`` s of rejected commands on the shared ``arm/move_command``
    from a separate process (``test/ros/flood_publisher.py``): its first third on the
    arm alone, then with goals one after another; goals on the quiet arm before it."""
    counters = ArmCounters(client)
    quiet = timed_goals(client, lambda: False, 4)
    flood = subprocess.Popen([sys.executable, str(ROOT / "test" / "ros" / "flood_publisher.py"),
                              f"{NS}/arm/move_command", "--seconds", str(seconds)],
                             stdout=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    try:
        if flood.stdout is None or flood.stdout.readline().strip() != "flooding":
            raise RuntimeError("the flood publisher did not start")
        alone, _ = measured(counters, arm_pid, lambda: time.sleep(seconds / 3))
        load = os.getloadavg()[0]
        busy, during = measured(counters, arm_pid, lambda: timed_goals(client, lambda: flood.poll() is None, 1))
        published = flood.stdout.read()
        flood.wait(30)
    finally:
        if flood.poll() is None:
            stop_process(flood)
    rate = re.search(r"(\d+)/s", published)
    print(f"flood of {seconds:g} s on arm/move_command from 50 commanders (load average {load:.1f}, "
          f"{os.getloadavg()[0]:.1f} after): the publisher sent {rate.group(1) if rate else '?'}/s")
    for name, (rejected, unanswered, cpu, took) in (("the arm alone", alone), ("while goals run", busy)):
        print(f"  {name}: handled {rejected / took:.0f}/s for {took:.0f} s ({rejected - unanswered} answered, "
              f"{unanswered} unanswered); the arm's CPU {cpu / took:.0%} of a core, "
              f"{cpu / max(rejected, 1) * 1e6:.0f} us per command", flush=True)
    for name, (times, replans, failed) in (("goals before the flood", quiet), ("goals during the flood", during)):
        print(f"  {name}: {len(times)}, {FLOOD_STEPS} steps each, p50 {percentile(times, 0.5):.2f} s, "
              f"max {max(times):.2f} s, {sum(replans)} replans, {len(failed)} failed"
              + (f" ({failed[0]})" if failed else ""), flush=True)


def report(name: str, counts: Counter, times: list[float], seconds: float) -> None:
    kinds = ", ".join(f"{k}: {v}" for k, v in sorted(counts.items()))
    print(f"{name:<34} {len(times):>6} {seconds:>7.1f} {percentile(times, 0.5):>8.2f} "
          f"{percentile(times, 0.99):>8.2f} {max(times):>8.2f}  {kinds}", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=10_000)
    ap.add_argument("--commands", type=int, default=10_000)
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--burst", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--flood-seconds", type=float, default=25.0, help="the flood phase (0: none)")
    ap.add_argument("--flood-only", action="store_true", help="only the flood phase")
    args = ap.parse_args()
    from domain_coordinator import domain_id
    from robot_pip_planner_interfaces.srv import PlanPath

    rng = random.Random(args.seed)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        common = ["--ros-args", "-r", f"__ns:={NS}"]
        arm = subprocess.Popen([str(Path(sys.executable).parent / "sim_arm_node"), *common,
                                "-p", "time_scale:=0.0"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        planner = subprocess.Popen([str(Path(sys.executable).parent / "planner_node"), *common],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL)
        client = Client("stress_client")
        try:
            ready(client.service(PlanPath, f"{NS}/robot_pip_planner/plan"))
            before = (rss_mb(planner.pid), rss_mb(arm.pid))
            print(f"stress of {NS}: strip arm, 9 links; load average {os.getloadavg()[0]:.1f} "
                  f"on {os.cpu_count()} CPUs")
            print(f"{'phase':<34} {'calls':>6} {'s':>7} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8}  answers")
            for name, run in () if args.flood_only else (
                    (f"PlanPath/GetPip, {IN_FLIGHT} in flight", lambda: phase_requests(client, args.requests, rng)),
                    ("MoveCommands, one at a time", lambda: phase_commands(client, args.commands, rng)),
                    (f"{args.clients} clients x {args.burst} plans at once",
                     lambda: phase_bursts(args.clients, args.burst, rng))):
                t0 = time.monotonic()
                counts, times = run()
                report(name, counts, times, time.monotonic() - t0)
            if args.flood_seconds > 0:
                phase_flood(client, args.flood_seconds, arm.pid)
            after = (rss_mb(planner.pid), rss_mb(arm.pid))
            alive = planner.poll() is None and arm.poll() is None
            print(f"RSS planner {before[0]:.1f} -> {after[0]:.1f} MB, sim arm {before[1]:.1f} -> "
                  f"{after[1]:.1f} MB; both nodes {'alive' if alive else 'NOT alive'}")
        finally:
            client.close()
            stop_process(planner)
            stop_process(arm)
    return 0 if alive else 1


if __name__ == "__main__":
    raise SystemExit(main())
