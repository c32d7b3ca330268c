"""Text for messages: the one way every message quotes its input, and bounded messages.

Every error message, log line, service answer and command status that repeats user
input quotes it with :func:`excerpt`: a string of at most :data:`EXCERPT_CHARS`
characters as its ``repr``, a longer one as the ``repr`` of its beginning and its
length, and any other value by a ``repr`` that is never built whole (a list of a
million numbers costs as little as a short one).  :func:`bounded_message` keeps a
whole message short: every quoted run longer than :data:`EXCERPT_CHARS` is cut the same
way, and the message itself at :data:`MESSAGE_CHARS` characters.

This module sits below everything else of the package but :mod:`~robot_pip_planner.errors`.

Examples
--------
>>> excerpt("{1,4}"), excerpt(5)
("'{1,4}'", '5')
>>> excerpt("N" * 1000, limit=5)
"'NNNNN'... (1000 characters)"
>>> excerpt(list(range(1000)))
'[0, 1, 2, 3, 4, 5, ...]'
>>> bounded_message("state 'X' is bad")
"state 'X' is bad"
>>> len(bounded_message("word '" + "N" * 5000 + "' has 5000 links")) < 120
True
>>> text = "state 'NZQ': 'Z' at link 2 is not a direction (allowed: E, N; or a vertical set, or 'home')"
>>> bounded_message(text) == text
True
"""
from __future__ import annotations

import re
import reprlib
from typing import Any

__all__ = ["EXCERPT_CHARS", "MESSAGE_CHARS", "excerpt", "bounded_message"]

#: Characters of user input a message quotes at most.
EXCERPT_CHARS = 60

#: Characters of a service answer, goal result or log message at most.
MESSAGE_CHARS = 300

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 40
_REPR.maxlevel = 3

#: A quoted run: opened after a space or bracket (not by the closing quote of a shorter
#: one, as in ``'Z' at ... 'home'``) and closed before a space or punctuation.
_QUOTED = re.compile(r"(?<![\w'])'([^'\n]{%d,})'(?![\w'])" % (EXCERPT_CHARS + 1))


def excerpt(value: Any, limit: int = EXCERPT_CHARS) -> str:
    """``value`` quoted for a message (see the module docstring): at most about
    ``limit`` characters of it.

    >>> excerpt("x" * 70, limit=3)
    "'xxx'... (70 characters)"
    """
    if isinstance(value, str):
        if len(value) <= limit:
            return repr(value)
        return f"{value[:limit]!r}... ({len(value)} characters)"
    shown = _REPR.repr(value)
    return shown if len(shown) <= limit else shown[: max(limit - 3, 0)] + "..."


def bounded_message(message: str, limit: int = MESSAGE_CHARS) -> str:
    """``message`` with every quoted run longer than :data:`EXCERPT_CHARS` cut by
    :func:`excerpt` and the whole at most ``limit`` characters.

    >>> bounded_message("x" * 10, limit=8)
    'xxxxx...'
    """
    message = _QUOTED.sub(lambda m: excerpt(m.group(1)), str(message))
    if len(message) > limit:
        message = message[: limit - 3] + "..."
    return message
