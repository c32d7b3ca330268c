"""PIP files at scale: chains, antichains and random PIPs of 1,000 to 10,000 elements.

Each PIP is written as a PIP file; every row plans from the root to a far state (a chain
and an antichain: every element; a random PIP: a maximal consistent ideal,
:func:`~robot_pip_planner.poset.generate.greedy_ideal`) and reports

* in a fresh process (so that its peak RSS is its own): the CPU time to load the file,
  to plan (metric ``steps`` and ``moves``) and to write the plan as JSON without states
  (``Plan.iter_json(states=False)``), and the peak RSS;
* the whole command ``robot-pip-planner plan --pip FILE --goal G --json --no-states``
  and ``robot-pip-planner complex --pip FILE``: CPU time (user + system) and peak RSS of
  the process (an antichain's complex has 2^n vertices: ``complex`` refuses it, and the
  time to refuse is shown).

Then ``complex``'s count (:func:`~robot_pip_planner.poset.face_counts.face_counts`) on
PIPs of ``k`` disjoint chains of ``L`` elements, whose ``X(P)`` has ``(L + 1)^k``
vertices, against the enumeration of :func:`~robot_pip_planner.poset.cube_complex.cube_complex`
on the same PIP, in one process: CPU time and vertices per second.

Run:  .venv/bin/python benchmarks/bench_pip_files.py [--quick]
"""
from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

#: Sizes of the PIPs (elements).
SIZES = (1000, 4000, 10_000)
#: The kinds of PIPs: (label, relations per element, window, inconsistent pairs per element).
KINDS = (("chain", None, None, None), ("antichain", None, None, None),
         ("random", 1.5, 0, 0.05), ("random deep", 1.2, 20, 0.05))
#: The goal for the 10,000-chain, in-process and as the whole plan command: CPU seconds, MB.
CHAIN_GOAL = (0.5, 100)
#: ``complex`` counts: (k, L) for k disjoint chains of L elements; the enumeration
#: by ``cube_complex`` is run where it has at most ENUMERATION_WORK vertices x elements.
CHAINS = ((1, 10_000), (2, 100), (2, 300), (2, 700), (3, 40), (3, 60), (4, 20))
ENUMERATION_WORK = 3 * 10**7


def write_pip(kind: str, n: int, directory: Path) -> tuple[Path, Path]:
    """The PIP file of ``kind`` with ``n`` elements and a file holding its far goal
    (written in a child process, ``--write``: see :func:`peak_rss_mb`)."""
    from robot_pip_planner.models.pip_file import pip_file_data
    from robot_pip_planner.poset.generate import greedy_ideal, random_pip

    label, relations, window, pairs = next(k for k in KINDS if k[0] == kind)
    names = [f"e{i}" for i in range(n)]
    if label in ("chain", "antichain"):
        less = [[names[i], names[i + 1]] for i in range(n - 1)] if label == "chain" else []
        data, goal = {"elements": names, "less": less}, names
    else:
        pip = random_pip(random.Random(n), n, relations=relations, window=window, pairs=int(pairs * n))
        data = pip_file_data(pip, names)
        goal = [names[i] for i in greedy_ideal(pip)]
    path = directory / f"{label.replace(' ', '_')}_{n}.json"
    path.write_text(json.dumps(data))
    goal_path = path.with_suffix(".goal")
    goal_path.write_text("{" + ",".join(goal) + "}")
    return path, goal_path


