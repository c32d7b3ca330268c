"""The arms whose PIP is a stack of chains: the hopping-particle views of the quadrant
and strip arms (sections ``sec:Qparticles`` and ``sec:Sparticles``).

Element ``(k, t)`` of the PIP is particle ``k``'s ``t``-th move: ``t = 1`` flips link
``n`` from ``E`` to vertical, ``t > 1`` switches links ``n+1-t, n+2-t`` from ``E V`` to
``V E``.  Within a particle the moves form a chain; particle ``k+1`` makes its ``t``-th
move only after particle ``k`` made its ``(t + gap)``-th (:attr:`ParticleArm.particle_gap`:
1 for the quadrant, 2 for the strip, whose particles repel).  A state's ideal is read off
its vertical set: particle ``k`` at slot ``a`` has made ``n + 1 - a`` moves (Propositions
``prop:bijQ``, ``prop:bijS``).

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("strip", 4)
>>> arm.element_name(0), arm.describe_element(0)
('(1,1)', Move(links=(4,), from_dirs='E', to_dirs='N'))
"""
from __future__ import annotations

import itertools
from bisect import bisect_right
from collections.abc import Iterable, Sequence
from functools import cached_property
from typing import Any, cast

import numpy as np

from ..poset.ideals import check_consistent_ideal
from ..poset.intervals import Interval, interval
from ..poset.pip import PIP, PIPView
from .base import Move
from .grid import Arm
from .moves import MoveArrays

__all__ = ["ParticleArm"]


class _ChainNames(Sequence[tuple[int, int]]):
    """Lazy element names ``(k, t)`` of a PIP stored chain by chain."""

    def __init__(self, offsets: np.ndarray) -> None:
        self._off = offsets.tolist()

    def __len__(self) -> int:
        n: int = self._off[-1]
        return n

    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if not -len(self) <= i < len(self):
            raise IndexError(i)
        i %= len(self)
        k = bisect_right(self._off, i)
        return (k, i - self._off[k - 1] + 1)


