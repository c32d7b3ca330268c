"""Big plans against what writing them down costs, peak memory, growth, CLI start-up.

Every row plans ``home`` -> a far state (:mod:`far_states`) in a fresh process (so its
peak RSS is its own) and reports: the planning CPU time (the PIP built beforehand, as
the planner node holds it), the *tuple floor* (building as many move tuples in a Python
loop, measured in the same process), the time to write the plan's moves as JSON
(``Plan.iter_json(states=False)``), the peak RSS and its growth while planning.  Then,
for the same arm and metric at n = 16, the plan against a breadth-first search on the
explicit networkx state graph (single moves for ``moves``, cube steps for ``steps``);
the growth exponent of the planning time fitted over n = 100, 300, 1000, 2000; the
tunnel arm w = 3, n = 23 in-process (median over random pairs); and the whole-process
time of ``robot-pip-planner plan`` against ``python -c "import numpy"``, interleaved.

Run:  .venv/bin/python benchmarks/bench_big_plans.py [--quick]
"""
from __future__ import annotations

import argparse
import json
import math
import random
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from far_states import far_state  # noqa: E402

#: (label, arm, n, width, metric, goal: seconds, MB of peak RSS, ratio to the tuple floor)
ROWS = [
    ("QR_1000 fewest moves", "quadrant", 1000, None, "moves", (None, 300, 5.0)),
    ("QR_2000 fewest moves", "quadrant", 2000, None, "moves", (10.0, 1000, None)),
    ("QR_2000 fewest steps", "quadrant", 2000, None, "steps", (5.0, 1000, None)),
    ("tunnel w=3 n=1000 fewest steps", "tunnel", 1000, 3, "steps", (1.0, None, None)),
    ("tunnel w=2 n=2000 fewest moves", "tunnel", 2000, 2, "moves", (10.0, 1000, None)),
]
GROWTH_N = (100, 300, 1000, 2000)
BFS_N = 16


def _rss_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return math.nan


def child(name: str, n: int, width: int | None, metric: str) -> dict:
    """One plan in this process: times, floor, RSS (printed as JSON by ``--child``)."""
    from robot_pip_planner.models.arms import make_arm
    from robot_pip_planner.planning.planner import plan

    arm = make_arm(name, n, width)
    t0 = time.process_time()
    arm.pip  # noqa: B018 - built once, as the planner node does
    pip_s = time.process_time() - t0
    goal = far_state(name, n, width)
    before = _rss_mb()
    t0 = time.process_time()
    p = plan(arm, "home", goal, metric)
    plan_s = time.process_time() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t0 = time.process_time()
    for _piece in p.iter_json(states=False):
        pass
    json_s = time.process_time() - t0
    t0 = time.process_time()
    floor = []
    for i in range(p.num_moves):  # the floor: one move tuple per move, in a Python loop
        k = i % n + 1
        floor.append(((k, k + 1), "EN", "NE"))
    floor_s = time.process_time() - t0
    return {"moves": p.num_moves, "steps": p.num_steps, "pip_s": pip_s, "plan_s": plan_s, "json_s": json_s,
            "floor_s": floor_s, "rss_mb": peak, "grew_mb": peak - before}


def bfs_child(name: str, n: int, width: int | None, metric: str) -> dict:
    """The plan and a networkx BFS on the explicit state graph, home -> far state."""
    import networkx as nx
    from bench_plan import bfs_steps

    from robot_pip_planner.models.arms import make_arm
    from robot_pip_planner.paper.stategraph import state_graph
    from robot_pip_planner.planning.planner import plan

    arm = make_arm(name, n, width)
    goal = far_state(name, n, width)
    g = state_graph(arm, max_states=10**6)
    plan(arm, "home", goal, metric)
    t0 = time.process_time()
    p = plan(arm, "home", goal, metric)
    plan_s = time.process_time() - t0
    t0 = time.process_time()
    if metric == "moves":
        d = nx.shortest_path_length(g, arm.home, goal)
        assert d == p.num_moves
    else:
        assert bfs_steps(arm, g, arm.home, goal) == p.num_steps
    return {"states": g.number_of_nodes(), "plan_s": plan_s, "bfs_s": time.process_time() - t0}