def peak_rss_mb() -> float:
    """This process's peak RSS since it started its program (``VmHWM``).  Not
    ``ru_maxrss``: Linux keeps it across ``exec``, so a child started by a large
    parent would report the parent's size; the parent stays small (it imports neither
    numpy nor the package) for the whole-process figures of :func:`measured`."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def child(path: str, goal_path: str) -> dict:
    """Load, plan (steps and moves) and write JSON in this process (``--child``)."""
    from robot_pip_planner.models.pip_file import load_pip_file
    from robot_pip_planner.planning.planner import plan

    goal = Path(goal_path).read_text()
    t0 = time.process_time()
    model = load_pip_file(path)
    out: dict = {"load_s": time.process_time() - t0}
    for metric in ("steps", "moves"):
        t0 = time.process_time()
        p = plan(model, model.home, goal, metric)
        out[f"{metric}_s"] = time.process_time() - t0
        t0 = time.process_time()
        size = sum(len(piece) for piece in p.iter_json(states=False))
        out[f"{metric}_json_s"] = time.process_time() - t0
        out.update(moves=p.num_moves, steps=p.num_steps, json_mb=size / 1e6)
    out["rss_mb"] = peak_rss_mb()
    return out


def measured(argv: list[str]) -> tuple[float, float, int]:
    """CPU seconds (user + system), peak RSS (MB) and exit status of one process."""
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024, proc.returncode


def row(kind: str, n: int, directory: Path) -> str:
    path, goal_path = (Path(x) for x in json.loads(subprocess.run(
        [sys.executable, __file__, "--write", kind, str(n), str(directory)],
        capture_output=True, text=True, check=True).stdout))
    r = json.loads(subprocess.run([sys.executable, __file__, "--child", str(path), str(goal_path)],
                                  capture_output=True, text=True, check=True).stdout)
    cli = [sys.executable, "-m", "robot_pip_planner"]
    plan_s, plan_mb, _ = measured([*cli, "plan", "--pip", str(path), "--goal", goal_path.read_text(),
                                   "--json", "--no-states"])
    cx_s, cx_mb, status = measured([*cli, "complex", "--pip", str(path)])
    complex_cell = f"{cx_s:.2f} s, {cx_mb:.0f} MB" + ("" if status == 0 else " (refused: too many states)")
    line = (f"| {kind} | {n:,} | {r['moves']:,} | {r['steps']:,} | {r['load_s']:.3f} | {r['steps_s']:.3f} "
            f"| {r['moves_s']:.3f} | {r['steps_json_s']:.3f} | {r['rss_mb']:.0f} | {plan_s:.2f} s, {plan_mb:.0f} MB "
            f"| {complex_cell} |")
    if kind == "chain" and n == SIZES[-1]:
        sec, mb = CHAIN_GOAL
        inside = r["load_s"] + r["steps_s"] + r["steps_json_s"]
        line += (f"\n\n{n:,}-chain, goal < {sec} s and < {mb} MB: in-process (load, plan, JSON) {inside:.2f} s, "
                 f"{r['rss_mb']:.0f} MB: {'met' if inside < sec and r['rss_mb'] < mb else 'NOT met'}; whole command "
                 f"{plan_s:.2f} s, {plan_mb:.0f} MB: {'met' if plan_s < sec and plan_mb < mb else 'NOT met'}\n")
    return line


def count_child(k: int, length: int) -> dict:
    """``face_counts`` and, if small enough, ``cube_complex`` on ``k`` chains (``--count``)."""
    from robot_pip_planner.poset.cube_complex import cube_complex
    from robot_pip_planner.poset.face_counts import face_counts
    from robot_pip_planner.poset.pip import PIP

    n = k * length
    pip = PIP(n, [(i, i + 1) for i in range(n - 1) if (i + 1) % length])
    states = (length + 1) ** k
    t0 = time.process_time()
    c = face_counts(pip, limit=states)
    out = {"states": c.states, "count_s": time.process_time() - t0, "enumerate_s": None}
    assert c.states == states
    if states * n <= ENUMERATION_WORK:
        t0 = time.process_time()
        x = cube_complex(pip, limit=states)
        out["enumerate_s"] = time.process_time() - t0
        assert x.f_vector == c.f_vector
    out["rss_mb"] = peak_rss_mb()
    return out


def counts(quick: bool) -> None:
    print("\n| PIP | elements | vertices of X(P) | count s | vertices / s | peak RSS MB | enumeration s | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for k, length in CHAINS[:3] if quick else CHAINS:
        r = json.loads(subprocess.run([sys.executable, __file__, "--count", str(k), str(length)],
                                      capture_output=True, text=True, check=True).stdout)
        enum = "-" if r["enumerate_s"] is None else f"{r['enumerate_s']:.2f}"
        ratio = "-" if r["enumerate_s"] is None else f"{r['enumerate_s'] / r['count_s']:.0f}x"
        print(f"| {k} chains of {length:,} | {k * length:,} | {r['states']:,} | {r['count_s']:.2f} "
              f"| {r['states'] / r['count_s']:,.0f} | {r['rss_mb']:.0f} | {enum} | {ratio} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="only 1,000 elements")
    ap.add_argument("--child", nargs=2, metavar=("FILE", "GOAL_FILE"), help=argparse.SUPPRESS)
    ap.add_argument("--count", nargs=2, type=int, metavar=("K", "L"), help=argparse.SUPPRESS)
    ap.add_argument("--write", nargs=3, metavar=("KIND", "N", "DIR"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.write:
        print(json.dumps([str(x) for x in write_pip(args.write[0], int(args.write[1]), Path(args.write[2]))]))
        return
    if args.child:
        print(json.dumps(child(*args.child)))
        return
    if args.count:
        print(json.dumps(count_child(*args.count)))
        return
    print(f"load average: {Path('/proc/loadavg').read_text().split()[:3]}")
    print("| PIP | elements | \\|B\\| | steps | load s | plan steps s | plan moves s | JSON s "
          "| peak RSS MB | whole `plan --json --no-states` (CPU, RSS) | whole `complex` (CPU, RSS) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES[:1] if args.quick else SIZES:
            for kind, *_ in KINDS:
                print(row(kind, n, Path(tmp)), flush=True)
    counts(args.quick)
    print(f"load average: {Path('/proc/loadavg').read_text().split()[:3]}")


if __name__ == "__main__":
    main()
