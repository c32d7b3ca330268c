r"""Exact CAT(0) geodesics in the interval complex ``K(B)`` of a finite poset.

The geodesic from vertex ``a`` to vertex ``b`` of a CAT(0) state complex stays in the
interval between them which, after rerooting at ``a``, is the cube complex of order
ideals of the poset ``B`` (the ideal of ``b`` in ``P_a``).  In ``R^B`` it is

    K(B) = { x in [0, 1]^B : for all e < f in B, x_f > 0 implies x_e = 1 },

a union of faces of the unit cube, whose piecewise-Euclidean length metric is the
length of paths in ``R^B``.  This module computes the geodesic from the empty ideal
``0`` to the full ideal ``1``: its length, a certified lower bound, and the path.

The program
-----------
*Monotone rearrangement.*  For a path ``x(t)`` in ``K(B)`` from 0 to 1, its running
maximum ``y_e(t) = max_{u <= t} x_e(u)`` is again in ``K(B)`` (``y_f(t) > 0`` means
``x_f(u) > 0`` for some ``u <= t``, so ``x_e(u) = 1`` and ``y_e(t) = 1`` for ``e < f``)
and is no longer (``|y_e'| <= |x_e'|`` almost everywhere).  So a shortest path may be
taken monotone: element ``e`` moves during an interval ``[s_e, s_e + w_e]`` of the
normalised parameter ``t in [0, 1]``, and ``K(B)`` forces ``s_e + w_e <= s_f`` for every
cover ``e <. f``, ``s_e >= 0``, ``s_e + w_e <= 1``.  By Cauchy-Schwarz a path with these
intervals has energy ``int |x'|^2 >= sum_e 1/w_e``, with equality when every element
moves linearly on its interval, which keeps the path in ``K(B)``; and the shortest
path at constant speed has energy ``L^2``.  Hence

    L^2 = min  sum_e 1/w_e   s.t.  s_e >= 0,  s_e + w_e <= 1,  s_e + w_e <= s_f (e <. f),

a smooth convex program with ``2|B|`` variables and one linear constraint per
minimal element, maximal element and cover.  At the optimum the speed is constant,
so the parameter ``t`` is the fraction of arc length; between consecutive event
times (the ``s_e`` and ``s_e + w_e``) the path is straight.

*Duality.*  Every maximal chain ``C`` has ``sum_{e in C} w_e <= 1``.  For a unit flow
``nu`` from the minimal to the maximal elements through the Hasse diagram (a
probability distribution on maximal chains, ``nu_e`` the mass through ``e``),
``sum_e nu_e w_e <= 1`` and Cauchy-Schwarz give ``L >= sum_e sqrt(nu_e)``; the bound is
tight at the optimal flow ``nu_e = (1/w_e^2) / L^2``, which is exactly the vector of
Lagrange multipliers of the program (they form a flow of value ``L^2``).

Method
------
1. *Primal-dual interior point* on the barrier problems
   ``min f(s, t) - mu sum log(slacks)`` in the event times ``(s, t = s + w)``, started
   from a strictly feasible point built from the heights of the elements, ``mu``
   divided by 10 per stage.  Each Newton direction solves the ``2|B| x 2|B|`` system
   ``H + G^T diag(z/r) G`` (``H`` block diagonal, ``G`` the incidence matrix of the
   Hasse diagram), a dense Cholesky factorisation for ``|B| <= 50`` and a sparse LU
   (SuperLU) beyond; an Armijo line search on the barrier function keeps it robust
   against the strong curvature of ``1/w`` (plain Mehrotra steps were not).  The
   multipliers ``z`` are a flow on the Hasse diagram extended by a source and a sink.
2. *Active-set polish.*  Constraints whose multiplier exceeds their slack are taken
   as equalities.  They merge event times into groups pinned at 0, at 1 or free; the
   objective is then a strictly convex function of the free group times,
   ``sum_e 1/(T_end(e) - T_start(e))``, minimised by damped Newton to machine
   precision.  A constraint the polished point violates joins the active set and the
   polish is redone.  Ties come out exactly equal, so a geodesic through a vertex of
   the complex (several elements starting as others end) is represented exactly.
3. *Certificate.*  Per group, the multipliers are projected onto the flow
   conservation constraints (least squares, nonnegativity restored by clipping); any
   nonnegative edge weights define a random walk from the source to the sink whose
   visiting probabilities are an exact unit flow, hence a valid lower bound
   ``sum_e sqrt(nu_e)``.  The reported length is that of the actual path given by the
   returned intervals; ``certified_gap`` is length minus lower bound (both evaluated
   in floating point, so each is exact up to rounding of order ``|B|`` ulps).

Why this and not a generic solver: the program is tiny and highly structured, the
interior point needs only numpy and scipy's linear algebra, and the polish gives
machine-precision answers with exactly tied event times that a conic solver's
``1e-8`` tolerances would not; the dual certificate checks the whole result
independently of how it was found.  It does not enumerate corridors of cubes.

Example
-------
The poset ``{a < c, b}``: ``a`` then ``c`` in sequence while ``b`` moves throughout.

>>> g = geodesic(3, [(0, 2)])
>>> round(g.length ** 2, 12), g.certified_gap <= 1e-9 * g.length
(5.0, True)
>>> g.starts.round(12).tolist(), g.ends.round(12).tolist()
([0.0, 0.0, 0.5], [0.5, 1.0, 1.0])
>>> g.times.tolist()
[0.0, 0.5, 1.0]
>>> g.breakpoints.tolist()
[[0.0, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 1.0]]
>>> round(euclidean_length_of_steps([2, 1]), 6)    # normal cube path {a, b}, {c}
2.414214
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .errors import InvalidInputError

__all__ = [
    "Geodesic",
    "geodesic",
    "euclidean_length_of_steps",
    "flow_lower_bound",
    "hasse_covers",
    "DEFAULT_RTOL",
]

#: Relative accuracy the solver certifies: ``certified_gap <= DEFAULT_RTOL * length``.
DEFAULT_RTOL = 1e-9

_DENSE_LIMIT = 100  # Newton systems up to this order are factorised densely (sparse LU beyond)
_EXACT = 1e-12  # the solver goes on (more interior-point stages) until this gap


@dataclass(frozen=True, eq=False)
class Geodesic:
    """The CAT(0) geodesic from the empty ideal to the full poset in ``K(B)``.

    Attributes
    ----------
    length:
        Length of the returned path (an upper bound on the geodesic distance).
    lower_bound:
        Certified lower bound on the geodesic distance (dual flow bound).
    certified_gap:
        ``length - lower_bound`` (>= 0).
    starts, ends:
        Element ``e`` moves linearly from 0 to 1 during ``[starts[e], ends[e]]`` of the
        path parameter, which is the fraction of arc length.
    times:
        The event times (sorted, first 0, last 1) at which the path bends.
    breakpoints:
        ``breakpoints[k, e]`` is the progress in ``[0, 1]`` of element ``e`` at
        ``times[k]``; the first row is all zeros and the last all ones, and the path is
        straight between consecutive rows.  (Computed on first use: a dense
        ``len(times) x |B|`` array; :meth:`point_at` gives one row.)
    """

    length: float
    lower_bound: float
    certified_gap: float
    starts: np.ndarray
    ends: np.ndarray
    times: np.ndarray

    @cached_property
    def breakpoints(self) -> np.ndarray:
        s, e, t = self.starts, self.ends, self.times
        bp = np.clip((t[:, None] - s[None, :]) / (e - s)[None, :], 0.0, 1.0)
        return _frozen(bp)

    @property
    def num_elements(self) -> int:
        return int(self.starts.shape[0])

    @property
    def relative_gap(self) -> float:
        """``certified_gap / length`` (0 for the empty poset)."""
        return self.certified_gap / self.length if self.length > 0 else 0.0

    def point_at(self, t: float) -> np.ndarray:
        """Progress of every element at parameter ``t`` in ``[0, 1]``."""
        return _progress(self.starts, self.ends, float(t))


# --------------------------------------------------------------------------- input


def _label(names: Sequence[object] | None, i: int) -> str:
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


def _topological_order(n: int, succ: list[list[int]], names: Sequence[object] | None) -> list[int]:
    """Kahn's algorithm; on a cycle, raise naming the elements of one cycle."""
    indeg = [0] * n
    for a in range(n):
        for b in succ[a]:
            indeg[b] += 1
    order = [a for a in range(n) if indeg[a] == 0]
    head = 0
    while head < len(order):
        a = order[head]
        head += 1
        for b in succ[a]:
            indeg[b] -= 1
            if indeg[b] == 0:
                order.append(b)
    if len(order) == n:
        return order
    # Every element left has a predecessor that is left: walk backwards to a cycle.
    left = {a for a in range(n) if indeg[a] > 0}
    pred: dict[int, int] = {}
    for a in left:
        for b in succ[a]:
            if b in left:
                pred.setdefault(b, a)
    v = min(left)
    seen: dict[int, int] = {}
    path = []
    while v not in seen:
        seen[v] = len(path)
        path.append(v)
        v = pred[v]
    cycle = path[seen[v]:][::-1]
    k = cycle.index(min(cycle))
    cycle = cycle[k:] + cycle[:k] + [cycle[k]]
    text = " < ".join(_label(names, c) for c in cycle)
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
            raise InvalidInputError(f"cover #{k}: element {_label(names, a)} cannot be below itself")
        succ_sets[a].add(b)
    succ = [sorted(s) for s in succ_sets]
    order = _topological_order(n, succ, names)
    # Transitive reduction with bitsets: above[e] = elements strictly above e.
    above = [0] * n
    covers: list[tuple[int, int]] = []
    for a in reversed(order):
        via = 0
        for b in succ[a]:
            via |= above[b]
        reach = via
        for b in succ[a]:
            reach |= 1 << b
            if not (via >> b) & 1:
                covers.append((a, b))
        above[a] = reach
    covers.sort()
    return covers, order


