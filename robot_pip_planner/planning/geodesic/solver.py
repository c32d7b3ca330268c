"""The solver: a primal-dual barrier interior-point method, then an active-set Newton
polish that ties event times exactly.  See :mod:`robot_pip_planner.planning.geodesic`."""
from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Literal

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ...poset.order import UnionFind
from .problem import Problem

DENSE_LIMIT = 100  # Newton systems up to this order are factorised densely (sparse LU beyond)
EXACT = 1e-12  # the solver goes on (more interior-point stages) until this gap

# ------------------------------------------------------------------ interior point


class _Newton:
    """Factorise and solve ``H + G^T diag(d) G``."""

    def __init__(self, prob: Problem, w: np.ndarray, d: np.ndarray):
        n = prob.n
        hw = 2.0 / w**3
        idx = np.arange(n)
        H = sp.csr_matrix(
            (np.concatenate([hw, hw, -hw, -hw]),
             (np.concatenate([idx, idx + n, idx, idx + n]), np.concatenate([idx, idx + n, idx + n, idx]))),
            shape=(2 * n, 2 * n),
        )
        M = H + prob.GT @ sp.diags(d) @ prob.G
        self._solve: Callable[[np.ndarray], np.ndarray]
        if 2 * n <= DENSE_LIMIT:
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
        out: np.ndarray = self._solve(b)
        return out


def interior_point(prob: Problem, targets: Sequence[float]) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Primal-dual interior point on the barrier problems
    ``min phi_mu(x) = f(x) - mu sum_i log(h - G x)_i`` for decreasing ``mu``.

    Each Newton direction solves ``(H + G^T diag(z/r) G) dx = -grad phi_mu`` (a
    descent direction, the matrix being positive definite) and is damped by an
    Armijo line search on ``phi_mu``, which keeps the iteration robust against the
    strong nonlinearity of ``1/w``; the multipliers follow ``r z = mu``.  Yields
    ``(x, z)`` whenever the relative barrier gap ``m mu / f`` has dropped below the
    next of ``targets`` (decreasing).
    """
    m = prob.m
    x = prob.start_point()
    r = prob.h - prob.G @ x
    mu = prob.objective(x) / m
    z = mu / r
    targets = list(targets)
    for _stage in range(200):
        for _inner in range(60):
            step = _barrier_step(prob, x, r, z, mu)
            if step is None:
                return
            if isinstance(step, str):  # stalled
                break
            x, r, z, dec = step
            if dec <= 1e-4 * mu:
                break
        gap = m * mu / prob.objective(x)
        while targets and gap <= targets[0]:
            targets.pop(0)
            yield x.copy(), z.copy()
        if not targets:
            return
        mu /= 10.0


#: What :func:`_barrier_step` returns when the line search finds no decrease.
_STALLED: Literal["stalled"] = "stalled"


def _barrier(prob: Problem, mu: float, x: np.ndarray, r: np.ndarray) -> float:
    """``phi_mu`` at ``x`` (slacks ``r = h - G x``)."""
    n = prob.n
    return float(np.sum(1.0 / (x[n:] - x[:n]))) - mu * float(np.sum(np.log(r)))


def _max_step(a: float, pairs: Iterable[tuple[np.ndarray, np.ndarray]], fraction: float = 0.99) -> float:
    """The largest step ``<= a`` keeping every ``v + step dv`` positive, damped by ``fraction``."""
    for v, dv in pairs:
        neg = dv < 0
        if neg.any():
            a = min(a, fraction * float(np.min(-v[neg] / dv[neg])))
    return a


def _barrier_step(prob: Problem, x: np.ndarray, r: np.ndarray, z: np.ndarray,
                  mu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float] | Literal["stalled"] | None:
    """One damped Newton step on ``phi_mu``: ``(x, r, z, decrement)``, :data:`_STALLED`,
    or ``None`` when the Newton system cannot be solved (stop)."""
    n, m, G, GT, h = prob.n, prob.m, prob.G, prob.GT, prob.h
    w = x[n:] - x[:n]
    iw2 = 1.0 / w**2
    gphi = np.concatenate([iw2, -iw2]) + mu * (GT @ (1.0 / r))
    try:
        K = _Newton(prob, w, z / r)
        dx = -K(gphi)
    except (RuntimeError, np.linalg.LinAlgError, ValueError):
        return None
    if not np.all(np.isfinite(dx)):
        return None
    dec = -float(gphi @ dx)  # Newton decrement squared
    dr = -(G @ dx)
    dz = (mu - r * z - z * dr) / r
    a = _max_step(1.0, ((r, dr), (w, dx[n:] - dx[:n])))
    # Below rounding level the line search cannot see a decrease: take the
    # (fraction-to-boundary damped) Newton step as it is.
    if dec > 1e-13 * (abs(_barrier(prob, mu, x, r)) + mu * m):
        p0 = _barrier(prob, mu, x, r)
        while a > 1e-14:
            xn = x + a * dx
            rn = h - G @ xn
            if np.all(rn > 0) and np.all(xn[n:] - xn[:n] > 0) and _barrier(prob, mu, xn, rn) <= p0 - 1e-4 * a * dec:
                break
            a *= 0.5
        else:
            return _STALLED
    x = x + a * dx
    r = h - G @ x
    z = z + _max_step(1.0, ((z, dz),)) * dz
    # keep the multipliers within a factor of the central ones mu / r
    z = np.clip(z, 1e-3 * mu / r, 1e3 * mu / r)
    return x, r, z, dec


# ------------------------------------------------------------------------- polish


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
        step = _group_step(ends_i, ends_j, free, pos, w)
        if step is None:
            return None
        full, decrement = step
        dw = full[ends_j] - full[ends_i]
        a = _max_step(1.0, ((w, dw),), fraction=0.9)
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


def _group_step(ends_i: np.ndarray, ends_j: np.ndarray, free: np.ndarray, pos: np.ndarray,
                w: np.ndarray) -> tuple[np.ndarray, float] | None:
    """The Newton step of ``sum_e 1/w_e`` on the free groups (zero on the fixed ones) and
    its decrement, or ``None`` if the Hessian cannot be solved."""
    ng, nf = len(free), int(free.sum())
    g_full = np.zeros(ng)
    np.add.at(g_full, ends_j, -1.0 / w**2)
    np.add.at(g_full, ends_i, 1.0 / w**2)
    grad = g_full[free]
    c = 2.0 / w**3
    pi, pj = pos[ends_i], pos[ends_j]
    rows: list[np.ndarray] = []
    cols: list[np.ndarray] = []
    vals: list[np.ndarray] = []
    for a, b, sign in ((pi, pi, 1.0), (pj, pj, 1.0), (pi, pj, -1.0), (pj, pi, -1.0)):
        ok = (a >= 0) & (b >= 0)
        rows.append(a[ok])
        cols.append(b[ok])
        vals.append(sign * c[ok])
    Hs = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(nf, nf))
    try:
        if nf <= DENSE_LIMIT:
            step = -scipy.linalg.solve(Hs.toarray(), grad, assume_a="pos", check_finite=False)
        else:
            step = -spla.spsolve(Hs.tocsc(), grad)
    except (np.linalg.LinAlgError, ValueError, RuntimeError):
        return None
    if not np.all(np.isfinite(step)):
        return None
    full = np.zeros(ng)
    full[free] = step
    return full, -float(grad @ step)


def polish(prob: Problem, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Active-set Newton polish of an interior point; returns ``(x, flow)`` or None."""
    n, m = prob.n, prob.m
    r = prob.h - prob.G @ x
    f = prob.objective(x)
    active = (z / f) > r
    for _ in range(m + 1):
        groups = _groups(prob, active)
        if groups is None:
            return None
        gid, zero, one = groups
        T0 = np.zeros(int(gid.max()) + 1)
        cnt = np.zeros(len(T0))
        np.add.at(T0, gid[: 2 * n], x)
        np.add.at(cnt, gid[: 2 * n], 1.0)
        T = _group_newton(gid[:n], gid[n : 2 * n], {zero: 0.0, one: 1.0}, T0 / np.maximum(cnt, 1.0))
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
    return xp, _flow(prob, xp, z, active, gid)


