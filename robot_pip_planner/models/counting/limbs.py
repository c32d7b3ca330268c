"""Exact nonnegative integers as numpy arrays of carry-save limbs.

A number is ``L`` consecutive ``uint64`` *limbs* ``x_0, ..., x_{L-1}`` worth
``sum_i x_i 2^(48 i)`` (:data:`LIMB_BITS`).  The limbs are *redundant*: they may exceed
``2^48``, so adding two numbers adds their limbs with no carry at all, which numpy does
for millions of numbers in one call.  Every few steps :func:`carry` moves each limb's
bits above 48 into the next limb.  Why nothing overflows:

* after :func:`carry` every limb is below ``2^48 + 2^16`` (its low 48 bits plus the
  carry of a limb below ``2^64``);
* a step that makes every new number a sum of at most ``terms`` old ones makes every new
  limb a sum of at most ``terms`` old limbs, so :func:`steps_between_carries` steps
  keep every limb below ``2^64``;
* if a number is below ``2^(48 L)``, so is each term ``x_i 2^(48 i)``: its top limb is
  below ``2^48`` and carries nothing out.  The transfers give every number a limb more
  before it could need it (:meth:`~.tiles.Tiles.window`), so ``L`` limbs always suffice
  and the carry of a number's top limb, which :func:`carry` adds to the next number's
  first limb, is zero.

>>> x = np.array([2**48 + 5, 7, 0], dtype=np.uint64)    # 5 + 8 * 2^48, redundant
>>> carry(x)
>>> x.tolist(), to_ints(x.reshape(1, 3))
([5, 8, 0], [2251799813685253])
"""
from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["LIMB_BITS", "Limbs", "carry", "limbs_for", "settle", "steps_between_carries", "to_ints"]

#: Bits of a number held by each ``uint64`` limb.
LIMB_BITS = 48

_SHIFT = np.uint64(LIMB_BITS)
_MASK = np.uint64((1 << LIMB_BITS) - 1)

#: An array of limbs.
Limbs = npt.NDArray[np.uint64]


def limbs_for(bound: int) -> int:
    """How many limbs hold every number from 0 to ``bound``.

    >>> limbs_for(0), limbs_for(2**48 - 1), limbs_for(2**48)
    (1, 1, 2)
    """
    return max(1, -(-bound.bit_length() // LIMB_BITS))


def steps_between_carries(terms: int) -> int:
    """Most steps whose numbers are sums of at most ``terms`` numbers of the step before
    that keep limbs below ``2^64``, starting from limbs below ``2^48 + 2^16``.

    >>> steps_between_carries(3), steps_between_carries(5)
    (10, 6)
    """
    steps, limb = 0, (1 << LIMB_BITS) + (1 << (64 - LIMB_BITS))
    while limb * terms < 1 << 64:
        steps, limb = steps + 1, limb * terms
    return steps


def carry(x: Limbs) -> None:
    """One carry pass, in place, over consecutive limbs: afterwards every limb is below
    ``2^48 + 2^16``.  The numbers must fit their limbs (see the module docstring)."""
    high = x >> _SHIFT
    x &= _MASK
    x[1:] += high[:-1]


def settle(rows: Limbs) -> Limbs:
    """The numbers of ``rows`` (one per row, shape ``(N, L)``, limbs below ``2^63``)
    with every limb below ``2^48``: the carries run through the whole row.  They must
    fit ``L`` limbs."""
    out = rows.copy()
    for i in range(out.shape[1] - 1):
        out[:, i + 1] += out[:, i] >> _SHIFT
        out[:, i] &= _MASK
    if (out[:, -1] >> _SHIFT).any():
        raise AssertionError("a number does not fit its limbs")
    return out


def to_ints(rows: Limbs) -> list[int]:
    """The numbers of ``rows`` (shape ``(N, L)``) as Python integers."""
    settled = settle(rows)
    # the low 6 bytes of each little-endian limb, one run of bytes per number
    raw = np.ascontiguousarray(settled.astype("<u8").view(np.uint8).reshape(len(settled), -1, 8)[:, :, :LIMB_BITS // 8])
    blob, width = raw.tobytes(), raw.shape[1] * raw.shape[2]
    return [int.from_bytes(blob[i * width:(i + 1) * width], "little") for i in range(len(settled))]
