"""Standard output that fails as one error: a full disk, a closed or read-only stdout.

:class:`GuardedOutput` stands in for ``sys.stdout`` while a command runs: it writes to
the real stream and turns a failure to write (``ENOSPC`` on a full disk, ``EBADF`` on a
stdout opened read-only, ``EIO``, ...) into :class:`OutputError`, which the command line
reports as one ``error:`` line; a stdout that was closed before the program started
(Python then has none) fails the same way at the first write.  A closed pipe stays a
:class:`BrokenPipeError` (the command line stops quietly on it).  :meth:`~GuardedOutput.discard`
points the real stream's file descriptor at ``/dev/null``, so that what is left in its
buffer cannot fail again when Python flushes it at exit.

Examples
--------
>>> import io
>>> out = GuardedOutput(io.StringIO())
>>> out.write("plan\\n"), out.target.getvalue()
(5, 'plan\\n')
>>> GuardedOutput(None).write("x")
Traceback (most recent call last):
...
robot_pip_planner.cli.stdout.OutputError: cannot write to standard output: it is closed
"""
from __future__ import annotations

import contextlib
import io
import os
import sys
from typing import TextIO

from ..errors import PipPlannerError

__all__ = ["GuardedOutput", "OutputError", "discard", "say_error"]


class OutputError(PipPlannerError):
    """Standard output cannot be written: what was asked for is (partly) lost."""


class GuardedOutput:
    """A text stream writing to ``target`` (``None``: a closed stdout); see the module.
    It offers what ``print`` and the commands use of ``sys.stdout`` (``write``,
    ``flush``, ``isatty``, ``fileno``, ``encoding``); closing it leaves ``target`` open."""

    def __init__(self, target: TextIO | None) -> None:
        self.target = target
        #: The first failure, kept: code that catches ``OSError`` around its writes (as
        #: ``argparse`` does) cannot hide it from :meth:`check`.
        self.error: OutputError | BrokenPipeError | None = None

    def _failed(self, exc: OSError | ValueError | None) -> OutputError | BrokenPipeError:
        if isinstance(exc, BrokenPipeError):
            error: OutputError | BrokenPipeError = exc
        elif exc is None:
            error = OutputError("cannot write to standard output: it is closed")
        else:  # (a ValueError: I/O on a closed file)
            why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc) or type(exc).__name__
            error = OutputError(f"cannot write to standard output: {why}")
        if self.error is None:
            self.error = error
        return error

    def write(self, text: str) -> int:
        if self.target is None:
            raise self._failed(None)
        try:
            return self.target.write(text)
        except (OSError, ValueError) as exc:
            raise self._failed(exc) from None

    def flush(self) -> None:
        if self.target is None:
            return
        try:
            self.target.flush()
        except (OSError, ValueError) as exc:
            raise self._failed(exc) from None

    def check(self) -> None:
        """Flush, and raise the first failure to write, if there was one."""
        self.flush()
        if self.error is not None:
            raise self.error

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        try:
            return self.target is not None and self.target.isatty()
        except (OSError, ValueError):
            return False

    def fileno(self) -> int:
        if self.target is None:
            raise io.UnsupportedOperation("standard output is closed")
        return self.target.fileno()

    @property
    def encoding(self) -> str:
        return getattr(self.target, "encoding", None) or "utf-8"

    def discard(self) -> None:
        """Send the real stream's pending output to ``/dev/null`` (after a failure)."""
        discard(self.target)


def discard(stream: TextIO | None) -> None:
    """Point ``stream``'s file descriptor at ``/dev/null`` and flush it: what its buffer
    holds (output that could not be written) goes nowhere, and flushing it at exit cannot
    fail again.  A stream without a file descriptor is left alone."""
    if stream is None:
        return
    try:
        fd = stream.fileno()
    except (OSError, ValueError):  # (io.UnsupportedOperation is both)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)
    with contextlib.suppress(OSError, ValueError):
        stream.flush()


def say_error(message: str) -> None:
    """Write ``error: message`` on stderr, if stderr can take it (else nothing, and its
    buffer is discarded: the exit status tells)."""
    err = sys.stderr
    if err is None:  # (print(file=None) would write to stdout)
        return
    try:
        err.write(f"error: {message}\n")
        err.flush()
    except (OSError, ValueError):
        discard(err)
