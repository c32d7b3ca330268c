"""Exact numbers of states and cubes of the arms' state complexes, without listing states.

The f-vector ``(f_0, f_1, ...)`` of a state complex (``f_d`` = number of ``d``-cubes,
``f_0`` = number of states) is the polynomial ``f(y) = sum_d f_d y^d``; this package
computes it exactly, as Python integers, for arms of up to
:data:`~robot_pip_planner.models.arms.MAX_LINKS` links.

``quadrant``, ``strip``  ``QR_n`` and ``SR_n`` from the paper's generating functions
    (:mod:`.series`).
``tunnel``  the arm in a tunnel of width ``w`` (Ardila, Bastidas, Ceballos, Guo): a
    transfer over the links (:mod:`.exact` says what it counts), run from both ends
    on numpy arrays of exact limbs and met in the middle modulo primes
    (:mod:`.tunnel`); :func:`~.exact.exact_tunnel_f_vector` is the same transfer with
    Python integers only, the reference, and the faster way for small complexes.

Modules: :mod:`.packing` (polynomials packed into Python integers), :mod:`.series`,
:mod:`.exact`, :mod:`.limbs` (exact integers as numpy limbs), :mod:`.tiles` (a
transfer's arrays, cut for the cache), :mod:`.transfer` (the tunnel's steps),
:mod:`.crt` (sums of products modulo primes), :mod:`.blas` (one BLAS thread for those),
:mod:`.tunnel`.

Examples
--------
>>> c = count_complex("strip", 9)
>>> c.states, c.f_vector, c.euler_characteristic
(89, (89, 164, 89, 13), 1)
>>> count_complex("tunnel", 6, width=2).f_vector
(53, 81, 30, 1)
>>> len(str(count_complex("strip", 2000).states))    # the Fibonacci number F_2002
419
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...errors import InvalidInputError
from ..arms import MAX_LINKS
from ..tunnel import DEFAULT_WIDTH, MAX_WIDTH
from .series import QUADRANT_GF, STRIP_GF, RationalGF, gf_coefficient
from .tunnel import tunnel_f_vector

__all__ = [
    "COUNTABLE_ARMS",
    "MAX_COUNT_WIDTH",
    "QUADRANT_GF",
    "STRIP_GF",
    "ComplexCounts",
    "RationalGF",
    "count_complex",
    "gf_coefficient",
    "tunnel_f_vector",
]

#: Arms whose counts are computed here (the others need enumeration).
COUNTABLE_ARMS: tuple[str, ...] = ("quadrant", "strip", "tunnel")

#: Largest tunnel width counted (the tunnel arm's own bound); the time grows with
#: ``min(width, links)`` (see benchmarks/bench_counts.py).
MAX_COUNT_WIDTH = MAX_WIDTH


class ComplexCounts(NamedTuple):
    """The counted state complex of an arm: its f-vector, states and Euler characteristic."""

    arm: str
    links: int
    width: int
    f_vector: tuple[int, ...]

    @property
    def states(self) -> int:
        """Number of states (vertices), ``f_0``."""
        return self.f_vector[0]

    @property
    def euler_characteristic(self) -> int:
        """Alternating sum of the f-vector (1 for a finite CAT(0) cube complex)."""
        return sum(f if d % 2 == 0 else -f for d, f in enumerate(self.f_vector))

    def to_json(self) -> dict[str, object]:
        """The JSON object of ``complex --count`` (integers stay exact)."""
        return {"arm": self.arm, "links": self.links, "width": self.width, "states": self.states,
                "f_vector": list(self.f_vector), "euler_characteristic": self.euler_characteristic}


def count_complex(arm: str, links: int, width: int | None = None) -> ComplexCounts:
    """Count the states and the cubes of every dimension of an arm's state complex.

    ``arm`` is one of :data:`COUNTABLE_ARMS`; ``links`` is in ``1..MAX_LINKS``; ``width``
    is the tunnel's (default :data:`~robot_pip_planner.models.tunnel.DEFAULT_WIDTH`, at most
    :data:`MAX_COUNT_WIDTH`) and, if given for the quadrant or the strip, must be their
    own (``links``, 1).  Bad input raises :class:`InvalidInputError`.

    >>> count_complex("quadrant", 3)
    ComplexCounts(arm='quadrant', links=3, width=3, f_vector=(8, 8, 1))
    >>> count_complex("tunnel", 5, width=65)
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidInputError: the tunnel's width must be an integer in 1..64, got 65
    """
    if arm not in COUNTABLE_ARMS:
        raise InvalidInputError(
            f"counts exist only for the arms {', '.join(COUNTABLE_ARMS)}, not {str(arm)[:60]!r}"
        )
    if not _is_int(links) or not 1 <= links <= MAX_LINKS:
        raise InvalidInputError(f"links must be an integer between 1 and {MAX_LINKS}, got {links!r}")
    n = int(links)
    if arm == "tunnel":
        w = DEFAULT_WIDTH if width is None else width
        if not _is_int(w) or not 1 <= w <= MAX_COUNT_WIDTH:
            raise InvalidInputError(f"the tunnel's width must be an integer in 1..{MAX_COUNT_WIDTH}, got {w!r}")
        return ComplexCounts(arm, n, int(w), tunnel_f_vector(n, int(w)))
    own = n if arm == "quadrant" else 1
    if width is not None and (not _is_int(width) or width != own):
        raise InvalidInputError(f"the {arm} arm with {n} links has width {own}, not {width!r}")
    gf = QUADRANT_GF if arm == "quadrant" else STRIP_GF
    return ComplexCounts(arm, n, own, gf_coefficient(gf, n))


def _is_int(x: object) -> bool:
    return isinstance(x, int | np.integer) and not isinstance(x, bool)
