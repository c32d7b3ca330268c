"""The moves of a model held as arrays (what a plan holds instead of move objects), and
the one move of an arm, :class:`Move`.

A plan's course (:mod:`robot_pip_planner.planning.course`) needs of its moves only what
:class:`MoveTable` declares: each move *writes letters* at positions of a state's
*letter word* (:meth:`MoveTable.word_of`), so a state is the start word with the writes
of the moves done, and it becomes text (:meth:`MoveTable.state_of`) only when read.

* An arm's letter word is its direction word; :class:`MoveArrays` holds its moves, a
  corner switch writing two letters, an end flip one.
* A PIP file's letter word has one letter per element, 1 if the element is in the ideal,
  0 if not; its moves (one element toggled in or out) are
  :class:`~robot_pip_planner.models.pip_moves.ToggleArrays`, one letter each.

A :class:`Move` names the links it changes (1-based, consecutive) and their directions
before and after, e.g. the corner switch ``NE -> EN`` of links 3, 4 or the end flip
``E -> N`` of link 9.

Examples
--------
>>> m = Move((3, 4), "NE", "EN")
>>> m.inverse(), str(m)
(Move(links=(3, 4), from_dirs='EN', to_dirs='NE'), 'links 3,4 NE->EN')
"""
from __future__ import annotations

from typing import Any, NamedTuple, Protocol

import numpy as np

__all__ = ["Move", "MoveArrays", "MoveTable", "WireMove", "Writes"]


class Move(NamedTuple):
    """One move of an arm: the links it changes and their directions before and after."""

    links: tuple[int, ...]
    from_dirs: str
    to_dirs: str

    def inverse(self) -> Move:
        """The move that undoes this one."""
        return Move(self.links, self.to_dirs, self.from_dirs)

    def to_json(self) -> dict[str, Any]:
        """The move as ``{"links": [...], "from": ..., "to": ...}``."""
        return {"links": list(self.links), "from": self.from_dirs, "to": self.to_dirs}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Move:
        """Inverse of :meth:`to_json`."""
        return cls(tuple(int(i) for i in data["links"]), str(data["from"]), str(data["to"]))

    def __str__(self) -> str:
        return f"links {','.join(map(str, self.links))} {self.from_dirs}->{self.to_dirs}"


class Writes(NamedTuple):
    """The letters a sequence of moves writes, flat: move ``j`` writes ``per_move[j]``
    letters, the next ones of ``pos`` (0-based positions in the letter word) and
    ``letter`` (byte values), after those of the moves before it."""

    per_move: np.ndarray
    pos: np.ndarray
    letter: np.ndarray


class MoveTable(Protocol):
    """Many moves of one model as arrays, in an order (see the module docstring)."""

    def take(self, idx: Any) -> MoveTable:
        """The moves at the indices ``idx``, in that order."""
        ...

    def inverted(self, mask: Any) -> MoveTable:
        """The same moves, those where ``mask`` is true undone."""
        ...

    def move(self, j: int) -> Any:
        """Move ``j`` as the model's move object."""
        ...

    def writes(self) -> Writes:
        """The letters the moves write, in order."""
        ...

    def keys(self) -> np.ndarray:
        """One integer per move; two moves of one model are equal exactly when their
        keys are (so equal keys have equal JSON)."""
        ...

    def word_of(self, state: str) -> np.ndarray:
        """The letter word of the model's state ``state`` (``uint8``)."""
        ...

    def state_of(self, word: bytes | bytearray) -> str:
        """The model's state of a letter word (inverse of :meth:`word_of`)."""
        ...


