"""The model of a PIP read from a file: the rooted CAT(0) cube complex ``X(P)``.

States are the consistent order ideals of ``P`` (Definition ``def:cubePIP``), written as
element names (:mod:`~robot_pip_planner.models.pip_notation`); a move toggles one
element (:class:`~robot_pip_planner.models.pip_moves.PipMove`).  States are checked as
membership masks against the PIP's arrays (its covers and minimal inconsistent pairs),
in time linear in the size of the PIP; a plan's toggles travel as
:class:`~robot_pip_planner.models.pip_moves.ToggleArrays`, so a plan is as cheap as an
arm's: its states are built only when read.

Examples
--------
>>> from robot_pip_planner.planning.planner import plan
>>> model = PipModel(PIP(3, [(0, 1), (0, 2)], [(1, 2)], names="abc"), "abc")
>>> p = plan(model, "root", "{a,c}")
>>> list(p.states), [str(m) for step in p.steps for m in step]
(['{}', '{a}', '{a,c}'], ['a out->in', 'c out->in'])
>>> [str(m) for m in model.moves_at("{a}")]
['a in->out', 'b out->in', 'c out->in']
>>> model.parse_state("b,c")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state 'b,c' is not an order ideal: it contains 'b' but not 'a' below it
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import cached_property

import numpy as np

from ..errors import IllegalMoveError, InvalidInputError, InvalidStateError
from ..poset.intervals import Interval, interval
from ..poset.pip import PIP
from ..text import excerpt
from .base import Feature
from .moves import WireMove
from .pip_moves import IN, OUT, PipMove, ToggleArrays
from .pip_notation import PipNotation

__all__ = ["PipModel"]


class PipModel:
    """The rooted CAT(0) cube complex ``X(P)`` of a PIP whose element ``i`` is named
    ``names[i]`` (valid names, each once: :func:`~.pip_notation.name_problem`)."""

    def __init__(self, pip: PIP, names: Sequence[str], source: str = "pip") -> None:
        self.pip = pip
        self.notation = PipNotation(names)
        self.names = self.notation.names
        self.source = source
        self.name = "pip"
        self.size = len(self.names)
        self.size_unit = "elements"
        self.width = None
        self.geometry = None
        #: A PIP file has no grid and no joints.
        self.features = Feature.NONE

    def __repr__(self) -> str:
        return f"PipModel({self.source!r}, {len(self.names)} elements)"

    @property
    def home(self) -> str:
        return "{}"

    @property
    def title(self) -> str:
        """What the model is, for people: ``PIP file p.json (3 elements)``."""
        return f"PIP file {self.source} ({len(self.names)} elements)"

    @property
    def max_state_chars(self) -> int:
        """The longest state text: every name once with a separator, the braces and a slack
        (:attr:`~.pip_notation.PipNotation.max_state_chars`)."""
        return self.notation.max_state_chars

    # ------------------------------------------------------------ states
    @cached_property
    def _relations(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The covers as arrays ``(upper, lower)`` and the minimal inconsistent pairs."""
        ptr, low = self.pip.adjacency("lower")
        upper = np.repeat(np.arange(self.size, dtype=np.int64), np.diff(ptr))
        return upper, low, self.pip.inconsistent_array()

    def _problem(self, mask: np.ndarray) -> str | None:
        """Why the elements of ``mask`` are not a consistent order ideal (``None`` if they are)."""
        upper, low, pairs = self._relations
        bad = np.flatnonzero(mask[upper] & ~mask[low])
        if len(bad):
            x, y = (self.names[int(e[bad[0]])] for e in (upper, low))
            return f"not an order ideal: it contains {excerpt(x)} but not {excerpt(y)} below it"
        both = np.flatnonzero(mask[pairs[:, 0]] & mask[pairs[:, 1]])
        if len(both):
            p, q = (self.names[int(e)] for e in pairs[both[0]])
            return f"not consistent: it contains the inconsistent pair {excerpt(p)}, {excerpt(q)}"
        return None

    def _members(self, text: str) -> np.ndarray:
        """The membership mask of the state ``text``, checked."""
        mask = self.notation.members(self.notation.read(text))
        why = self._problem(mask)
        if why:
            raise InvalidStateError(f"state {excerpt(text)} is {why}")
        return mask

    def parse_state(self, text: str) -> str:
        """The state ``text`` names, written canonically (``{a,b}``, names sorted)."""
        return self.notation.format(self._members(text))

    def check_word(self, word: str) -> None:
        self._members(word)

    def is_legal(self, word: str) -> bool:
        try:
            self._members(word)
        except InvalidInputError:
            return False
        return True

    def rank_if_cheap(self, word: str) -> int | None:
        """Not told without the ideal."""
        return None

    def ideal(self, word: str) -> frozenset[int]:
        return frozenset(self.ideal_array(word).tolist())

    def ideal_array(self, word: str) -> np.ndarray:
        """:meth:`ideal` as a sorted integer array."""
        found: np.ndarray = np.flatnonzero(self._members(word))
        return found

    def state(self, ideal: Iterable[int]) -> str:
        idx = np.fromiter((int(i) for i in ideal), dtype=np.int64)
        if len(idx) and (idx.min() < 0 or idx.max() >= self.size):
            raise InvalidInputError(f"the set names an element outside 0..{self.size - 1}")
        mask = self.notation.members(idx)
        why = self._problem(mask)
        if why:
            raise InvalidInputError(f"the set is {why}")
        return self.notation.format(mask)

    def describe_state(self, word: str) -> str:
        """A state is shown as itself (its names)."""
        return word

    def state_json(self, word: str) -> list[str]:
        """The state as the sorted list of its element names."""
        return self.notation.json(self._members(word))

    # ------------------------------------------------------------- moves
    def describe_element(self, i: int) -> PipMove:
        return PipMove(self.names[i], OUT, IN)

    def element_name(self, i: int) -> str:
        return self.names[i]

    def element_slot(self, i: int) -> int | None:
        """A PIP's elements are not particle moves."""
        return None

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` from ``a`` to ``b``, from the ideals as arrays."""
        return interval(self.pip, self.ideal_array(a), self.ideal_array(b))

    def move_arrays(self, iv: Interval) -> ToggleArrays:
        """The toggles adding the elements of ``iv``, in ``iv``'s order."""
        ids = iv.ids if iv.ids is not None else np.array(iv.elements, dtype=np.int64)
        return ToggleArrays(ids, np.ones(len(ids), dtype=bool), self.notation)

    def moves_at(self, word: str) -> list[PipMove]:
        """Every single toggle from ``word``: add an element whose lower covers are in
        and whose inconsistent partners are out, or remove a maximal element."""
        mask = self._members(word)
        upper, low, pairs = self._relations
        n = self.size
        missing_below = np.bincount(upper[~mask[low]], minlength=n)
        above_in = np.bincount(low[mask[upper]], minlength=n)
        partner_in = np.bincount(pairs[:, 0][mask[pairs[:, 1]]], minlength=n) + \
            np.bincount(pairs[:, 1][mask[pairs[:, 0]]], minlength=n)
        movable = np.where(mask, above_in == 0, (missing_below == 0) & (partner_in == 0))
        names = self.names
        return [PipMove(names[i], IN, OUT) if mask[i] else PipMove(names[i], OUT, IN)
                for i in np.flatnonzero(movable).tolist()]

    def encode_move(self, move: PipMove) -> WireMove:
        """The move as the 1-based position of its element and the sides ``out``/``in``.

        >>> m = PipModel(PIP(2, names="ab"), "ab")
        >>> m.encode_move(PipMove("b", "out", "in")), m.decode_move(WireMove((2,), "out", "in"))
        (WireMove(positions=(2,), before='out', after='in'), PipMove(element='b', from_side='out', to_side='in'))
        """
        return WireMove((self._element(move) + 1,), move.from_side, move.to_side)

    def decode_move(self, move: WireMove) -> PipMove:
        if len(move.positions) != 1 or not 1 <= move.positions[0] <= len(self.names) or {
                move.before, move.after} != {IN, OUT}:
            raise IllegalMoveError(f"{excerpt(str(tuple(move)))} toggles no element of this PIP "
                                   f"(links [i], i in 1..{len(self.names)}, from/to 'out', 'in')")
        return PipMove(self.names[move.positions[0] - 1], move.before, move.after)

    def _element(self, m: object) -> int:
        index = self.notation.index
        if not isinstance(m, PipMove) or m.element not in index or {m.from_side, m.to_side} != {IN, OUT}:
            raise IllegalMoveError(f"{excerpt(str(m))} is not a move of this PIP")
        return index[m.element]

    def advance(self, word: str, moves: Iterable[PipMove]) -> str:
        """Apply toggles known to be legal together (the state is not checked)."""
        mask = self.notation.members(self.notation.read(word))
        for m in moves:
            mask[self._element(m)] = m.to_side == IN
        return self.notation.format(mask)

    def apply(self, word: str, moves: Sequence[PipMove]) -> str:
        """Apply simultaneous toggles, checking each is legal at ``word`` and that they
        span a cube (distinct elements, no added pair inconsistent, no element added
        above one removed); :class:`IllegalMoveError` otherwise."""
        legal = set(self.moves_at(word))
        idx = [self._element(m) for m in moves]
        for m in moves:
            if m not in legal:
                raise IllegalMoveError(f"move {excerpt(str(m))} is not legal in state {excerpt(word)}")
        if len(set(idx)) != len(idx):
            raise IllegalMoveError("two moves toggle the same element")
        added = {i for i, m in zip(idx, moves, strict=True) if m.to_side == IN}
        removed = set(idx) - added
        for i in added:
            low = set(self.pip.lower_covers(i)) & removed
            clash = set(self.pip.inconsistent_partners(i)) & added
            if low or clash:
                other = self.names[min(low or clash)]
                raise IllegalMoveError(f"moves on {excerpt(self.names[i])} and {excerpt(other)} do not commute")
        return self.advance(word, moves)
