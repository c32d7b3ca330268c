"""Polynomials in ``y`` packed into one Python integer (Kronecker substitution).

A :class:`Packing` puts one polynomial per height ``0..heights-1`` into one integer: the
coefficient of ``y^d`` at height ``h`` takes ``bits`` bits (a multiple of 8) at
``(d * heights + h) * bits``, so adding packed integers adds every coefficient at once
and shifting by ``y_shift`` bits multiplies by ``y``.  The slots are wide enough for a
bound given beforehand; nothing checks it afterwards, so the callers bound first.

>>> pk = Packing(2, 200, 3)              # two heights, coefficients up to 200, degrees < 3
>>> x = pk.times((1, 2), 1 + (5 << pk.bits))   # (1 + 2y) * (1 at height 0, 5 at height 1)
>>> pk.coefficients(x)                   # summed over the heights
(6, 12)
"""
from __future__ import annotations

import numpy as np

__all__ = ["PHASES", "Packing", "phase_ends"]

#: Number of phases of a packed computation; each packs coefficients as tightly as the
#: counts of its last step allow (fewer bits early on).
PHASES = 8


class Packing:
    """Polynomials in ``y``, one per height, packed into one integer (see the module
    docstring).  With ``at_one`` there is a single degree block and multiplying by ``y``
    is the identity: the polynomials are evaluated at ``y = 1``."""

    def __init__(self, heights: int, bound: int, degrees: int, *, at_one: bool = False) -> None:
        self.heights = heights
        self.nbytes = max(1, -(-bound.bit_length() // 8))
        self.bits = 8 * self.nbytes
        self.blocks = 1 if at_one else degrees
        self.y_shift = 0 if at_one else self.bits * heights

    def mask(self, keep: range) -> int:
        """Ones in the slots of the heights in ``keep``, in every degree block."""
        block = b"".join((b"\xff" if h in keep else b"\x00") * self.nbytes for h in range(self.heights))
        return int.from_bytes(block * self.blocks, "little")

    def times(self, poly: tuple[int, ...], x: int) -> int:
        """``poly(y) * x`` for a polynomial with small nonnegative coefficients."""
        out = 0
        for i, a in enumerate(poly):
            if a:
                t = x << (i * self.y_shift) if i else x
                term = t if a == 1 else a * t
                out = out + term if out else term  # no copy of the first term
        return out

    def slots(self, x: int) -> np.ndarray:
        """The coefficients of ``x`` as a ``(slots, nbytes)`` array of bytes."""
        count = -(-x.bit_length() // self.bits) or 1
        raw = x.to_bytes(count * self.nbytes, "little")
        return np.frombuffer(raw, dtype=np.uint8).reshape(count, self.nbytes)

    def repack(self, x: int, old: Packing) -> int:
        """``x`` packed by ``old`` (with no wider slots, the same heights), packed by ``self``."""
        if old.nbytes == self.nbytes:
            return x
        src = old.slots(x)
        out = np.zeros((len(src), self.nbytes), dtype=np.uint8)
        out[:, :old.nbytes] = src
        return int.from_bytes(out.tobytes(), "little")

    def coefficients(self, x: int, count: int | None = None) -> tuple[int, ...]:
        """The coefficients ``c_d`` of ``x``, summed over the heights: the first ``count``
        (zeros padded), or all without trailing zeros."""
        raw = self.slots(x).tobytes()
        per_block = self.heights * self.nbytes
        out = [
            sum(int.from_bytes(raw[k:k + self.nbytes], "little") for k in range(b, b + per_block, self.nbytes))
            for b in range(0, len(raw), per_block)
        ]
        if count is not None:
            return tuple(out[:count] + [0] * (count - len(out)))
        while len(out) > 1 and out[-1] == 0:
            out.pop()
        return tuple(out)


def phase_ends(steps: int) -> list[int]:
    """Where the :data:`PHASES` phases of ``steps`` steps end.

    >>> phase_ends(20), phase_ends(3)
    ([2, 5, 7, 10, 12, 15, 17, 20], [1, 2, 3])
    """
    phases = min(PHASES, steps)
    return [steps * (j + 1) // phases for j in range(phases)]