def _groups(prob: Problem, active: np.ndarray) -> tuple[np.ndarray, int, int] | None:
    """The variables ``s_0..s_{n-1}, t_0..t_{n-1}`` and the constants 0, 1 joined by the
    active constraints (``s_b = 0``, ``t_a = 1``, ``t_a = s_b``): each one's group and the
    groups of 0 and 1; ``None`` if 0 and 1 are joined or an element gets length 0."""
    n = prob.n
    ZERO, ONE = 2 * n, 2 * n + 1
    uf = UnionFind(range(2 * n + 2))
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
    _, gid = np.unique(root, return_inverse=True)
    if np.any(gid[:n] == gid[n : 2 * n]):
        return None
    return gid, int(gid[ZERO]), int(gid[ONE])


def _flow(prob: Problem, xp: np.ndarray, z: np.ndarray, active: np.ndarray, gid: np.ndarray) -> np.ndarray:
    """Per group, the multipliers projected onto conservation of ``1/w^2``."""
    n, m = prob.n, prob.m
    w = xp[n:] - xp[:n]
    q = 1.0 / w**2
    flow = np.where(active, np.maximum(z, 0.0), 0.0)
    row_group = np.empty(m, int)
    for i in range(m):
        a = int(prob.tails[i])
        row_group[i] = gid[2 * n] if a < 0 else gid[n + a]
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
    return flow
