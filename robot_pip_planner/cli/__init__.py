"""Command-line interface: ``robot-pip-planner`` and ``python -m robot_pip_planner``.

Each subcommand lives in its own module ``robot_pip_planner.cli.cmd_<name>`` that
defines ``register(subparsers)``; the module adds its parser and sets ``func`` (a
callable taking the parsed namespace and returning an exit code).  Library errors
become one ``error: ...`` line on stderr and exit status 2, and so does a failure to
write the output (a full disk, a stdout closed or opened read-only: the command's stdout
is a :class:`~robot_pip_planner.cli.stdout.GuardedOutput`, flushed before :func:`main`
returns, so that Python's own flush at exit has nothing left to fail on); a closed pipe
(``| head``) ends the command quietly with status 141, as a shell's SIGPIPE would.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence
from typing import NoReturn, TextIO, cast

from ..errors import PipPlannerError
from ..text import EXCERPT_CHARS, bounded_message, excerpt
from .stdout import GuardedOutput, OutputError, say_error

__all__ = ["EXIT_BROKEN_PIPE", "EXIT_INTERRUPTED", "EXIT_USAGE", "build_parser", "main"]

#: Exit status of bad input, of a library error and of output that cannot be written.
EXIT_USAGE = 2
#: Exit status after Ctrl-C.
EXIT_INTERRUPTED = 130
#: Exit status when the reader of the output went away (128 + SIGPIPE).
EXIT_BROKEN_PIPE = 141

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


_LONG_QUOTE = re.compile(f"'([^']{{{EXCERPT_CHARS + 1},}})'")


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
    """Run the CLI; return the exit status (see the module docstring)."""
    real = sys.stdout
    out = GuardedOutput(real)
    sys.stdout = cast(TextIO, out)
    try:
        try:
            status = _run(sys.argv[1:] if argv is None else list(argv))
        except SystemExit:  # argparse: --help, or a usage error (on stderr)
            out.check()
            raise
        out.check()
        return status
    except OutputError as exc:
        out.discard()
        say_error(str(exc))
        return EXIT_USAGE
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        out.discard()
        return EXIT_BROKEN_PIPE
    finally:
        sys.stdout = real


def _run(argv: list[str]) -> int:
    """Parse ``argv`` and run its command; a library error becomes one ``error:`` line."""
    parser = build_parser(argv[0] if argv and argv[0] in SUBCOMMANDS else None)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except OutputError:
        raise
    except PipPlannerError as exc:
        say_error(bounded_message(str(exc)))
        return EXIT_USAGE
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
