"""Sums of products of polynomials with huge coefficients, by the Chinese remainder theorem.

:func:`product_sum` computes ``c(y) = sum_s a_s(y) b_s(y)`` for a few hundred pairs of
polynomials whose coefficients are exact integers held as limbs (:mod:`.limbs`), cut
into 24-bit :func:`pieces`: modulo each of a few hundred primes ``2^22 < p < 2^23``
(:data:`PRIME_BITS`), where all of it is matrix products in ``float64`` (BLAS), and then
exactly by the Chinese remainder theorem (:func:`reconstruct`).  Why the floating point
is exact:

* every value is an integer, and an integer below ``2^53`` in size is a ``float64``;
* residues are *balanced*: ``r = x - rint(x / p) p`` with ``|x| < 2^53 - 2^23``.  The
  quotient is below ``2^31``, computed with a relative error below ``2^-51``, so
  ``rint`` is off by less than ``1/2 + 2^-20`` and ``|r| <= p/2 + 8 <= 2^22 + 8``
  (:func:`balanced_mod`); ``rint(x / p) p`` and ``r`` are integers below ``2^53``, exact;
* a product of two residues is below ``(2^22 + 8)^2`` and a dot product adds at most
  :data:`MAX_DOT_TERMS` of them to a residue, so every partial sum, in whatever order
  BLAS adds, is an integer below ``2^53 - 2^23`` and exact; so are the residues of a
  number, dot products of its pieces (below ``2^24``) and of ``2^(24 j) mod p`` (below
  ``2^22`` in size), at most :data:`_PIECES_PER_DOT` at a time;
* Karatsuba's sums and differences, and the sums along a grid's antidiagonals, add a
  few residues, or at most a degree's worth: far below ``2^53``.

The primes are enough when their product exceeds a bound on every coefficient
(:func:`crt_primes`): a nonnegative integer below the product is its residues' only
preimage there.

>>> a = np.array([[[3, 0], [1, 0]]], dtype=np.uint64)      # one pair: a(y) = 3 + y
>>> b = np.array([[[2**50, 0], [0, 0], [5, 0]]], dtype=np.uint64)  # as limbs (2 each)
>>> primes = crt_primes(2**60)
>>> reconstruct(product_sum(pieces(a), pieces(b), primes), primes) == [3 * 2**50, 2**50, 15, 5]
True
"""
from __future__ import annotations

import math
from functools import cache

import numpy as np
import numpy.typing as npt

from ...errors import InvalidInputError
from .blas import one_blas_thread
from .limbs import LIMB_BITS, Limbs, settle

__all__ = [
    "EXACT_BELOW", "KARATSUBA_DEGREES", "MAX_BOUND_BITS", "MAX_DOT_TERMS", "PRIMES_PER_BATCH", "PRIMES_PER_GROUP", "PRIME_BITS",
    "RESIDUE_BOUND", "ROWS_PER_BATCH", "Pieces", "balanced_mod", "crt_primes", "pieces", "product_sum", "reconstruct",
]

#: The primes are the largest below ``2^PRIME_BITS``.
PRIME_BITS = 23

#: Where :func:`balanced_mod` is exact: integers ``x`` with ``|x| < EXACT_BELOW``.
EXACT_BELOW = (1 << 53) - (1 << PRIME_BITS)

#: Most bits of the numbers :func:`crt_primes` finds primes for (the tunnel's ``f(1)`` has
#: at most about 4200 at 2000 links; a few thousand primes, all above ``2^22``).
MAX_BOUND_BITS = 1 << 16

#: A bound on the size of balanced residues (see the module docstring).
RESIDUE_BOUND = (1 << (PRIME_BITS - 1)) + 8

#: Most products of two residues that one exact ``float64`` dot product adds to a
#: residue (511).
MAX_DOT_TERMS = (EXACT_BELOW - 1 - RESIDUE_BOUND) // RESIDUE_BOUND ** 2

#: Primes whose products are computed together (their matrices stay a few tens of MB).
PRIMES_PER_BATCH = 8

#: Primes whose residues are taken together (those of both sides stay a few tens of MB).
PRIMES_PER_GROUP = 32

#: Below this many degrees, a sum of products is computed from the grid of all products
#: of coefficients, above it by Karatsuba's three half-size products.
KARATSUBA_DEGREES = 256

#: Numbers whose residues are computed together.
ROWS_PER_BATCH = 1 << 13

#: Bits of the pieces a limb is cut into before its residues are taken.
_PIECE_BITS = LIMB_BITS // 2