# ---------------------------------------------------------------------- structure


class _Problem:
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
        rows, cols, vals = [], [], []
        for i in range(m):
            if tails[i] >= 0:  # + t_tail
                rows.append(i), cols.append(n + tails[i]), vals.append(1.0)
            if heads[i] < n:  # - s_head
                rows.append(i), cols.append(heads[i]), vals.append(-1.0)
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


# ---------------------------------------------------------------- certificate


def _walk_flow(prob: _Problem, weights: np.ndarray) -> np.ndarray:
    """Visiting probabilities of the walk source -> sink that leaves every node along
    its outgoing edges in proportion to ``weights`` (uniformly where they vanish).
    The result is an exact unit flow through the elements."""
    n = prob.n
    weights = np.where(np.isfinite(weights), np.maximum(weights, 0.0), 0.0)
    nu = np.zeros(n)

    def split(rows: np.ndarray) -> np.ndarray:
        wr = weights[rows]
        tot = wr.sum()
        if not tot > 0:
            return np.full(len(rows), 1.0 / len(rows))
        return wr / tot

    heads = prob.heads
    p = split(prob.source_rows)
    np.add.at(nu, heads[prob.source_rows], p)
    for e in prob.order:
        rows = prob.out_rows[e]
        p = split(rows) * nu[e]
        hd = heads[rows]
        inner = hd < n
        np.add.at(nu, hd[inner], p[inner])
    return nu


