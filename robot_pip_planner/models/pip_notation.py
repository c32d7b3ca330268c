"""How the elements and the states of a PIP file are written.

Element names are strings of printable characters, without ``{``, ``}`` or spaces at
either end, with balanced parentheses and commas only inside them (``(1,2)`` is a
name), at most :data:`MAX_NAME_CHARS` characters, and not ``root`` or ``home``
(:func:`name_problem`).  A state is its element names separated by commas, optionally
in braces; ``""``, ``{}``, ``root`` and ``home`` are the empty ideal; states print as
``{a,b}`` with the names sorted.  :class:`PipNotation` reads and writes the states of
one list of names: its text is bounded before it is read
(:attr:`PipNotation.max_state_chars`: every name once, each with a separator ``, ``, the
braces and :data:`~robot_pip_planner.models.notation.MAX_STATE_SLACK_CHARS`).

Examples
--------
>>> n = PipNotation(["b", "a", "(1,2)"])
>>> n.read(" {a, (1,2)} ").tolist(), n.format(n.members([2, 1])), n.max_state_chars
([1, 2], '{(1,2),a}', 47)
>>> n.read("{a,b")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state '{a,b': unbalanced brace: the '{' at character 1 has no closing '}'
"""
from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from itertools import compress

import numpy as np

from ..errors import InvalidStateError
from ..text import excerpt
from .notation import MAX_STATE_SLACK_CHARS

__all__ = ["EMPTY_IDEAL_NAMES", "MAX_NAME_CHARS", "SEPARATOR_CHARS", "PipNotation", "name_problem", "split_names"]

#: Longest element name (characters).
MAX_NAME_CHARS = 100
#: What a state may say for the empty ideal.
EMPTY_IDEAL_NAMES = ("", "{}", "root", "home")
#: Characters a state may spend between two names (``", "``).
SEPARATOR_CHARS = 2


def split_names(text: str) -> list[str]:
    """Split at the commas outside parentheses, stripping spaces.

    >>> split_names("a, (1,2) ,b")
    ['a', '(1,2)', 'b']
    """
    if "(" not in text and ")" not in text:
        return [part.strip() for part in text.split(",")]
    out, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append(text[start:i].strip())
            start = i + 1
    out.append(text[start:].strip())
    return out


def name_problem(name: object) -> str | None:
    """Why ``name`` cannot name an element (``None`` if it can).

    >>> name_problem("(1,2)"), name_problem("a,b")
    (None, 'has a comma outside parentheses or unbalanced parentheses')
    """
    if not isinstance(name, str):
        return f"must be a string, got {json.dumps(name)[:40]}"
    if not name or name != name.strip():
        return "must be non-empty, without spaces at either end"
    if len(name) > MAX_NAME_CHARS:
        return f"is longer than {MAX_NAME_CHARS} characters"
    if not name.isprintable() or "{" in name or "}" in name:
        return "must be printable, without braces"
    if name in EMPTY_IDEAL_NAMES:
        return f"{name!r} is a name of the empty state"
    if split_names(name) != [name] or name.count("(") != name.count(")"):
        return "has a comma outside parentheses or unbalanced parentheses"
    return None


class PipNotation:
    """The states of the PIP whose element ``i`` is named ``names[i]`` (valid names,
    each once): read as sorted index arrays, written from membership masks."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = list(names)
        self.index = {name: i for i, name in enumerate(self.names)}
        #: The elements in the order of their names.
        self.by_name = np.array(sorted(range(len(self.names)), key=self.names.__getitem__), dtype=np.int64)
        self.sorted_names = [self.names[i] for i in self.by_name.tolist()]
        #: ``rank[i]``: the place of element ``i``'s name in :attr:`sorted_names`.
        self.rank = np.empty(len(self.names), dtype=np.int64)
        self.rank[self.by_name] = np.arange(len(self.names))
        #: The longest state text :meth:`read` reads.
        self.max_state_chars = sum(map(len, self.names)) + SEPARATOR_CHARS * len(self.names) + 2 + \
            MAX_STATE_SLACK_CHARS

    def read(self, text: object) -> np.ndarray:
        """The elements ``text`` names, as a sorted index array (not checked to be an
        ideal); :class:`InvalidStateError` for text that names no set of elements."""
        if not isinstance(text, str):
            raise InvalidStateError(f"a state must be a string, got {type(text).__name__}")
        if len(text) > self.max_state_chars:
            raise InvalidStateError(f"state {excerpt(text)} is longer than any state of this PIP "
                                    f"({self.max_state_chars} characters)")
        inner = self._inside_braces(text)
        if inner in EMPTY_IDEAL_NAMES:
            return np.zeros(0, dtype=np.int64)
        parts = split_names(inner)
        index = self.index
        found = [index.get(name, -1) for name in parts]
        if -1 in found:
            name = parts[found.index(-1)]
            raise InvalidStateError(f"state {excerpt(text)}: unknown element {excerpt(name)}")
        out = np.sort(np.array(found, dtype=np.int64))
        twice = np.flatnonzero(out[1:] == out[:-1])
        if len(twice):
            raise InvalidStateError(f"state {excerpt(text)} lists {excerpt(self.names[out[twice[0]]])} twice")
        return out

    def _inside_braces(self, text: str) -> str:
        """``text`` without spaces at either end and without its one pair of braces."""
        s = text.strip()
        lead = len(text) - len(text.lstrip())
        opened, closed = s.startswith("{"), s.endswith("}")
        if opened != closed:
            where = lead + 1 if opened else lead + len(s)
            what = "has no closing '}'" if opened else "closes no '{'"
            brace = "{" if opened else "}"
            raise InvalidStateError(f"state {excerpt(text)}: unbalanced brace: the {brace!r} at character {where} {what}")
        inner = s[1:-1] if opened else s
        stray = next((k for k, ch in enumerate(inner) if ch in "{}"), None)
        if stray is not None:
            raise InvalidStateError(f"state {excerpt(text)}: unbalanced brace: the {inner[stray]!r} at character "
                                    f"{lead + int(opened) + stray + 1} is inside the state (names have no braces)")
        return inner.strip()

    def members(self, elements: Iterable[int] | np.ndarray) -> np.ndarray:
        """The membership mask (one ``bool`` per element) of a set of elements."""
        mask = np.zeros(len(self.names), dtype=bool)
        mask[np.asarray(elements if isinstance(elements, np.ndarray) else list(elements), dtype=np.int64)] = True
        return mask

    def format(self, mask: np.ndarray) -> str:
        """The state of a membership mask, written ``{a,b}`` (names sorted)."""
        return self.format_ranked(mask[self.by_name].tobytes())

    def format_ranked(self, word: bytes | bytearray) -> str:
        """The state of a membership word in the order of :attr:`sorted_names` (one byte
        per name, nonzero if in)."""
        return "{" + ",".join(compress(self.sorted_names, word)) + "}"

    def json(self, mask: np.ndarray) -> list[str]:
        """The state as the sorted list of its names."""
        return list(compress(self.sorted_names, mask[self.by_name].tolist()))
