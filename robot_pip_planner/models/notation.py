"""The one grammar of state text, shared by the CLI, the services, action goals and parameters.

A state is written as

* a *direction word* — one letter per link (which letters, the arm decides);
* ``home`` (any case) or the empty string — the horizontal arm;
* the *vertical set* (the paper labels a state by it): the positions of the vertical links as distinct, strictly
  increasing integers, ``{i,j,...}`` or ``i,j,...``, with optional spaces; ``{}`` is home.

Everything else is an error: ``{,}``, ``,``, ``{1,4``, ``1,4}``, ``{1,4,}``, ``{4,1}``,
``{1,1}``.  The parser is a single left-to-right scan (linear time, no regular
expression that could backtrack), the length of the text is bounded *before* it is
read (:func:`max_state_chars`: :data:`MAX_STATE_CHARS_PER_LINK` characters per link),
and a number is bounded in digits (:data:`MAX_POSITION_DIGITS`) before ``int`` sees it.
Error messages quote at most :data:`~robot_pip_planner.text.EXCERPT_CHARS` characters of
the input (:func:`~robot_pip_planner.text.excerpt`, which every message that repeats user
input uses).

Examples
--------
>>> read_state("{1, 4,7,9}", links=9)
(1, 4, 7, 9)
>>> read_state(" Home ", links=9), read_state("NEES", links=4)
((), 'NEES')
>>> format_vertical((1, 4, 7, 9))
'{1,4,7,9}'
>>> read_state("{4,1}", links=9)
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state '{4,1}': vertical positions must increase, but 1 follows 4
"""
from __future__ import annotations

from collections.abc import Callable

from ..errors import InvalidStateError
from ..text import excerpt
from .base import format_vertical  # the one writer of vertical sets; read_vertical reads them

__all__ = [
    "MAX_STATE_CHARS_PER_LINK",
    "MAX_STATE_SLACK_CHARS",
    "MAX_POSITION_DIGITS",
    "max_state_chars",
    "check_state_length",
    "read_state",
    "read_vertical",
    "format_vertical",
]

#: Characters a state may spend per link (a vertical set entry like ``1999, `` needs six).
MAX_STATE_CHARS_PER_LINK = 8

#: Characters allowed on top of that for braces, padding and ``home``.
MAX_STATE_SLACK_CHARS = 32

#: Digits a position in a vertical set may have (links are at most a few thousand).
MAX_POSITION_DIGITS = 6

_SPACES = " \t"
_VERTICAL_START = "{},0123456789"



def max_state_chars(links: int, unit_chars: int = 1) -> int:
    """Longest state text accepted for ``links`` links (or vertices whose labels take up
    to ``unit_chars`` characters each).

    >>> max_state_chars(9), max_state_chars(9, unit_chars=2)
    (104, 176)
    """
    return MAX_STATE_CHARS_PER_LINK * max(int(links), 1) * max(int(unit_chars), 1) + MAX_STATE_SLACK_CHARS


def check_state_length(text: str, links: int, *, unit_chars: int = 1, noun: str = "links") -> None:
    """Raise :class:`InvalidStateError` if ``text`` is longer than :func:`max_state_chars`.

    >>> check_state_length("E" * 200, 9)
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidStateError: state of 200 characters is too long: at most 104 for 9 links
    """
    limit = max_state_chars(links, unit_chars)
    if len(text) > limit:
        raise InvalidStateError(f"state of {len(text)} characters is too long: at most {limit} for {links} {noun}")


def read_state(text: object, links: int) -> tuple[int, ...] | str:
    """Read state text: a vertical set as a tuple of increasing positions (``()`` for home),
    or a direction word as the stripped text, whose letters the arm then checks.

    >>> read_state("3,5", links=5), read_state("{}", links=5), read_state("eeNeS", links=5)
    ((3, 5), (), 'eeNeS')
    """
    if not isinstance(text, str):
        raise InvalidStateError(f"a state must be a string, got {type(text).__name__}")
    check_state_length(text, links)
    s = text.strip()
    if not s or s.lower() == "home":
        return ()
    if s[0] in _VERTICAL_START:
        return read_vertical(s)
    return s


def read_vertical(s: str, quoted: str | None = None) -> tuple[int, ...]:
    """Read a vertical set ``{i,j,...}`` or ``i,j,...`` (no surrounding spaces) in one scan.

    ``quoted`` is the text the error messages quote (default ``s``).

    >>> read_vertical("{ 2 , 5 }"), read_vertical("{ }")
    ((2, 5), ())
    >>> read_vertical("{1,4,}")
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidStateError: state '{1,4,}': expected a link number at character 6
    """
    shown = excerpt(s if quoted is None else quoted)

    def fail(why: str) -> InvalidStateError:
        return InvalidStateError(f"state {shown}: {why}")

    braced = s.startswith("{")
    n, pos = len(s), int(braced)
    nums: list[int] = []
    while True:
        pos = _skip_spaces(s, pos)
        if braced and not nums and pos < n and s[pos] == "}":  # {} and { } are home
            pos += 1
            break
        start = pos
        while pos < n and "0" <= s[pos] <= "9" and pos - start <= MAX_POSITION_DIGITS:
            pos += 1
        if pos == start:
            raise fail(f"expected a link number at character {pos + 1}")
        if pos - start > MAX_POSITION_DIGITS:
            raise fail(f"a position has more than {MAX_POSITION_DIGITS} digits")
        nums.append(_checked_increase(nums, int(s[start:pos]), fail))
        pos = _skip_spaces(s, pos)
        if pos < n and s[pos] == ",":
            pos += 1
            continue
        if braced:
            if pos < n and s[pos] == "}":
                pos += 1
                break
            raise fail("the vertical set has no closing '}'" if pos == n else _unexpected(s, pos, "',' or '}'"))
        break
    if pos < n:
        if s[pos] == "}" and not braced:
            raise fail(f"'}}' at character {pos + 1} closes no '{{'")
        raise fail(_unexpected(s, pos, "the end of the vertical set"))
    return tuple(nums)


def _skip_spaces(s: str, pos: int) -> int:
    while pos < len(s) and s[pos] in _SPACES:
        pos += 1
    return pos


def _checked_increase(nums: list[int], value: int, fail: Callable[[str], Exception]) -> int:
    if nums and value == nums[-1]:
        raise fail(f"the vertical set repeats a position ({value})")
    if nums and value < nums[-1]:
        raise fail(f"vertical positions must increase, but {value} follows {nums[-1]}")
    return value


def _unexpected(s: str, pos: int, wanted: str) -> str:
    return f"unexpected {s[pos]!r} at character {pos + 1} (expected {wanted})"
