"""Joint trajectories of plans: how long :func:`plan_trajectory` takes, how many points and
joints it gives, and how far linear interpolation between its points strays from the
motion model.

Every row plans ``home`` -> a far state (:mod:`far_states`) with the steps metric (and, for
the small arms, the euclidean metric), builds the trajectory with the default
``points_per_step`` and reports its CPU time (best of 3), its points x joints, the
PlanPath response it makes (:func:`robot_pip_planner.ros.conversions.response_bytes`) and
the largest distance, in link lengths, between the arm moved by linearly interpolated
joint values and the motion model at the quarter, half and three-quarter points of every
interval (on at most ``--check`` intervals, a seeded random sample).  Then, for SR_9 home ->
{1,4,7,9}, the same error for ``points_per_step`` 4, 8, 12 and 16.

Run:  .venv/bin/python benchmarks/bench_trajectory.py [--check N]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from far_states import far_state  # noqa: E402

from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.models.kinematics import chain_pose  # noqa: E402
from robot_pip_planner.models.motion import arm_pose  # noqa: E402
from robot_pip_planner.planning.planner import plan  # noqa: E402
from robot_pip_planner.planning.trajectory import DEFAULT_POINTS_PER_STEP, plan_segments, plan_trajectory  # noqa: E402
from robot_pip_planner.ros.conversions import response_bytes  # noqa: E402

ROWS = [("strip", 9, None, "steps"), ("strip", 9, None, "euclidean"), ("tunnel", 12, 3, "euclidean"),
        ("quadrant", 50, None, "steps"), ("tunnel", 100, 2, "steps"), ("quadrant", 200, None, "steps"),
        ("strip", 400, None, "steps")]


def interpolation_error(p, points_per_step: int, most: int) -> float:
    """The largest distance (link lengths) between the lerped trajectory and the motion."""
    t = plan_trajectory(p, points_per_step=points_per_step)
    segments = list(plan_segments(p))
    starts = np.array([s.t0 for s in segments])
    full = np.zeros(2 * p.size + 1)
    slots = [j.slot for j in t.joints]
    worst = 0.0
    rng = np.random.default_rng(len(t.times))  # a seeded sample of the intervals
    for k in np.sort(rng.choice(len(t.times) - 1, size=min(most, len(t.times) - 1), replace=False)):
        for share in (0.25, 0.5, 0.75):
            at = t.times[k] + share * (t.times[k + 1] - t.times[k])
            seg = segments[int(np.searchsorted(starts, at, side="right")) - 1]
            part = (at - seg.t0) / (seg.t1 - seg.t0)
            fractions = [a + part * (b - a) for a, b in zip(seg.begin, seg.end, strict=True)]
            full[slots] = (1 - share) * t.positions[k] + share * t.positions[k + 1]
            want = arm_pose(seg.word, seg.moves, fractions).points
            worst = max(worst, float(np.linalg.norm(chain_pose(full).points - want, axis=1).max()))
    return worst


def cpu(f) -> float:
    best = float("inf")
    for _ in range(3):
        t0 = time.process_time()
        f()
        best = min(best, time.process_time() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", type=int, default=400, help="intervals checked per row (default 400)")
    args = ap.parse_args()
    print(f"points_per_step = {DEFAULT_POINTS_PER_STEP}")
    print(f"{'arm':<14} {'n':>4} {'metric':<9} {'steps':>6} {'points':>7} {'joints':>6} {'MB':>6} "
          f"{'CPU s':>7} {'max error':>9}")
    for name, n, width, metric in ROWS:
        arm = make_arm(name, n, width)
        p = plan(arm, "home", far_state(name, n, width), metric)
        t = plan_trajectory(p)
        seconds = cpu(lambda p=p: plan_trajectory(p))
        error = interpolation_error(p, DEFAULT_POINTS_PER_STEP, args.check)
        label = name + (f" w={width}" if width else "")
        print(f"{label:<14} {n:>4} {metric:<9} {len(p.steps):>6} {len(t.times):>7} {len(t.joints):>6} "
              f"{response_bytes(p, 'joint', arm) / 1e6:>6.2f} {seconds:>7.3f} {error:>9.4f}", flush=True)
    strip = plan(make_arm("strip", 9), "home", "{1,4,7,9}")
    print("\nSR_9 home -> {1,4,7,9}: max error (link lengths) by points_per_step")
    for k in (4, 8, 12, 16):
        print(f"  {k:>3}  {interpolation_error(strip, k, 10**6):.4f}")


if __name__ == "__main__":
    main()