def flow_lower_bound(
    num_elements: int,
    covers: Iterable[Sequence[int]],
    flow: dict[tuple[int, int], float] | None = None,
) -> float:
    """The dual bound ``sum_e sqrt(nu_e)`` for the unit flow defined by edge weights.

    ``flow`` maps edges of the Hasse diagram extended by a source ``-1`` and a sink
    ``num_elements`` to nonnegative weights (missing edges weigh 0; a node whose
    outgoing weights all vanish splits uniformly).  Whatever the weights, the result
    is a lower bound on the geodesic length.

    For ``{a < c, b}`` the uniform walk gives ``3/sqrt(2)``; sending 4/5 of the flow
    through the chain ``a < c`` gives the optimum ``sqrt(5)``:

    >>> round(flow_lower_bound(3, [(0, 2)]), 6)
    2.12132
    >>> round(flow_lower_bound(3, [(0, 2)], {(-1, 0): 4.0, (-1, 1): 1.0}) ** 2, 12)
    5.0
    """
    cov, order = hasse_covers(num_elements, covers)
    prob = _Problem(int(num_elements), cov, order)
    w = np.zeros(prob.m)
    if flow:
        index = {(int(a), int(b)): i for i, (a, b) in enumerate(zip(prob.tails, prob.heads))}
        for key, val in flow.items():
            if key in index:
                w[index[key]] = float(val)
    return float(np.sum(np.sqrt(_walk_flow(prob, w))))