class ParticleArm(Arm):
    """An arm whose PIP is a stack of particle chains (see the module docstring); a
    subclass gives :attr:`chain_lengths`."""

    @cached_property
    def pip(self) -> PIPView:
        """The PIP of the state complex rooted at :attr:`home` (built in O(|P|))."""
        lengths = self.chain_lengths
        off = np.zeros(len(lengths) + 1, dtype=np.int64)
        np.cumsum(lengths, out=off[1:])
        total = int(off[-1])
        idx = np.arange(total, dtype=np.int64)
        chain_end = np.zeros(total, dtype=bool)
        chain_end[off[1:] - 1] = True
        within = np.stack([idx[~chain_end], idx[~chain_end] + 1], axis=1)
        cross = []
        gap = self.particle_gap
        for k in range(1, len(lengths)):  # (k, t + gap) < (k + 1, t) for t = 1 .. L_{k+1}
            t = np.arange(1, lengths[k] + 1, dtype=np.int64)
            cross.append(np.stack([off[k - 1] + t + gap - 1, off[k] + t - 1], axis=1))
        covers = np.concatenate([within] + cross) if cross else within
        self._offsets = off
        return PIP(total, covers, names=_ChainNames(off), validate=False)

    @property
    def chain_lengths(self) -> list[int]:
        """Number of moves of particle ``k = 1, 2, ...``."""
        raise NotImplementedError

    #: particle k+1's t-th move needs particle k's (t + gap)-th move.
    particle_gap = 1

    def _off(self) -> np.ndarray:
        self.pip  # noqa: B018 - builds the offsets
        return self._offsets

    def vertical_direction(self, k: int) -> str:
        """Direction of the ``k``-th vertical link (particle ``k``)."""
        return "N"

    def rank_if_cheap(self, word: str) -> int | None:
        """``len(ideal(word))`` from the vertical set alone: ``n + 1 - a`` moves of the
        particle at slot ``a`` (for the strip, ``{1,4,7,9}`` has rank 19)."""
        return sum(self.links + 1 - a for a in self.vertical(word))

    def ideal(self, word: str) -> frozenset[int]:
        """The consistent order ideal of ``P`` of state ``word`` (Propositions
        ``prop:bijQ``, ``prop:bijS``): particle ``k`` at slot ``a`` has made
        ``n + 1 - a`` moves."""
        self.check_word(word)
        off = self._off()
        n = self.links
        return frozenset(
            itertools.chain.from_iterable(
                range(int(off[k]), int(off[k]) + n + 1 - a) for k, a in enumerate(self.vertical(word))
            )
        )

    def ideal_array(self, word: str) -> np.ndarray:
        """:meth:`ideal` as a sorted integer array (built without Python sets)."""
        self.check_word(word)
        pos = np.array(self.vertical(word), dtype=np.int64)
        counts = self.links + 1 - pos
        before = np.cumsum(counts) - counts
        out: np.ndarray = np.arange(int(counts.sum()), dtype=np.int64) + np.repeat(self._off()[: len(pos)] - before, counts)
        return out

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` from ``a`` to ``b``, from the ideals as arrays."""
        return interval(self.pip, self.ideal_array(a), self.ideal_array(b))

    def move_arrays(self, iv: Interval) -> MoveArrays:
        """The moves of the elements of the interval ``iv`` (adding each, as
        :meth:`describe_element`), as arrays in ``iv``'s order."""
        off = self._off()
        ids = iv.ids if iv.ids is not None else np.array(iv.elements, dtype=np.int64)
        k = np.searchsorted(off, ids, side="right")
        t = ids - off[k - 1] + 1
        v = self._vertical_codes(k)
        flip = t == 1
        e = np.full(len(t), ord("E"), dtype=np.uint8)
        zero = np.zeros(len(t), dtype=np.uint8)
        return MoveArrays(np.where(flip, self.links, self.links + 1 - t), np.where(flip, 1, 2).astype(np.int8),
                          np.stack([e, np.where(flip, zero, v)], axis=1), np.stack([v, np.where(flip, zero, e)], axis=1))

    def _vertical_codes(self, k: np.ndarray) -> np.ndarray:
        """ASCII codes of the directions of the vertical links number ``k`` (as :meth:`vertical_direction`)."""
        return np.full(len(k), ord("N"), dtype=np.uint8)

    def state(self, ideal: Iterable[int]) -> str:
        """The state of a consistent order ideal (inverse of :meth:`ideal`)."""
        s = check_consistent_ideal(self.pip, ideal)
        off = self._off()
        if not s:
            return self.home
        counts = np.bincount(np.searchsorted(off, np.fromiter(s, dtype=np.int64), side="right") - 1,
                             minlength=len(off) - 1)
        n = self.links
        pos = [n + 1 - int(c) for c in counts if c]
        return self._word_from_vertical(pos)

    def element_coordinates(self, i: int) -> tuple[int, int]:
        """PIP element ``i`` as ``(k, t)``: particle ``k``'s ``t``-th move."""
        k, t = cast(tuple[int, int], self.pip.name(i))
        return k, t

    def describe_element(self, i: int) -> Move:
        """The physical move of PIP element ``i`` (adding it to an ideal)."""
        k, t = self.element_coordinates(i)
        v = self.vertical_direction(k)
        n = self.links
        if t == 1:
            return Move((n,), "E", v)
        return Move((n + 1 - t, n + 2 - t), "E" + v, v + "E")

    def element_slot(self, i: int) -> int | None:
        """Particle ``k``'s ``t``-th move brings it to slot ``n + 1 - t``."""
        _, t = self.element_coordinates(i)
        return self.links + 1 - t

    def element_name(self, i: int) -> str:
        """A short name for PIP element ``i``: particle ``k``'s ``t``-th move."""
        k, t = self.element_coordinates(i)
        return f"({k},{t})"
