"""Round-trip latency of the planner node's ``~/plan`` service, seen from a client process.

For each arm (quadrant, strip) and n = 10, 50, 200 links it starts ``planner_node`` as a
process, waits for it, makes a few warm-up calls and then ``--calls`` timed calls
(default 300) that cycle through random start/goal pairs, and prints per row the PIP
size, the mean plan size, the in-process planning time (the core alone, for
comparison) and the service's p50 / p99 / max round trip, then the p50 / p99 with 4 concurrent clients (4
threads, one client each, ``--calls`` calls in all).  Target at n = 50: p50 < 10 ms and
p99 < 30 ms (one client).  Last, for the default ``max_response_mb`` (64), the largest n
whose plan home -> a far state (``benchmarks/far_states.py``) fits, per arm and metric.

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
sys.path.insert(0, str(Path(__file__).resolve().parent))

from far_states import far_state

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan

SIZES = (10, 50, 200)
ARMS = ("quadrant", "strip")
PAIRS = 25
WARMUP = 10
CONCURRENT = 4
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
    clients = [node.create_client(PlanPath, f"{ns}/robot_pip_planner/plan") for _ in range(CONCURRENT)]
    client = clients[0]
    try:
        if not client.wait_for_service(timeout_sec=30):
            raise RuntimeError(f"{ns}: the plan service did not appear")

        def call(a: str, b: str, timeout: float = 10.0, via=client):
            done = threading.Event()
            future = via.call_async(PlanPath.Request(start=a, goal=b, metric="steps"))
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
        together = concurrent_times(clients, pairs, calls, call)
    finally:
        for c in clients:
            node.destroy_client(c)
        stop_process(proc)
    return {"arm": name, "n": n, "pip": len(arm.pip), "moves": mean_moves,
            "core": statistics.median(core), "p50": percentile(times, 0.5),
            "p99": percentile(times, 0.99), "max": max(times), "calls": calls,
            "p50_4": percentile(together, 0.5), "p99_4": percentile(together, 0.99)}


def concurrent_times(clients, pairs, calls: int, call) -> list[float]:
    """Round trips (ms) of ``calls`` calls made by one thread per client at once."""
    for via in clients[1:]:  # each new client must be discovered before it is answered
        deadline = time.monotonic() + 30
        while call(*pairs[0], timeout=2.0, via=via) is None:
            if time.monotonic() > deadline:
                raise RuntimeError("no answer to a new client")
    times: list[float] = []
    errors: list[str] = []

    def worker(j: int, via) -> None:
        for k in range(j, calls, len(clients)):
            t0 = time.perf_counter()
            response = call(*pairs[k % PAIRS], via=via)
            times.append((time.perf_counter() - t0) * 1e3)
            if response is None or not response.success:
                errors.append(f"call {k}: {response and response.message}")

    threads = [threading.Thread(target=worker, args=(j, via)) for j, via in enumerate(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise RuntimeError(f"{len(errors)} concurrent calls failed, first {errors[0]}")
    return times


def largest_fitting(max_mb: float) -> None:
    """The largest n whose plan home -> far state has a PlanPath response of at most ``max_mb``."""
    from robot_pip_planner.ros.conversions import response_bytes

    print(f"\nlargest plans (home -> far state) whose PlanPath response fits max_response_mb = {max_mb:g}")
    print(f"{'arm':<14} {'metric':<7} {'n':>5} {'moves':>9} {'steps':>6} {'MB':>6}")
    for name, width in (("quadrant", None), ("strip", None), ("tunnel", 2), ("tunnel", 3)):
        for metric in ("moves", "steps"):
            def size(n: int, name: str = name, width: int | None = width, metric: str = metric):
                arm = make_arm(name, n, width)
                p = plan(arm, "home", far_state(name, n, width), metric)
                return response_bytes(p, "joint", arm), p

            lo, hi = 1, 2000  # response sizes grow with n: bisect for the last that fits
            if size(hi)[0] <= max_mb * 1e6:
                lo = hi
            while lo < hi:
                mid = (lo + hi + 1) // 2
                lo, hi = (mid, hi) if size(mid)[0] <= max_mb * 1e6 else (lo, mid - 1)
            b, p = size(lo)
            label = name + (f" w={width}" if width else "")
            print(f"{label:<14} {metric:<7} {lo:>5} {p.num_moves:>9} {len(p.steps):>6} {b / 1e6:>6.1f}", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=300, help="timed calls per row (default 300, at least 200)")
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    if args.calls < 200:
        ap.error("--calls must be at least 200")
    import rclpy
    from domain_coordinator import domain_id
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
              f"{'p50 ms':>8} {'p99 ms':>8} {'max ms':>8} {'4: p50':>8} {'4: p99':>8}  target")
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
                          f"{r['p50']:>8.2f} {r['p99']:>8.2f} {r['max']:>8.2f} {r['p50_4']:>8.2f} "
                          f"{r['p99_4']:>8.2f}  {target}", flush=True)
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(timeout=2.0)
            node.destroy_node()
            rclpy.try_shutdown()
    from robot_pip_planner.ros.conversions import DEFAULT_MAX_RESPONSE_MB

    largest_fitting(DEFAULT_MAX_RESPONSE_MB)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
