"""The simulated arm's state file: where the arm is, kept across restarts.

After every completed command the arm writes a small JSON object (:func:`save_state`)
atomically: into a temporary file next to the target, flushed and ``fsync``-ed, then
renamed over it (and the directory ``fsync``-ed), so a crash leaves either the old or
the new file, never a torn one.  On start the arm resumes from it (:func:`load_state`),
after checking it was written by an arm of the same kind, links and width and holds a
legal state; anything else raises :class:`StateFileError` (the node stops with one
``error:`` line).  No rclpy here.

Examples
--------
>>> import tempfile, pathlib
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("strip", 9)
>>> path = pathlib.Path(tempfile.mkdtemp()) / "arm.json"
>>> save_state(path, arm, "NEESEENES", 17)
>>> load_state(path, arm)
('NEESEENES', 17)
>>> load_state(path, make_arm("quadrant", 9))  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robot_pip_planner.ros.state_file.StateFileError: ... was written by a strip arm with 9 links (width 1), not this quadrant arm with 9 links (width 9)
"""
from __future__ import annotations

import json
import os
import stat
import tempfile
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from ..text import EXCERPT_CHARS, excerpt

__all__ = ["FORMAT", "MAX_STATE_FILE_BYTES", "StateFileError", "check_state_path", "load_state", "open_state",
           "save_state"]

#: The ``format`` key of a state file.
FORMAT = "robot_pip_planner/sim_arm_state/1"

#: Largest state file read (a state is a few characters per link).
MAX_STATE_FILE_BYTES = 64 * 1024


class StateFileError(InvalidInputError):
    """A state file cannot be read, or was written by another arm."""


def _identity(arm: Any) -> dict[str, Any]:
    return {"arm": arm.name, "links": int(arm.size), "width": int(arm.width or 0)}


def save_state(path: str | Path, arm: Any, word: str, last_command: int) -> None:
    """Write ``word`` (and the last command's sequence number) to ``path`` atomically."""
    path = Path(path)
    data = {"format": FORMAT, **_identity(arm), "state": word, "last_command": int(last_command)}
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def check_state_path(path: str | Path) -> bool:
    """Whether a state file is at ``path``; a :class:`StateFileError` if something else is
    there (a directory, a FIFO, a device: reading one could block or never end).

    >>> check_state_path("/nonexistent/arm.json")
    False
    >>> check_state_path("/dev/null")
    Traceback (most recent call last):
    ...
    robot_pip_planner.ros.state_file.StateFileError: state file /dev/null: not a regular file
    """
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        if path.is_symlink():
            raise StateFileError(f"state file {path}: a dangling symbolic link") from None
        return False
    except OSError as exc:
        raise StateFileError(f"state file {path}: cannot look at it: {exc.strerror}") from None
    if not stat.S_ISREG(mode):
        raise StateFileError(f"state file {path}: not a regular file")
    return True


def open_state(path: str | Path, arm: Any, word: str) -> tuple[str, int, bool]:
    """Where the arm starts: the state and last command in the file at ``path`` (read only:
    a full or read-only disk does not matter), or ``word`` and 0 written into a new file
    there.  Returns ``(word, last_command, resumed)``; a :class:`StateFileError` for a file
    that is no state file of ``arm``, or one that cannot be created."""
    if check_state_path(path):
        return (*load_state(path, arm), True)
    try:
        save_state(path, arm, word, 0)
    except OSError as exc:
        raise StateFileError(f"state file {path}: cannot create it: {exc.strerror}") from None
    return word, 0, False


def load_state(path: str | Path, arm: Any) -> tuple[str, int]:
    """The state and last command stored in ``path`` for ``arm``; raises
    :class:`StateFileError` saying what is wrong."""
    path = Path(path)
    check_state_path(path)
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_STATE_FILE_BYTES + 1)
    except OSError as exc:
        raise StateFileError(f"state file {path}: cannot read it: {exc.strerror}") from None
    if len(raw) > MAX_STATE_FILE_BYTES:
        raise StateFileError(f"state file {path}: larger than {MAX_STATE_FILE_BYTES} bytes, not a state file")
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise StateFileError(f"state file {path}: not a state file (corrupt JSON: "
                             f"{excerpt(raw.decode('utf-8', 'replace'))})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise StateFileError(f"state file {path}: not a state file of this arm (no format {FORMAT!r})")
    ident = {k: data.get(k) for k in ("arm", "links", "width")}
    if ident != _identity(arm):
        raise StateFileError(
            f"state file {path} was written by a {_what(ident)}, not this {_what(_identity(arm))}")
    word, last = data.get("state"), data.get("last_command")
    if not isinstance(word, str) or len(word) > arm.max_state_chars or not arm.is_legal(word):
        raise StateFileError(f"state file {path}: {excerpt(word)} is not a state of this arm")
    if isinstance(last, bool) or not isinstance(last, int) or not 0 <= last < 2**64:
        raise StateFileError(f"state file {path}: last_command {excerpt(last)} is not a sequence number")
    return word, last


def _what(ident: dict[str, Any]) -> str:
    return f"{str(ident['arm'])[:EXCERPT_CHARS]} arm with {ident['links']} links (width {ident['width']})"
