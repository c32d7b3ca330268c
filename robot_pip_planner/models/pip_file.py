"""Any PIP, read from a file, as a model the planner, the CLI and the nodes plan on.

The file (JSON, or YAML with the same keys) lists the elements, any generating set of
the order and any generating set of the inconsistency::

    {"elements": ["a", "b", "c"], "less": [["a", "b"], ["a", "c"]], "inconsistent": [["b", "c"]]}

``less`` lists relations ``x < y`` (the order is their transitive closure; the covers
are computed), ``inconsistent`` lists pairs (inherited upward; the minimal pairs are
computed); both may be omitted.  Element names are strings of printable characters,
without ``{``, ``}`` or spaces at either end, with balanced parentheses and commas only
inside them (``(1,2)`` is a name), and not ``root`` or ``home``.  Every axiom violation (a cycle, an
inconsistent pair with a common upper bound, an unknown or duplicate name) is one
:class:`~robot_pip_planner.errors.PIPAxiomError` naming the elements.

A state is a consistent order ideal, written as its element names separated by
commas, optionally in braces; ``""``, ``{}``, ``root`` and ``home`` are the empty ideal.  States
print as ``{a,b}`` (names sorted) and in JSON as the sorted list of names.  A move
toggles one element: :class:`PipMove` ``b out->in`` (JSON
``{"element": "b", "from": "out", "to": "in"}``).

Examples
--------
>>> from robot_pip_planner.planning.planner import plan
>>> model = pip_model_from_data({"elements": ["a", "b", "c"], "less": [["a", "b"], ["a", "c"]],
...                              "inconsistent": [["b", "c"]]})
>>> p = plan(model, "root", "{a,c}")
>>> list(p.states), [str(m) for step in p.steps for m in step]
(['{}', '{a}', '{a,c}'], ['a out->in', 'c out->in'])
>>> p.to_json()["states"], p.to_json()["steps"][1]
([[], ['a'], ['a', 'c']], [{'element': 'c', 'from': 'out', 'to': 'in'}])
>>> model.parse_state("b,c")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state 'b,c' is not an order ideal: it contains 'b' but not 'a' below it
"""
from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

from ..errors import IllegalMoveError, InvalidInputError, InvalidStateError, PIPAxiomError
from ..poset.generate import pip_from_generators, quote_names
from ..poset.ideals import consistent_ideal_problem
from ..poset.intervals import Interval, interval
from ..poset.pip import PIP
from .base import Move

__all__ = [
    "PipMove", "PipModel", "load_pip_file", "pip_model_from_data", "pip_file_data",
    "MAX_PIP_ELEMENTS", "MAX_NAME_CHARS", "EMPTY_IDEAL_NAMES",
]

#: Directory of the shipped PIP files.
DATA_DIR = Path(__file__).with_name("data")
#: Most elements a PIP file may list.
MAX_PIP_ELEMENTS = 10_000
#: Longest element name (characters).
MAX_NAME_CHARS = 100
#: What a state may say for the empty ideal.
EMPTY_IDEAL_NAMES = ("", "{}", "root", "home")
_KEYS = ("elements", "less", "inconsistent")
OUT, IN = "out", "in"


class PipMove(NamedTuple):
    """Toggling one element: ``from_side`` and ``to_side`` are ``"out"`` and ``"in"``."""

    element: str
    from_side: str
    to_side: str

    def inverse(self) -> "PipMove":
        return PipMove(self.element, self.to_side, self.from_side)

    def to_json(self) -> dict[str, Any]:
        return {"element": self.element, "from": self.from_side, "to": self.to_side}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "PipMove":
        return cls(str(data["element"]), str(data["from"]), str(data["to"]))

    def __str__(self) -> str:
        return f"{self.element} {self.from_side}->{self.to_side}"


# ------------------------------------------------------------------ names
def split_names(text: str) -> list[str]:
    """Split at the commas outside parentheses, stripping spaces.

    >>> split_names("a, (1,2) ,b")
    ['a', '(1,2)', 'b']
    """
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
    """Why ``name`` cannot name an element (``None`` if it can)."""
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


# ------------------------------------------------------------------- files
def _parse_file(path: str) -> Any:
    """The parsed contents of a PIP file, read within the bounds of
    :mod:`robot_pip_planner.inputs` (size, nesting, numbers, no YAML aliases)."""
    from ..inputs import load_json, load_yaml, read_text, show_path

    text = read_text(path, "PIP file")
    where = f"PIP file {show_path(path)}"
    return load_yaml(text, where) if path.lower().endswith((".yaml", ".yml")) else load_json(text, where)


