"""Optimal paths between two vertices of ``X(P)`` (section ``sec:optimization``).

To go from vertex ``a`` to vertex ``b`` reroot at ``a`` and take the ideal ``B`` of
``b`` in ``P_a``.  By Proposition ``prop:reroot``, ``B`` consists of the elements in
``I_a - I_b`` (moves to undo, order reversed) and in ``I_b - I_a`` (moves to do),
with an undo ``i`` below a do ``j`` exactly when ``{i, j}`` is inconsistent in ``P``.
:func:`interval` builds this poset directly from the covers and minimal inconsistent
pairs touching the symmetric difference, never rerooting the whole PIP.  Then:

* fewest moves: any linear extension of ``B``, ``|B|`` moves; there are
  ``e(B)`` optimal move sequences (:func:`count_linear_extensions`);
* fewest steps and least time: the normal cube path (Definition ``def:normal``),
  ``d(B)`` steps, each an antichain of ``B``.

Examples
--------
A chain ``0 < 1`` and a lone element ``2``; from the empty ideal to everything:

>>> from robot_pip_planner.poset.pip import PIP
>>> B = interval(PIP(3, [(0, 1)]), set(), {0, 1, 2})
>>> normal_cube_path(B), linear_extension(B), count_linear_extensions(B)
([[0, 2], [1]], [0, 2, 1], 3)
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from math import factorial

from .ideals import longest_chain_layers
from .pip import PIP

__all__ = [
    "Interval",
    "interval",
    "normal_cube_path",
    "linear_extension",
    "count_linear_extensions",
    "COUNT_WORK_LIMIT",
    "COUNT_MAX_ELEMENTS",
]

#: Above this ``|B|`` the count is not even attempted.
COUNT_MAX_ELEMENTS = 300

#: Most work (ideals visited times component size) the exact count of linear
#: extensions may take before giving up; a few milliseconds of Python.
COUNT_WORK_LIMIT = 3_000


@dataclass(frozen=True)
class Interval:
    """The ideal ``B`` of ``b`` in ``P_a`` as a poset of its own.

    ``elements`` are indices of the PIP ``P_u``; an element in ``undo`` is a move of
    ``I_a`` performed backwards.  ``lower[x]`` lists the lower covers of ``x`` in
    ``P_a`` (all inside ``B``).
    """

    elements: tuple[int, ...]
    undo: frozenset[int]
    lower: dict[int, list[int]] = field(repr=False)

    def __len__(self) -> int:
        return len(self.elements)

    def covers(self) -> list[tuple[int, int]]:
        """Cover relations ``(lower, upper)`` of ``B``, as PIP indices."""
        return [(y, x) for x in self.elements for y in self.lower[x]]

    def positional_covers(self) -> list[tuple[int, int]]:
        """Cover relations as positions into :attr:`elements`."""
        pos = {x: i for i, x in enumerate(self.elements)}
        return [(pos[y], pos[x]) for y, x in self.covers()]


def interval(pip: PIP, start_ideal: Iterable[int], goal_ideal: Iterable[int]) -> Interval:
    """The poset ``B`` for going from the vertex of ``start_ideal`` to that of ``goal_ideal``.

    Both ideals must be consistent order ideals of ``pip`` (not re-checked here).
    Cost: linear in ``|I_a - I_b| + |I_b - I_a|`` times the degree.
    """
    a = start_ideal if isinstance(start_ideal, (set, frozenset)) else frozenset(start_ideal)
    b = goal_ideal if isinstance(goal_ideal, (set, frozenset)) else frozenset(goal_ideal)
    undo = frozenset(a - b)
    do = b - a
    lower: dict[int, list[int]] = {}
    for x in undo:  # reversed order inside I_a: upper covers in I_a become lower covers
        lower[x] = [y for y in pip.upper_covers(x) if y in a]
    for x in do:
        low = [y for y in pip.lower_covers(x) if y not in a]
        low.extend(y for y in pip.inconsistent_partners(x) if y in a)
        lower[x] = low
    return Interval(tuple(sorted(lower)), undo, lower)


def normal_cube_path(iv: Interval) -> list[list[int]]:
    """The normal cube path ``M_1, M_2 - M_1, ...``: each step adds every minimal
    element not yet added.  It has ``d(B)`` steps, the fewest possible."""
    return longest_chain_layers(iv.elements, iv.lower.__getitem__)


def linear_extension(iv: Interval) -> list[int]:
    """A linear extension of ``B`` (a fewest-moves sequence): the normal cube path's
    steps one move at a time."""
    return [x for step in normal_cube_path(iv) for x in step]


def count_linear_extensions(iv: Interval, *, work_limit: int = COUNT_WORK_LIMIT) -> int | None:
    """The exact number ``e(B)`` of linear extensions (= optimal move sequences), or
    ``None`` if the dynamic program over the ideals of ``B`` would need more than
    ``work_limit`` steps (ideals visited times component size).

    Connected components are counted separately and combined with a multinomial.
    """
    if len(iv) > COUNT_MAX_ELEMENTS:
        return None
    comps = _components(iv)
    total = factorial(len(iv))
    budget = work_limit
    for comp in comps:
        total //= factorial(len(comp))
        if len(comp) <= 2 or _is_chain(iv, comp):
            continue  # one linear extension for a chain; an antichain of 2 is not connected
        res = _count_component(iv, comp, budget)
        if res is None:
            return None
        count, used = res
        budget -= used
        total *= count
    return total


def _is_chain(iv: Interval, comp: list[int]) -> bool:
    return sum(len(iv.lower[x]) for x in comp) == len(comp) - 1 and all(
        len(iv.lower[x]) <= 1 for x in comp
    ) and len(longest_chain_layers(comp, iv.lower.__getitem__)) == len(comp)


def _components(iv: Interval) -> list[list[int]]:
    parent = {x: x for x in iv.elements}

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for x in iv.elements:
        for y in iv.lower[x]:
            rx, ry = find(x), find(y)
            if rx != ry:
                parent[rx] = ry
    groups: dict[int, list[int]] = {}
    for x in iv.elements:
        groups.setdefault(find(x), []).append(x)
    return list(groups.values())


def _count_component(iv: Interval, comp: list[int], budget: int) -> tuple[int, int] | None:
    """Count linear extensions of one component by DP over its ideals (bitsets),
    level by level; each ideal carries the mask of elements that can be added next,
    updated from the upper covers of the element just added."""
    pos = {x: i for i, x in enumerate(comp)}
    low = [sum(1 << pos[y] for y in iv.lower[x]) for x in comp]
    ups: list[list[int]] = [[] for _ in comp]
    for x in comp:
        for y in iv.lower[x]:
            ups[pos[y]].append(pos[x])
    start = sum(1 << i for i, need in enumerate(low) if need == 0)
    level: dict[int, list[int]] = {0: [1, start]}  # ideal -> [count, addable mask]
    used = 0
    for _ in range(len(comp)):
        nxt: dict[int, list[int]] = {}
        for ideal, (w, addable) in level.items():
            bits = addable
            while bits:
                low_bit = bits & -bits
                bits ^= low_bit
                new = ideal | low_bit
                entry = nxt.get(new)
                if entry is None:
                    add = addable ^ low_bit
                    for j in ups[low_bit.bit_length() - 1]:
                        if low[j] & ~new == 0:
                            add |= 1 << j
                    nxt[new] = [w, add]
                else:
                    entry[0] += w
            used += 1 + addable.bit_count()
            if used > budget:
                return None
        level = nxt
    (count, _), = level.values()
    return count, used
