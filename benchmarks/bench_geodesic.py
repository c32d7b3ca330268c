"""Benchmark of the exact CAT(0) geodesic solver against Clarabel on the same program.

For |B| from 1 000 to 100 000 it solves, side by side in one run, the program
``min sum 1/w_e  s.t.  s_e >= 0, s_e + w_e <= 1, s_e + w_e <= s_f (e <. f)`` with
robot_pip_planner's solver (``geodesic``: interior point, polish, dual certificate)
and with Clarabel, an interior-point conic solver, through cvxpy (default
tolerances, ``time_limit`` per solve), on four families:

* ``QR_n home -> all N``: the interval of the quadrant arm's plan from home to every
  link N (n(n+1)/2 elements: QR_100 has 5 050, QR_200 20 100, QR_447 100 128);
* ``strip plans``: the strip arm from home to the vertical links {1, 4, 7, ...};
* ``random order``: relations i < j of a random labelling, each with probability 3/n;
* ``random 2-dim order``: the intersection of two random linear orders (covers only).

Per row: the covers, our time (everything from the covers to the certified geodesic),
our certified relative gap (length - lower bound) / length, Clarabel's solve time
(and cvxpy's total), its status, its length's relative error against our certified
length, its worst constraint violation, and the ratio of the times.  The load average
is printed before and after.  Benchmark-only dependencies: ``benchmarks/requirements.txt``.

    .venv/bin/python benchmarks/bench_geodesic.py [--sizes 1000,5000,20000,100000]
        [--families qr,strip,random,2d] [--clarabel-seconds 120] [--no-clarabel] [--seed S]
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.geodesic import geodesic
from robot_pip_planner.planning.planner import plan_interval

Instance = tuple[int, np.ndarray]  # elements, (k, 2) covers

#: The goals: |B| = 20 000 in at most 2 s, 100 000 in at most 15 s, faster than Clarabel from 5 000.
TARGET_SECONDS = {20_000: 2.0, 100_000: 15.0}


def _arm_interval(name: str, links: int, goal: str) -> Instance:
    _, _, iv = plan_interval(make_arm(name, links), "home", goal)
    owners = np.repeat(np.arange(len(iv), dtype=np.int64), np.diff(iv.low_ptr))
    return len(iv), np.stack([np.asarray(iv.low, dtype=np.int64), owners], axis=1)


def quadrant_plan(size: int, rng: np.random.Generator) -> Instance:
    """QR_n home -> every link N, with n(n+1)/2 closest to ``size``."""
    n = max(2, round((math.sqrt(8 * size + 1) - 1) / 2))
    return _arm_interval("quadrant", n, "N" * n)


def strip_plan(size: int, rng: np.random.Generator) -> Instance:
    """The strip arm from home to the vertical links 1, 4, 7, ... (|B| about n^2 / 6)."""
    n = max(4, round(math.sqrt(6 * size)))
    return _arm_interval("strip", n, "{" + ",".join(map(str, range(1, n + 1, 3))) + "}")


def random_order(size: int, rng: np.random.Generator) -> Instance:
    """Relations i < j of a random labelling, each kept with probability 3 / n."""
    n = size
    k = rng.binomial(n * (n - 1) // 2, min(1.0, 3.0 / n))
    i, j = rng.integers(0, n, k), rng.integers(0, n, k)
    keep = i != j
    lo, hi = np.minimum(i, j)[keep], np.maximum(i, j)[keep]
    perm = rng.permutation(n)
    return n, np.unique(np.stack([perm[lo], perm[hi]], axis=1), axis=0)


def random_2d_order(size: int, rng: np.random.Generator) -> Instance:
    """The covers of the intersection of two random linear orders: ``i <. j`` when ``j``
    is above ``i`` in both and no element lies between them in both."""
    n = size
    b = rng.permutation(n)  # element at position p of the first order has rank b[p] in the second
    pairs: list[np.ndarray] = []
    for p in range(n - 1):
        later = np.arange(p + 1, n)
        above = later[b[later] > b[p]]
        if not len(above):
            continue
        run = np.minimum.accumulate(b[above])
        new = np.concatenate([[True], run[1:] < run[:-1]])  # a new lowest rank: nothing between
        pairs.append(np.stack([np.full(int(new.sum()), p), above[new]], axis=1))
    return n, np.concatenate(pairs) if pairs else np.zeros((0, 2), dtype=np.int64)


FAMILIES: dict[str, tuple[str, Callable[[int, np.random.Generator], Instance]]] = {
    "qr": ("QR_n home -> all N", quadrant_plan),
    "strip": ("strip plans", strip_plan),
    "random": ("random order, 3/n", random_order),
    "2d": ("random 2-dim order", random_2d_order),
}


def ours(n: int, covers: np.ndarray) -> tuple[float, float, float]:
    """Seconds, certified length and certified relative gap of our solver."""
    t0 = time.perf_counter()
    g = geodesic(n, covers)
    return time.perf_counter() - t0, g.length, g.relative_gap


def clarabel(n: int, covers: np.ndarray, seconds: float) -> tuple[float, float, str, float, float]:
    """Clarabel's solve time, cvxpy's total time, status, length and worst violation."""
    import cvxpy as cp

    t0 = time.perf_counter()
    s, t = cp.Variable(n), cp.Variable(n)
    a, b = covers[:, 0], covers[:, 1]
    prob = cp.Problem(cp.Minimize(cp.sum(cp.inv_pos(t - s))), [s >= 0, t <= 1, t[a] <= s[b]])
    try:
        prob.solve(solver="CLARABEL", time_limit=seconds)
    except cp.error.SolverError as exc:
        return math.nan, time.perf_counter() - t0, f"error: {str(exc)[:30]}", math.nan, math.nan
    total = time.perf_counter() - t0
    if s.value is None:
        return prob.solver_stats.solve_time or math.nan, total, str(prob.status), math.nan, math.nan
    sv, tv = np.asarray(s.value), np.asarray(t.value)
    violation = max(0.0, float(-sv.min()), float(tv.max() - 1.0),
                    float(np.max(tv[a] - sv[b])) if len(a) else 0.0, float(np.max(sv - tv)))
    w = tv - sv
    length = math.sqrt(float(np.sum(1.0 / w))) if np.all(w > 0) else math.nan
    return float(prob.solver_stats.solve_time), total, str(prob.status), length, violation


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,5000,20000,100000")
    ap.add_argument("--families", default="qr,strip,random,2d")
    ap.add_argument("--clarabel-seconds", type=float, default=120.0, help="Clarabel's time limit per solve")
    ap.add_argument("--no-clarabel", action="store_true")
    ap.add_argument("--max-size", default="2d=20000,random=20000",
                    help="largest |B| per family (building a 2-dim order is quadratic)")
    ap.add_argument("--seed", type=int, default=2024)
    args = ap.parse_args(argv)
    caps = {k: int(v) for k, v in (item.split("=") for item in args.max_size.split(",") if item)}
    rng = np.random.default_rng(args.seed)
    geodesic(3, [(0, 2)])  # warm up imports
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    head = (f"{'poset':<22} {'|B|':>7} {'covers':>7} {'ours s':>7} {'our gap':>8} {'Clarabel s':>10} "
            f"{'(cvxpy s)':>9} {'status':<18} {'rel. err':>9} {'violation':>9} {'Clarabel/ours':>13}")
    print(head)
    print("-" * len(head))
    ok = True
    for size in (int(x) for x in args.sizes.split(",")):
        for key in args.families.split(","):
            label, make = FAMILIES[key]
            if size > caps.get(key, size):
                continue
            n, covers = make(size, rng)
            secs, length, gap = ours(n, covers)
            row = f"{label:<22} {n:>7} {len(covers):>7} {secs:>7.2f} {gap:>8.1e} "
            if args.no_clarabel:
                print(row, flush=True)
            else:
                cs, total, status, clen, viol = clarabel(n, covers, args.clarabel_seconds)
                err = (clen - length) / length
                print(row + f"{cs:>10.2f} {total:>9.2f} {status[:18]:<18} {err:>9.1e} {viol:>9.1e} "
                      f"{cs / secs:>12.1f}x", flush=True)
                ok = ok and (n < 5000 or not cs <= secs)
            limit = next((v for k, v in TARGET_SECONDS.items() if 0.9 * k <= n <= 1.1 * k), None)
            ok = ok and gap <= 1e-12 and (limit is None or secs <= limit)
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
