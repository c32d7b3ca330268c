"""The rooted cube complex ``X(P)`` of a PIP (Definition ``def:cubePIP``), for small ``P``.

Vertices are the consistent order ideals; for each such ideal ``I`` and each subset
``M`` of its maximal elements there is a cube ``C(I, M)`` of dimension ``|M|`` whose
vertices are ``I - S`` for ``S`` a subset of ``M``.  Hence the number of
``d``-cubes is the sum over ``I`` of ``binomial(|I_max|, d)``.

Ideals are enumerated explicitly (as Python-int bitsets), so this is for PIPs whose
complex fits in memory: a ``limit`` bounds the number of vertices.

Examples
--------
>>> from robot_pip_planner.poset.pip import PIP
>>> X = cube_complex(PIP(2, []))          # two incomparable moves: a square
>>> X.f_vector, X.euler_characteristic
((4, 4, 1), 1)
>>> cube_complex(PIP(2, [], [(0, 1)])).f_vector   # inconsistent: two edges at the root
(3, 2)
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from math import comb

from ..errors import InvalidInputError
from .pip import PIP

__all__ = ["DEFAULT_VERTEX_LIMIT", "CubeComplex", "consistent_ideals", "cube_complex"]

DEFAULT_VERTEX_LIMIT = 2_000_000


@dataclass(frozen=True)
class CubeComplex:
    """``X(P)``: its vertices (ideals as bitsets, bit ``i`` = element ``i``) and face counts."""

    pip: PIP
    ideals: tuple[int, ...]
    max_counts: tuple[int, ...]

    @property
    def f_vector(self) -> tuple[int, ...]:
        """Number of ``d``-cubes for ``d = 0, 1, ...`` (no trailing zeros)."""
        top = max(self.max_counts, default=0)
        return tuple(sum(comb(m, d) for m in self.max_counts) for d in range(top + 1))

    @property
    def euler_characteristic(self) -> int:
        """Alternating sum of the f-vector; 1 for every finite CAT(0) cube complex."""
        return sum((-1) ** d * f for d, f in enumerate(self.f_vector))

    def cubes(self, dim: int | None = None) -> Iterator[tuple[frozenset[int], frozenset[int]]]:
        """Yield every cube ``C(I, M)`` (of dimension ``dim``, or all) as the pair
        ``(I, M)`` of frozensets; its vertices are ``I - S`` for ``S`` within ``M``.

        >>> from robot_pip_planner.poset.pip import PIP
        >>> sorted((sorted(i), sorted(m)) for i, m in cube_complex(PIP(2, [])).cubes(1))
        [([0], [0]), ([0, 1], [0]), ([0, 1], [1]), ([1], [1])]
        """
        from itertools import combinations

        for ideal in self.ideals:
            top = sorted(_bits(ideal & self._maximal_mask(ideal)))
            sizes = range(len(top) + 1) if dim is None else (dim,)
            for d in sizes:
                for m in combinations(top, d):
                    yield _bits(ideal), frozenset(m)

    def ideal_sets(self) -> list[frozenset[int]]:
        """The vertices as frozensets of elements."""
        return [_bits(b) for b in self.ideals]

    def edges(self) -> list[tuple[int, int]]:
        """The 1-skeleton as pairs of bitsets ``(I - {m}, I)`` for ``m`` maximal in ``I``."""
        out = []
        for ideal in self.ideals:
            for m in _bits(ideal & self._maximal_mask(ideal)):
                out.append((ideal & ~(1 << m), ideal))
        return out

    def _maximal_mask(self, ideal: int) -> int:
        up = self._upper_masks
        return sum(1 << x for x in _bits(ideal) if not up[x] & ideal)

    @cached_property
    def _upper_masks(self) -> list[int]:
        return _masks(self.pip)[1]


def _bits(b: int) -> frozenset[int]:
    out = []
    while b:
        low = b & -b
        out.append(low.bit_length() - 1)
        b ^= low
    return frozenset(out)


def _masks(pip: PIP) -> tuple[list[int], list[int], list[int]]:
    n = len(pip)
    lower = [sum(1 << y for y in pip.lower_covers(x)) for x in range(n)]
    upper = [sum(1 << y for y in pip.upper_covers(x)) for x in range(n)]
    partner = [sum(1 << y for y in pip.inconsistent_partners(x)) for x in range(n)]
    return lower, upper, partner


def consistent_ideals(pip: PIP, *, limit: int = DEFAULT_VERTEX_LIMIT) -> list[int]:
    """All consistent order ideals of ``pip`` as bitsets, in breadth-first order
    from the empty ideal.  Raises :class:`InvalidInputError` past ``limit``."""
    lower, _, partner = _masks(pip)
    n = len(pip)
    seen = {0}
    order = [0]
    head = 0
    while head < len(order):
        ideal = order[head]
        head += 1
        for x in range(n):
            bit = 1 << x
            if ideal & bit or (lower[x] & ~ideal) or (partner[x] & ideal):
                continue
            nxt = ideal | bit
            if nxt not in seen:
                seen.add(nxt)
                order.append(nxt)
                if len(order) > limit:
                    raise InvalidInputError(
                        f"X(P) has more than {limit} vertices; raise the limit or use a smaller PIP"
                    )
    return order


def cube_complex(pip: PIP, *, limit: int = DEFAULT_VERTEX_LIMIT) -> CubeComplex:
    """Enumerate ``X(P)``: its vertices and, per vertex, the number of maximal elements."""
    ideals = consistent_ideals(pip, limit=limit)
    _, upper, _ = _masks(pip)
    counts = []
    for ideal in ideals:
        counts.append(sum(1 for x in _bits(ideal) if not upper[x] & ideal))
    return CubeComplex(pip, tuple(ideals), tuple(counts))