class MoveArrays(NamedTuple):
    """Many arm moves as arrays: a :class:`MoveTable` whose letter word is the
    direction word.

    Move ``j`` changes ``nl[j]`` (1 or 2) links from ``link[j]`` (1-based) on, from the
    letters ``frm[j, :nl[j]]`` to ``to[j, :nl[j]]`` (ASCII codes; 0 past the last link).

    >>> arr = MoveArrays.of([Move((3, 4), "NE", "EN"), Move((9,), "E", "N")])
    >>> arr.move(0), arr.move(1)
    (Move(links=(3, 4), from_dirs='NE', to_dirs='EN'), Move(links=(9,), from_dirs='E', to_dirs='N'))
    >>> arr.take([1]).inverted([True]).move(0)
    Move(links=(9,), from_dirs='N', to_dirs='E')
    >>> w = arr.writes()
    >>> w.per_move.tolist(), w.pos.tolist(), bytes(w.letter.tolist())
    ([2, 1], [2, 3, 8], b'ENN')
    """

    link: np.ndarray
    nl: np.ndarray
    frm: np.ndarray
    to: np.ndarray

    @classmethod
    def of(cls, moves: list[Move]) -> MoveArrays:
        """The arrays of a list of moves."""
        def letters(words: list[str]) -> np.ndarray:
            return np.frombuffer("".join(w.ljust(2, "\0") for w in words).encode("ascii"),
                                 dtype=np.uint8).reshape(-1, 2).copy()

        return cls(np.array([m.links[0] for m in moves], dtype=np.int64),
                   np.array([len(m.links) for m in moves], dtype=np.int8),
                   letters([m.from_dirs for m in moves]), letters([m.to_dirs for m in moves]))

    def move(self, j: int) -> Move:
        """Move ``j`` as a :class:`Move`."""
        first, k = int(self.link[j]), int(self.nl[j])
        return Move(tuple(range(first, first + k)), self.frm[j, :k].tobytes().decode("ascii"),
                    self.to[j, :k].tobytes().decode("ascii"))

    def take(self, idx: Any) -> MoveArrays:
        """The moves at the indices ``idx``, in that order."""
        return MoveArrays(self.link[idx], self.nl[idx], self.frm[idx], self.to[idx])

    def inverted(self, mask: Any) -> MoveArrays:
        """The same moves, those where ``mask`` is true undone (``frm`` and ``to`` swapped)."""
        m = np.asarray(mask, dtype=bool)[:, None]
        return MoveArrays(self.link, self.nl, np.where(m, self.to, self.frm), np.where(m, self.frm, self.to))

    def writes(self) -> Writes:
        """Each move writes its ``to`` letters at its links."""
        nl = self.nl.astype(np.int64)
        first = np.cumsum(nl) - nl
        total = int(nl.sum())
        pos = np.empty(total, dtype=np.int64)
        letter = np.empty(total, dtype=np.uint8)
        pos[first] = self.link - 1
        letter[first] = self.to[:, 0]
        two = nl == 2
        pos[first[two] + 1] = self.link[two]
        letter[first[two] + 1] = self.to[two, 1]
        return Writes(nl, pos, letter)

    def keys(self) -> np.ndarray:
        """The first link, the number of links and the four letters in one integer."""
        key: np.ndarray = (self.link * 2 + self.nl - 1) * 2**32 + (self.frm[:, 0].astype(np.int64) << 24) + \
            (self.frm[:, 1].astype(np.int64) << 16) + (self.to[:, 0].astype(np.int64) << 8) + self.to[:, 1]
        return key

    def word_of(self, state: str) -> np.ndarray:
        """An arm's letter word is its direction word."""
        return np.frombuffer(state.encode("ascii"), dtype=np.uint8).copy()

    def state_of(self, word: bytes | bytearray) -> str:
        """The direction word itself."""
        return bytes(word).decode("ascii")


class WireMove(NamedTuple):
    """A model's move as it travels in messages and bags (the one wire encoding,
    :meth:`Model.encode_move <robot_pip_planner.models.base.Model.encode_move>`): the
    1-based ``positions`` of the letters of a state word it changes, and the letters there
    ``before`` and ``after``.  An arm's move: its links and their directions; a system's:
    its generator's cells and their local states; a PIP file's: the element's position in
    the file and ``out``/``in``.

    >>> WireMove((3, 4), "NE", "EN").positions
    (3, 4)
    """

    positions: tuple[int, ...]
    before: str
    after: str
