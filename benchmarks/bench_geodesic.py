"""Benchmark of the exact CAT(0) geodesic solver (robot_pip_planner.planning.geodesic).

For |B| = 10, 50 and 200 it solves random posets of three kinds and the interval
posets of real plans of both arms (random start and goal states), and prints per
row the number of instances, the mean number of cover relations, the median and
worst solve time, and the worst certified relative gap (length - lower bound) /
length.  Targets: |B| = 50 in under 1 s, |B| = 200 in under 10 s, gap <= 1e-9.

    .venv/bin/python benchmarks/bench_geodesic.py [--repeat K] [--seed S]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.planning.geodesic import geodesic, hasse_covers  # noqa: E402
from robot_pip_planner.poset.intervals import interval  # noqa: E402

SIZES = (10, 50, 200)
TARGET_SECONDS = {50: 1.0, 200: 10.0}

Instance = tuple[int, list[tuple[int, int]]]


def random_dag(n: int, degree: float, rng: np.random.Generator) -> Instance:
    """Random order: i < j kept with probability degree / n in a random labelling."""
    perm = rng.permutation(n)
    p = min(1.0, degree / n)
    return n, [(int(perm[i]), int(perm[j])) for i in range(n) for j in range(i + 1, n) if rng.random() < p]


def random_2d_order(n: int, rng: np.random.Generator) -> Instance:
    """Intersection of two random linear orders (a random 2-dimensional poset)."""
    a, b = rng.permutation(n), rng.permutation(n)
    return n, [(i, j) for i in range(n) for j in range(n) if a[i] < a[j] and b[i] < b[j]]


def arm_intervals(name: str, size: int, count: int, rng: np.random.Generator) -> Iterator[Instance]:
    """Interval posets B of plans of ``name`` between random states with |B| near ``size``."""
    found = 0
    links = 4
    tries = 0
    while found < count and tries < 20000:
        tries += 1
        arm = make_arm(name, links)
        pip = arm.pip
        states = [_random_state(arm, rng) for _ in range(2)]
        ia, ib = (arm.ideal(w) for w in states)
        if len(ia ^ ib) < 0.8 * size:
            links = min(links + 1, 200)
            continue
        if len(ia ^ ib) > 1.25 * size:
            links = max(links - 1, 2)
            continue
        iv = interval(pip, ia, ib)
        found += 1
        yield len(iv), iv.positional_covers()


def _random_state(arm, rng: np.random.Generator) -> str:
    """A random legal state from a random label (set of vertical links)."""
    while True:
        p = float(rng.uniform(0.1, 0.6))
        pos = [i for i in range(1, arm.links + 1) if rng.random() < p]
        if arm.name == "strip":  # vertical links never touch in the strip
            pos = [q for k, q in enumerate(pos) if k == 0 or q != pos[k - 1] + 1]
            pos = [q for k, q in enumerate(pos) if k == 0 or q - pos[k - 1] > 1]
        try:
            return arm.from_vertical(pos)
        except ValueError:
            continue


def families(size: int, repeat: int, rng: np.random.Generator) -> list[tuple[str, Callable[[], Iterator[Instance]]]]:
    return [
        ("random order, degree 3", lambda: (random_dag(size, 3.0, rng) for _ in range(repeat))),
        ("random order, p = 0.1", lambda: (random_dag(size, 0.1 * size, rng) for _ in range(repeat))),
        ("random 2-dim order", lambda: (random_2d_order(size, rng) for _ in range(repeat))),
        ("quadrant arm plans", lambda: arm_intervals("quadrant", size, repeat, rng)),
        ("strip arm plans", lambda: arm_intervals("strip", size, repeat, rng)),
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="instances per row (default: 5)")
    ap.add_argument("--seed", type=int, default=2024)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    geodesic(3, [(0, 2)])  # warm up imports
    header = f"{'poset':<24} {'|B|':>5} {'inst':>4} {'covers':>7} {'median s':>9} {'max s':>8} {'max rel gap':>11}"
    print(header)
    print("-" * len(header))
    ok = True
    for size in SIZES:
        for label, make in families(size, args.repeat, rng):
            times, gaps, covers, sizes = [], [], [], []
            for n, rel in make():
                covers.append(len(hasse_covers(n, rel)[0]))
                sizes.append(n)
                t0 = time.perf_counter()
                g = geodesic(n, rel)
                times.append(time.perf_counter() - t0)
                gaps.append(g.relative_gap)
            if not times:
                continue
            size_txt = f"{size}" if len(set(sizes)) == 1 else f"~{round(statistics.mean(sizes))}"
            print(f"{label:<24} {size_txt:>5} {len(times):>4} {statistics.mean(covers):>7.0f} "
                  f"{statistics.median(times):>9.3f} {max(times):>8.3f} {max(gaps):>11.1e}")
            limit = TARGET_SECONDS.get(size)
            if (limit is not None and max(times) > limit) or max(gaps) > 1e-9:
                ok = False
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
