"""A slow plan does not block the planner: latency of small plans while a multi-second one runs.

Starts ``planner_node`` for a strip arm of ``--links`` links (default 800) and two
clients, each a process of its own.  The slow client asks ``~/plan`` for
home -> {1,3,5,...} (every other link vertical: about n²/4 moves, several seconds to plan
and send); the fast client meanwhile asks for plans between random states of the last 9
links (exactly the plans of the strip arm SR_9, |P| = 25).  It prints the slow plans'
round trips and the fast plans' p50 / p99 / max, measured only while a slow plan was in
flight, next to the same figures with the planner otherwise idle.  Target: p99 < 50 ms.

    .venv/bin/python benchmarks/bench_responsive.py [--links N] [--calls K] [--seed S]

It takes a free ROS_DOMAIN_ID from the domain coordinator and keeps DDS on this host.
"""
from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.bench_ros_service import percentile, stop_process
from robot_pip_planner.models.arms import make_arm

TARGET_P99_MS = 50.0
SLOW_PLANS = 2
TAIL = 9


class Caller:
    """A client node of its own, spun in a thread, calling one service synchronously."""

    def __init__(self, name: str, service: str) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from robot_pip_planner_interfaces.srv import PlanPath

        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.client = self.node.create_client(PlanPath, service)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()
        self.request = PlanPath.Request

    def call(self, start: str, goal: str, timeout: float = 120.0):
        done = threading.Event()
        future = self.client.call_async(self.request(start=start, goal=goal))
        future.add_done_callback(lambda _f: done.set())
        done.wait(timeout)
        return future.result()

    def ready(self, start: str, goal: str) -> None:
        if not self.client.wait_for_service(timeout_sec=30):
            raise RuntimeError("the plan service did not appear")
        deadline = time.monotonic() + 30
        while self.call(start, goal, timeout=2.0) is None:  # lost until discovered
            if time.monotonic() > deadline:
                raise RuntimeError("no answer from the plan service")

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.context.try_shutdown()


def tail_states(n: int, count: int, rng: random.Random) -> list[tuple[str, str]]:
    """Random start/goal pairs of the strip arm of n links that differ only in its last
    9 links (the first n-9 face E): plans of SR_9."""
    small = make_arm("strip", TAIL)
    prefix = "E" * (n - TAIL)
    return [(prefix + small.random_state(rng), prefix + small.random_state(rng))
            for _ in range(count)]


def fast_latencies(caller: Caller, pairs, calls: int, in_flight=lambda: True,
                   enough=lambda: True) -> list[float]:
    """Time at least ``calls`` fast plans, only those made entirely while
    ``in_flight()``, and go on until ``enough()``."""
    times: list[float] = []
    k = 0
    while len(times) < calls or not enough():
        a, b = pairs[k % len(pairs)]
        k += 1
        before = in_flight()
        t0 = time.perf_counter()
        response = caller.call(a, b, timeout=30)
        elapsed = (time.perf_counter() - t0) * 1e3
        if response is None or not response.success:
            raise RuntimeError(f"fast plan failed: {response and response.message}")
        if before and in_flight():
            times.append(elapsed)
    return times


def slow_client(service: str, links: int) -> int:
    """The slow client (a process of its own, so that receiving its large answers does not
    compete with the fast client): plans until killed, printing ``start`` and
    ``end SECONDS`` around every call."""
    caller = Caller("bench_slow", service)
    goal = slow_goal(links)
    caller.ready("home", "home")
    while True:
        print("start", flush=True)
        t0 = time.perf_counter()
        response = caller.call("home", goal)
        print(f"end {time.perf_counter() - t0:.3f}", flush=True)
        if response is None or not response.success:
            print(f"failed {response and response.message}", flush=True)
            return 1
        time.sleep(0.2)  # a gap, so that the fast client sees the start of one too


def slow_goal(links: int) -> str:
    """Every other link vertical."""
    return "{" + ",".join(str(i) for i in range(1, links + 1, 2)) + "}"


def follow(proc: subprocess.Popen, busy: threading.Event, times: list[float]) -> None:
    """Track the slow client's calls from its output."""
    for line in proc.stdout:
        if line.startswith("start"):
            busy.set()
        elif line.startswith("end"):
            busy.clear()
            times.append(float(line.split()[1]))
        elif line.startswith("failed"):
            print(f"slow client: {line.strip()}", file=sys.stderr)


def start(argv: list[str], **kwargs) -> subprocess.Popen:
    return subprocess.Popen(argv, stdin=subprocess.DEVNULL, **kwargs)


def run(links: int, calls: int, seed: int) -> bool:
    rng = random.Random(seed)
    ns = f"/bench_responsive_{os.getpid()}"
    service = f"{ns}/robot_pip_planner/plan"
    planner = start([str(Path(sys.executable).parent / "planner_node"), "--ros-args",
                     "-r", f"__ns:={ns}", "-p", "arm:=strip", "-p", f"links:={links}"],
                    stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    pairs = tail_states(links, 50, rng)
    fast = Caller("bench_fast", service)
    slow = None
    busy = threading.Event()
    slow_times: list[float] = []
    try:
        fast.ready(*pairs[0])
        idle = fast_latencies(fast, pairs, calls)
        slow = start([sys.executable, __file__, "--slow-client", service, "--links", str(links)],
                     stdout=subprocess.PIPE, text=True)
        threading.Thread(target=follow, args=(slow, busy, slow_times), daemon=True).start()
        # at least two slow plans from start to end (answer received) are covered
        during = fast_latencies(fast, pairs, calls, in_flight=busy.is_set,
                                enough=lambda: len(slow_times) >= SLOW_PLANS)
    finally:
        fast.close()
        for proc in (slow, planner):
            if proc is not None:
                stop_process(proc)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"slow plan: strip arm of {links} links, home -> {{1,3,5,...}} "
          f"({len(range(1, links + 1, 2))} vertical links); {len(slow_times)} round trips"
          + (f" of {min(slow_times):.2f} to {max(slow_times):.2f} s" if slow_times else ""))
    print(f"{'fast plans (SR_9)':<28} {'calls':>6} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8}")
    for label, t in (("planner otherwise idle", idle), ("while a slow plan runs", during)):
        print(f"{label:<28} {len(t):>6} {percentile(t, 0.5):>8.2f} {percentile(t, 0.99):>8.2f} "
              f"{max(t):>8.2f}")
    ok = percentile(during, 0.99) < TARGET_P99_MS
    print(f"target p99 < {TARGET_P99_MS:g} ms while a slow plan runs: {'ok' if ok else 'MISSED'}")
    return ok


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--links", type=int, default=800, help="links of the strip arm (default 800)")
    ap.add_argument("--calls", type=int, default=300, help="timed fast calls per row (default 300)")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--slow-client", metavar="SERVICE", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.slow_client:
        return slow_client(args.slow_client, args.links)
    from domain_coordinator import domain_id

    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        return 0 if run(args.links, args.calls, args.seed) else 1


if __name__ == "__main__":
    raise SystemExit(main())
