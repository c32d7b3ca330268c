"""The numbers of vertices and cubes of ``X(P)``, by a search that stores no vertex.

The vertices of ``X(P)`` are the consistent order ideals of ``P``; an ideal ``I`` with
``m`` maximal elements is the top of ``binomial(m, d)`` cubes ``C(I, M)`` of dimension
``d`` (Definition ``def:cubePIP``; :mod:`~robot_pip_planner.poset.cube_complex` lists
them).  So the f-vector needs, per ideal, only its number of maximal elements.

The ideals are enumerated by *reverse search*: number the elements along a linear
extension; the parent of a nonempty ideal ``J`` is ``J`` minus its largest element
(which is maximal in ``J``, and ``J`` minus it is again a consistent ideal), so every
ideal is reached exactly once from the empty one, and the children of ``I`` are
``I + y`` for the elements ``y`` addable to ``I`` and larger than all of ``I``.  Those
of ``I + y`` are the children of ``I`` after ``y`` that are not inconsistent with
``y``, and the upper covers of ``y`` it makes addable; counters of lower covers,
upper covers and inconsistent partners inside the ideal are updated at each step.  The
work is linear in the number of ideals times the number of relations at an element,
and the memory is what the depth-first search still has to visit, which is bounded by
the limit: the search stops as soon as the ideals found plus those it holds to visit
exceed it.

Examples
--------
>>> from robot_pip_planner.poset.pip import PIP
>>> c = face_counts(PIP(3, [(0, 1)], [(1, 2)]))
>>> c.states, c.f_vector, c.euler_characteristic
(5, (5, 5, 1), 1)
"""
from __future__ import annotations

from math import comb
from typing import NamedTuple

from ..errors import InvalidInputError
from .cube_complex import DEFAULT_VERTEX_LIMIT
from .pip import PIP

__all__ = ["FaceCounts", "face_counts"]


class FaceCounts(NamedTuple):
    """The vertices of ``X(P)`` counted by their number of maximal elements:
    ``by_maximal[m]`` ideals have ``m`` maximal elements."""

    by_maximal: tuple[int, ...]

    @property
    def states(self) -> int:
        """The number of vertices (consistent order ideals)."""
        return sum(self.by_maximal)

    @property
    def f_vector(self) -> tuple[int, ...]:
        """Number of ``d``-cubes for ``d = 0, 1, ...`` (no trailing zeros)."""
        return tuple(sum(count * comb(m, d) for m, count in enumerate(self.by_maximal))
                     for d in range(len(self.by_maximal)))

    @property
    def euler_characteristic(self) -> int:
        """Alternating sum of the f-vector; 1 for every finite CAT(0) cube complex."""
        return sum((-1) ** d * f for d, f in enumerate(self.f_vector))


class _Search:
    """The ideal at the current node of the search, as counters over the elements
    numbered along a linear extension."""

    def __init__(self, pip: PIP) -> None:
        order = pip.topological_order().tolist()
        label = [0] * len(order)
        for k, x in enumerate(order):
            label[x] = k
        self.low = [[label[y] for y in pip.lower_covers(x)] for x in order]
        self.up = [sorted(label[y] for y in pip.upper_covers(x)) for x in order]
        self.partners = [[label[y] for y in pip.inconsistent_partners(x)] for x in order]
        self.lows_in = [0] * len(order)
        self.ups_in = [0] * len(order)
        self.blocked = [0] * len(order)
        self.maximal = 0

    def add(self, y: int) -> None:
        """Add ``y`` (addable) to the ideal."""
        for u in self.up[y]:
            self.lows_in[u] += 1
        for d in self.low[y]:
            self.ups_in[d] += 1
            self.maximal -= self.ups_in[d] == 1
        self.maximal += 1
        for q in self.partners[y]:
            self.blocked[q] += 1

    def remove(self, y: int) -> None:
        """Undo :meth:`add` of ``y``."""
        for u in self.up[y]:
            self.lows_in[u] -= 1
        for d in self.low[y]:
            self.maximal += self.ups_in[d] == 1
            self.ups_in[d] -= 1
        self.maximal -= 1
        for q in self.partners[y]:
            self.blocked[q] -= 1

    def children(self, later: list[int], y: int) -> list[int]:
        """The children of the ideal just grown by ``y``, sorted: those of its parent
        after ``y`` (``later``) that ``y`` does not block, and the upper covers of
        ``y`` it makes addable."""
        blocked, lows_in, low = self.blocked, self.lows_in, self.low
        kept = [z for z in later if not blocked[z]]
        new = [u for u in self.up[y] if lows_in[u] == len(low[u]) and not blocked[u]]
        return sorted(kept + new) if new else kept


def face_counts(pip: PIP, *, limit: int = DEFAULT_VERTEX_LIMIT) -> FaceCounts:
    """Count the vertices of ``X(P)`` by their numbers of maximal elements (see the
    module docstring); :class:`InvalidInputError` as soon as it is clear that there are
    more than ``limit`` vertices."""
    search = _Search(pip)
    by_maximal = [1]
    roots = [y for y in range(len(pip)) if not search.low[y]]
    stack: list[tuple[list[int], int]] = [(roots, 0)]
    found, pending = 1, len(roots)
    path: list[int] = []
    while stack:
        todo, i = stack.pop()
        if i == len(todo):
            if path:
                search.remove(path.pop())
            continue
        stack.append((todo, i + 1))
        y = todo[i]
        search.add(y)
        path.append(y)
        found, pending = found + 1, pending - 1
        while len(by_maximal) <= search.maximal:
            by_maximal.append(0)
        by_maximal[search.maximal] += 1
        kids = search.children(todo[i + 1:], y)
        pending += len(kids)
        if found + pending > limit:
            raise InvalidInputError(f"X(P) has more than {limit} vertices; raise the limit or use a smaller PIP")
        stack.append((kids, 0))
    return FaceCounts(tuple(by_maximal))
