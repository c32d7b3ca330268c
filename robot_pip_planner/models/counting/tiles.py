"""The arrays of a transfer over the links, cut into tiles of degrees that fit a cache.

A transfer keeps, for each of its arrays, one polynomial in ``y`` per height; every
coefficient is a number of :data:`~.limbs.LIMB_BITS`-bit limbs (:mod:`.limbs`).  An array
is flat: degree-major, then the ``heights + 1`` slots of a degree (the last one, the
*guard*, is always zero), then the limbs.  So a move one height up or down is an offset
of ``limbs`` elements, a factor ``y`` is an offset of one degree (a *row*), and a step is
a few numpy additions of long contiguous ranges.

The degrees are cut into :class:`Tile` s of about :data:`TILE_ELEMENTS` elements per array,
and each window of steps runs tile after tile: a factor ``y`` only moves a count up a
degree, so a tile needs from the tile below just its top row of the two arrays read one
degree down (arrays 3 and 4), step by step; the tile below hands them over
(:meth:`Tile.run`).  Each tile has two rows below its degrees (the lower one stays zero)
and one above, so every read of a step stays inside the tile.

>>> tiles = Tiles(heights=3, degrees=10, widest=2, tile_elements=40)
>>> [(t.first, t.span) for t in tiles.tiles], tiles.row
([(0, 5), (5, 5)], 4)
"""
from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .limbs import Limbs, carry

__all__ = ["ARRAYS", "STATE_ARRAYS", "TILE_ELEMENTS", "WIDEN_LIMBS", "Slots", "Step", "Tile", "Tiles"]

#: Elements of one array of a tile: 7 such arrays of ``uint64`` stay in the level-3 cache.
TILE_ELEMENTS = 1 << 17

#: Limbs added to every number at a time, when one needs its top limb (a copy of all
#: the arrays: the fewer the better, but each is work on every step after).
WIDEN_LIMBS = 4

#: Arrays of a transfer: five of state, then two of scratch.
ARRAYS = 7

#: The arrays that hold the state (the others are scratch).
STATE_ARRAYS = 5

#: The arrays read one degree down, whose top row a tile hands to the next.
_HANDED = (3, 4)


class Slots(NamedTuple):
    """Where a tile's own degrees are: elements ``start:stop`` of each flat array, with
    ``limbs`` limbs per number and ``row`` elements per degree."""

    start: int
    stop: int
    limbs: int
    row: int

    def clear_guards(self, x: Limbs) -> None:
        """Zero the guard slot (the one above the top height) of every degree."""
        slots = self.row // self.limbs
        x[self.start:self.stop].reshape(-1, slots, self.limbs)[:, slots - 1] = 0


#: One step of a transfer: the arrays after it, from the arrays before (some rebound).
Step = Callable[[list[Limbs], Slots], list[Limbs]]


class Tile:
    """Degrees ``first .. first + span - 1`` of every array of a transfer."""

    def __init__(self, first: int, span: int, row: int) -> None:
        self.first, self.span = first, span
        self.arrays = [np.zeros((span + 3) * row, dtype=np.uint64) for _ in range(ARRAYS)]

    def slots(self, limbs: int, row: int) -> Slots:
        """The slots of this tile's own degrees."""
        return Slots(2 * row, (2 + self.span) * row, limbs, row)

    def widen(self, old: int, new: int, slots: int) -> None:
        """Give every number ``new`` limbs instead of ``old`` (the new ones zero; the
        scratch arrays start afresh)."""
        for i, x in enumerate(self.arrays):
            wide = np.zeros((self.span + 3) * slots * new, dtype=np.uint64)
            if i < STATE_ARRAYS:
                wide.reshape(-1, slots, new)[:, :, :old] = x.reshape(-1, slots, old)
            self.arrays[i] = wide

    def run(self, steps: int, step: Step, below: Limbs, at: Slots, *, first: bool, last: bool) -> Limbs:
        """Run ``steps`` steps; ``below[t]`` holds the rows of degree ``self.first - 1``
        of the handed arrays before step ``t`` (zero, and not copied, for the ``first``
        tile).  Returns this tile's top rows the same way (unless it is the ``last``)."""
        row, start, stop = at.row, at.start, at.stop
        handed = below if last else np.empty_like(below)
        s = self.arrays
        for t in range(steps):
            for j, i in enumerate(_HANDED):
                if not first:
                    s[i][row:start] = below[t, j]
                if not last:
                    handed[t, j] = s[i][stop - row:stop]
            s = step(s, at)
        self.arrays = s
        return handed


class Tiles:
    """All the degrees ``0 .. degrees - 1`` of a transfer, as tiles."""

    def __init__(self, heights: int, degrees: int, *, widest: int, tile_elements: int = TILE_ELEMENTS) -> None:
        """Numbers of one limb for now; the tiles are cut for ``widest`` limbs."""
        self.slots_per_degree = heights + 1
        self.limbs = 1
        span = max(1, tile_elements // (self.slots_per_degree * widest))
        self.tiles = [Tile(d, min(span, degrees - d), self.row) for d in range(0, degrees, span)]

    @property
    def row(self) -> int:
        """Elements of one degree of an array."""
        return self.slots_per_degree * self.limbs

    def window(self, steps: int, step: Step, top_degree: int) -> None:
        """Run ``steps`` steps on every tile that may hold a degree up to ``top_degree``
        (the others are still zero), then carry (:func:`~.limbs.carry`).  First, if a
        number uses its top limb, every number gets :data:`WIDEN_LIMBS` limbs more.  So
        each number starts below ``2^(48 (L - 1) + 1)`` (its other limbs are below
        ``2^48 + 2^16``) and, growing at most ``terms^steps < 2^16`` times (a number of a
        step adds at most ``terms`` of the step before,
        :func:`~.limbs.steps_between_carries`), fits its ``L`` limbs at every step."""
        active = [tile for tile in self.tiles if tile.first <= top_degree]
        if any(x.reshape(-1, self.limbs)[:, -1].any() for tile in active for x in tile.arrays[:STATE_ARRAYS]):
            for tile in self.tiles:
                tile.widen(self.limbs, self.limbs + WIDEN_LIMBS, self.slots_per_degree)
            self.limbs += WIDEN_LIMBS
        below = np.zeros((steps, len(_HANDED), self.row), dtype=np.uint64)
        for i, tile in enumerate(active):
            at = tile.slots(self.limbs, self.row)
            below = tile.run(steps, step, below, at, first=i == 0, last=i == len(active) - 1)
            for x in tile.arrays[:STATE_ARRAYS]:
                carry(x[at.start:at.stop])

    def take(self, degrees: int, *, pad: int = 0) -> Limbs:
        """The state as one ``(5, heights, degrees + pad, limbs)`` array (the first
        ``degrees`` degrees, then ``pad`` zero ones), emptying the tiles as it goes."""
        out = np.zeros((STATE_ARRAYS, self.slots_per_degree - 1, degrees + pad, self.limbs), dtype=np.uint64)
        for tile in self.tiles:
            count = min(tile.span, degrees - tile.first)
            for i in range(STATE_ARRAYS):
                if count > 0:
                    own = tile.arrays[i][2 * self.row:(2 + count) * self.row]
                    out[i, :, tile.first:tile.first + count] = own.reshape(count, self.slots_per_degree, -1)[:, :-1] \
                        .transpose(1, 0, 2)
            tile.arrays = []
        self.tiles = []
        return out
