"""The interior-point stage: Mehrotra's predictor-corrector primal-dual method on the
geodesic program, with the Newton systems solved on the Hasse diagram.

The program (:mod:`robot_pip_planner.planning.geodesic`) is ``min f(x) = sum_e 1/w_e``,
``w = t - s``, subject to ``G x <= h``.  With slacks ``r = h - G x > 0`` and
multipliers ``z > 0``, each iteration solves ``(H + G^T diag(z/r) G) dx = rhs`` (``H``
the Hessian of ``f``) twice with one factorisation: an affine predictor, then a
corrector aiming at ``sigma mu`` with ``sigma = (mu_aff / mu)^3``.  That matrix is the
grounded Laplacian of the *split* Hasse diagram (a node ``s_e`` and a node ``t_e`` per
element joined by an edge of weight ``2/w_e^3``, an edge ``t_e - s_f`` of weight
``z/r`` per cover, the source and the sink grounded), so the ``s`` nodes, an
independent set, are eliminated first
(:class:`~robot_pip_planner.planning.geodesic.laplacian.GroundedLaplacian`).  Steps keep
``r``, ``z`` and ``w`` positive (fraction to the boundary; ``r`` is updated with the
step, so that it stays positive where ``h - G x`` would round to 0).  The function ``1/w`` is
self-concordant for ``w <= 8/9``, which keeps these Newton steps well behaved; a step
that would raise the objective by more than the gap ``r.z`` is halved.

Example: the poset ``{a < c, b}`` (``L^2 = 5``) to a relative gap of ``1e-8``:

>>> import numpy as np
>>> from .problem import Problem
>>> prob = Problem(3, np.array([[0, 2]]))
>>> x, z = next(interior_point(prob, [1e-8]))
>>> round(prob.objective(x), 6)
5.0
"""
from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from .laplacian import GroundedLaplacian
from .limits import Budget
from .problem import Problem

__all__ = ["MAX_ITERATIONS", "interior_point"]

#: Most predictor-corrector iterations (each one factorisation).
MAX_ITERATIONS = 200
#: Most centrality correctors per iteration (each one solve, no factorisation).
MAX_CORRECTORS = 2
#: Fraction of the way to the boundary a step may go.
_FRACTION = 0.99


def newton_matrix(prob: Problem, budget: Budget | None = None) -> GroundedLaplacian:
    """The Laplacian of the split Hasse diagram: edges ``s_e - t_e`` first, then one
    per constraint row (see :class:`~robot_pip_planner.planning.geodesic.problem.Problem`)."""
    n = prob.n
    idx = np.arange(n, dtype=np.int64)
    tails = np.concatenate([idx, prob.row_tail])
    heads = np.concatenate([idx + n, prob.row_head])
    return GroundedLaplacian(2 * n, tails, heads, eliminate=np.arange(2 * n) < n, budget=budget)


def _max_step(v: np.ndarray, dv: np.ndarray, fraction: float) -> float:
    neg = dv < 0
    if not neg.any():
        return 1.0
    return min(1.0, fraction * float(np.min(-v[neg] / dv[neg])))


