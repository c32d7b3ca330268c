"""Command-line interface: ``robot-pip-planner`` and ``python -m robot_pip_planner``.

Each subcommand lives in its own module ``robot_pip_planner.cli.cmd_<name>`` that
defines ``register(subparsers)``; the module adds its parser and sets ``func`` (a
callable taking the parsed namespace and returning an exit code).  Library errors
become one ``error: ...`` line on stderr and exit status 2.
"""
from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
from collections.abc import Sequence
from typing import NoReturn

from ..errors import PipPlannerError
from ..text import EXCERPT_CHARS, bounded_message, excerpt

__all__ = ["main", "build_parser", "EXIT_USAGE"]

EXIT_USAGE = 2

#: Subcommand modules, in the order they appear in ``--help``.
SUBCOMMANDS: tuple[str, ...] = (
    "plan",
    "pip",
    "complex",
    "geodesic",
    "shorten",
    "demo",
    "bag",
    "urdf",
)


_LONG_QUOTE = re.compile("'([^']{%d,})'" % (EXCERPT_CHARS + 1))


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one ``error:`` line and exit status 2."""

    def error(self, message: str) -> NoReturn:  # pragma: no cover - exercised via CLI tests
        # argparse quotes the bad value whole: quote at most an excerpt of it, on one line
        message = _LONG_QUOTE.sub(lambda m: excerpt(m.group(1)), message).replace("\n", " ")
        self.exit(EXIT_USAGE, f"error: {message}\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Build the top-level parser with every registered subcommand (``only``: with
    that one alone, so running a command imports nothing the others need)."""
    parser = _Parser(
        prog="robot-pip-planner",
        description="Optimal motion plans for reconfigurable robots with CAT(0) state complexes.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in SUBCOMMANDS if only is None else (only,):
        module = importlib.import_module(f"{__name__}.cmd_{name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv[0] if argv and argv[0] in SUBCOMMANDS else None)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except PipPlannerError as exc:
        print(f"error: {bounded_message(str(exc))}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
