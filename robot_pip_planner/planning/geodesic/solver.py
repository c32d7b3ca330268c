"""The solver: interior point to a moderate gap, active-set polish, certificate; more
interior-point iterations only if the certificate is not yet at machine precision.
See :mod:`robot_pip_planner.planning.geodesic`.

>>> import numpy as np
>>> from .problem import Problem
>>> x, lower = solve(Problem(2, np.array([[0, 1]])))      # a chain of two: L = 2
>>> x.tolist(), lower
([0.0, 0.5, 0.5, 1.0], 2.0)
"""
from __future__ import annotations

import math

import numpy as np

from ...errors import NoPlanError
from .certificate import lower_bound
from .interior import interior_point
from .limits import Budget
from .polish import polish
from .problem import Problem

__all__ = ["EXACT", "STAGES", "chain_guess", "solve"]

EXACT = 1e-12  # the solver goes on (more interior-point iterations) until this gap
#: The relative gaps at which the interior point hands over to the polish, in turn.
#: The polish takes as active the constraints whose relative multiplier exceeds this
#: many times their slack: first 1, then (fewer of them) 10.
KAPPAS = (1.0, 10.0)
STAGES = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14)


def solve(prob: Problem, budget: Budget | None = None) -> tuple[np.ndarray, float]:
    """The best path found, ``x = (s, t)``, and the best certified lower bound on its length."""
    if budget is None:
        budget = Budget()
    first = chain_guess(prob, budget)
    if first is not None:
        return first
    best_f, best_x, lower = math.inf, None, 0.0
    for x, z in interior_point(prob, STAGES, budget):
        lower = max(lower, lower_bound(prob, z))
        if np.all(prob.h - prob.G @ x >= 0) and prob.objective(x) < best_f:
            best_f, best_x = prob.objective(x), x
        for kappa in KAPPAS:
            polished = polish(prob, x, z, budget, kappa=kappa)
            if polished is None:
                continue
            xp, flow = polished
            lower = max(lower, lower_bound(prob, flow))
            if prob.objective(xp) < best_f:
                best_f, best_x = prob.objective(xp), xp
            if _certified(best_f, lower):
                break
        if _certified(best_f, lower):
            break
    if best_x is None:  # pragma: no cover - the interior point always yields
        raise NoPlanError("geodesic: the interior point method failed")
    return best_x, lower


def _certified(f: float, lower: float) -> bool:
    return math.sqrt(f) - lower <= EXACT * math.sqrt(f)


def chain_guess(prob: Problem, budget: Budget | None = None) -> tuple[np.ndarray, float] | None:
    """The combinatorial guess for a graded ``B`` (every maximal chain of the same
    length ``d``, like the plans of the quadrant arm to far states), if the certificate
    proves it optimal: the levels of the normal cube path, each element taking ``1/d``
    of the length as early as it can; the constraints this leaves tight are the active
    set, and the polish finds the best path for them (one speed per level where the
    levels are balanced).  Where the polish then certifies a gap at rounding level, no
    interior point is needed; otherwise (or for ``B`` not graded) ``None``.

    >>> import numpy as np
    >>> x, lower = chain_guess(Problem(3, np.array([[0, 1], [0, 2]])))   # a < b, c
    >>> round(lower ** 2, 12)    # (1 + sqrt 2)^2: a, then b and c together
    5.828427124746
    """
    if np.any(prob.height + prob.chain_above() - 1 < prob.depth):
        return None  # not graded: no single schedule of levels to try
    x = prob.start_point(theta=1.0)
    active = prob.h - prob.G @ x <= EXACT
    polished = polish(prob, x, np.zeros(prob.m), budget, active=active)
    if polished is None:
        return None
    xp, flow = polished
    length, lower = math.sqrt(prob.objective(xp)), lower_bound(prob, flow)
    return (xp, lower) if length - lower <= EXACT * length else None
