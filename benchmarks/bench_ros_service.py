"""Round-trip latency of the planner node's ``~/plan`` service, seen from a client process.

For each arm (quadrant, strip) and n = 10, 50, 200 links it starts ``planner_node`` as a
process, waits for it, makes a few warm-up calls and then ``--calls`` timed calls
(default 300) that cycle through random start/goal pairs, and prints per row the PIP
size, the mean plan size, the in-process planning time (the core alone, for
comparison) and the service's p50 / p99 / max round trip.  Target at n = 50:
p50 < 10 ms and p99 < 30 ms.

    .venv/bin/python benchmarks/bench_ros_service.py [--calls K] [--seed S]

It takes a free ROS_DOMAIN_ID from the domain coordinator and keeps DDS on this host.
"""
from __future__ import annotations

import argparse
import os
import random
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.planning.planner import plan  # noqa: E402

SIZES = (10, 50, 200)
ARMS = ("quadrant", "strip")
PAIRS = 25
WARMUP = 10
TARGET = {50: (10.0, 30.0)}  # n: (p50 ms, p99 ms)


def percentile(values: list[float], q: float) -> float:
    """The q-quantile (0..1) by linear interpolation."""
    s = sorted(values)
    k = (len(s) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def stop_process(proc: subprocess.Popen) -> None:
    """Terminate, wait, then kill."""
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def bench_one(node, executor, name: str, n: int, calls: int, rng: random.Random) -> dict:
    from robot_pip_planner_interfaces.srv import PlanPath

    arm = make_arm(name, n)
    pairs = [(arm.random_state(rng), arm.random_state(rng)) for _ in range(PAIRS)]
    core = []
    for a, b in pairs:
        t0 = time.perf_counter()
        plan(arm, a, b, "steps")
        core.append((time.perf_counter() - t0) * 1e3)
    mean_moves = statistics.mean(plan(arm, a, b).num_moves for a, b in pairs)
    ns = f"/bench_{name}_{n}"
    proc = subprocess.Popen(
        [str(Path(sys.executable).parent / "planner_node"), "--ros-args", "-r", f"__ns:={ns}",
         "-p", f"arm:={name}", "-p", f"links:={n}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    client = node.create_client(PlanPath, f"{ns}/robot_pip_planner/plan")
    try:
        if not client.wait_for_service(timeout_sec=30):
            raise RuntimeError(f"{ns}: the plan service did not appear")

        def call(a: str, b: str, timeout: float = 10.0):
            done = threading.Event()
            future = client.call_async(PlanPath.Request(start=a, goal=b, metric="steps"))
            future.add_done_callback(lambda _f: done.set())
            done.wait(timeout)
            return future.result()

        # Until the server has discovered this client its answers are lost: retry.
        deadline = time.monotonic() + 30
        while call(*pairs[0], timeout=2.0) is None:
            if time.monotonic() > deadline:
                raise RuntimeError(f"{ns}: no answer from the plan service")
        for k in range(WARMUP):
            call(*pairs[k % PAIRS])
        times = []
        for k in range(calls):
            a, b = pairs[k % PAIRS]
            t0 = time.perf_counter()
            response = call(a, b)
            times.append((time.perf_counter() - t0) * 1e3)
            if response is None or not response.success:
                raise RuntimeError(f"{ns}: call {k} failed: {response and response.message}")
    finally:
        node.destroy_client(client)
        stop_process(proc)
    return {"arm": name, "n": n, "pip": len(arm.pip), "moves": mean_moves,
            "core": statistics.median(core), "p50": percentile(times, 0.5),
            "p99": percentile(times, 0.99), "max": max(times), "calls": calls}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=300, help="timed calls per row (default 300, at least 200)")
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    if args.calls < 200:
        ap.error("--calls must be at least 200")
    from domain_coordinator import domain_id

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rng = random.Random(args.seed)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    failed = False
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        rclpy.init()
        node = rclpy.create_node("bench_ros_service")
        # The executor spins in its own thread and calls wait on an event: rclpy 7.1's
        # spin_until_future_complete leaks a few tasks per call, so every call made
        # that way is slower than the one before.
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        print(f"~/plan round trip, {args.calls} calls per row, metric steps, ROS_DOMAIN_ID {did}")
        print(f"{'arm':<9} {'n':>4} {'|P|':>6} {'moves':>7} {'core ms':>8} "
              f"{'p50 ms':>8} {'p99 ms':>8} {'max ms':>8}  target")
        try:
            for name in ARMS:
                for n in SIZES:
                    r = bench_one(node, executor, name, n, args.calls, rng)
                    target = ""
                    if n in TARGET:
                        p50, p99 = TARGET[n]
                        ok = r["p50"] < p50 and r["p99"] < p99
                        failed |= not ok
                        target = f"p50<{p50:g} p99<{p99:g}: {'ok' if ok else 'MISSED'}"
                    print(f"{r['arm']:<9} {r['n']:>4} {r['pip']:>6} {r['moves']:>7.1f} {r['core']:>8.2f} "
                          f"{r['p50']:>8.2f} {r['p99']:>8.2f} {r['max']:>8.2f}  {target}", flush=True)
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(timeout=2.0)
            node.destroy_node()
            rclpy.try_shutdown()
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
