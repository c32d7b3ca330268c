"""Options shared by the subcommands: which arm or system, and JSON output."""
from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

from ..app.model_options import ARM_KINDS, ModelOptions, build_arm_system, build_model, build_system
from ..errors import InvalidInputError
from ..models.arms import MAX_LINKS
from ..models.base import AnyModel

if TYPE_CHECKING:
    from argparse import _ActionsContainer  # what parsers and argument groups share (typeshed's name)

    from ..systems.library import ArmSystem
    from ..systems.model import ReconfigurableSystem

__all__ = ["add_model_arguments", "model_options", "model_from_args", "system_from_args", "arm_system_from_args",
           "print_json"]


def add_model_arguments(parser: argparse.ArgumentParser, *, pip: bool = False) -> None:
    """Add ``--arm``, ``--links``, ``--width``, ``--columns`` and ``--system`` (and
    ``--pip`` if ``pip``; without it ``args.pip`` is ``None``, so :func:`model_from_args`
    reads the same attributes for every command)."""
    parser.add_argument("--arm", default="strip",
                        help=f"which arm: {', '.join(ARM_KINDS)} (default: strip)")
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


def model_options(args: argparse.Namespace) -> ModelOptions:
    """The options of :func:`add_model_arguments` as the application layer's
    :class:`~robot_pip_planner.app.model_options.ModelOptions`."""
    return ModelOptions(arm=args.arm, links=args.links, width=args.width, columns=args.columns,
                        system=args.system, pip=args.pip)


def model_from_args(args: argparse.Namespace) -> AnyModel:
    """The model the options of :func:`add_model_arguments` name (an arm, a system as a
    :class:`~robot_pip_planner.systems.system_model.SystemModel`, a PIP file's model;
    errors are :class:`InvalidInputError`)."""
    return build_model(model_options(args))


def system_from_args(args: argparse.Namespace) -> ReconfigurableSystem:
    """The reconfigurable system the options name: ``--system FILE``, the snake, or an
    arm as a system."""
    return build_system(model_options(args))


def arm_system_from_args(args: argparse.Namespace) -> ArmSystem:
    """The arm ``--arm`` names (quadrant, strip, tunnel) as a reconfigurable system."""
    return build_arm_system(model_options(args))


def print_json(obj: object) -> None:
    """Print one JSON object on stdout (strict JSON: a non-finite number is an error)."""
    try:
        text = json.dumps(obj, indent=None, allow_nan=False)
    except ValueError:
        raise InvalidInputError("the result has a number out of range (infinite or NaN); "
                                "choose smaller inputs") from None
    sys.stdout.write(text + "\n")
