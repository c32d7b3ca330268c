"""The active-set polish: from an interior point to machine precision, with event times
tied exactly, and the flow that certifies it.

Constraints whose multiplier exceeds their slack are taken as equalities.  They join
the event times (the nodes ``s_e``, ``t_e`` of the split Hasse diagram, with 0 and 1)
into *groups*, the connected components of the active edges; the objective is then a
strictly convex function of the free group times, ``sum_e 1/(T_end(e) - T_start(e))``,
whose Hessian is the grounded Laplacian of the group graph (an edge per element), so
damped Newton reaches machine precision in a few factorisations.  A constraint the
polished point violates joins the active set and the polish is redone.  The flow of
the certificate: the multipliers on the active edges, corrected by the least-norm
change that conserves ``q_e = 1/w_e^2`` through every element (a Laplacian solve on
the active edges), negative parts clipped.

>>> import numpy as np
>>> from .interior import interior_point
>>> from .problem import Problem
>>> prob = Problem(3, np.array([[0, 2]]))
>>> x, z = next(interior_point(prob, [1e-6]))
>>> xp, flow = polish(prob, x, z)
>>> xp.tolist(), prob.objective(xp)
([0.0, 0.0, 0.5, 0.5, 1.0, 1.0], 5.0)
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph

from ...poset.csr import from_pairs
from ...poset.order import kahn_rounds
from .laplacian import GroundedLaplacian
from .limits import Budget
from .problem import Problem

__all__ = ["polish"]

#: Most rounds of the polish (each adds the constraints a Newton step ran into).
MAX_POLISH_ROUNDS = 200
#: A slack at most this (rounding level of times in [0, 1]) makes a constraint active.
_TIGHT = 1e-14
#: Most damped Newton steps on the group times per round.
MAX_GROUP_NEWTON = 100


def polish(prob: Problem, x: np.ndarray, z: np.ndarray, budget: Budget | None = None,
           active: np.ndarray | None = None, kappa: float = 1.0) -> tuple[np.ndarray, np.ndarray] | None:
    """Active-set Newton polish of an interior point ``(x, z)``: ``(x, flow)`` or ``None``.
    ``active``: the constraints taken as equalities to begin with (default: those
    whose multiplier, relative to the objective, exceeds ``kappa`` times their slack).  A Newton step
    stops at the first inactive constraint it would violate, which then joins the
    active set (a primal active-set method)."""
    n = prob.n
    if active is None:
        active = (z / prob.objective(x)) > kappa * (prob.h - prob.G @ x)
    ends = _row_ends(prob)
    current = x
    for _ in range(MAX_POLISH_ROUNDS):
        if budget is not None:
            budget.check_time()
        groups = _groups(prob, active)
        if groups is None:
            return None
        gid, zero, one = groups
        count = np.bincount(gid[: 2 * n], minlength=int(gid.max()) + 1).astype(float)
        T0 = np.bincount(gid[: 2 * n], current, len(count)) / np.maximum(count, 1.0)
        rows = GroupRows(gid[ends[0]], gid[ends[1]], ~active)
        if np.any(T0[gid[n : 2 * n]] <= T0[gid[:n]]):  # averaging shortened an element to nothing
            T0 = _levels(gid[:n], gid[n : 2 * n], rows, zero, one, len(count))
            if T0 is None:
                return None
        T, blocked = _group_newton(gid[:n], gid[n : 2 * n], zero, one, T0, rows, budget)
        if T is None:
            return None
        current = T[gid[: 2 * n]]
        tight = (prob.h - prob.G @ current <= _TIGHT) & ~active
        if not tight.any() and not blocked:
            return current, _flow(prob, current, z, active, budget)
        active = active | tight
    return None


class GroupRows:
    """The inactive constraint rows in group times: ``T[low] <= T[high]``."""

    def __init__(self, low: np.ndarray, high: np.ndarray, inactive: np.ndarray) -> None:
        keep = inactive & (low != high)
        self.low, self.high = low[keep], high[keep]


def _levels(i: np.ndarray, j: np.ndarray, rows: GroupRows, zero: int, one: int, ng: int) -> np.ndarray | None:
    """Group times from the rounds of Kahn's algorithm on the group graph (elements
    ``i -> j`` and the inactive rows): every element gets a positive length and every
    row its order; ``None`` on a cycle (no feasible times for these groups)."""
    heads = np.concatenate([j, rows.high])
    tails = np.concatenate([i, rows.low])
    ptr, low = from_pairs(ng, heads, tails)
    rounds = kahn_rounds(ptr, low)
    if sum(len(r) for r in rounds) != ng:
        return None
    level = np.zeros(ng)
    for k, r in enumerate(rounds):
        level[r] = k
    top = level[one]
    if level[zero] != 0 or top <= 0 or np.any(level > top):
        return None
    out: np.ndarray = level / top
    return out


def _row_ends(prob: Problem) -> tuple[np.ndarray, np.ndarray]:
    """Each row's lower and upper node: ``t`` of its tail (or 0, node ``2n``) and ``s``
    of its head (or 1, node ``2n + 1``)."""
    n = prob.n
    low = np.where(prob.row_tail >= 0, prob.row_tail, 2 * n)
    high = np.where(prob.row_head >= 0, prob.row_head, 2 * n + 1)
    return low, high


def _groups(prob: Problem, active: np.ndarray) -> tuple[np.ndarray, int, int] | None:
    """Each of ``s_0..s_{n-1}, t_0..t_{n-1}, 0, 1``'s group and the groups of 0 and 1
    (node ``e``: ``s_e``, ``n + e``: ``t_e``); ``None`` if 0 and 1 are joined or an
    element would get length 0."""
    n = prob.n
    rows = np.flatnonzero(active)
    low, high = _row_ends(prob)
    u, v = low[rows], high[rows]
    graph = sp.csr_matrix((np.ones(len(rows)), (u, v)), shape=(2 * n + 2, 2 * n + 2))
    _, gid = csgraph.connected_components(graph, directed=False)
    if gid[2 * n] == gid[2 * n + 1] or np.any(gid[:n] == gid[n : 2 * n]):
        return None
    return gid.astype(np.int64), int(gid[2 * n]), int(gid[2 * n + 1])


def _group_newton(i: np.ndarray, j: np.ndarray, zero: int, one: int, T: np.ndarray, rows: GroupRows,
                  budget: Budget | None) -> tuple[np.ndarray | None, bool]:
    """Minimise ``sum_e 1/(T[j_e] - T[i_e])`` over the group times with ``T[zero] = 0``
    and ``T[one] = 1``, keeping ``rows``: ``(T, blocked)``, ``blocked`` when a step
    stopped at one of them; ``T`` is ``None`` if the start has some ``w_e <= 0`` or a
    Newton system fails."""
    T = T.copy()
    T[zero], T[one] = 0.0, 1.0
    fixed = np.zeros(len(T), bool)
    fixed[[zero, one]] = True
    if np.any(T[j] - T[i] <= 0):
        return None, False
    free = np.flatnonzero(~fixed)
    pos = np.full(len(T), -1, dtype=np.int64)
    pos[free] = np.arange(len(free))
    lap = GroundedLaplacian(len(free), pos[i], pos[j], budget=budget)
    fval = float(np.sum(1.0 / (T[j] - T[i])))
    settled = 0  # steps taken since the decrement reached rounding level
    for _ in range(MAX_GROUP_NEWTON):
        w = T[j] - T[i]
        grad = np.bincount(i, 1.0 / w**2, len(T)) - np.bincount(j, 1.0 / w**2, len(T))
        step = np.zeros(len(T))
        try:
            lap.factor(2.0 / w**3)
            step[free] = -lap.solve(grad[free])
        except (RuntimeError, np.linalg.LinAlgError):
            return None, False
        moved = _line_search(i, j, T, step, fval, rows)
        if moved is None:
            break
        Tn, fn, blocked = moved
        if blocked:
            return Tn, True
        if np.array_equal(Tn, T):
            break
        T, fval = Tn, fn
        if -float(grad @ step) <= 1e-28 * fval:
            settled += 1
            if settled > 2:  # a last step or two at rounding level settles ties
                break
    return _tidy(i, j, T, fval), False


def _line_search(i: np.ndarray, j: np.ndarray, T: np.ndarray, step: np.ndarray, fval: float,
                 rows: GroupRows) -> tuple[np.ndarray, float, bool] | None:
    """Halve the step until every ``w_e`` stays positive and the objective does not
    rise; a step reaching an inactive row stops there: ``(T, f, blocked)``."""
    a = _boundary(T[j] - T[i], step[j] - step[i], 0.9)
    block = _boundary(T[rows.high] - T[rows.low], step[rows.high] - step[rows.low], 1.0)
    blocked = block < a
    a = min(a, block)
    while a > 1e-12:
        Tn = T + a * step
        wn = Tn[j] - Tn[i]
        if np.all(wn > 0):
            fn = float(np.sum(1.0 / wn))
            if fn <= fval:
                return Tn, fn, blocked
        a *= 0.5
        blocked = False
    return (T, fval, True) if blocked or block <= 1e-12 else None


def _boundary(v: np.ndarray, dv: np.ndarray, fraction: float) -> float:
    """The largest step ``<= 1`` keeping ``v + a dv >= 0``, times ``fraction``."""
    neg = dv < 0
    if not neg.any():
        return 1.0
    return min(1.0, fraction * float(np.min(np.maximum(v[neg], 0.0) / -dv[neg])))


def _tidy(i: np.ndarray, j: np.ndarray, T: np.ndarray, fval: float) -> np.ndarray:
    """``T`` rounded to 15 significant digits if that is no worse in floating point (a
    time such as 0.49999999999999994 is then 0.5)."""
    with np.errstate(divide="ignore"):
        scale = 10.0 ** (14 - np.floor(np.log10(np.abs(np.where(T == 0, 1.0, T)))))
    tidy: np.ndarray = np.round(T * scale) / scale
    w = tidy[j] - tidy[i]
    if np.all(w > 0) and float(np.sum(1.0 / w)) <= fval:
        return tidy
    return T


def _flow(prob: Problem, xp: np.ndarray, z: np.ndarray, active: np.ndarray,
          budget: Budget | None) -> np.ndarray:
    """The active multipliers, projected (least-norm correction) onto conservation of
    ``q_e = 1/w_e^2`` through every element; edges whose flow comes out negative are
    set to 0 and the rest projected again, up to :data:`MAX_FLOW_ROUNDS` times."""
    n = prob.n
    w = xp[n:] - xp[:n]
    q = 1.0 / w**2
    rows = np.flatnonzero(active)
    g = np.maximum(z[rows], 0.0)
    for _ in range(MAX_FLOW_ROUNDS):
        g = _project(n, q, prob.row_tail[rows], prob.row_head[rows], g, budget)
        if np.all(g >= 0):
            break
        keep = g > 0
        rows, g = rows[keep], g[keep]
    flow = np.zeros(prob.m)
    flow[rows] = np.maximum(g, 0.0)
    return flow


#: Most projections of the certificate's flow (each drops the edges it made negative).
MAX_FLOW_ROUNDS = 6


def _project(n: int, q: np.ndarray, tail: np.ndarray, head: np.ndarray, g0: np.ndarray,
             budget: Budget | None) -> np.ndarray:
    """``g0`` plus the least-norm change that makes inflow into ``s_e`` and outflow from
    ``t_e`` equal to ``q_e`` (``tail``: ``t`` nodes ``n + e``, ``head``: ``s`` nodes ``e``,
    ``-1``: source or sink).  With the ``t`` unknowns negated the normal equations are
    the grounded Laplacian of these edges."""
    inflow = np.bincount(head[head >= 0], g0[head >= 0], 2 * n)
    outflow = np.bincount(tail[tail >= 0], g0[tail >= 0], 2 * n)
    res = np.concatenate([q, -q]) - inflow + outflow
    anchor = _floating_anchors(2 * n, tail, head)
    lap = GroundedLaplacian(2 * n, np.concatenate([tail, anchor]),
                            np.concatenate([head, -np.ones(len(anchor), np.int64)]), budget=budget)
    try:
        lap.factor(np.ones(len(tail) + len(anchor)))
        y = lap.solve(res)
    except RuntimeError:
        return g0
    yt = np.where(tail >= 0, y[np.maximum(tail, 0)], 0.0)
    ys = np.where(head >= 0, y[np.maximum(head, 0)], 0.0)
    out: np.ndarray = g0 + ys - yt
    return out


def _floating_anchors(k: int, tail: np.ndarray, head: np.ndarray) -> np.ndarray:
    """One node of every connected component of the active edges that touches neither
    the source nor the sink (and of every isolated node): its ground edge makes the
    Laplacian definite without changing the solution of a consistent system."""
    inner = (tail >= 0) & (head >= 0)
    graph = sp.csr_matrix((np.ones(int(inner.sum())), (tail[inner], head[inner])), shape=(k, k))
    ncomp, label = csgraph.connected_components(graph, directed=False)
    grounded = np.zeros(ncomp, bool)
    grounded[label[np.where(tail >= 0, tail, head)[~inner]]] = True
    first = np.full(ncomp, -1, dtype=np.int64)
    first[label[::-1]] = np.arange(k - 1, -1, -1)
    out: np.ndarray = first[~grounded]
    return out
