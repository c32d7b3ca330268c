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

import itertools
from collections.abc import Iterable, Sequence
from functools import cached_property
from math import factorial

import numpy as np

from .csr import from_pairs, gather
from .order import UnionFind, kahn_layers, longest_chain_layers
from .pip import PIP, PIPView

__all__ = [
    "COUNT_MAX_ELEMENTS",
    "COUNT_WORK_LIMIT",
    "Interval",
    "count_linear_extensions",
    "cube_path_arrays",
    "interval",
    "linear_extension",
    "normal_cube_path",
]

#: Above this ``|B|`` the count is not even attempted.
COUNT_MAX_ELEMENTS = 300

#: Most work (ideals visited times component size) the exact count of linear
#: extensions may take before giving up; a few milliseconds of Python.
COUNT_WORK_LIMIT = 3_000


class Interval:
    """The ideal ``B`` of ``b`` in ``P_a`` as a poset of its own, held as arrays.

    Positions ``0 .. len-1`` are the elements of ``B`` in increasing PIP index;
    ``undo_mask[p]`` tells whether position ``p`` is a move of ``I_a`` performed
    backwards; the lower covers of position ``p`` in ``P_a`` (all inside ``B``) are
    ``low[low_ptr[p]:low_ptr[p+1]]``.  The PIP indices are ``ids`` (an integer array)
    or, for PIPs whose indices exceed a machine integer (the lazy coral PIP), runs
    ``segments`` of consecutive indices ``(first, count)``.  ``data`` is what the
    builder knows of each position (the coral PIP's words), for the arm's moves.

    :attr:`elements`, :attr:`undo` and :attr:`lower` give the same as Python values.
    """

    def __init__(self, undo_mask: np.ndarray, low_ptr: np.ndarray, low: np.ndarray, *,
                 ids: np.ndarray | None = None, segments: Sequence[tuple[int, int]] | None = None,
                 data: object = None) -> None:
        self.undo_mask = np.asarray(undo_mask, dtype=bool)
        self.low_ptr = low_ptr
        self.low = low
        self.ids = ids
        self.segments = segments
        self.data = data

    def __len__(self) -> int:
        return len(self.undo_mask)

    def __repr__(self) -> str:
        return f"Interval({len(self)} elements, {int(self.undo_mask.sum())} undone)"

    @cached_property
    def elements(self) -> tuple[int, ...]:
        """PIP indices of the elements, increasing."""
        if self.ids is not None:
            return tuple(self.ids.tolist())
        return tuple(first + j for first, count in self.segments or () for j in range(count))

    @cached_property
    def undo(self) -> frozenset[int]:
        """The elements of ``I_a`` performed backwards."""
        el = self.elements
        return frozenset(el[p] for p in np.flatnonzero(self.undo_mask).tolist())

    @cached_property
    def lower(self) -> dict[int, list[int]]:
        """``lower[x]``: the lower covers of element ``x`` in ``P_a``."""
        el, ptr, low = self.elements, self.low_ptr.tolist(), self.low.tolist()
        return {x: [el[q] for q in low[ptr[p]:ptr[p + 1]]] for p, x in enumerate(el)}

    def covers(self) -> list[tuple[int, int]]:
        """Cover relations ``(lower, upper)`` of ``B``, as PIP indices."""
        el = self.elements
        return [(el[y], el[x]) for y, x in self.positional_covers()]

    def positional_covers(self) -> list[tuple[int, int]]:
        """Cover relations as positions into :attr:`elements`."""
        owners = np.repeat(np.arange(len(self)), np.diff(self.low_ptr))
        return list(zip(self.low.tolist(), owners.tolist(), strict=True))


def interval(pip: PIPView, start_ideal: Iterable[int], goal_ideal: Iterable[int]) -> Interval:
    """The poset ``B`` for going from the vertex of ``start_ideal`` to that of ``goal_ideal``.

    Both ideals must be consistent order ideals of ``pip`` (not re-checked here); they
    may be sets or integer arrays.  On a :class:`~robot_pip_planner.poset.pip.PIP` the
    work is a few array operations over ``|I_a| + |I_b|``; on any other PIP-like object
    (the lazy coral PIP) it asks for the covers of each element of the symmetric
    difference.
    """
    if isinstance(pip, PIP):
        return _interval_arrays(pip, _as_array(start_ideal), _as_array(goal_ideal))
    return _interval_generic(pip, start_ideal, goal_ideal)


