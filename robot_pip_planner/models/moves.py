"""The moves of an arm: one :class:`Move`, or many as :class:`MoveArrays` (what a plan
holds instead of :class:`Move` objects).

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

from typing import Any, NamedTuple

import numpy as np

__all__ = ["Move", "MoveArrays"]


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


class MoveArrays(NamedTuple):
    """Many arm moves as arrays (what a plan holds instead of :class:`Move` objects).

    Move ``j`` changes ``nl[j]`` (1 or 2) links from ``link[j]`` (1-based) on, from the
    letters ``frm[j, :nl[j]]`` to ``to[j, :nl[j]]`` (ASCII codes; 0 past the last link).

    >>> arr = MoveArrays.of([Move((3, 4), "NE", "EN"), Move((9,), "E", "N")])
    >>> arr.move(0), arr.move(1)
    (Move(links=(3, 4), from_dirs='NE', to_dirs='EN'), Move(links=(9,), from_dirs='E', to_dirs='N'))
    >>> arr.take([1]).inverted([True]).move(0)
    Move(links=(9,), from_dirs='N', to_dirs='E')
    """

    link: "np.ndarray"
    nl: "np.ndarray"
    frm: "np.ndarray"
    to: "np.ndarray"

    @classmethod
    def of(cls, moves: "list[Move]") -> "MoveArrays":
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

    def take(self, idx: Any) -> "MoveArrays":
        """The moves at the indices ``idx``, in that order."""
        return MoveArrays(self.link[idx], self.nl[idx], self.frm[idx], self.to[idx])

    def inverted(self, mask: Any) -> "MoveArrays":
        """The same moves, those where ``mask`` is true undone (``frm`` and ``to`` swapped)."""
        m = np.asarray(mask, dtype=bool)[:, None]
        return MoveArrays(self.link, self.nl, np.where(m, self.to, self.frm), np.where(m, self.frm, self.to))
