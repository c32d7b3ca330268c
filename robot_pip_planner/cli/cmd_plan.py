"""``robot-pip-planner plan``: an optimal plan between two states."""
from __future__ import annotations

import argparse

from ..planning.planner import METRICS, Plan, plan
from .common import add_arm_arguments, arm_from_args, print_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plan", help="plan an optimal motion between two states")
    add_arm_arguments(p)
    p.add_argument("--start", default="home", help="start state: word, label like {1,4} or 'home' (default: home)")
    p.add_argument("--goal", required=True, help="goal state, same notations as --start")
    p.add_argument("--metric", default="steps", help=f"what to minimise: {' | '.join(METRICS)} (default: steps)")
    p.add_argument("--move-duration", type=float, default=1.0, help="seconds per move (default: 1.0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--render", metavar="FILE", default=None,
                   help="also draw the plan: a picture (.png, .svg, .pdf) or an animation (.gif)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    result = plan(arm, args.start, args.goal, args.metric, move_duration=args.move_duration)
    if args.render:
        from .render import cli_render_plan  # matplotlib only when a picture is asked for

        cli_render_plan(result, args.render)
    if args.json:
        print_json(result.to_json())
    else:
        print(format_plan(result))
    return 0


def format_plan(p: Plan) -> str:
    """The plan as text for people."""
    count = "unknown (too many to count)" if p.optimal_move_sequences is None else str(p.optimal_move_sequences)
    lines = [
        f"{p.arm} arm, {p.links} links" + ("" if p.geometry is None else f" (width {p.geometry.width})") + f", metric {p.metric}",
        f"start {p.start}  ->  goal {p.goal}",
        f"{p.num_moves} moves, {p.num_steps} steps of simultaneous moves, {p.duration:g} s; "
        f"optimal move sequences: {count}",
        f"  0  {p.states[0]}",
    ]
    width = len(str(len(p.steps)))
    for k, (step, state) in enumerate(zip(p.steps, p.states[1:]), 1):
        moves = "; ".join(str(m) for m in step)
        lines.append(f"{k:>{max(width, 3)}}  {state}  {moves}")
    if p.euclidean is not None:
        lines.extend(p.euclidean.summary_lines())
    return "\n".join(lines)
