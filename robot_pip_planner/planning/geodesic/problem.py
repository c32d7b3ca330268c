"""The geodesic program's input and structure: a poset given by relations, checked
and reduced to its Hasse diagram, and the arrays of the convex program.

Examples
--------
>>> hasse_covers(3, [(0, 1), (1, 2), (0, 2)])     # covers, and a topological order
([(0, 1), (1, 2)], [0, 1, 2])
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import scipy.sparse as sp

from ...errors import InvalidInputError
from ...poset.order import find_cycle, topological_order, transitive_reduction

# --------------------------------------------------------------------------- input


def element_name(names: Sequence[object] | None, i: int) -> str:
    return repr(names[i]) if names is not None else str(i)


def _as_index(v: object, n: int, k: int, pair: object, names: Sequence[object] | None) -> int:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise InvalidInputError(f"cover #{k} {pair!r}: element {v!r} is not an integer index")
    i = int(v)
    if not 0 <= i < n:
        raise InvalidInputError(
            f"cover #{k} {pair!r}: element {i} is out of range (the poset has {n} elements, 0..{n - 1})"
        )
    return i


def checked_order(n: int, succ: list[list[int]], names: Sequence[object] | None) -> list[int]:
    """A topological order (:func:`~robot_pip_planner.poset.order.topological_order`);
    on a cycle, raise naming the elements of one cycle."""
    order, left = topological_order(n, succ)
    if not left:
        return order
    cycle = find_cycle(left, succ)
    text = " < ".join(element_name(names, c) for c in cycle)
    raise InvalidInputError(f"the cover relations contain a cycle: {text}")


def hasse_covers(
    num_elements: int,
    relations: Iterable[Sequence[int]],
    names: Sequence[object] | None = None,
) -> tuple[list[tuple[int, int]], list[int]]:
    """Validate ``relations`` (pairs ``(lower, upper)``) and reduce them to covers.

    Returns ``(covers, order)``: the cover relations of the generated partial order
    (duplicates and relations implied by transitivity dropped), sorted, and a
    topological order of the elements.  Raises :class:`InvalidInputError` naming the
    offending element(s) for a bad count, a malformed pair, an index out of range, an
    element below itself or a cycle.

    >>> hasse_covers(3, [(0, 1), (1, 2), (0, 2), (0, 1)])
    ([(0, 1), (1, 2)], [0, 1, 2])
    """
    if isinstance(num_elements, (bool, np.bool_)) or not isinstance(num_elements, (int, np.integer)):
        raise InvalidInputError(f"the number of elements must be an integer, got {num_elements!r}")
    n = int(num_elements)
    if n < 0:
        raise InvalidInputError(f"the number of elements must be >= 0, got {n}")
    if names is not None and len(names) != n:
        raise InvalidInputError(f"{len(names)} names given for {n} elements")
    if relations is None:
        relations = ()
    succ_sets: list[set[int]] = [set() for _ in range(n)]
    try:
        items = list(relations)
    except TypeError:
        raise InvalidInputError(f"the covers must be a list of (lower, upper) pairs, got {relations!r}") from None
    for k, pair in enumerate(items):
        if isinstance(pair, (str, bytes)):
            raise InvalidInputError(f"cover #{k} must be a pair (lower, upper), got {pair!r}")
        try:
            a, b = pair
        except (TypeError, ValueError):
            raise InvalidInputError(f"cover #{k} must be a pair (lower, upper), got {pair!r}") from None
        a = _as_index(a, n, k, pair, names)
        b = _as_index(b, n, k, pair, names)
        if a == b:
            raise InvalidInputError(f"cover #{k}: element {element_name(names, a)} cannot be below itself")
        succ_sets[a].add(b)
    succ = [sorted(s) for s in succ_sets]
    order = checked_order(n, succ, names)
    covers = transitive_reduction(n, succ, order)
    return covers, order


# ---------------------------------------------------------------------- structure


class Problem:
    """The program in variables ``x = (s_0..s_{n-1}, t_0..t_{n-1})``.

    Constraint rows ``G x <= h``, one per edge of the Hasse diagram extended by a
    source (``-1``) below the minimal and a sink (``n``) above the maximal elements:
    ``-s_e <= 0`` (source -> e), ``t_e <= 1`` (e -> sink), ``t_e - s_f <= 0`` (e -> f).
    """

    def __init__(self, n: int, covers: list[tuple[int, int]], order: list[int]):
        self.n = n
        self.order = order
        has_lower = np.zeros(n, bool)
        has_upper = np.zeros(n, bool)
        for a, b in covers:
            has_upper[a] = True
            has_lower[b] = True
        minimal = np.flatnonzero(~has_lower)
        maximal = np.flatnonzero(~has_upper)
        tails = np.concatenate([np.full(len(minimal), -1), maximal, [a for a, _ in covers]]).astype(int)
        heads = np.concatenate([minimal, np.full(len(maximal), n), [b for _, b in covers]]).astype(int)
        self.tails, self.heads = tails, heads
        m = len(tails)
        self.m = m
        rows: list[int] = []
        cols: list[int] = []
        vals: list[float] = []
        for i in range(m):
            if tails[i] >= 0:  # + t_tail
                rows.append(i)
                cols.append(n + tails[i])
                vals.append(1.0)
            if heads[i] < n:  # - s_head
                rows.append(i)
                cols.append(heads[i])
                vals.append(-1.0)
        self.G = sp.csr_matrix((vals, (rows, cols)), shape=(m, 2 * n))
        self.GT = self.G.T.tocsr()
        self.h = np.where(heads == n, 1.0, 0.0)
        # Heights (longest chain ending at e) and depth (longest chain).
        lower: list[list[int]] = [[] for _ in range(n)]
        for a, b in covers:
            lower[b].append(a)
        height = np.zeros(n, int)
        for e in order:
            height[e] = 1 + max((height[d] for d in lower[e]), default=0)
        self.height = height
        self.depth = int(height.max()) if n else 0
        # Outgoing rows per node (source first as node -1 -> index 0).
        self.out_rows: list[np.ndarray] = []
        by_tail: dict[int, list[int]] = {}
        for i, a in enumerate(tails.tolist()):
            by_tail.setdefault(a, []).append(i)
        self.source_rows = np.array(by_tail.get(-1, []), int)
        self.out_rows = [np.array(by_tail.get(e, []), int) for e in range(n)]

    def start_point(self) -> np.ndarray:
        d = float(self.depth)
        s = (self.height - 1 + 0.25) / d
        t = (self.height - 0.25) / d
        return np.concatenate([s, t])

    def objective(self, x: np.ndarray) -> float:
        n = self.n
        return float(np.sum(1.0 / (x[n:] - x[:n])))
