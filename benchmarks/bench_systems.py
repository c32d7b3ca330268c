"""Time and peak memory to build and decide explicit state complexes.

For the tunnel arm (widths 2 and 3) and the quadrant arm QR_n, with n growing until
the complex has more than ``--max-states`` states, each case runs in a fresh process
(so the peak resident memory is its own) and reports: states, dimension, seconds to
build the complex (BFS), to count all cubes (f-vector), to decide CAT(0) by Gromov's
test and by the hyperplane/PIP test, the PIP size, and the peak memory.

    .venv/bin/python benchmarks/bench_systems.py [--max-states 150000]
"""
from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time


def run_case(name: str, n: int, w: int | None, max_states: int) -> dict:
    from robot_pip_planner.systems import arm_system, explore, gromov_decision, hyperplane_decision
    from robot_pip_planner.systems.cat0 import extract_pip
    from robot_pip_planner.systems.complex import StateLimitError

    system = arm_system(name, n, w)
    t0 = time.perf_counter()
    try:
        X = explore(system, max_states=max_states)
    except StateLimitError:
        return {"over": True}
    t1 = time.perf_counter()
    f = X.f_vector
    t2 = time.perf_counter()
    g = gromov_decision(X)
    t3 = time.perf_counter()
    h = hyperplane_decision(X)
    t4 = time.perf_counter()
    pip = len(extract_pip(X).pip) if h.cat0 else None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"over": False, "states": X.num_states, "dim": len(f) - 1, "cubes": sum(f),
            "build": t1 - t0, "cubes_s": t2 - t1, "gromov": t3 - t2, "hyper": t4 - t3,
            "cat0": g.cat0 and h.cat0, "pip": pip, "peak_mb": peak}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-states", type=int, default=150_000)
    ap.add_argument("--case", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.case:
        name, n, w = args.case
        print(json.dumps(run_case(name, int(n), None if w == "-" else int(w), args.max_states)))
        return
    print(f"{'system':<16}{'n':>4}{'states':>9}{'dim':>4}{'cubes':>10}{'build s':>9}{'cubes s':>9}"
          f"{'gromov s':>10}{'hyperpl s':>10}{'total s':>9}{'PIP':>6}{'peak MB':>9}  CAT(0)")
    for name, w, start in (("tunnel", 2, 6), ("tunnel", 3, 6), ("quadrant", None, 8)):
        n = start
        while True:
            out = subprocess.run([sys.executable, __file__, "--max-states", str(args.max_states), "--case",
                                  name, str(n), "-" if w is None else str(w)], capture_output=True, text=True)
            if out.returncode:
                print(out.stderr, file=sys.stderr)
                break
            r = json.loads(out.stdout)
            label = f"{name} w={w}" if w else "quadrant QR_n"
            if r["over"]:
                print(f"{label:<16}{n:>4}  more than {args.max_states} states: stop")
                break
            total = r["build"] + r["cubes_s"] + r["gromov"] + r["hyper"]
            print(f"{label:<16}{n:>4}{r['states']:>9}{r['dim']:>4}{r['cubes']:>10}{r['build']:>9.2f}"
                  f"{r['cubes_s']:>9.2f}{r['gromov']:>10.2f}{r['hyper']:>10.2f}{total:>9.2f}{r['pip']:>6}"
                  f"{r['peak_mb']:>9.0f}  {'yes' if r['cat0'] else 'no'}", flush=True)
            n += 1 if name == "quadrant" or n >= 10 else 2


if __name__ == "__main__":
    main()