def _lower_bound(prob: _Problem, weights: np.ndarray) -> float:
    return float(np.sum(np.sqrt(_walk_flow(prob, weights))))


# ------------------------------------------------------------------ interior point


class _Newton:
    """Factorise and solve ``H + G^T diag(d) G``."""

    def __init__(self, prob: _Problem, w: np.ndarray, d: np.ndarray):
        n = prob.n
        hw = 2.0 / w**3
        idx = np.arange(n)
        H = sp.csr_matrix(
            (np.concatenate([hw, hw, -hw, -hw]),
             (np.concatenate([idx, idx + n, idx, idx + n]), np.concatenate([idx, idx + n, idx + n, idx]))),
            shape=(2 * n, 2 * n),
        )
        M = H + prob.GT @ sp.diags(d) @ prob.G
        if 2 * n <= _DENSE_LIMIT:
            A = M.toarray()
            try:
                self._cho = scipy.linalg.cho_factor(A, check_finite=False)
                self._solve = lambda b: scipy.linalg.cho_solve(self._cho, b, check_finite=False)
            except np.linalg.LinAlgError:
                lu = scipy.linalg.lu_factor(A, check_finite=False)
                self._solve = lambda b: scipy.linalg.lu_solve(lu, b, check_finite=False)
        else:
            lu = spla.splu(M.tocsc(), permc_spec="MMD_AT_PLUS_A")
            self._solve = lu.solve

    def __call__(self, b: np.ndarray) -> np.ndarray:
        return self._solve(b)


def _ipm(prob: _Problem, targets: Sequence[float]):
    """Primal-dual interior point on the barrier problems
    ``min phi_mu(x) = f(x) - mu sum_i log(h - G x)_i`` for decreasing ``mu``.

    Each Newton direction solves ``(H + G^T diag(z/r) G) dx = -grad phi_mu`` (a
    descent direction, the matrix being positive definite) and is damped by an
    Armijo line search on ``phi_mu``, which keeps the iteration robust against the
    strong nonlinearity of ``1/w``; the multipliers follow ``r z = mu``.  Yields
    ``(x, z)`` whenever the relative barrier gap ``m mu / f`` has dropped below the
    next of ``targets`` (decreasing).
    """
    n, m, G, GT, h = prob.n, prob.m, prob.G, prob.GT, prob.h
    x = prob.start_point()
    r = h - G @ x
    mu = prob.objective(x) / m
    z = mu / r
    targets = list(targets)

    def phi(x: np.ndarray, r: np.ndarray) -> float:
        return float(np.sum(1.0 / (x[n:] - x[:n]))) - mu * float(np.sum(np.log(r)))

    for _stage in range(200):
        for _inner in range(60):
            w = x[n:] - x[:n]
            iw2 = 1.0 / w**2
            gphi = np.concatenate([iw2, -iw2]) + mu * (GT @ (1.0 / r))
            try:
                K = _Newton(prob, w, z / r)
                dx = -K(gphi)
            except (RuntimeError, np.linalg.LinAlgError, ValueError):
                return
            if not np.all(np.isfinite(dx)):
                return
            dec = -float(gphi @ dx)  # Newton decrement squared
            dr = -(G @ dx)
            dz = (mu - r * z - z * dr) / r
            dw = dx[n:] - dx[:n]
            a = 1.0
            for v, dv in ((r, dr), (w, dw)):
                neg = dv < 0
                if neg.any():
                    a = min(a, 0.99 * float(np.min(-v[neg] / dv[neg])))
            # Below rounding level the line search cannot see a decrease: take the
            # (fraction-to-boundary damped) Newton step as it is.
            if dec > 1e-13 * (abs(phi(x, r)) + mu * m):
                p0 = phi(x, r)
                while a > 1e-14:
                    xn = x + a * dx
                    rn = h - G @ xn
                    if np.all(rn > 0) and np.all(xn[n:] - xn[:n] > 0) and phi(xn, rn) <= p0 - 1e-4 * a * dec:
                        break
                    a *= 0.5
                else:
                    break
            x = x + a * dx
            r = h - G @ x
            az = 1.0
            neg = dz < 0
            if neg.any():
                az = min(1.0, 0.99 * float(np.min(-z[neg] / dz[neg])))
            z = z + az * dz
            # keep the multipliers within a factor of the central ones mu / r
            z = np.clip(z, 1e-3 * mu / r, 1e3 * mu / r)
            if dec <= 1e-4 * mu:
                break
        gap = m * mu / prob.objective(x)
        while targets and gap <= targets[0]:
            targets.pop(0)
            yield x.copy(), z.copy()
        if not targets:
            return
        mu /= 10.0