def interior_point(prob: Problem, targets: Sequence[float],
                   budget: Budget | None = None) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Yield ``(x, z)`` each time the relative complementarity gap ``r.z / f`` and the
    relative dual residual have both dropped below the next of ``targets``
    (decreasing); stop after the last, or when no further progress can be made."""
    n, m, G, GT, h = prob.n, prob.m, prob.G, prob.GT, prob.h
    lap = newton_matrix(prob, budget)
    x = prob.start_point()
    r = h - G @ x
    z = (prob.objective(x) / m) / r
    todo = list(targets)
    for _ in range(MAX_ITERATIONS):
        if budget is not None:
            budget.check_time()
        w = x[n:] - x[:n]
        g = np.concatenate([1.0 / w**2, -1.0 / w**2])
        f = float(np.sum(1.0 / w))
        rd = g + GT @ z
        measure = max(float(r @ z) / f, float(np.max(np.abs(rd))) / float(np.max(np.abs(g))))
        if todo and measure <= todo[0]:
            while todo and measure <= todo[0]:
                todo.pop(0)
            yield x.copy(), z.copy()
        if not todo:
            return
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            step = _step(prob, lap, x, r, z, w, g)
        if step is None:
            return
        x, r, z = step


def _step_length(n: int, r: np.ndarray, z: np.ndarray, w: np.ndarray,
                 dx: np.ndarray, dr: np.ndarray, dz: np.ndarray) -> float:
    return min(_max_step(r, dr, _FRACTION), _max_step(w, dx[n:] - dx[:n], _FRACTION), _max_step(z, dz, _FRACTION))


def _centrality_correctors(prob: Problem, lap: GroundedLaplacian, point: tuple[np.ndarray, np.ndarray, np.ndarray],
                           direction: tuple[np.ndarray, np.ndarray, np.ndarray],
                           sigma_mu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gondzio's multiple centrality correctors, each one more solve with the same
    factorisation: aim the products ``r z`` of a longer step at ``[0.1, 10] sigma mu``
    and keep the corrected direction while it allows a longer step."""
    n, G, GT = prob.n, prob.G, prob.GT
    r, z, w = point
    dx, dr, dz = direction
    a = _step_length(n, r, z, w, dx, dr, dz)
    for _ in range(MAX_CORRECTORS):
        if a >= 1.0:
            break
        trial = min(1.0, 1.5 * a + 0.1)
        v = (r + trial * dr) * (z + trial * dz)
        corr = np.clip(v, 0.1 * sigma_mu, 10.0 * sigma_mu) - v
        corr = np.maximum(corr, -10.0 * sigma_mu)
        cx = lap.solve(-(GT @ (corr / r)))
        cr = -(G @ cx)
        cz = corr / r - (z / r) * cr
        nx_, nr, nz = dx + cx, dr + cr, dz + cz
        a_new = _step_length(n, r, z, w, nx_, nr, nz)
        if not a_new >= 1.01 * a:
            break
        dx, dr, dz, a = nx_, nr, nz, a_new
    return dx, dr, dz


def _step(prob: Problem, lap: GroundedLaplacian, x: np.ndarray, r: np.ndarray, z: np.ndarray,
          w: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """One predictor-corrector step, or ``None`` if the Newton system fails or the step vanishes."""
    n, m, G, GT = prob.n, prob.m, prob.G, prob.GT
    d = z / r
    try:
        lap.factor(np.concatenate([2.0 / w**3, d]))
        dx = lap.solve(-g)
    except (RuntimeError, FloatingPointError, np.linalg.LinAlgError):
        return None
    mu = float(r @ z) / m
    dr = -(G @ dx)
    dz = -z - d * dr
    ap = min(_max_step(r, dr, 1.0), _max_step(w, dx[n:] - dx[:n], 1.0))
    ad = _max_step(z, dz, 1.0)
    mu_aff = float((r + ap * dr) @ (z + ad * dz)) / m
    sigma_mu = (mu_aff / mu) ** 3 * mu
    target = sigma_mu - dr * dz
    dx = lap.solve(-g - GT @ (target / r))
    dr = -(G @ dx)
    dz = target / r - z - d * dr
    dx, dr, dz = _centrality_correctors(prob, lap, (r, z, w), (dx, dr, dz), sigma_mu)
    a = _step_length(n, r, z, w, dx, dr, dz)
    if not (np.all(np.isfinite(dx)) and np.all(np.isfinite(dz))):
        return None
    # The objective of a step must not exceed the current one by more than the gap
    # r.z, a bound on how far it is from the optimum: otherwise halve the step.
    f, dw = float(np.sum(1.0 / w)), dx[n:] - dx[:n]
    while a > 1e-12 and not float(np.sum(1.0 / (w + a * dw))) <= f + mu * m:
        a *= 0.5
    if a <= 1e-12:
        return None
    return x + a * dx, r + a * dr, z + a * dz
