"""``robot-pip-planner urdf``: the arm as a URDF robot model, on stdout.

For ``robot_state_publisher`` and RViz: the links, the revolute joints named like the
simulated arm's ``joint_states`` and the walls around the grid
(:mod:`robot_pip_planner.models.urdf`).  Reconfigurable systems (``--system``, the snake) have
no arm geometry and no URDF, and a ``--frame`` named like a link of the model would make
it invalid: one ``error:`` line, exit status 2.
"""
from __future__ import annotations

import argparse
import sys

from ..models.urdf import DEFAULT_FRAME, DEFAULT_JOINT_PREFIX, arm_urdf
from .common import add_model_arguments, model_from_args


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("urdf", help="print a URDF robot model of the arm (links, joints, walls)")
    add_model_arguments(p)
    p.add_argument("--joint-prefix", default=DEFAULT_JOINT_PREFIX,
                   help="joints are <prefix><i>_ne, <prefix><i>_nw (i < n) and <prefix><n>_roll, _pitch, _yaw, "
                        f"as in joint_states (default: {DEFAULT_JOINT_PREFIX})")
    p.add_argument("--frame", default=DEFAULT_FRAME,
                   help="name of the root link, the frame of the markers; not a link of the model such as "
                        f"base_link (default: {DEFAULT_FRAME})")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    text = arm_urdf(model_from_args(args), joint_prefix=args.joint_prefix, frame=args.frame)
    sys.stdout.write(text)
    return 0
