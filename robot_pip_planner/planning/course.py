"""The moves of a plan held as arrays, and lazy views of its steps and states.

A plan performs the elements of ``B`` in the order of a linear extension, cut into
steps at ``bounds``: step ``k`` is moves ``bounds[k] .. bounds[k+1]-1``.  An
:class:`ArrayCourse` keeps the moves as a model's
:class:`~robot_pip_planner.models.moves.MoveTable` (an arm's
:class:`~robot_pip_planner.models.moves.MoveArrays`, a PIP file's
:class:`~robot_pip_planner.models.pip_moves.ToggleArrays`) and the letters they write
into the letter word of a state, so a state is computed when asked for — one by
:meth:`ArrayCourse.state` in ``O(n log |B|)``, all of them in order by
:meth:`ArrayCourse.iter_states` at the cost of writing them — and a move object exists
only while someone holds it.  Other systems (a :class:`~robot_pip_planner.systems.system_model.SystemModel`,
whose states are small explicit complexes) use :class:`ListCourse`.

Examples
--------
>>> from robot_pip_planner.models.base import Move
>>> from robot_pip_planner.models.moves import MoveArrays
>>> import numpy as np
>>> moves = MoveArrays.of([Move((3,), "E", "N"), Move((2, 3), "EN", "NE")])
>>> c = ArrayCourse("EEE", moves, np.array([0, 1, 2]))
>>> c.state(2), list(c.iter_states()), c.step(1)
('ENE', ['EEE', 'EEN', 'ENE'], (Move(links=(2, 3), from_dirs='EN', to_dirs='NE'),))
>>> c.links_moved()
3
>>> v = StatesView(c)
>>> len(v), v[-1], v[:2], ("x",) + v
(3, 'ENE', ('EEE', 'EEN'), ('x', 'EEE', 'EEN', 'ENE'))
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Sequence
from itertools import pairwise
from typing import Any

import numpy as np

from ..models.moves import MoveTable

__all__ = ["ArmCourse", "ArrayCourse", "ListCourse", "StatesView", "StepsView"]

#: Up to this many moves ahead a state is reached by applying moves to the last one
#: computed; farther, by the index of last writes.
SEQUENTIAL_MOVES = 4096


class ArrayCourse:
    """A plan of a model whose moves come as arrays: start state, moves in order (a
    :class:`~robot_pip_planner.models.moves.MoveTable`), step bounds."""

    def __init__(self, start: str, moves: MoveTable, bounds: np.ndarray) -> None:
        self.start = start
        self.moves = moves
        self.bounds = np.asarray(bounds, dtype=np.int64)
        self._start = moves.word_of(start)
        writes = moves.writes()
        self._wbound = np.concatenate([[0], np.cumsum(writes.per_move)]).astype(np.int64)
        self._wpos = writes.pos
        self._wlet = writes.letter
        self._index: np.ndarray | None = None
        self._cursor: tuple[int, bytearray] = (0, bytearray(self._start.tobytes()))

    @property
    def num_steps(self) -> int:
        return len(self.bounds) - 1

    def links_moved(self) -> int | None:
        """How many letters the moves write, all moves counted: the links an arm's
        moves change (one per toggle of a PIP file)."""
        return len(self._wpos)

    def step(self, k: int) -> tuple[Any, ...]:
        """The moves of step ``k`` (0-based)."""
        return tuple(self.moves.move(j) for j in range(int(self.bounds[k]), int(self.bounds[k + 1])))

    def iter_steps(self) -> Iterator[tuple[Any, ...]]:
        return (self.step(k) for k in range(self.num_steps))

    def state(self, k: int) -> str:
        """The state after ``k`` steps."""
        done, word = self._cursor
        target = int(self._wbound[self.bounds[k]])
        if done <= target <= done + SEQUENTIAL_MOVES:
            word = bytearray(word)
            for j in range(done, target):
                word[self._wpos[j]] = self._wlet[j]
        else:
            word = self._state_by_index(target)
        self._cursor = (target, word)
        return self.moves.state_of(word)

    def _state_by_index(self, target: int) -> bytearray:
        """The word after the first ``target`` writes: for each position its last write before."""
        total = len(self._wpos)
        if self._index is None:
            self._index = np.sort(self._wpos * (total + 1) + np.arange(total))
        n = len(self._start)
        keys = np.arange(n, dtype=np.int64) * (total + 1)
        at = np.searchsorted(self._index, keys + target) - 1
        word = self._start.copy()
        hit = at >= 0
        hit[hit] = self._index[at[hit]] >= keys[hit]
        word[hit] = self._wlet[self._index[at[hit]] - keys[hit]]
        return bytearray(word.tobytes())

    def iter_states(self) -> Iterator[str]:
        """Every state, in order (each built once)."""
        word = bytearray(self._start.tobytes())
        text = self.moves.state_of
        yield text(word)
        wb = self._wbound[self.bounds].tolist()
        pos, let = self._wpos.tolist(), self._wlet.tolist()
        for k in range(self.num_steps):
            for j in range(wb[k], wb[k + 1]):
                word[pos[j]] = let[j]
            yield text(word)

    def iter_step_json(self) -> Iterator[str]:
        """Each step as the JSON text of its list of moves."""
        _, first, inverse = np.unique(self.moves.keys(), return_index=True, return_inverse=True)
        frag = [json.dumps(self.moves.move(int(j)).to_json()) for j in first.tolist()]
        texts = [frag[i] for i in inverse.ravel().tolist()]
        b = self.bounds.tolist()
        for k in range(self.num_steps):
            yield "[" + ", ".join(texts[b[k]:b[k + 1]]) + "]"

    def __eq__(self, other: object) -> bool:
        """Equal start, step bounds and moves (by their keys, of the same kind)."""
        return (isinstance(other, ArrayCourse) and type(self.moves) is type(other.moves)
                and self.start == other.start and np.array_equal(self.bounds, other.bounds)
                and np.array_equal(self.moves.keys(), other.moves.keys()))


#: The name of :class:`ArrayCourse` when only arms had one.
ArmCourse = ArrayCourse


class ListCourse:
    """A plan of any system: its moves as objects, states by the system's ``advance``."""

    def __init__(self, start: str, moves: Sequence[Any], bounds: np.ndarray,
                 advance: Callable[[str, Sequence[Any]], str]) -> None:
        b = np.asarray(bounds, dtype=np.int64).tolist()
        self.start = start
        self._steps = [tuple(moves[i:j]) for i, j in pairwise(b)]
        self._advance = advance
        self._states: list[str] | None = None

    @property
    def num_steps(self) -> int:
        return len(self._steps)

    def links_moved(self) -> None:
        """Unknown: the moves are the model's objects (``None``)."""
        return None

    def step(self, k: int) -> tuple[Any, ...]:
        return self._steps[k]

    def iter_steps(self) -> Iterator[tuple[Any, ...]]:
        return iter(self._steps)

    def _all_states(self) -> list[str]:
        if self._states is None:
            states = [self.start]
            for step in self._steps:
                states.append(self._advance(states[-1], step))
            self._states = states
        return self._states

    def state(self, k: int) -> str:
        return self._all_states()[k]

    def iter_states(self) -> Iterator[str]:
        return iter(self._all_states())

    def iter_step_json(self) -> Iterator[str]:
        return (json.dumps([m.to_json() for m in step]) for step in self._steps)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ListCourse) and self.start == other.start and self._steps == other._steps


