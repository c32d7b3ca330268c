"""Least time with durations: the gain over step-by-step execution, and what it costs.

For QR_n, SR_n and the tunnel arm (w = 2) at n = 9, 50 and 500, and typical duration
models, prints the *gain* -- the time of the plan executed step by step (the normal cube
path, each step as long as its slowest move) divided by the least time (the earliest-start
schedule, the heaviest chain of B) -- for home -> a far state (:mod:`far_states`) and the
median over random pairs of states.  Then the planning cost: ``plan(..., "steps")``
against ``plan_least_time`` (states parsed, B built, durations bound, schedule) for the
same pairs, medians of wall-clock times, and the schedule alone on the biggest plans.

Run:  .venv/bin/python benchmarks/bench_schedule.py [--pairs K] [--repeat R] [--quick]
"""
from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from functools import partial
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from far_states import far_state  # noqa: E402

from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.planning.duration_forms import parse_durations  # noqa: E402
from robot_pip_planner.planning.durations import move_durations  # noqa: E402
from robot_pip_planner.planning.planner import plan, plan_interval  # noqa: E402
from robot_pip_planner.planning.schedule import least_time_schedule  # noqa: E402
from robot_pip_planner.planning.timed import plan_least_time  # noqa: E402
from robot_pip_planner.poset.intervals import cube_path_arrays  # noqa: E402

ARMS = [("quadrant", None), ("strip", None), ("tunnel", 2)]
SIZES = (9, 50, 500)
#: (label, text of the duration model; ``{random}``: seconds per link drawn in 0.5..2).
MODELS = [
    ("base 2x slower (linear:2..1)", "linear:2..1"),
    ("flip = half a corner", "kind:corner=1,flip=0.5"),
    ("both", "linear:2..1*kind:corner=1,flip=0.5"),
    ("random link speeds 0.5..2 s", "{random}"),
]
BIG = [("quadrant", 2000, None), ("tunnel", 1000, 3)]


def label(name: str, width: int | None, n: int | None = None) -> str:
    """``QR_n``, ``SR_500``, ``tunnel w=2``, ``tunnel w=3, n=1000``."""
    if name in ("quadrant", "strip"):
        return f"{name[0].upper()}R_{n or 'n'}"
    return f"tunnel w={width}" + (f", n={n}" if n else "")


def model_text(text: str, n: int, rng: random.Random) -> str:
    if text != "{random}":
        return text
    return "links:" + ",".join(f"{rng.uniform(0.5, 2.0):.3f}" for _ in range(n))


def pairs_of(arm, n: int, width: int | None, count: int, rng: random.Random) -> list[tuple[str, str]]:
    return [(arm.random_state(rng), arm.random_state(rng)) for _ in range(count)]


def gains(pairs_count: int) -> None:
    print("gain = step-by-step time / least time (far: home -> far state; random: median over "
          f"{pairs_count} random pairs)\n")
    print("| arm | n | " + " | ".join(f"{m}: far, random" for m, _ in MODELS) + " |")
    print("|---|---:|" + "---|" * len(MODELS))
    for name, width in ARMS:
        for n in SIZES:
            arm = make_arm(name, n, width)
            rng = random.Random(n)
            pairs = pairs_of(arm, n, width, pairs_count, rng)
            cells = []
            for _, text in MODELS:
                d = parse_durations(model_text(text, n, rng))
                far = plan_least_time(arm, "home", far_state(name, n, width), d).schedule
                med = statistics.median(plan_least_time(arm, a, b, d).schedule.gain for a, b in pairs)
                cells.append(f"{far.gain:.3f}, {med:.3f}")
            print(f"| {label(name, width)} | {n} | " + " | ".join(cells) + " |", flush=True)


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def costs(pairs_count: int, repeat: int) -> None:
    print("\nplanning cost, medians of wall-clock ms over the random pairs (each timed as the median of "
          f"{repeat} runs), model 'both'\n")
    print("| arm | n | median \\|B\\| | plan, steps ms | plan_least_time ms | ratio | schedule alone ms |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    d = parse_durations("linear:2..1*kind:corner=1,flip=0.5")
    for name, width in ARMS:
        for n in SIZES:
            arm = make_arm(name, n, width)
            arm.pip  # noqa: B018 - built once, as the planner node holds it
            rows = []
            for a, b in pairs_of(arm, n, width, pairs_count, random.Random(n + 1)):
                _, _, iv = plan_interval(arm, a, b)
                secs = move_durations(arm, iv, d)
                layers = cube_path_arrays(iv)
                rows.append((len(iv), best(partial(plan, arm, a, b, "steps"), repeat),
                             best(partial(plan_least_time, arm, a, b, d), repeat),
                             best(partial(least_time_schedule, iv, secs, layers=layers), repeat)))
            size, steps, least, alone = (statistics.median(col) for col in zip(*rows, strict=True))
            print(f"| {label(name, width)} | {n} | {size:,.0f} | {1e3 * steps:.2f} | {1e3 * least:.2f} | "
                  f"{least / steps:.2f} | {1e3 * alone:.2f} |", flush=True)


def big(repeat: int) -> None:
    print("\nthe biggest plans, home -> far state, model 'both' (median of wall-clock s)\n")
    print("| plan | \\|B\\| | steps | plan, steps s | plan_least_time s | schedule alone s | gain |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    d = parse_durations("linear:2..1*kind:corner=1,flip=0.5")
    for name, n, width in BIG:
        arm = make_arm(name, n, width)
        arm.pip  # noqa: B018
        goal = far_state(name, n, width)
        _, _, iv = plan_interval(arm, "home", goal)
        secs, layers = move_durations(arm, iv, d), cube_path_arrays(iv)
        steps = best(partial(plan, arm, "home", goal, "steps"), repeat)
        least = best(partial(plan_least_time, arm, "home", goal, d), repeat)
        alone = best(partial(least_time_schedule, iv, secs, layers=layers), repeat)
        s = least_time_schedule(iv, secs, layers=layers)
        print(f"| {label(name, width, n)} | {s.num_moves:,} | "
              f"{s.num_steps:,} | {steps:.2f} | {least:.2f} | {alone:.2f} | {s.gain:.3f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=9, help="random pairs of states per arm and size (default 9)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per timing, the median kept (default 3)")
    ap.add_argument("--quick", action="store_true", help="skip the biggest plans")
    args = ap.parse_args()
    with open("/proc/loadavg") as f:
        print(f"load average at start: {f.read().split()[0]}\n")
    gains(args.pairs)
    costs(args.pairs, args.repeat)
    if not args.quick:
        big(args.repeat)
    with open("/proc/loadavg") as f:
        print(f"\nload average at end: {f.read().split()[0]}")


if __name__ == "__main__":
    main()
