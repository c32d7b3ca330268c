"""Seconds to count the states and cubes of the arms' state complexes exactly.

For the quadrant arm QR_n and the strip arm SR_n (the paper's generating functions) and
the arm in a tunnel of width w (the transfer over the links), the time of
``count_complex`` at n = 100, 300, 1000, 2000 (the best of ``--repeat`` runs), and at
n = 2000 the number of decimal digits of the number of states and the dimension.  The
time is the process's CPU time (the computation is single-threaded; on an idle machine
it is the wall-clock time, and on a shared one it does not count the waits).

Run:  .venv/bin/python benchmarks/bench_counts.py [--widths 1 2 3 4 8] [--repeat 3]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.counting import count_complex  # noqa: E402

SIZES = (100, 300, 1000, 2000)


def best_seconds(arm: str, n: int, width: int | None, repeat: int):
    best, counts = float("inf"), None
    for _ in range(repeat):
        t0 = time.process_time()
        counts = count_complex(arm, n, width)
        best = min(best, time.process_time() - t0)
    return best, counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--widths", type=int, nargs="*", default=[1, 2, 3, 4, 8], help="tunnel widths")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case; the best is shown")
    args = ap.parse_args()
    cases = [("quadrant", None), ("strip", None)] + [("tunnel", w) for w in args.widths]
    print(f"{'arm':<12}" + "".join(f"{'n=' + str(n):>9}" for n in SIZES) + f"{'digits':>8}{'dim':>5}   (CPU seconds)")
    for arm, w in cases:
        row = f"{arm if w is None else f'tunnel w={w}':<12}"
        for n in SIZES:
            seconds, counts = best_seconds(arm, n, w, args.repeat)
            assert counts.euler_characteristic == 1
            row += f"{seconds:9.3f}"
        print(row + f"{len(str(counts.states)):>8}{len(counts.f_vector) - 1:>5}", flush=True)


if __name__ == "__main__":
    main()
