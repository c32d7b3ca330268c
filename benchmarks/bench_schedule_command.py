"""Executing a least-time plan as schedule commands: what the chunks cost in time, and
what the arm's side costs.

For QR_n, SR_n and the tunnel arm (w = 2) at n = 9, 50, 500, home -> a far state
(:mod:`far_states`) and a random pair, with durations ``linear:2..1*kind:corner=1,flip=0.5``,
prints the least time, the time of its schedule commands (chunks of ``MAX_SCHEDULE_MOVES``
moves, each sent when the one before is done), the step-by-step time, the number of
chunks and what the executor sends (the chunks when they are faster than the steps);
then the arm's check of one command (``Timeline``: every start checked against the moves
then in progress), per command and per move, and one ``joint_states`` sample
during a command (the progress and the joint values of the moves in progress), medians of
wall-clock times.

Run:  .venv/bin/python benchmarks/bench_schedule_command.py [--repeat R]
"""
from __future__ import annotations

import argparse
import os
import random
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from bench_schedule import best  # noqa: E402  (the median of wall-clock seconds)
from far_states import far_state  # noqa: E402

from robot_pip_planner.app.schedule_chunks import schedule_chunks  # noqa: E402
from robot_pip_planner.app.schedule_rules import MAX_SCHEDULE_MOVES, Timeline  # noqa: E402
from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.models.joint_motion import MovingChain  # noqa: E402
from robot_pip_planner.planning.duration_forms import parse_durations  # noqa: E402
from robot_pip_planner.planning.timed import plan_least_time  # noqa: E402

ARMS = [("quadrant", None, "QR_n"), ("strip", None, "SR_n"), ("tunnel", 2, "tunnel w=2")]
SIZES = (9, 50, 500)
DURATIONS = "linear:2..1*kind:corner=1,flip=0.5"


def row(label: str, n: int, which: str, arm, start: str, goal: str, repeat: int) -> str:
    tp = plan_least_time(arm, start, goal, parse_durations(DURATIONS))
    chunks = schedule_chunks(tp)
    chunked = sum(c.length for c in chunks)
    biggest = max(chunks, key=lambda c: len(c.moves))
    check = best(lambda: Timeline(arm, biggest.before, biggest.moves, biggest.starts, biggest.durations),
                           repeat)
    line = Timeline(arm, biggest.before, biggest.moves, biggest.starts, biggest.durations)
    middle = biggest.length / 2

    def sample() -> None:
        word, moves, fractions = line.at(middle)
        MovingChain(word, moves).values(fractions)

    sampled = best(sample, repeat)
    s = tp.schedule
    sends = "schedule" if len(chunks) == 1 or chunked < s.step_by_step_time else "steps"
    return (f"| {label} | {n} | {which} | {s.num_moves} | {s.length:.6g} | {chunked:.6g} | {s.step_by_step_time:.6g} "
            f"| {len(chunks)} | {sends} | {check * 1e3:.3g} | {check / len(biggest.moves) * 1e6:.3g} "
            f"| {sampled * 1e3:.3g} |")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    print(f"load average at the start: {os.getloadavg()[0]:.2f}; durations {DURATIONS}; "
          f"MAX_SCHEDULE_MOVES = {MAX_SCHEDULE_MOVES}\n")
    print("| arm | n | plan | moves | least time s | as schedule commands s | step by step s | chunks | executor sends "
          "| arm's check ms (largest command) | per move µs | one joint_states sample ms |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---|---:|---:|---:|")
    for name, width, label in ARMS:
        for n in SIZES:
            arm = make_arm(name, n, width)
            rng = random.Random(n)
            print(row(label, n, "home -> far", arm, arm.home, far_state(name, n, width), args.repeat))
            print(row(label, n, "random pair", arm, arm.random_state(rng), arm.random_state(rng), args.repeat))
            sys.stdout.flush()
    print(f"\nload average at the end: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
