"""Progress of long commands: one status line on a terminal, nothing elsewhere.

A :class:`Progress` writes ``title: text`` to stderr, overwriting itself with a carriage
return, at most every :data:`PROGRESS_INTERVAL` seconds; it writes nothing at all when
stderr is not a terminal (a pipe, a file, a test) or with ``--quiet``, so output that is
captured or parsed never changes.  :meth:`Progress.line` prints an ordinary line of
output (stdout) without mixing it with the status line, and leaving the ``with`` block
clears the status line.  Used by ``complex``, ``bag record``, ``bag replay`` and
``--render``.

>>> import io
>>> with Progress("complex", stream=io.StringIO()) as p:   # not a terminal: silent
...     p.count(5, 10, "states")
...     p.enabled
False
>>> p = Progress("x", stream=io.StringIO(), force=True, interval=0.0)
>>> p.count(5, 10, "states"); p.close(); p.stream.getvalue()
'\\rx: 5/10 states (50%)\\r                    \\r'
"""
from __future__ import annotations

import argparse
import io
import os
import sys
import time
from typing import TextIO

__all__ = ["PROGRESS_INTERVAL", "Progress", "add_quiet_argument", "progress_for"]

#: Seconds between two updates of the status line at most.
PROGRESS_INTERVAL = 0.1

#: Columns assumed when the terminal does not say.
DEFAULT_COLUMNS = 80


class Progress:
    """A throttled status line on ``stream`` (stderr), only if it is a terminal
    (``force``: whatever it is) and not ``quiet``."""

    def __init__(self, title: str, *, quiet: bool = False, stream: TextIO | None = None,
                 force: bool = False, interval: float = PROGRESS_INTERVAL) -> None:
        self.title = title
        self.stream = sys.stderr if stream is None else stream
        self.enabled = not quiet and (force or _is_terminal(self.stream))
        self.interval = interval
        self._last = float("-inf")
        self._shown = ""  # what the status line holds now

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def show(self, text: str, *, now: bool = False) -> None:
        """Put ``title: text`` on the status line (unless shown less than ``interval``
        seconds ago; ``now``: anyway)."""
        if not self.enabled:
            return
        t = time.monotonic()
        if not now and t - self._last < self.interval:
            return
        self._last = t
        line = f"{self.title}: {text}"[:max(1, self._columns() - 1)]
        self._write("\r" + line.ljust(len(self._shown)))
        self._shown = line

    def count(self, done: int, total: int | None = None, what: str = "", *, now: bool = False) -> None:
        """``done/total what (p%)``, or ``done what`` without a total."""
        if not self.enabled:
            return
        text = f"{done}/{total}" if total else f"{done}"
        text += f" {what}" if what else ""
        if total:
            text += f" ({100 * done // total}%)"
        self.show(text, now=now)

    def _columns(self) -> int:
        """Width of the terminal: ``COLUMNS``, else the stream's own, else the default."""
        if os.environ.get("COLUMNS", "").isdigit() and int(os.environ["COLUMNS"]) > 0:
            return int(os.environ["COLUMNS"])
        try:
            return os.get_terminal_size(self.stream.fileno()).columns or DEFAULT_COLUMNS
        except (AttributeError, ValueError, OSError, io.UnsupportedOperation):
            return DEFAULT_COLUMNS

    def line(self, text: str, *, file: TextIO | None = None) -> None:
        """Print ``text`` as a line of output (stdout) under a cleared status line."""
        shown = self._shown
        self.clear()
        print(text, file=sys.stdout if file is None else file, flush=True)
        if shown:
            self._write("\r" + shown)
            self._shown = shown

    def clear(self) -> None:
        """Blank the status line."""
        if self._shown:
            self._write("\r" + " " * len(self._shown) + "\r")
            self._shown = ""

    close = clear

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed or not a file
        return False


def add_quiet_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--quiet`` (no progress line)."""
    parser.add_argument("--quiet", "-q", action="store_true",
                        help="no progress line on the terminal (it never appears when stderr "
                             "is not a terminal)")


def progress_for(args: argparse.Namespace, title: str) -> Progress:
    """The progress line of a command, quiet with ``--quiet`` (:func:`add_quiet_argument`)."""
    return Progress(title, quiet=bool(args.quiet))