# ------------------------------------------------------------------------- polish


class _UnionFind:
    def __init__(self, size: int):
        self.parent = list(range(size))

    def find(self, a: int) -> int:
        p = self.parent
        while p[a] != a:
            p[a] = p[p[a]]
            a = p[a]
        return a

    def union(self, a: int, b: int) -> None:
        a, b = self.find(a), self.find(b)
        if a != b:
            self.parent[max(a, b)] = min(a, b)


def _group_newton(
    ends_i: np.ndarray, ends_j: np.ndarray, fixed: dict[int, float], T: np.ndarray, max_iter: int = 100
) -> np.ndarray | None:
    """Minimise ``sum_e 1/(T[j_e] - T[i_e])`` over the groups not in ``fixed``."""
    ng = len(T)
    free = np.ones(ng, bool)
    for k, v in fixed.items():
        free[k] = False
        T[k] = v
    pos = -np.ones(ng, int)
    pos[free] = np.arange(int(free.sum()))
    nf = int(free.sum())
    if nf == 0:
        return T
    if np.any(T[ends_j] - T[ends_i] <= 0):
        return None

    def F(T: np.ndarray) -> float:
        return float(np.sum(1.0 / (T[ends_j] - T[ends_i])))

    fval = F(T)
    for _ in range(max_iter):
        w = T[ends_j] - T[ends_i]
        g_full = np.zeros(ng)
        np.add.at(g_full, ends_j, -1.0 / w**2)
        np.add.at(g_full, ends_i, 1.0 / w**2)
        grad = g_full[free]
        c = 2.0 / w**3
        pi, pj = pos[ends_i], pos[ends_j]
        rows, cols, vals = [], [], []
        for a, b, sign in ((pi, pi, 1.0), (pj, pj, 1.0), (pi, pj, -1.0), (pj, pi, -1.0)):
            ok = (a >= 0) & (b >= 0)
            rows.append(a[ok]), cols.append(b[ok]), vals.append(sign * c[ok])
        Hs = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nf, nf))
        try:
            if nf <= _DENSE_LIMIT:
                step = -scipy.linalg.solve(Hs.toarray(), grad, assume_a="pos", check_finite=False)
            else:
                step = -spla.spsolve(Hs.tocsc(), grad)
        except (np.linalg.LinAlgError, ValueError, RuntimeError):
            return None
        if not np.all(np.isfinite(step)):
            return None
        decrement = -float(grad @ step)
        full = np.zeros(ng)
        full[free] = step
        dw = full[ends_j] - full[ends_i]
        a = 1.0
        neg = dw < 0
        if neg.any():
            a = min(1.0, 0.9 * float(np.min(-w[neg] / dw[neg])))
        while a > 1e-12:
            Tn = T + a * full
            if np.all(Tn[ends_j] - Tn[ends_i] > 0):
                fn = F(Tn)
                if fn <= fval:
                    break
            a *= 0.5
        else:
            break
        moved = np.max(np.abs(Tn - T))
        T, fval = Tn, fn
        if decrement <= 1e-28 * fval or moved == 0.0:
            break
    return T


