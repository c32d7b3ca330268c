"""Plan latency with the PIP against breadth-first search on the explicit state graph.

For each arm and n (the quadrant, the strip, and the arm in a tunnel of width 2 and 3):
the median time of ``plan(..., metric="steps")`` between random
states (the PIP is built once, as a planner node holds it), and, where the explicit
networkx state graph fits, the median time of a BFS over cube steps (simultaneous
commuting moves) between the same states, with the graph built beforehand.

Run:  .venv/bin/python benchmarks/bench_plan.py [--quick] [--bfs-max N]
"""
from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections import deque
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.paper.stategraph import state_graph
from robot_pip_planner.planning.planner import plan


def cube_neighbours(arm, graph, v: str) -> list[str]:
    """Far corners of every cube at ``v``: sets of pairwise commuting moves (graph edges)."""
    moves = [graph.edges[v, u]["move"] for u in graph[v]]
    moves = [m if "".join(v[i - 1] for i in m.links) == m.from_dirs else m.inverse() for m in moves]
    ok = {}
    for i, a in enumerate(moves):
        for b in moves[i + 1 :]:
            try:
                arm.apply(v, [a, b])
                ok[a, b] = ok[b, a] = True
            except ValueError:
                pass
    out = []

    def grow(chosen: list, start: int) -> None:
        for j in range(start, len(moves)):
            if all((moves[j], c) in ok for c in chosen):
                nxt = chosen + [moves[j]]
                out.append(arm.advance(v, nxt))
                grow(nxt, j + 1)

    grow([], 0)
    return out


def bfs_steps(arm, graph, a: str, b: str) -> int:
    dist = {a: 0}
    queue = deque([a])
    while queue:
        v = queue.popleft()
        if v == b:
            return dist[v]
        for u in cube_neighbours(arm, graph, v):
            if u not in dist:
                dist[u] = dist[v] + 1
                queue.append(u)
    raise RuntimeError("unreachable")


def median_ms(fn, pairs) -> float:
    times = []
    for a, b in pairs:
        t0 = time.perf_counter()
        fn(a, b)
        times.append(time.perf_counter() - t0)
    return 1000 * statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes only")
    ap.add_argument("--bfs-max", type=int, default=None, help="largest n searched by BFS (default 16, quick 12)")
    args = ap.parse_args()
    rng = random.Random(2026)
    sizes = [10, 16, 100] if args.quick else [10, 16, 100, 1000, 2000]
    bfs_max = args.bfs_max if args.bfs_max is not None else 12 if args.quick else 16
    print(f"{'arm':<9} {'n':>5} {'|P|':>8} {'build s':>8} {'PIP ms':>9} {'BFS ms':>10} {'BFS/PIP':>9}  (median)")
    for name in ("quadrant", "strip"):
        for n in sizes:
            arm = make_arm(name, n)
            t0 = time.perf_counter()
            arm.pip  # noqa: B018 - built once, as the planner node does
            build = time.perf_counter() - t0
            pairs = [(arm.random_state(rng), arm.random_state(rng)) for _ in range(21)]
            pip_ms = median_ms(lambda a, b, arm=arm: plan(arm, a, b, "steps"), pairs)
            bfs = ratio = ""
            if n <= bfs_max:
                graph = state_graph(arm)
                few = pairs[:5]
                for a, b in few:
                    assert bfs_steps(arm, graph, a, b) == plan(arm, a, b).num_steps
                b_ms = median_ms(lambda a, b, arm=arm, graph=graph: bfs_steps(arm, graph, a, b), few)
                bfs, ratio = f"{b_ms:10.1f}", f"{b_ms / pip_ms:8.0f}x"
            print(f"{name:<9} {n:>5} {len(arm.pip):>8} {build:8.2f} {pip_ms:9.3f} {bfs:>10} {ratio:>9}", flush=True)
    for w in (2, 3):  # the arm in a tunnel: its coral PIP is exponential, built lazily
        for n in ([10, 100] if args.quick else [10, 16, 100, 300]):
            arm = make_arm("tunnel", n, w)
            t0 = time.perf_counter()
            size = arm.pip.size
            build = time.perf_counter() - t0
            pairs = [(arm.random_state(rng), arm.random_state(rng)) for _ in range(21)]
            pip_ms = median_ms(lambda a, b, arm=arm: plan(arm, a, b, "steps"), pairs)
            print(f"{'tunnel w=' + str(w):<9} {n:>5} {size:>8.3g} {build:8.2f} {pip_ms:9.3f}", flush=True)


if __name__ == "__main__":
    main()
