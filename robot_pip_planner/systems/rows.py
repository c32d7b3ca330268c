"""States of the explicit state complex as rows of label indices, and their keys.

:func:`~robot_pip_planner.systems.complex.explore` holds a state as a row of label
indices (``uint8``, one per vertex) and finds it again through a hashable key: the row
packed into one integer when its labels fit in 64 bits, its bytes otherwise.

Examples
--------
>>> import numpy as np
>>> RowPacker(num_vertices=3, num_labels=2).keys(np.array([[1, 0, 1], [0, 1, 1]], dtype=np.uint8))
[5, 6]
>>> RowPacker(num_vertices=33, num_labels=4).fits     # 2 bits x 33 vertices > 64
False
"""
from __future__ import annotations

from typing import TypeAlias, cast

import numpy as np
import numpy.typing as npt

__all__ = ["Key", "RowPacker", "Rows"]

#: Rows of label indices, one per state.
Rows: TypeAlias = npt.NDArray[np.uint8]
#: A state's key: its row packed into an integer, or its bytes.
Key: TypeAlias = int | bytes


class RowPacker:
    """Turns rows of ``num_vertices`` label indices (of ``num_labels`` labels) into keys."""

    def __init__(self, num_vertices: int, num_labels: int) -> None:
        self.bits = max(1, int(num_labels - 1).bit_length())
        self.fits = self.bits * num_vertices <= 64
        if self.fits:
            self.shifts = (np.arange(num_vertices, dtype=np.uint64) * np.uint64(self.bits))
        self.width = num_vertices

    def keys(self, rows: Rows) -> list[Key]:
        """The key of every row: Python integers (``tolist`` of ``uint64``) or bytes."""
        if not len(rows):
            return []
        if self.fits:
            packed = np.bitwise_or.reduce(rows.astype(np.uint64) << self.shifts, axis=1)
            keys: list[Key] = packed.tolist()
            return keys
        rows = np.ascontiguousarray(rows)
        # a void dtype without fields lists its items as bytes (numpy's stubs allow tuples too)
        return cast("list[Key]", rows.view(np.dtype((np.void, rows.shape[1] * rows.itemsize))).ravel().tolist())
