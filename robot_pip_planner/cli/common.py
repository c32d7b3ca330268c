"""Options shared by the subcommands: which arm or system, and JSON output."""
from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

from ..errors import InvalidInputError
from ..models.arms import ARMS, MAX_LINKS, make_arm
from ..models.base import AnyModel

if TYPE_CHECKING:
    from argparse import _ActionsContainer  # what parsers and argument groups share (typeshed's name)

    from ..systems.library import ArmSystem
    from ..systems.model import ReconfigurableSystem

__all__ = ["add_arm_arguments", "arm_from_args", "system_from_args", "arm_system_from_args",
           "print_json", "SYSTEM_ARMS"]

#: Arms that exist only as reconfigurable systems (no closed-form PIP).
SYSTEM_ARMS: tuple[str, ...] = ("snake",)


def add_arm_arguments(parser: argparse.ArgumentParser, *, pip: bool = False) -> None:
    """Add ``--arm``, ``--links``, ``--width``, ``--columns`` and ``--system`` (and
    ``--pip`` if ``pip``; without it ``args.pip`` is ``None``, so :func:`arm_from_args`
    reads the same attributes for every command)."""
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
    else:
        parser.set_defaults(pip=None)


def add_pip_argument(parser: _ActionsContainer, required: bool = False) -> None:
    """Add ``--pip FILE``: any PIP from a JSON or YAML file."""
    parser.add_argument("--pip", metavar="FILE", default=None, required=required,
                        help='any PIP from a JSON or YAML file {"elements": [...], "less": [[x, y], ...], '
                             '"inconsistent": [[x, y], ...]} instead of --arm; states are element names '
                             "like {a,b} (root: the empty ideal)")


def arm_from_args(args: argparse.Namespace) -> AnyModel:
    """The arm the options of :func:`add_arm_arguments` name (errors are
    :class:`InvalidInputError`); a :class:`~robot_pip_planner.systems.system_model.SystemModel`
    for ``--system`` and the snake, a :class:`~robot_pip_planner.models.pip_file.PipModel`
    for ``--pip``."""
    if args.pip:
        from ..models.pip_file import load_pip_file

        if args.system:
            raise InvalidInputError("give --pip or --system, not both")
        return load_pip_file(args.pip)
    _check_arm_name(args)
    if args.system or args.arm in SYSTEM_ARMS:
        from ..systems.system_model import SystemModel

        return SystemModel(system_from_args(args))
    return make_arm(args.arm, args.links, args.width)


def _check_arm_name(args: argparse.Namespace) -> None:
    """Refuse an ``--arm`` that is neither a registered arm nor a system-only one."""
    if not args.system and args.arm not in ARMS and args.arm not in SYSTEM_ARMS:
        raise InvalidInputError(f"unknown arm {args.arm!r} (choose from: {', '.join(tuple(ARMS) + SYSTEM_ARMS)})")


def system_from_args(args: argparse.Namespace) -> ReconfigurableSystem:
    """The reconfigurable system the options name: ``--system FILE``, the snake, or an
    arm as a system (:func:`arm_system_from_args`)."""
    from ..systems.system_model import load_system_model
    from ..systems.library import snake

    if args.system:
        return load_system_model(args.system).system
    if args.arm == "snake":
        return snake(args.links, args.width or 1, args.columns or args.links)
    return arm_system_from_args(args)


def arm_system_from_args(args: argparse.Namespace) -> ArmSystem:
    """The arm ``--arm`` names (quadrant, strip, tunnel) as a reconfigurable system."""
    from ..systems.library import arm_system

    _check_arm_name(args)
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
