"""Draw the arm in 3D part-way through a step of a plan (the README's docs/flip.png).

    python tools/pose_picture.py OUT.png --arm tunnel --links 6 --width 2 --goal NNEESS --step 6 --fraction 0.5

Plans ``--start`` (default home) to ``--goal`` (fewest steps) and draws the arm during
step ``--step`` (1-based) with its moves done to ``--fraction``
(:func:`robot_pip_planner.draw.arm3d.render_pose`).
"""
from __future__ import annotations

import argparse

from robot_pip_planner.draw.arm3d import render_pose
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--arm", default="tunnel")
    p.add_argument("--links", type=int, default=6)
    p.add_argument("--width", type=int, default=None)
    p.add_argument("--start", default="home")
    p.add_argument("--goal", required=True)
    p.add_argument("--step", type=int, required=True)
    p.add_argument("--fraction", type=float, default=0.5)
    args = p.parse_args()
    arm = make_arm(args.arm, args.links, args.width)
    route = plan(arm, args.start, args.goal)
    k = args.step - 1
    moves = list(route.steps[k])
    word, after = route.states[k], route.states[k + 1]
    what = "; ".join(f"links {','.join(map(str, m.links))} {m.from_dirs}->{m.to_dirs}" for m in moves)
    title = f"{arm.title} in a grid {arm.width} high: {word}, {args.fraction:g} of the way to {after}\n{what}"
    render_pose(args.out, word, arm.geometry, moves, args.fraction, title=title)


if __name__ == "__main__":
    main()