class _View(Sequence[Any]):
    """A read-only sequence computed item by item from a course."""

    def __init__(self, course: ArrayCourse | ListCourse) -> None:
        self._course = course

    def _item(self, k: int) -> Any:
        raise NotImplementedError

    def __getitem__(self, k: Any) -> Any:
        if isinstance(k, slice):
            return tuple(self[j] for j in range(*k.indices(len(self))))
        if not -len(self) <= k < len(self):
            raise IndexError(k)
        return self._item(k % len(self))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str) or len(other) != len(self):
            return NotImplemented if not isinstance(other, Sequence) else False
        return all(x == y for x, y in zip(self, other, strict=True))

    __hash__ = None  # type: ignore[assignment]

    def __add__(self, other: Sequence[Any]) -> tuple[Any, ...]:
        """Concatenation gives a tuple, as the tuples the plan held before."""
        return tuple(self) + tuple(other)

    def __radd__(self, other: Sequence[Any]) -> tuple[Any, ...]:
        return tuple(other) + tuple(self)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self)} items)"


class StepsView(_View):
    """The steps of a plan, each a tuple of simultaneous moves, built when read."""

    def __len__(self) -> int:
        return self._course.num_steps

    def _item(self, k: int) -> tuple[Any, ...]:
        return self._course.step(k)

    def __iter__(self) -> Iterator[tuple[Any, ...]]:
        return self._course.iter_steps()


class StatesView(_View):
    """The states of a plan (the start, then one after each step), computed when read."""

    def __len__(self) -> int:
        return self._course.num_steps + 1

    def _item(self, k: int) -> str:
        return self._course.state(k)

    def __iter__(self) -> Iterator[str]:
        return self._course.iter_states()
