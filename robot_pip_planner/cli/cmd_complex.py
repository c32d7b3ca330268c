"""``robot-pip-planner complex``: face counts of the state complex X(P)."""
from __future__ import annotations

import argparse

from ..cubes import cube_complex
from .common import add_arm_arguments, arm_from_args, print_json

#: Default bound on the number of states enumerated.
DEFAULT_MAX_STATES = 300_000


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("complex", help="f-vector and Euler characteristic of the state complex")
    add_arm_arguments(p)
    p.add_argument("--max-states", type=int, default=DEFAULT_MAX_STATES,
                   help=f"refuse to enumerate more states than this (default: {DEFAULT_MAX_STATES})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    x = cube_complex(arm.pip, limit=args.max_states)
    out = {
        "arm": arm.name,
        "links": arm.links,
        "width": arm.width,
        "f_vector": list(x.f_vector),
        "euler_characteristic": x.euler_characteristic,
        "pip_size": len(arm.pip),
        "states": len(x.ideals),
    }
    if args.json:
        print_json(out)
    else:
        print(f"{arm.name} arm, {arm.links} links: {out['states']} states, PIP of {out['pip_size']} elements")
        print("f-vector (d-cubes for d = 0, 1, ...): " + " ".join(map(str, out["f_vector"])))
        print(f"Euler characteristic: {out['euler_characteristic']}")
    return 0