#: Pieces of limbs one exact dot product adds to a residue: a piece is below ``2^24``,
#: a balanced power of 2 modulo ``p`` below ``2^22`` in size (127).
_PIECES_PER_DOT = (EXACT_BELOW - 1 - RESIDUE_BOUND) // ((1 << _PIECE_BITS) * (1 << (PRIME_BITS - 1)))

#: Numbers the sieve of primes looks at, at a time.
_SIEVE_WINDOW = 1 << 14

Floats = npt.NDArray[np.float64]

#: Numbers cut into 24-bit pieces (:func:`pieces`).
Pieces = npt.NDArray[np.float32]


def crt_primes(bound: int) -> tuple[int, ...]:
    """The fewest of the largest primes below ``2^PRIME_BITS`` whose product exceeds
    ``bound`` (of at most :data:`MAX_BOUND_BITS` bits).

    >>> crt_primes(10)
    (8388593,)
    >>> len(crt_primes(2**1000))                    # each prime holds almost 23 bits
    44
    """
    if bound.bit_length() > MAX_BOUND_BITS:
        raise InvalidInputError(f"the remainder theorem here takes numbers of at most {MAX_BOUND_BITS} bits, "
                                f"not {bound.bit_length()}")
    chosen: list[int] = []
    product, window = 1, 0
    while product <= bound:
        for p in _sieve_window(window):
            chosen.append(p)
            product *= p
            if product > bound:
                break
        window += 1
    return tuple(chosen)


@cache
def _sieve_window(i: int) -> tuple[int, ...]:
    """The primes of the ``i``-th window of :data:`_SIEVE_WINDOW` numbers below
    ``2^PRIME_BITS``, counted from the top, largest first."""
    hi = (1 << PRIME_BITS) - i * _SIEVE_WINDOW
    lo = hi - _SIEVE_WINDOW
    sieve = np.ones(_SIEVE_WINDOW, dtype=bool)
    for d in range(2, math.isqrt(hi) + 1):
        sieve[-lo % d::d] = False
    return tuple(int(p) for p in (np.flatnonzero(sieve) + lo)[::-1])


def pieces(x: Limbs) -> Pieces:
    """The numbers of ``x`` (``(pairs, degrees, limbs)``) cut into 24-bit pieces, lowest
    first: ``(pairs, degrees, 2 limbs)`` in ``float32``, which holds them exactly."""
    rows = x.reshape(-1, x.shape[-1])
    out = np.empty((len(rows), 2 * rows.shape[1]), dtype=np.float32)
    for r in range(0, len(rows), ROWS_PER_BATCH):
        limbs = settle(rows[r:r + ROWS_PER_BATCH])
        out[r:r + len(limbs), 0::2] = limbs & np.uint64((1 << _PIECE_BITS) - 1)
        out[r:r + len(limbs), 1::2] = limbs >> np.uint64(_PIECE_BITS)
    return out.reshape(*x.shape[:2], -1)


def product_sum(a: Pieces, b: Pieces, primes: tuple[int, ...], *, batch: int = PRIMES_PER_BATCH,
                group: int = PRIMES_PER_GROUP, karatsuba: int = KARATSUBA_DEGREES) -> Floats:
    """The balanced residues of the coefficients ``c_t`` of ``c(y) = sum_s a_s(y) b_s(y)``,
    one row per prime: ``a`` and ``b`` are the :func:`pieces` of ``(pairs, degrees,
    limbs)`` arrays.  The residues are taken ``group`` primes at a time, the products
    ``batch`` primes at a time (Karatsuba above ``karatsuba`` degrees)."""
    out = np.empty((len(primes), a.shape[1] + b.shape[1] - 1))
    with one_blas_thread():
        for g in range(0, len(primes), group):
            ra, rb = _residues(a, primes[g:g + group]), _residues(b, primes[g:g + group])  # (primes, pairs, degrees)
            for k in range(0, len(ra), batch):
                p = np.array(primes[g + k:g + min(k + batch, len(ra))], dtype=np.float64)[:, None, None]
                out[g + k:g + k + len(p)] = _karatsuba(ra[k:k + len(p)].astype(np.float64),
                                                       rb[k:k + len(p)].astype(np.float64), p, karatsuba)
    return out


