"""The face numbers of ``QR_n`` and ``SR_n`` from the paper's generating functions.

``quadrant``  ``QR_n``: the coefficient of ``x^n`` in
    ``sum q_{n,d} x^n y^d = (1 + xy) / (1 - 2x - x^2 y)`` (the proposition after
    Theorem ``th:QR``; :data:`QUADRANT_GF`).
``strip``  ``SR_n``: likewise from ``(1 + x + xy + x^2 y) / (1 - x - x^2 - x^3 y)``
    (the proposition after Theorem ``th:SR``; :data:`STRIP_GF`).

The recurrence of the denominator runs on polynomials in ``y`` packed into Python
integers (:class:`~.packing.Packing`), with ``b`` bits per coefficient bounded
beforehand by the same recurrence at ``y = 1``.

>>> gf_coefficient(STRIP_GF, 9)          # SR_9: 89 states, 164 edges, 89 squares, 13 cubes
(89, 164, 89, 13)
"""
from __future__ import annotations

from typing import NamedTuple

from .packing import Packing, phase_ends

__all__ = ["QUADRANT_GF", "STRIP_GF", "RationalGF", "gf_coefficient"]


class RationalGF(NamedTuple):
    """``sum_n p_n(y) x^n = N(x, y) / (1 - sum_j x^j c_j(y))`` with nonnegative integer
    coefficients: ``numerator[i]`` and ``steps[j - 1]`` are the coefficients, in ``y``,
    of ``x^i`` in ``N`` and of ``c_j``."""

    numerator: tuple[tuple[int, ...], ...]
    steps: tuple[tuple[int, ...], ...]


#: ``(1 + xy) / (1 - 2x - x^2 y)``: the cubes of ``QR_n`` (partial NE-paths).
QUADRANT_GF = RationalGF(numerator=((1,), (0, 1)), steps=((2,), (0, 1)))

#: ``(1 + x + xy + x^2 y) / (1 - x - x^2 - x^3 y)``: the cubes of ``SR_n`` (partial F-paths).
STRIP_GF = RationalGF(numerator=((1,), (1, 1), (0, 1)), steps=((1,), (1,), (0, 1)))


def gf_coefficient(gf: RationalGF, n: int) -> tuple[int, ...]:
    """The coefficients, in ``y``, of ``x^n`` in a :class:`RationalGF`.

    >>> gf_coefficient(QUADRANT_GF, 2), gf_coefficient(STRIP_GF, 3)
    ((4, 3), (5, 4))
    """
    one = Packing(1, 0, 1, at_one=True)
    at_one: list[int] = []
    past: list[int] = []
    for m in range(n + 1):  # p_m(1): plain integers, bounds on every coefficient of p_m
        past = _series_step(gf, m, past, one)
        at_one.append(past[0])
    pk, past, start = one, [], 0
    for end in phase_ends(n + 1):
        new = Packing(1, max(at_one[start:end]), n + 2)
        past, pk = [new.repack(q, pk) for q in past], new
        for m in range(start, end):
            past = _series_step(gf, m, past, pk)
        start = end
    return pk.coefficients(past[0])


def _series_step(gf: RationalGF, m: int, past: list[int], pk: Packing) -> list[int]:
    """``[p_m, p_{m-1}, ...]`` from ``past = [p_{m-1}, p_{m-2}, ...]``:
    ``p_m = N_m + sum_j c_j p_{m-j}``."""
    p = pk.times(gf.numerator[m], 1) if m < len(gf.numerator) else 0
    for c, q in zip(gf.steps, past, strict=False):  # fewer past terms than steps at first
        p += pk.times(c, q)
    return [p, *past[:len(gf.steps) - 1]]
