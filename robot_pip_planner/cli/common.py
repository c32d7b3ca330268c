"""Options shared by the subcommands: which arm, and JSON output."""
from __future__ import annotations

import argparse
import json
import sys

from ..arms import ARM_NAMES, MAX_LINKS, Arm, make_arm

__all__ = ["add_arm_arguments", "arm_from_args", "print_json"]


def add_arm_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--arm``, ``--links`` and ``--width``."""
    parser.add_argument("--arm", default="strip", help=f"which arm: {', '.join(ARM_NAMES)} (default: strip)")
    parser.add_argument("--links", type=int, default=9, help=f"number of links n, 1..{MAX_LINKS} (default: 9)")
    parser.add_argument("--width", type=int, default=None, help="grid height, where the arm takes one")


def arm_from_args(args: argparse.Namespace) -> Arm:
    """The arm the options name (errors are :class:`InvalidInputError`)."""
    return make_arm(args.arm, args.links, args.width)


def print_json(obj: object) -> None:
    """Print one JSON object on stdout."""
    json.dump(obj, sys.stdout, indent=None)
    sys.stdout.write("\n")
