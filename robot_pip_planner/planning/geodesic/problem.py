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
from ...poset.csr import from_pairs
from ...poset.order import find_cycle, kahn_rounds, topological_order, transitive_reduction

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


def program_relations(num_elements: int, relations: object,
                      names: Sequence[object] | None = None) -> tuple[int, np.ndarray]:
    """The relations of the program: ``(n, pairs)``, ``pairs`` a ``(k, 2)`` array of
    distinct ``(lower, upper)`` pairs generating a partial order, checked like
    :func:`hasse_covers` (the same errors).  Relations implied by transitivity are
    dropped when that is cheap (at most :data:`MAX_REDUCED_ELEMENTS` elements, or no
    relation that can be implied: every pair one level apart in height); otherwise they
    stay, as constraints of the program that the others imply, which changes nothing.

    >>> n, pairs = program_relations(3, np.array([[0, 1], [1, 2], [0, 2]]))
    >>> pairs.tolist()
    [[0, 1], [1, 2]]
    """
    pairs = _int_pairs(relations)
    n = int(num_elements) if isinstance(num_elements, (int, np.integer)) and not isinstance(
        num_elements, (bool, np.bool_)) else -1
    if pairs is None or n < 0 or (names is not None and len(names) != n) or not _in_range(pairs, n):
        cov, _ = hasse_covers(num_elements, relations, names)  # type: ignore[arg-type]  # raises the precise error
        return int(num_elements), np.array(cov, dtype=np.int64).reshape(-1, 2)
    pairs = np.unique(pairs[:, 0] * max(n, 1) + pairs[:, 1])
    pairs = np.stack([pairs // max(n, 1), pairs % max(n, 1)], axis=1)
    height = _heights(n, pairs)
    if height is None:
        checked_order(n, _upper_lists(n, pairs), names)  # raises naming a cycle
        raise AssertionError("unreachable: Kahn's rounds stopped without a cycle")  # pragma: no cover
    implied = height[pairs[:, 1]] - height[pairs[:, 0]] >= 2
    if implied.any() and n <= MAX_REDUCED_ELEMENTS:
        upper = _upper_lists(n, pairs)
        cov = transitive_reduction(n, upper, checked_order(n, upper, names))
        pairs = np.array(cov, dtype=np.int64).reshape(-1, 2)
    return n, pairs


#: Up to this many elements, relations implied by transitivity are found and dropped
#: (bitsets of ``n^2 / 8`` bytes: 50 MB at 20 000); beyond, they stay in the program.
MAX_REDUCED_ELEMENTS = 20_000


def _int_pairs(relations: object) -> np.ndarray | None:
    """``relations`` as a ``(k, 2)`` int64 array if it plainly is one (else ``None``)."""
    if relations is None:
        return np.zeros((0, 2), dtype=np.int64)
    if isinstance(relations, np.ndarray):
        arr = relations
    elif isinstance(relations, (list, tuple)):
        if not relations:
            return np.zeros((0, 2), dtype=np.int64)
        if {type(p) for p in relations} - {tuple, list} or {type(v) for p in relations for v in p} != {int}:
            return None  # anything but plain pairs of ints: checked pair by pair
        try:
            arr = np.array(relations, dtype=np.int64)
        except (ValueError, TypeError, OverflowError):
            return None
    else:
        return None
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.dtype.kind not in "iu":
        return None
    return arr.astype(np.int64)


def _in_range(pairs: np.ndarray, n: int) -> bool:
    return bool(np.all((pairs >= 0) & (pairs < n)) and np.all(pairs[:, 0] != pairs[:, 1]))


def _upper_lists(n: int, pairs: np.ndarray) -> list[list[int]]:
    upper: list[list[int]] = [[] for _ in range(n)]
    for a, b in pairs.tolist():
        upper[a].append(b)
    return upper


def _heights(n: int, pairs: np.ndarray) -> np.ndarray | None:
    """Elements in the longest chain ending at each element, or ``None`` on a cycle."""
    ptr, low = from_pairs(n, pairs[:, 1], pairs[:, 0])
    rounds = kahn_rounds(ptr, low)
    if sum(len(r) for r in rounds) != n:
        return None
    height = np.zeros(n, dtype=np.int64)
    for k, r in enumerate(rounds):
        height[r] = k + 1
    return height


# ---------------------------------------------------------------------- structure


class Problem:
    """The program in variables ``x = (s_0..s_{n-1}, t_0..t_{n-1})``.

    Constraint rows ``G x <= h``, one per edge of the Hasse diagram extended by a
    source (``-1``) below the minimal and a sink (``n``) above the maximal elements:
    ``-s_e <= 0`` (source -> e), ``t_e <= 1`` (e -> sink), ``t_e - s_f <= 0`` (e -> f).
    Rows are sorted by tail (the source's first).
    """

    def __init__(self, n: int, pairs: np.ndarray) -> None:
        self.n = n
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        height = _heights(n, pairs)
        if height is None:  # pragma: no cover - the relations were checked
            raise AssertionError("the relations have a cycle")
        self.height = height
        self.depth = int(height.max()) if n else 0
        self.order = np.argsort(height, kind="stable")  # a linear extension
        has_lower = np.bincount(pairs[:, 1], minlength=n) > 0
        has_upper = np.bincount(pairs[:, 0], minlength=n) > 0
        minimal = np.flatnonzero(~has_lower)
        maximal = np.flatnonzero(~has_upper)
        tails = np.concatenate([np.full(len(minimal), -1), maximal, pairs[:, 0]]).astype(np.int64)
        heads = np.concatenate([minimal, np.full(len(maximal), n), pairs[:, 1]]).astype(np.int64)
        by_tail = np.argsort(tails, kind="stable")
        self.tails, self.heads = tails[by_tail], heads[by_tail]
        self.m = m = len(tails)
        # constraint rows as edges of the split graph: node e is s_e, node n + e is t_e,
        # -1 the source or the sink (the ground of the Newton systems' Laplacians)
        self.row_tail = np.where(self.tails >= 0, n + self.tails, -1)
        self.row_head = np.where(self.heads < n, self.heads, -1)
        rows = np.concatenate([np.flatnonzero(self.tails >= 0), np.flatnonzero(self.heads < n)])
        cols = np.concatenate([self.row_tail[self.tails >= 0], self.row_head[self.heads < n]])
        vals = np.concatenate([np.ones(int((self.tails >= 0).sum())), -np.ones(int((self.heads < n).sum()))])
        self.G = sp.csr_matrix((vals, (rows, cols)), shape=(m, 2 * n))
        self.GT = self.G.T.tocsr()
        self.h = np.where(self.heads == n, 1.0, 0.0)
        self._levels: list[np.ndarray] | None = None

    def start_point(self, theta: float = 0.5) -> np.ndarray:
        """A strictly feasible point: element ``e`` gets the length ``theta / c_e``, ``c_e``
        the most elements of a chain through it, and every constraint row the slack
        ``(1 - theta) / (c + 1)``, ``c`` the most elements of a chain through the row's
        edge; no chain of ``k`` elements then takes more than ``theta + (1 - theta) = 1``,
        and every element starts as early as these lengths allow."""
        n, tails, heads = self.n, self.tails, self.heads
        up = self.chain_above()
        w = theta / (self.height + up - 1)
        h_tail = np.where(tails >= 0, self.height[np.maximum(tails, 0)], 0)
        up_head = np.where(heads < n, up[np.minimum(heads, n - 1)], 0)
        gap = (1.0 - theta) / (h_tail + up_head + 1)
        s = np.zeros(n)
        src = tails < 0
        np.maximum.at(s, heads[src], gap[src])
        for rows in self.rows_by_level():
            np.maximum.at(s, heads[rows], s[tails[rows]] + w[tails[rows]] + gap[rows])
        return np.concatenate([s, s + w])

    def chain_above(self) -> np.ndarray:
        """Elements in the longest chain starting at each element."""
        n, tails, heads = self.n, self.tails, self.heads
        up = np.ones(n, dtype=np.int64)
        for rows in reversed(self.rows_by_level()):
            np.maximum.at(up, tails[rows], up[heads[rows]] + 1)
        return up

    def rows_by_level(self) -> list[np.ndarray]:
        """The cover rows (element to element) grouped by the height of their head,
        increasing: a row's tail is final once the groups before it are done."""
        if self._levels is None:
            n, tails, heads = self.n, self.tails, self.heads
            rows = np.flatnonzero((tails >= 0) & (heads < n))
            level = self.height[heads[rows]]
            order = np.argsort(level, kind="stable")
            cuts = np.searchsorted(level[order], np.arange(3, self.depth + 1))
            self._levels = np.split(rows[order], cuts)
        return self._levels

    def objective(self, x: np.ndarray) -> float:
        n = self.n
        return float(np.sum(1.0 / (x[n:] - x[:n])))
