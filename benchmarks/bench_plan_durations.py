"""``plan --metric time --durations`` on big plans: what the schedule adds to the command.

For home -> a far state (:mod:`far_states`; QR_2000: 2 001 000 moves in 3 999 steps), each
row runs the whole command ``robot-pip-planner plan ... --metric time --no-states`` in a
fresh process, once without durations and once with ``--durations SPEC``, side by side,
and reports the wall-clock seconds, the seconds to the first byte of output, the bytes
written and the process's peak RSS (its own, from ``wait4``).  Then, in a fresh process
per row, the streaming check: the peak RSS once the plan is made and once its whole JSON
has been written to ``/dev/null`` -- the growth is what writing costs; a JSON built in
memory would add at least its own size.

Run:  .venv/bin/python benchmarks/bench_plan_durations.py [--quick]
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

from far_states import far_state  # noqa: E402

SPEC = "linear:2..1*kind:corner=1,flip=0.5"
#: (label, arm, n, width)
ROWS = [
    ("QR_2000", "quadrant", 2000, None),
    ("SR_2000", "strip", 2000, None),
    ("tunnel w=2 n=1000", "tunnel", 1000, 2),
]
QUICK_ROWS = [("QR_300", "quadrant", 300, None)]
READ_BYTES = 1 << 20


def _argv(arm: str, n: int, width: int | None) -> list[str]:
    argv = ["plan", "--arm", arm, "--links", str(n), "--goal", far_state(arm, n, width), "--metric", "time",
            "--no-states"]
    return argv + (["--width", str(width)] if width else [])


def run_cli(argv: list[str]) -> tuple[float, float, int, float]:
    """Wall seconds, seconds to the first byte, bytes written, peak RSS in MB."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "robot_pip_planner", *argv], stdout=subprocess.PIPE, env=env)
    assert proc.stdout is not None
    first, size = None, 0
    while chunk := proc.stdout.read1(READ_BYTES):
        first = first or time.perf_counter() - t0
        size += len(chunk)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    assert proc.returncode == 0, argv
    return time.perf_counter() - t0, first or 0.0, size, usage.ru_maxrss / 1024


def child(arm: str, n: int, width: int | None) -> dict[str, float]:
    """In a fresh process: peak RSS after planning and after writing the whole JSON."""
    from robot_pip_planner.app.requests import PlanRequest, plan_request
    from robot_pip_planner.models.arms import make_arm
    from robot_pip_planner.planning.duration_forms import parse_durations

    model = make_arm(arm, n, width)
    request = PlanRequest(goal=far_state(arm, n, width), metric="time", durations=parse_durations(SPEC))
    t0 = time.perf_counter()
    p = plan_request(model, request, current=model.home)
    plan_s = time.perf_counter() - t0
    planned = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t0 = time.perf_counter()
    size, pieces = 0, 0
    with open(os.devnull, "w") as out:
        for piece in p.iter_json(states=False):
            out.write(piece)
            size, pieces = size + len(piece), pieces + 1
    return {"moves": p.num_moves, "plan_s": plan_s, "json_s": time.perf_counter() - t0, "planned_mb": planned,
            "written_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "json_mb": size / 2**20,
            "pieces": pieces}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a small row only")
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        arm, n, width = args.child
        print(json.dumps(child(arm, int(n), int(width) or None)))
        return
    rows = QUICK_ROWS if args.quick else ROWS
    print(f"load average at the start: {Path('/proc/loadavg').read_text().split()[:3]}")
    print("| plan | output | durations | s | first byte s | MB written | peak RSS MB |")
    print("|---|---|---|---:|---:|---:|---:|")
    for label, arm, n, width in rows:
        for output in (["--json"], []):
            for timing in ([], ["--durations", SPEC]):
                wall, first, size, rss = run_cli(_argv(arm, n, width) + output + timing)
                print(f"| {label} | {'JSON' if output else 'text'} | {SPEC if timing else 'none'} | {wall:.2f} | "
                      f"{first:.2f} | {size / 2**20:.1f} | {rss:.0f} |", flush=True)
    print()
    print("| plan | moves | plan s | JSON s | JSON MB | pieces | peak RSS planned MB | peak RSS written MB |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for label, arm, n, width in rows:
        out = subprocess.run([sys.executable, __file__, "--child", arm, str(n), str(width or 0)], check=True,
                             capture_output=True, text=True).stdout
        c = json.loads(out)
        print(f"| {label} | {c['moves']:,} | {c['plan_s']:.2f} | {c['json_s']:.2f} | {c['json_mb']:.1f} | "
              f"{c['pieces']:,} | {c['planned_mb']:.0f} | {c['written_mb']:.0f} |", flush=True)
    print(f"load average at the end: {Path('/proc/loadavg').read_text().split()[:3]}")


if __name__ == "__main__":
    main()