def _as_array(ideal: Iterable[int]) -> np.ndarray:
    if isinstance(ideal, np.ndarray):
        return ideal.astype(np.int64, copy=False)
    return np.fromiter(ideal, dtype=np.int64)


def _interval_arrays(pip: PIP, a: np.ndarray, b: np.ndarray) -> Interval:
    n = len(pip)
    in_a = np.zeros(n, dtype=bool)
    in_a[a] = True
    in_b = np.zeros(n, dtype=bool)
    in_b[b] = True
    ids = np.sort(np.concatenate([a[~in_b[a]], b[~in_a[b]]]))
    undo = in_a[ids]
    upos, dpos = np.flatnonzero(undo), np.flatnonzero(~undo)
    owners, targets = [], []
    # reversed order inside I_a: upper covers in I_a become lower covers; then, for a
    # move to do, its lower covers outside I_a and its inconsistent partners inside I_a
    for pos, relation, keep_in_a in ((upos, "upper", True), (dpos, "lower", False), (dpos, "partners", True)):
        which, tgt = gather(*pip.adjacency(relation), ids[pos])
        keep = in_a[tgt] == keep_in_a
        owners.append(pos[which[keep]])
        targets.append(tgt[keep])
    low_ptr, low_ids = from_pairs(len(ids), np.concatenate(owners), np.concatenate(targets))
    return Interval(undo, low_ptr, np.searchsorted(ids, low_ids), ids=ids)


def _interval_generic(pip: PIPView, start_ideal: Iterable[int], goal_ideal: Iterable[int]) -> Interval:
    a = start_ideal if isinstance(start_ideal, (set, frozenset)) else frozenset(start_ideal)
    b = goal_ideal if isinstance(goal_ideal, (set, frozenset)) else frozenset(goal_ideal)
    lower: dict[int, list[int]] = {}
    for x in a - b:  # reversed order inside I_a: upper covers in I_a become lower covers
        lower[x] = [y for y in pip.upper_covers(x) if y in a]
    for x in b - a:
        below = [y for y in pip.lower_covers(x) if y not in a]
        below.extend(y for y in pip.inconsistent_partners(x) if y in a)
        lower[x] = below
    el = sorted(lower)
    pos = {x: p for p, x in enumerate(el)}
    owners = np.array([p for p, x in enumerate(el) for _ in lower[x]], dtype=np.int64)
    targets = np.array([pos[y] for x in el for y in lower[x]], dtype=np.int64)
    low_ptr, low = from_pairs(len(el), owners, targets)
    undo = np.array([x in a for x in el], dtype=bool)
    try:
        ids = np.array(el, dtype=np.int64)
    except OverflowError:
        return Interval(undo, low_ptr, low, segments=[(x, 1) for x in el])
    return Interval(undo, low_ptr, low, ids=ids)


def cube_path_arrays(iv: Interval) -> tuple[np.ndarray, np.ndarray]:
    """The normal cube path as arrays ``(order, bounds)``: step ``k`` performs the
    positions ``order[bounds[k]:bounds[k+1]]`` of ``B`` (increasing); ``order`` is
    also a linear extension of ``B``."""
    return kahn_layers(iv.low_ptr, iv.low)


def normal_cube_path(iv: Interval) -> list[list[int]]:
    """The normal cube path ``M_1, M_2 - M_1, ...``: each step adds every minimal
    element not yet added.  It has ``d(B)`` steps, the fewest possible."""
    order, bounds = cube_path_arrays(iv)
    el = iv.elements
    flat = [el[p] for p in order.tolist()]
    b = bounds.tolist()
    return [flat[i:j] for i, j in itertools.pairwise(b)]


def linear_extension(iv: Interval) -> list[int]:
    """A linear extension of ``B`` (a fewest-moves sequence): the normal cube path's
    steps one move at a time."""
    el = iv.elements
    return [el[p] for p in cube_path_arrays(iv)[0].tolist()]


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
    uf = UnionFind(iv.elements)
    for x in iv.elements:
        for y in iv.lower[x]:
            uf.union(x, y)
    groups: dict[int, list[int]] = {}
    for x in iv.elements:
        groups.setdefault(uf.find(x), []).append(x)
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