def run_child(flag: str, name: str, n: int, width: int | None, metric: str) -> dict:
    out = subprocess.run([sys.executable, __file__, flag, name, str(n), str(width or 0), metric],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def exponent(ns, ts) -> float:
    """Slope of log t against log n (least squares)."""
    xs, ys = [math.log(x) for x in ns], [math.log(max(t, 1e-9)) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum((x - mx) ** 2 for x in xs)


def verdict(goal, r: dict) -> str:
    sec, mb, ratio = goal
    parts = []
    if sec is not None:
        parts.append(f"< {sec:g} s: {'met' if r['plan_s'] < sec else 'NOT met'}")
    if mb is not None:
        parts.append(f"<= {mb} MB: {'met' if r['rss_mb'] <= mb else 'NOT met'}")
    if ratio is not None:
        parts.append(f"<= {ratio:g}x floor: {'met' if r['plan_s'] <= ratio * r['floor_s'] else 'NOT met'}")
    return "; ".join(parts)


def headline(quick: bool) -> dict:
    print("| plan | \\|B\\| | steps | plan s (CPU) | tuple floor s | plan / floor | JSON of the moves s "
          "| peak RSS MB (+ while planning) | at n = 16: plan ms, BFS ms, BFS / plan | goal |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|---|")
    done = {}
    for label, name, n, width, metric, goal in ROWS:
        if quick:
            n = n // 10
        r = run_child("--child", name, n, width, metric)
        done[name, n, width, metric] = r
        b = run_child("--bfs", name, 10 if quick else BFS_N, width, metric)
        bfs = f"{1e3 * b['plan_s']:.2f}, {1e3 * b['bfs_s']:.0f}, {b['bfs_s'] / b['plan_s']:.0f}x"
        print(f"| {label} | {r['moves']:,} | {r['steps']:,} | {r['plan_s']:.2f} | {r['floor_s']:.2f} "
              f"| {r['plan_s'] / r['floor_s']:.1f}x | {r['json_s']:.2f} | {r['rss_mb']:.0f} (+{r['grew_mb']:.0f}) "
              f"| {bfs} | {verdict(goal, r)} |", flush=True)
    return done


def growth(quick: bool, done: dict) -> None:
    sizes = GROWTH_N[:2] if quick else GROWTH_N
    print(f"\ngrowth exponent of the planning CPU time, fitted over n = {', '.join(map(str, sizes))}")
    print("| plan | " + " | ".join(f"n = {n} s" for n in sizes) + " | exponent of time | exponent of \\|B\\| |")
    print("|---|" + "---:|" * (len(sizes) + 2))
    kinds = {(name, width, metric): label for label, name, _n, width, metric, _goal in ROWS}
    for (name, width, metric), label in kinds.items():
        rs = [done.get((name, n, width, metric)) or run_child("--child", name, n, width, metric) for n in sizes]
        kind = label.split(" ", 1)[0].split("_")[0] + (f" w={width}" if width else "") + f", {metric}"
        print(f"| {kind} | " + " | ".join(f"{r['plan_s']:.3f}" for r in rs)
              + f" | {exponent(sizes, [r['plan_s'] for r in rs]):.2f} | {exponent(sizes, [r['moves'] for r in rs]):.2f} |",
              flush=True)


def small_tunnel() -> None:
    from robot_pip_planner.models.arms import make_arm
    from robot_pip_planner.planning.planner import plan

    arm = make_arm("tunnel", 23, 3)
    rng = random.Random(23)
    pairs = [("home", far_state("tunnel", 23, 3))] + [(arm.random_state(rng), arm.random_state(rng))
                                                       for _ in range(20)]
    plan(arm, *pairs[0])
    times = []
    for a, b in pairs:
        t0 = time.perf_counter()
        plan(arm, a, b, "steps")
        times.append(time.perf_counter() - t0)
    print(f"\ntunnel w=3 n=23, in-process plan (steps), 21 pairs: median {1e3 * statistics.median(times):.2f} ms, "
          f"max {1e3 * max(times):.2f} ms (goal < 20 ms: {'met' if max(times) < 0.02 else 'NOT met'})")


def startup(repeat: int = 7) -> None:
    bin_dir = Path(sys.executable).parent
    cli = [str(bin_dir / "robot-pip-planner"), "plan", "--arm", "quadrant", "--links", "9",
           "--goal", "NNNENNNEN", "--metric", "steps"]
    numpy = [sys.executable, "-c", "import numpy"]
    took = {"cli": [], "numpy": []}
    for _ in range(repeat):
        for key, argv in (("cli", cli), ("numpy", numpy)):
            t0 = time.perf_counter()
            subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
            took[key].append(time.perf_counter() - t0)
    c, n = statistics.median(took["cli"]), statistics.median(took["numpy"])
    print(f"\nwhole process, median of {repeat}, interleaved: `robot-pip-planner plan` (9 links, steps) "
          f"{1e3 * c:.0f} ms, `python -c \"import numpy\"` {1e3 * n:.0f} ms: {c / n:.2f}x "
          f"(goal <= 2x: {'met' if c <= 2 * n else 'NOT met'})")


def main() -> None:
    if len(sys.argv) == 6 and sys.argv[1] in ("--child", "--bfs"):
        fn = child if sys.argv[1] == "--child" else bfs_child
        print(json.dumps(fn(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]) or None, sys.argv[5])))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n / 10 and BFS at n = 10")
    args = ap.parse_args()
    done = headline(args.quick)
    growth(args.quick, done)
    small_tunnel()
    startup()


if __name__ == "__main__":
    main()