def _polish(prob: _Problem, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Active-set Newton polish of an interior point; returns ``(x, flow)`` or None."""
    n, m = prob.n, prob.m
    r = prob.h - prob.G @ x
    f = prob.objective(x)
    active = (z / f) > r
    for _ in range(m + 1):
        ZERO, ONE = 2 * n, 2 * n + 1
        uf = _UnionFind(2 * n + 2)
        for i in np.flatnonzero(active):
            a, b = int(prob.tails[i]), int(prob.heads[i])
            if a < 0:
                uf.union(b, ZERO)  # s_b = 0
            elif b == n:
                uf.union(n + a, ONE)  # t_a = 1
            else:
                uf.union(n + a, b)  # t_a = s_b
        root = np.array([uf.find(v) for v in range(2 * n + 2)])
        if root[ZERO] == root[ONE]:
            return None
        groups, gid = np.unique(root, return_inverse=True)
        ends_i, ends_j = gid[:n], gid[n : 2 * n]
        if np.any(ends_i == ends_j):
            return None
        T = np.zeros(len(groups))
        cnt = np.zeros(len(groups))
        np.add.at(T, gid[: 2 * n], x)
        np.add.at(cnt, gid[: 2 * n], 1.0)
        T = T / np.maximum(cnt, 1.0)
        T = _group_newton(ends_i, ends_j, {int(gid[ZERO]): 0.0, int(gid[ONE]): 1.0}, T)
        if T is None:
            return None
        xp = T[gid[: 2 * n]]
        rp = prob.h - prob.G @ xp
        bad = (rp < 0) & ~active
        if not bad.any():
            break
        active = active | bad
    else:  # pragma: no cover - the active set only grows
        return None
    # Flow: per group, project the multipliers onto conservation of 1/w^2.
    w = xp[n:] - xp[:n]
    q = 1.0 / w**2
    flow = np.where(active, np.maximum(z, 0.0), 0.0)
    row_group = np.empty(m, int)
    for i in range(m):
        a = int(prob.tails[i])
        row_group[i] = gid[ZERO] if a < 0 else gid[n + a]
    act_rows = np.flatnonzero(active)
    for k in np.unique(row_group[act_rows]):
        rows = act_rows[row_group[act_rows] == k]
        tails, heads = prob.tails[rows], prob.heads[rows]
        nodes_in = np.unique(tails[tails >= 0])
        nodes_out = np.unique(heads[heads < n])
        ni, no = len(nodes_in), len(nodes_out)
        N = np.zeros((ni + no, len(rows)))
        b = np.concatenate([q[nodes_in], q[nodes_out]])
        for c, (a, bb) in enumerate(zip(tails.tolist(), heads.tolist())):
            if a >= 0:
                N[np.searchsorted(nodes_in, a), c] = 1.0
            if bb < n:
                N[ni + np.searchsorted(nodes_out, bb), c] = 1.0
        g0 = flow[rows]
        delta = np.linalg.lstsq(N, b - N @ g0, rcond=None)[0]
        flow[rows] = np.maximum(g0 + delta, 0.0)
    return xp, flow


# ----------------------------------------------------------------------- results


def _progress(starts: np.ndarray, ends: np.ndarray, t: float) -> np.ndarray:
    return np.clip((t - starts) / (ends - starts), 0.0, 1.0)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _result(x: np.ndarray, n: int, lower: float) -> Geodesic:
    s, t = x[:n].copy(), x[n:].copy()
    length = math.sqrt(float(np.sum(1.0 / (t - s))))
    lower = min(lower, length)
    times = np.unique(np.concatenate([[0.0, 1.0], s, t]))
    return Geodesic(
        length=length,
        lower_bound=lower,
        certified_gap=length - lower,
        starts=_frozen(s),
        ends=_frozen(t),
        times=_frozen(times),
    )


def geodesic(
    num_elements: int,
    covers: Iterable[Sequence[int]],
    *,
    names: Sequence[object] | None = None,
    rtol: float = DEFAULT_RTOL,
) -> Geodesic:
    """The CAT(0) geodesic from the empty ideal to the whole poset in ``K(B)``.

    ``B`` has elements ``0 .. num_elements - 1`` and the order generated by
    ``covers``, pairs ``(lower, upper)`` (relations implied by transitivity are
    allowed and ignored).  ``names``, if given, are used in error messages.  The
    solver aims at machine precision (relative gap ``1e-12``, usually reached with
    gap 0 up to rounding) and certifies at least ``certified_gap <= rtol * length``;
    should it fall short of ``rtol``, the result still holds a valid path and bound
    and a :class:`RuntimeWarning` is issued.

    >>> geodesic(3, [(0, 1), (1, 2)]).length          # a chain: L = k
    3.0
    >>> round(geodesic(4, []).length, 12)              # an antichain: L = sqrt(k)
    2.0
    >>> geodesic(0, []).length
    0.0
    """
    cov, order = hasse_covers(num_elements, covers, names)
    n = int(num_elements)
    if n == 0:
        return Geodesic(0.0, 0.0, 0.0, _frozen(np.zeros(0)), _frozen(np.zeros(0)),
                        _frozen(np.zeros(1)))
    prob = _Problem(n, cov, order)
    if not cov:  # antichain: every element moves throughout, L = sqrt(n)
        x = np.concatenate([np.zeros(n), np.ones(n)])
        return _result(x, n, _lower_bound(prob, np.zeros(prob.m)))
    candidates: list[tuple[float, np.ndarray]] = []
    lowers: list[float] = []
    length, lower = math.inf, 0.0
    for x, z in _ipm(prob, [1e-7, 1e-9, 1e-11, 1e-13]):
        candidates.append((prob.objective(x), x))
        lowers.append(_lower_bound(prob, z))
        polished = _polish(prob, x, z)
        if polished is not None:
            xp, flow = polished
            candidates.append((prob.objective(xp), xp))
            lowers.append(_lower_bound(prob, flow))
        best_f, best_x = min(candidates, key=lambda c: c[0])
        length, lower = math.sqrt(best_f), max(lowers)
        if length - lower <= _EXACT * length:
            break
    if not candidates:  # pragma: no cover - the interior point always yields
        raise RuntimeError("geodesic: the interior point method failed")
    if not length - lower <= rtol * length:
        warnings.warn(
            f"geodesic: certified relative gap {(length - lower) / length:.2e} exceeds {rtol:.0e}",
            RuntimeWarning,
            stacklevel=2,
        )
    return _result(best_x, n, max(lowers))


def euclidean_length_of_steps(steps: Iterable[object]) -> float:
    """Euclidean length of a cube path given as its layers.

    Each step is either the number ``k`` of whole moves made simultaneously or a
    collection of them; a step of ``k`` moves crosses the diagonal of a ``k``-cube,
    of length ``sqrt(k)``.

    >>> euclidean_length_of_steps([1, 1, 1])           # three single moves
    3.0
    >>> round(euclidean_length_of_steps([[0, 1], [2]]), 6)
    2.414214
    """
    total = 0.0
    try:
        items = list(steps)
    except TypeError:
        raise InvalidInputError(f"steps must be a sequence of layers, got {steps!r}") from None
    for k, step in enumerate(items):
        if isinstance(step, (bool, np.bool_)):
            raise InvalidInputError(f"step #{k} must be a move count or a collection of moves, got {step!r}")
        if isinstance(step, (int, np.integer)):
            size = int(step)
        else:
            try:
                size = len(step)  # type: ignore[arg-type]
            except TypeError:
                raise InvalidInputError(
                    f"step #{k} must be a move count or a collection of moves, got {step!r}"
                ) from None
        if size < 0:
            raise InvalidInputError(f"step #{k} has a negative number of moves ({size})")
        total += math.sqrt(size)
    return total