def _karatsuba(a: Floats, b: Floats, p: Floats, smallest: int) -> Floats:
    """``sum_s a_s(y) b_s(y)`` modulo ``p`` for balanced residues ``(primes, pairs,
    degrees)``: Karatsuba's three half-size products (``a0 b0``, ``a1 b1`` and
    ``(a0 + a1)(b0 + b1)``) down to ``smallest`` degrees, then :func:`_grid`."""
    da, db = a.shape[2], b.shape[2]
    if min(da, db) <= smallest:
        return _grid(a, b, p)
    m = (min(da, db) + 1) // 2
    low = _karatsuba(a[:, :, :m], b[:, :, :m], p, smallest)
    high = _karatsuba(a[:, :, m:], b[:, :, m:], p, smallest)
    mid = _karatsuba(balanced_mod(_padded_sum(a[:, :, :m], a[:, :, m:]), p), balanced_mod(_padded_sum(b[:, :, :m], b[:, :, m:]), p),
                     p, smallest)
    mid[:, :low.shape[1]] -= low
    mid[:, :high.shape[1]] -= high
    out = np.zeros((len(p), max(da + db - 1, m + mid.shape[1])))
    out[:, :low.shape[1]] += low
    out[:, m:m + mid.shape[1]] += mid
    out[:, 2 * m:2 * m + high.shape[1]] += high  # at most 5 residues added: exact
    return balanced_mod(out[:, :da + db - 1], p[:, :, 0])


def _padded_sum(x: Floats, y: Floats) -> Floats:
    """``x + y`` along the last axis, the shorter one padded with zeros."""
    if x.shape[2] < y.shape[2]:
        x, y = y, x
    out = x.copy()
    out[:, :, :y.shape[2]] += y
    return out


def _grid(a: Floats, b: Floats, p: Floats) -> Floats:
    """``sum_s a_s(y) b_s(y)`` modulo ``p`` from the grid of all ``a_si b_sj``
    (summed over ``s`` by matrix products), added along its antidiagonals."""
    pairs, da, db = a.shape[1], a.shape[2], b.shape[2]
    grid = np.zeros((len(p), da, db))
    for s in range(0, pairs, MAX_DOT_TERMS):  # |grid| + a dot product < 2^53 - 2^23
        grid = balanced_mod(grid + a[:, s:s + MAX_DOT_TERMS].transpose(0, 2, 1) @ b[:, s:s + MAX_DOT_TERMS], p)
    sums = np.zeros((len(p), da + db - 1))
    for i in range(da):  # c_t adds grid[i, t - i]: at most da residues
        sums[:, i:i + db] += grid[:, i]
    return balanced_mod(sums, p[:, :, 0])


def reconstruct(residues: Floats, primes: tuple[int, ...]) -> list[int]:
    """The integers in ``0 .. prod(primes) - 1`` with these residues (one column each)."""
    whole = math.prod(primes)
    basis = [(whole // p) * pow(whole // p, -1, p) for p in primes]  # 1 modulo p, 0 modulo the others
    columns = (residues.astype(np.int64) % np.array(primes, dtype=np.int64)[:, None]).T.tolist()
    return [sum(r * e for r, e in zip(col, basis, strict=True)) % whole for col in columns]


def _residues(x: Pieces, primes: tuple[int, ...]) -> npt.NDArray[np.float32]:
    """``(primes, pairs, degrees)``: the balanced residues of the numbers whose
    :func:`pieces` are ``x``, exact in ``float32`` (below ``2^24`` in size)."""
    p = np.array(primes, dtype=np.float64)
    rows = x.reshape(-1, x.shape[-1])
    weights = np.array([[_balanced(1 << (_PIECE_BITS * j), q) for q in primes] for j in range(rows.shape[1])],
                       dtype=np.float64)
    out = np.empty((len(primes), len(rows)), dtype=np.float32)
    for r in range(0, len(rows), ROWS_PER_BATCH):
        chunk = rows[r:r + ROWS_PER_BATCH].astype(np.float64)
        acc = np.zeros((len(primes), len(chunk)))
        for j in range(0, chunk.shape[1], _PIECES_PER_DOT):  # |acc| + a dot product < 2^53 - 2^23
            acc = balanced_mod(acc + weights[j:j + _PIECES_PER_DOT].T @ chunk[:, j:j + _PIECES_PER_DOT].T, p[:, None])
        out[:, r:r + len(chunk)] = acc
    return out.reshape(len(primes), *x.shape[:2])


def _balanced(x: int, p: int) -> int:
    """``x mod p`` in ``-p/2 .. p/2``."""
    r = x % p
    return r - p if 2 * r > p else r


def balanced_mod(x: Floats, p: Floats) -> Floats:
    """The balanced residue of each integer ``|x| < 2^53 - 2^23`` modulo ``p`` (see the
    module docstring), in ``-p/2 - 8 .. p/2 + 8``.

    >>> balanced_mod(np.array([12.0, 2.0**52 + 1]), np.array([7.0, 8388593.0])).tolist()
    [-2.0, 14401.0]
    """
    q = x * (1.0 / p)
    np.rint(q, out=q)
    q *= p
    np.subtract(x, q, out=q)
    return q