def _pairs(data: dict[str, Any], key: str, index: dict[str, int]) -> list[tuple[int, int]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise PIPAxiomError(f"'{key}' must be a list of pairs of names")
    out = []
    for k, pair in enumerate(items):
        if not isinstance(pair, list) or len(pair) != 2:
            raise PIPAxiomError(f"{key} #{k} must be a pair of names, got {json.dumps(pair)[:60]}")
        for name in pair:
            if not isinstance(name, str) or name not in index:
                raise PIPAxiomError(f"{key} #{k}: unknown element {json.dumps(name)[:60]}")
        out.append((index[pair[0]], index[pair[1]]))
    return out


def _names(data: dict[str, Any]) -> list[str]:
    elements = data.get("elements")
    if not isinstance(elements, list):
        raise PIPAxiomError("'elements' must be a list of names")
    if len(elements) > MAX_PIP_ELEMENTS:
        raise PIPAxiomError(f"{len(elements)} elements; at most {MAX_PIP_ELEMENTS} are allowed")
    seen: set[str] = set()
    for k, name in enumerate(elements):
        why = name_problem(name)
        if why:
            raise PIPAxiomError(f"element #{k} {why}")
        if name in seen:
            raise PIPAxiomError(f"element {quote_names([name])!r} is listed twice")
        seen.add(name)
    return list(elements)


def pip_model_from_data(data: Any, source: str = "pip") -> "PipModel":
    """The model of a parsed PIP file (a mapping with the keys of the module docstring)."""
    if not isinstance(data, dict):
        raise PIPAxiomError("a PIP file holds one mapping with the keys 'elements', 'less', 'inconsistent'")
    unknown = sorted(str(k) for k in data if k not in _KEYS)
    if unknown:
        raise PIPAxiomError(f"unknown key {quote_names(unknown[:1])!r} (the keys are {', '.join(_KEYS)})")
    names = _names(data)
    index = {name: i for i, name in enumerate(names)}
    pip = pip_from_generators(names, _pairs(data, "less", index), _pairs(data, "inconsistent", index))
    return PipModel(pip, names, source)


def load_pip_file(path: str | os.PathLike[str]) -> "PipModel":
    """The model of the PIP in a JSON or YAML (``.yaml``, ``.yml``) file, or of a shipped
    one by name (``example_pip``: :data:`DATA_DIR` ``/example_pip.json``); every problem
    is an :class:`InvalidInputError` naming the file."""
    from ..inputs import show_path

    p = os.fspath(path)
    shipped = DATA_DIR / f"{p}.json"
    if not os.path.exists(p) and p.isidentifier() and shipped.exists():
        p = os.fspath(shipped)
    data = _parse_file(p)
    try:
        return pip_model_from_data(data, os.path.basename(p))
    except InvalidInputError as exc:
        raise type(exc)(f"PIP file {show_path(p)}: {exc}") from None


def pip_file_data(pip: Any, names: Sequence[str]) -> dict[str, Any]:
    """A PIP as the contents of a PIP file: its covers as ``less`` and its minimal
    inconsistent pairs as ``inconsistent`` (``pip`` may be a lazy PIP view)."""
    return {
        "elements": list(names),
        "less": [[names[a], names[b]] for a, b in pip.covers()],
        "inconsistent": [[names[a], names[b]] for a, b in pip.minimal_inconsistent_pairs()],
    }


# ------------------------------------------------------------------- model
class PipModel:
    """The rooted CAT(0) cube complex ``X(P)`` of a PIP: states are consistent order
    ideals, a move toggles one element (see the module docstring)."""

    def __init__(self, pip: PIP, names: Sequence[str], source: str = "pip") -> None:
        self.pip = pip
        self.names = list(names)
        self.source = source
        self._index = {name: i for i, name in enumerate(self.names)}
        self.name = "pip"
        self.size = len(self.names)
        self.size_unit = "elements"
        self.width = None
        self.geometry = None
        self._max_state_chars = sum(len(n) for n in self.names) + 3 * len(self.names) + 16

    def __repr__(self) -> str:
        return f"PipModel({self.source!r}, {len(self.names)} elements)"

    @property
    def home(self) -> str:
        return "{}"

    @property
    def title(self) -> str:
        """What the model is, for people: ``PIP file p.json (3 elements)``."""
        return f"PIP file {self.source} ({len(self.names)} elements)"

    # ------------------------------------------------------------ states
    def _format(self, ideal: Iterable[int]) -> str:
        return "{" + ",".join(sorted(self.names[i] for i in ideal)) + "}"

    def _elements(self, text: str) -> frozenset[int]:
        if not isinstance(text, str):
            raise InvalidStateError(f"a state must be a string, got {type(text).__name__}")
        quoted = repr(quote_names([text]))
        if len(text) > self._max_state_chars:
            raise InvalidStateError(f"state {quoted} is longer than any state of this PIP "
                                    f"({self._max_state_chars} characters)")
        s = text.strip()
        if s.startswith("{") and s.endswith("}"):
            s = s[1:-1].strip()
        if s in EMPTY_IDEAL_NAMES:
            return frozenset()
        out: set[int] = set()
        for name in split_names(s):
            if name not in self._index:
                raise InvalidStateError(f"state {quoted}: unknown element {quote_names([name])!r}")
            if self._index[name] in out:
                raise InvalidStateError(f"state {quoted} lists {quote_names([name])!r} twice")
            out.add(self._index[name])
        why = consistent_ideal_problem(self.pip, out)
        if why:
            raise InvalidStateError(f"state {quoted} is {why}")
        return frozenset(out)

    def parse_state(self, text: str) -> str:
        """The state ``text`` names, written canonically (``{a,b}``, names sorted)."""
        return self._format(self._elements(text))

    def check_word(self, word: str) -> None:
        self._elements(word)

    def is_legal(self, word: str) -> bool:
        try:
            self._elements(word)
        except InvalidInputError:
            return False
        return True

    def rank_if_cheap(self, word: str) -> int | None:
        """Not told without the ideal."""
        return None

    def ideal(self, word: str) -> frozenset[int]:
        return self._elements(word)

    def state(self, ideal: Iterable[int]) -> str:
        s = frozenset(int(i) for i in ideal)
        why = consistent_ideal_problem(self.pip, s)
        if why:
            raise InvalidInputError(f"the set is {why}")
        return self._format(s)

    def describe_state(self, word: str) -> str:
        """A state is shown as itself (its names)."""
        return word

    def state_json(self, word: str) -> list[str]:
        """The state as the sorted list of its element names."""
        return sorted(self.names[i] for i in self._elements(word))

    # ------------------------------------------------------------- moves
    def describe_element(self, i: int) -> PipMove:
        return PipMove(self.names[i], OUT, IN)

    def element_name(self, i: int) -> str:
        return self.names[i]

    def element_slot(self, i: int) -> int | None:
        """A PIP's elements are not particle moves."""
        return None

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` from ``a`` to ``b``."""
        return interval(self.pip, self.ideal(a), self.ideal(b))

    def move_arrays(self, iv: Interval) -> None:
        """A PIP's moves are not arm moves: none as arrays."""
        return None

    def moves_at(self, word: str) -> list[PipMove]:
        """Every single toggle from ``word``: add an element whose lower covers are in
        and whose inconsistent partners are out, or remove a maximal element."""
        ideal = self._elements(word)
        out = []
        for i in range(len(self.names)):
            if i in ideal:
                if not any(int(u) in ideal for u in self.pip.upper_covers(i)):
                    out.append(PipMove(self.names[i], IN, OUT))
            elif all(int(d) in ideal for d in self.pip.lower_covers(i)) and not any(
                    int(q) in ideal for q in self.pip.inconsistent_partners(i)):
                out.append(PipMove(self.names[i], OUT, IN))
        return out

    def encode_move(self, move: PipMove) -> Move:
        """The move as the 1-based position of its element and the sides ``out``/``in``.

        >>> m = PipModel(PIP(2, names="ab"), "ab")
        >>> m.encode_move(PipMove("b", "out", "in")), m.decode_move(Move((2,), "out", "in"))
        (Move(links=(2,), from_dirs='out', to_dirs='in'), PipMove(element='b', from_side='out', to_side='in'))
        """
        return Move((self._element(move) + 1,), move.from_side, move.to_side)

    def decode_move(self, move: Move) -> PipMove:
        if len(move.links) != 1 or not 1 <= move.links[0] <= len(self.names) or {
                move.from_dirs, move.to_dirs} != {IN, OUT}:
            raise IllegalMoveError(f"{str(move)[:60]!r} toggles no element of this PIP "
                                   f"(links [i], i in 1..{len(self.names)}, from/to 'out', 'in')")
        return PipMove(self.names[move.links[0] - 1], move.from_dirs, move.to_dirs)

    def _element(self, m: object) -> int:
        if not isinstance(m, PipMove) or m.element not in self._index or {m.from_side, m.to_side} != {IN, OUT}:
            raise IllegalMoveError(f"{str(m)[:60]!r} is not a move of this PIP")
        return self._index[m.element]

    def advance(self, word: str, moves: Iterable[PipMove]) -> str:
        """Apply toggles known to be legal together (no checks)."""
        ideal = set(self._elements(word))
        for m in moves:
            (ideal.add if m.to_side == IN else ideal.discard)(self._index[m.element])
        return self._format(ideal)

    def apply(self, word: str, moves: Sequence[PipMove]) -> str:
        """Apply simultaneous toggles, checking each is legal at ``word`` and that they
        span a cube (distinct elements, no added pair inconsistent, no element added
        above one removed); :class:`IllegalMoveError` otherwise."""
        legal = set(self.moves_at(word))
        idx = [self._element(m) for m in moves]
        for m in moves:
            if m not in legal:
                raise IllegalMoveError(f"move '{str(m)[:60]}' is not legal in state {quote_names([word])!r}")
        if len(set(idx)) != len(idx):
            raise IllegalMoveError("two moves toggle the same element")
        added = {i for i, m in zip(idx, moves) if m.to_side == IN}
        removed = set(idx) - added
        for i in added:
            low = {int(d) for d in self.pip.lower_covers(i)} & removed
            clash = {int(q) for q in self.pip.inconsistent_partners(i)} & added
            if low or clash:
                other = self.names[min(low or clash)]
                raise IllegalMoveError(f"moves on {quote_names([self.names[i], other], ' and ')} do not commute")
        return self.advance(word, moves)
