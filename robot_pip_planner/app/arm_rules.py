"""What an arm checks of a command before it looks at its moves, without any transport.

The checks raise :class:`Rejection` with a :class:`~robot_pip_planner.app.protocol.Code`
and a short reason (quoting at most :data:`~robot_pip_planner.text.EXCERPT_CHARS`
characters of the command); none of them changes anything.

* :func:`check_sizes` bounds the command's strings and its number of moves before
  anything else reads them (:data:`MAX_COMMANDER_CHARS`; at most one move per link; the
  expected state bounded like a state, by the model's
  :attr:`~robot_pip_planner.models.base.Model.max_state_chars`), and
  :func:`check_move_sizes` each move's links and letters;
* :func:`check_duration`: finite, ``>= 0`` and ``<=`` the arm's ``max_command_duration``;
* :class:`SequenceBook`: per commander, sequence numbers must strictly increase.  The
  book is checked first and written only when a command is accepted: a rejected command,
  whatever number it carries, leaves every commander's numbers as they were.

Examples
--------
>>> book = SequenceBook()
>>> book.check("planner", 5); book.record("planner", 5)
>>> book.check("planner", 5)
Traceback (most recent call last):
...
robot_pip_planner.app.arm_rules.Rejection: stale sequence number 5: commander 'planner' already sent 5
>>> book.check("other", 1)   # each commander has its own numbers
>>> check_duration(float("inf"), 60.0)
Traceback (most recent call last):
...
robot_pip_planner.app.arm_rules.Rejection: duration must be a finite number of seconds in [0, 60], got inf
"""
from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence

from ..models.moves import WireMove
from ..text import excerpt
from .protocol import Code

__all__ = [
    "DEFAULT_MAX_COMMAND_DURATION",
    "MAX_COMMANDERS",
    "MAX_COMMANDER_CHARS",
    "MAX_COMMAND_DURATION_LIMIT",
    "Rejection",
    "SequenceBook",
    "check_duration",
    "check_move_sizes",
    "check_sizes",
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
    """A command the arm refuses with ``code``, saying ``why``."""

    def __init__(self, code: Code, why: str) -> None:
        super().__init__(why)
        self.code = code
        self.why = why


def check_sizes(commander: str, expected_state: str, moves: int, *, links: int, state_chars: int) -> None:
    """``REJECTED_MALFORMED`` unless the commander, the expected state and the number of
    moves fit an arm of ``links`` links (or vertices) whose states have at most
    ``state_chars`` characters.

    >>> check_sizes("x" * 300, "", 0, links=9, state_chars=104)
    Traceback (most recent call last):
    ...
    robot_pip_planner.app.arm_rules.Rejection: commander of 300 characters (at most 256)
    """
    if len(commander) > MAX_COMMANDER_CHARS:
        raise Rejection(Code.REJECTED_MALFORMED, f"commander of {len(commander)} characters "
                                                 f"(at most {MAX_COMMANDER_CHARS})")
    if len(expected_state) > state_chars:
        raise Rejection(Code.REJECTED_MALFORMED, f"expected state of {len(expected_state)} "
                                                 f"characters (at most {state_chars})")
    if moves > links:
        raise Rejection(Code.REJECTED_MALFORMED, f"{moves} moves: a command of this arm has at most {links}")


def check_move_sizes(moves: Sequence[WireMove], *, move_links: int, move_chars: int) -> None:
    """``REJECTED_MALFORMED`` unless every move names at most ``move_links`` positions
    with letters of at most ``move_chars`` characters (an arm's: 2 and 2).

    >>> check_move_sizes([WireMove((1, 2, 3), "ENE", "NEE")], move_links=2, move_chars=2)
    Traceback (most recent call last):
    ...
    robot_pip_planner.app.arm_rules.Rejection: move 1 names 3 links with 3 and 3 direction characters (at most 2 links and 2 characters)
    """
    for k, m in enumerate(moves, 1):
        if len(m.positions) > move_links or max(len(m.before), len(m.after)) > move_chars:
            raise Rejection(Code.REJECTED_MALFORMED, f"move {k} names {len(m.positions)} links with "
                                                     f"{len(m.before)} and {len(m.after)} direction characters "
                                                     f"(at most {move_links} links and {move_chars} characters)")


def check_duration(duration: float, limit: float) -> None:
    """``REJECTED_BAD_DURATION`` unless ``0 <= duration <= limit``."""
    if not (math.isfinite(duration) and 0.0 <= duration <= limit):
        raise Rejection(Code.REJECTED_BAD_DURATION, f"duration must be a finite number of seconds in "
                                                    f"[0, {limit:g}], got {duration:g}")


class SequenceBook:
    """The last accepted sequence number of each commander (at most :data:`MAX_COMMANDERS`)."""

    def __init__(self, limit: int = MAX_COMMANDERS) -> None:
        self._last: OrderedDict[str, int] = OrderedDict()
        self._limit = limit

    def last(self, commander: str) -> int | None:
        """The commander's last accepted number (``None``: never heard of)."""
        return self._last.get(commander)

    def check(self, commander: str, sequence: int) -> None:
        """``REJECTED_STALE`` if ``sequence`` is not larger than the commander's last one."""
        last = self._last.get(commander)
        if last is not None and sequence <= last:
            raise Rejection(Code.REJECTED_STALE, f"stale sequence number {sequence}: commander "
                                                 f"{excerpt(commander)} already sent {last}")

    def record(self, commander: str, sequence: int) -> None:
        """``sequence`` is the commander's latest (its command was accepted)."""
        self._last[commander] = sequence
        self._last.move_to_end(commander)
        while len(self._last) > self._limit:
            self._last.popitem(last=False)

    def __len__(self) -> int:
        return len(self._last)
