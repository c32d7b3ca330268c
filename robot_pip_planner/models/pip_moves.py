"""The moves of a PIP file's model: one element toggled in or out.

A :class:`PipMove` is one toggle, ``b out->in`` (JSON ``{"element": "b", "from": "out",
"to": "in"}``).  A plan holds its toggles as :class:`ToggleArrays`, the
:class:`~robot_pip_planner.models.moves.MoveTable` of a PIP file: the letter word of a
state has one byte per element, in the order of the names
(:attr:`~robot_pip_planner.models.pip_notation.PipNotation.sorted_names`), 1 if the
element is in the ideal; a toggle writes one byte.  So a plan's states are built only
when read, by the same course as an arm's (:mod:`robot_pip_planner.planning.course`).

Examples
--------
>>> import numpy as np
>>> from .pip_notation import PipNotation
>>> t = ToggleArrays(np.array([1, 0]), np.array([True, True]), PipNotation(["b", "a"]))
>>> t.move(0), str(t.inverted([False, True]).move(1))
(PipMove(element='a', from_side='out', to_side='in'), 'b in->out')
>>> w = t.writes()
>>> w.pos.tolist(), w.letter.tolist(), t.state_of(bytes([1, 0])), t.word_of("{b}").tolist()
([0, 1], [1, 1], '{a}', [0, 1])
"""
from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .moves import Writes
from .pip_notation import PipNotation

__all__ = ["IN", "OUT", "PipMove", "ToggleArrays"]

#: The sides of an element: out of the ideal, in it.
OUT, IN = "out", "in"


class PipMove(NamedTuple):
    """Toggling one element: ``from_side`` and ``to_side`` are ``"out"`` and ``"in"``."""

    element: str
    from_side: str
    to_side: str

    def inverse(self) -> PipMove:
        return PipMove(self.element, self.to_side, self.from_side)

    def to_json(self) -> dict[str, Any]:
        return {"element": self.element, "from": self.from_side, "to": self.to_side}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> PipMove:
        return cls(str(data["element"]), str(data["from"]), str(data["to"]))

    def __str__(self) -> str:
        return f"{self.element} {self.from_side}->{self.to_side}"


class ToggleArrays(NamedTuple):
    """Many toggles of one PIP file's elements: toggle ``j`` brings element
    ``element[j]`` (its index in the file) in if ``added[j]``, out if not."""

    element: np.ndarray
    added: np.ndarray
    notation: PipNotation

    def move(self, j: int) -> PipMove:
        """Toggle ``j`` as a :class:`PipMove`."""
        name = self.notation.names[int(self.element[j])]
        return PipMove(name, OUT, IN) if self.added[j] else PipMove(name, IN, OUT)

    def take(self, idx: Any) -> ToggleArrays:
        """The toggles at the indices ``idx``, in that order."""
        return ToggleArrays(self.element[idx], self.added[idx], self.notation)

    def inverted(self, mask: Any) -> ToggleArrays:
        """The same toggles, those where ``mask`` is true the other way."""
        return ToggleArrays(self.element, self.added ^ np.asarray(mask, dtype=bool), self.notation)

    def writes(self) -> Writes:
        """Each toggle writes its element's byte: 1 in, 0 out."""
        return Writes(np.ones(len(self.element), dtype=np.int64), self.notation.rank[self.element],
                      self.added.astype(np.uint8))

    def keys(self) -> np.ndarray:
        """The element and the side it goes to in one integer."""
        key: np.ndarray = self.element.astype(np.int64) * 2 + self.added
        return key

    def word_of(self, state: str) -> np.ndarray:
        """The membership bytes of a state, in the order of the names."""
        word: np.ndarray = self.notation.members(self.notation.read(state))[self.notation.by_name].view(np.uint8)
        return word

    def state_of(self, word: bytes | bytearray) -> str:
        """The state ``{a,b}`` of membership bytes in the order of the names."""
        return self.notation.format_ranked(word)
