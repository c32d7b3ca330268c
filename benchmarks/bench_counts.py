"""Seconds to count the states and cubes of the arms' state complexes exactly.

For the quadrant arm QR_n and the strip arm SR_n (the paper's generating functions) and
the arm in a tunnel of width w (the transfer over the links), the time of
``count_complex`` at n = 100, 300, 1000, 2000 (the best of ``--repeat`` runs), and at
the largest n the number of decimal digits of the number of states and the dimension.
The time is the process's CPU time (the computation is single-threaded, BLAS included;
on an idle machine it is the wall-clock time, and on a shared one it does not count the
waits).  The load average is printed before and after.

``--ways`` adds, under each tunnel row, the two ways ``count_complex`` chooses between:
the arrays met in the middle (``meet_in_the_middle``) and the Python integers
(``exact_tunnel_f_vector``, slow for wide tunnels: limit it with ``--sizes``).

Run:  .venv/bin/python benchmarks/bench_counts.py [--widths 1 2 3 4 8 16 32 64] [--repeat 3]
      .venv/bin/python benchmarks/bench_counts.py --ways --widths 1 2 4 16 --sizes 100 300 1000
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot_pip_planner.models.counting import count_complex
from robot_pip_planner.models.counting.exact import exact_tunnel_f_vector
from robot_pip_planner.models.counting.tunnel import meet_in_the_middle

SIZES = (100, 300, 1000, 2000)
WIDTHS = (1, 2, 3, 4, 8, 16, 32, 64)

Count = Callable[[int], tuple[int, ...]]


def best_seconds(count: Count, n: int, repeat: int) -> tuple[float, tuple[int, ...]]:
    best, f = float("inf"), ()
    for _ in range(repeat):
        t0 = time.process_time()
        f = count(n)
        best = min(best, time.process_time() - t0)
    return best, f


def row(label: str, count: Count, sizes: list[int], repeat: int) -> str:
    line, f = f"{label:<14}", ()
    for n in sizes:
        seconds, f = best_seconds(count, n, repeat)
        assert sum(x if d % 2 == 0 else -x for d, x in enumerate(f)) == 1  # the Euler characteristic
        line += f"{seconds:9.3f}"
    return line + f"{len(str(f[0])):>8}{len(f) - 1:>5}"


def rows(widths: list[int], ways: bool) -> list[tuple[str, Count]]:
    out: list[tuple[str, Count]] = [
        ("quadrant", lambda n: count_complex("quadrant", n).f_vector),
        ("strip", lambda n: count_complex("strip", n).f_vector),
    ]
    for w in widths:
        out.append((f"tunnel w={w}", lambda n, w=w: count_complex("tunnel", n, w).f_vector))
        if ways:
            out.append(("  arrays", lambda n, w=w: meet_in_the_middle(n, w)))
            out.append(("  integers", lambda n, w=w: exact_tunnel_f_vector(n, w)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--widths", type=int, nargs="*", default=list(WIDTHS), help="tunnel widths")
    ap.add_argument("--sizes", type=int, nargs="*", default=list(SIZES), help="numbers of links")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case; the best is shown")
    ap.add_argument("--ways", action="store_true", help="also time the tunnel's two ways")
    args = ap.parse_args()
    print("load average: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    print(f"{'arm':<14}" + "".join(f"{'n=' + str(n):>9}" for n in args.sizes) + f"{'digits':>8}{'dim':>5}"
          "   (CPU seconds; digits and dim at the largest n)")
    for label, count in rows(args.widths, args.ways):
        print(row(label, count, args.sizes, args.repeat), flush=True)
    print("load average: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))


if __name__ == "__main__":
    main()
