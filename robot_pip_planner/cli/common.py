"""Options shared by the subcommands: which arm or system, and JSON output."""
from __future__ import annotations

import argparse
import json
import sys

from ..errors import InvalidInputError
from ..models.arms import ARMS, MAX_LINKS, make_arm
from ..models.base import AnyModel

__all__ = ["add_arm_arguments", "arm_from_args", "system_from_args", "print_json", "SYSTEM_ARMS"]

#: Arms that exist only as reconfigurable systems (no closed-form PIP).
SYSTEM_ARMS: tuple[str, ...] = ("snake",)


def add_arm_arguments(parser: argparse.ArgumentParser, *, pip: bool = False) -> None:
    """Add ``--arm``, ``--links``, ``--width``, ``--columns`` and ``--system`` (and
    ``--pip`` if ``pip``)."""
    parser.add_argument("--arm", default="strip",
                        help=f"which arm: {', '.join(tuple(ARMS) + SYSTEM_ARMS)} (default: strip)")
    parser.add_argument("--links", type=int, default=9, help=f"number of links n, 1..{MAX_LINKS} (default: 9)")
    parser.add_argument("--width", type=int, default=None,
                        help="grid height, where the arm takes one (tunnel: default 2; snake: rows)")
    parser.add_argument("--columns", type=int, default=None, help="snake only: columns of the grid (default: links)")
    parser.add_argument("--system", metavar="FILE.yaml", default=None,
                        help="a reconfigurable system from a YAML file (or a shipped one: hexagonal_robot) "
                             "instead of --arm; at most 8 MiB of UTF-8, no YAML aliases (limits: README)")
    if pip:
        add_pip_argument(parser)


def add_pip_argument(parser: argparse.ArgumentParser, required: bool = False) -> None:
    """Add ``--pip FILE``: any PIP from a JSON or YAML file."""
    parser.add_argument("--pip", metavar="FILE", default=None, required=required,
                        help='any PIP from a JSON or YAML file {"elements": [...], "less": [[x, y], ...], '
                             '"inconsistent": [[x, y], ...]} instead of --arm; states are element names '
                             "like {a,b} (root: the empty ideal)")


def arm_from_args(args: argparse.Namespace) -> AnyModel:
    """The arm the options name (errors are :class:`InvalidInputError`); a
    :class:`~robot_pip_planner.systems.SystemArm` for ``--system`` and the snake, a
    :class:`~robot_pip_planner.models.pip_file.PipModel` for ``--pip``."""
    if getattr(args, "pip", None):
        from ..models.pip_file import load_pip_file

        if getattr(args, "system", None):
            raise InvalidInputError("give --pip or --system, not both")
        return load_pip_file(args.pip)  # type: ignore[return-value]
    _check_arm_name(args)
    if getattr(args, "system", None) or getattr(args, "arm", None) in SYSTEM_ARMS:
        from ..models.system import SystemArm

        kwargs = {"max_states": args.max_states} if getattr(args, "max_states", None) else {}
        return SystemArm(system_from_args(args), **kwargs)
    return make_arm(args.arm, args.links, args.width)


def _check_arm_name(args: argparse.Namespace) -> None:
    """Refuse an ``--arm`` that is neither a registered arm nor a system-only one."""
    if not getattr(args, "system", None) and args.arm not in ARMS and args.arm not in SYSTEM_ARMS:
        raise InvalidInputError(f"unknown arm {args.arm!r} (choose from: {', '.join(tuple(ARMS) + SYSTEM_ARMS)})")


def system_from_args(args: argparse.Namespace):
    """The reconfigurable system the options name: ``--system FILE``, the snake, or an
    arm as a system (quadrant, strip, tunnel)."""
    from ..models.system import load_system_arm
    from ..systems.library import arm_system, snake

    _check_arm_name(args)
    if getattr(args, "system", None):
        return load_system_arm(args.system).system
    if args.arm == "snake":
        return snake(args.links, args.width or 1, args.columns or args.links)
    make_arm(args.arm, args.links, args.width)  # same checks and messages as the arms
    return arm_system(args.arm, args.links, args.width)


def print_json(obj: object) -> None:
    """Print one JSON object on stdout (strict JSON: a non-finite number is an error)."""
    try:
        text = json.dumps(obj, indent=None, allow_nan=False)
    except ValueError:
        raise InvalidInputError("the result has a number out of range (infinite or NaN); "
                                "choose smaller inputs") from None
    sys.stdout.write(text + "\n")
