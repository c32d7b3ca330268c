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

__all__ = ["solve", "EXACT", "STAGES"]

EXACT = 1e-12  # the solver goes on (more interior-point iterations) until this gap
#: The relative gaps at which the interior point hands over to the polish, in turn.
STAGES = (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14)


def solve(prob: Problem, budget: Budget | None = None) -> tuple[np.ndarray, float]:
    """The best path found, ``x = (s, t)``, and the best certified lower bound on its length."""
    if budget is None:
        budget = Budget()
    best_f, best_x, lower = math.inf, None, 0.0
    for x, z in interior_point(prob, STAGES, budget):
        feasible = bool(np.all(prob.h - prob.G @ x >= 0))
        candidates = [(prob.objective(x), x)] if feasible else []
        lower = max(lower, lower_bound(prob, z))
        polished = polish(prob, x, z, budget)
        if polished is not None:
            xp, flow = polished
            candidates.append((prob.objective(xp), xp))
            lower = max(lower, lower_bound(prob, flow))
        for f, xb in candidates:
            if f < best_f:
                best_f, best_x = f, xb
        length = math.sqrt(best_f)
        if length - lower <= EXACT * length:
            break
    if best_x is None:  # pragma: no cover - the interior point always yields
        raise NoPlanError("geodesic: the interior point method failed")
    return best_x, lower
