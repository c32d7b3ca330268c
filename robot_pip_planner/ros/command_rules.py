"""What the simulated arm checks of a ``MoveCommand`` before looking at its moves.

No rclpy here: the checks read the message's fields and raise :class:`Rejection` with
the name of a ``CommandStatus`` code and a short reason (quoting at most
:data:`~robot_pip_planner.models.notation.EXCERPT_CHARS` characters of the command).

* :func:`check_shape` bounds every string and array of the command before anything
  else reads it (:data:`MAX_COMMANDER_CHARS`; at most one move per link; a move names
  at most as many links as the arm has and its direction strings are bounded like a
  state, by the model's :attr:`~robot_pip_planner.models.base.Model.max_state_chars`).
* :func:`check_duration`: finite, ``>= 0`` and ``<=`` the arm's ``max_command_duration``.
* :class:`SequenceBook`: per commander, sequence numbers must strictly increase.

Examples
--------
>>> book = SequenceBook()
>>> book.admit("planner", 5)
>>> book.admit("planner", 5)
Traceback (most recent call last):
...
robot_pip_planner.ros.command_rules.Rejection: stale sequence number 5: commander 'planner' already sent 5
>>> book.admit("other", 1)   # each commander has its own numbers
>>> check_duration(float("inf"), 60.0)
Traceback (most recent call last):
...
robot_pip_planner.ros.command_rules.Rejection: duration must be a finite number of seconds in [0, 60], got inf
"""
from __future__ import annotations

import math
from collections import OrderedDict
from typing import Any

from ..text import excerpt

__all__ = [
    "MAX_COMMANDER_CHARS",
    "MAX_COMMANDERS",
    "DEFAULT_MAX_COMMAND_DURATION",
    "MAX_COMMAND_DURATION_LIMIT",
    "Rejection",
    "SequenceBook",
    "check_shape",
    "check_duration",
    "is_rejection",
]

#: Longest ``commander`` accepted.
MAX_COMMANDER_CHARS = 256

#: Commanders whose last sequence number the arm remembers (the least recently heard
#: one is forgotten first).
MAX_COMMANDERS = 1024

#: Default of the arm's ``max_command_duration`` parameter (seconds).
DEFAULT_MAX_COMMAND_DURATION = 60.0

#: Largest value the ``max_command_duration`` parameter may take (one day).
MAX_COMMAND_DURATION_LIMIT = 86_400.0


class Rejection(Exception):
    """A command the arm refuses: ``code`` names the ``CommandStatus`` constant."""

    def __init__(self, code: str, why: str) -> None:
        super().__init__(why)
        self.code = code
        self.why = why


def check_shape(msg: Any, links: int, *, state_chars: int, move_links: int | None = None,
                move_chars: int | None = None) -> None:
    """Raise ``Rejection("REJECTED_MALFORMED", ...)`` unless every string and array of
    the command ``msg`` is within bounds for an arm of ``links`` links (or vertices): a
    move names at most ``move_links`` links (default ``links``) with direction strings
    of at most ``move_chars`` characters (default ``state_chars``, the longest state); an arm's
    moves name at most 2 links, with a letter each.

    >>> from types import SimpleNamespace as M
    >>> check_shape(M(commander="", expected_state="EE", moves=[M(links=[1, 2, 3],
    ...     from_directions="ENE", to_directions="NEE")]), 3, state_chars=56, move_links=2, move_chars=2)
    Traceback (most recent call last):
    ...
    robot_pip_planner.ros.command_rules.Rejection: move 1 names 3 links with 3 and 3 direction characters (at most 2 links and 2 characters)
    """
    if len(msg.commander) > MAX_COMMANDER_CHARS:
        raise Rejection("REJECTED_MALFORMED", f"commander of {len(msg.commander)} characters "
                                              f"(at most {MAX_COMMANDER_CHARS})")
    limit = state_chars
    if len(msg.expected_state) > limit:
        raise Rejection("REJECTED_MALFORMED", f"expected state of {len(msg.expected_state)} "
                                              f"characters (at most {limit})")
    if len(msg.moves) > links:
        raise Rejection("REJECTED_MALFORMED", f"{len(msg.moves)} moves: a command of this arm "
                                              f"has at most {links}")
    most_links = links if move_links is None else move_links
    most_chars = limit if move_chars is None else move_chars
    for k, m in enumerate(msg.moves, 1):
        if len(m.links) > most_links or max(len(m.from_directions), len(m.to_directions)) > most_chars:
            raise Rejection("REJECTED_MALFORMED", f"move {k} names {len(m.links)} links with "
                                                  f"{len(m.from_directions)} and {len(m.to_directions)} "
                                                  f"direction characters (at most {most_links} links "
                                                  f"and {most_chars} characters)")


def is_rejection(status: Any) -> bool:
    """Whether a ``CommandStatus`` is a rejection: decided on its code, never its text.

    >>> from types import SimpleNamespace
    >>> class Status(SimpleNamespace):
    ...     REJECTED_BUSY = 10
    >>> is_rejection(Status(code=2)), is_rejection(Status(code=11))
    (False, True)
    """
    return int(status.code) >= int(type(status).REJECTED_BUSY)


def check_duration(duration: float, limit: float) -> None:
    """Raise ``Rejection("REJECTED_BAD_DURATION", ...)`` unless ``0 <= duration <= limit``."""
    if not (math.isfinite(duration) and 0.0 <= duration <= limit):
        raise Rejection("REJECTED_BAD_DURATION", f"duration must be a finite number of seconds in "
                                                 f"[0, {limit:g}], got {duration:g}")


class SequenceBook:
    """The last sequence number of each commander (at most :data:`MAX_COMMANDERS`)."""

    def __init__(self, limit: int = MAX_COMMANDERS) -> None:
        self._last: OrderedDict[str, int] = OrderedDict()
        self._limit = limit

    def last(self, commander: str) -> int | None:
        """The commander's last admitted number (``None``: never heard of)."""
        return self._last.get(commander)

    def admit(self, commander: str, sequence: int) -> None:
        """Record ``sequence`` as ``commander``'s latest, or raise
        ``Rejection("REJECTED_STALE", ...)`` if it is not larger than the last one."""
        last = self._last.get(commander)
        if last is not None and sequence <= last:
            raise Rejection("REJECTED_STALE", f"stale sequence number {sequence}: commander "
                                              f"{excerpt(commander)} already sent {last}")
        self._last[commander] = sequence
        self._last.move_to_end(commander)
        while len(self._last) > self._limit:
            self._last.popitem(last=False)

    def __len__(self) -> int:
        return len(self._last)
