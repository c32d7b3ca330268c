"""The dual certificate: any nonnegative edge weights on the Hasse diagram define a
unit flow whose value bounds the geodesic's length from below.

Examples
--------
>>> round(flow_lower_bound(2, []), 12)     # two incomparable elements: sqrt 2
1.414213562373
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .problem import Problem, hasse_covers

# ---------------------------------------------------------------- certificate


def walk_flow(prob: Problem, weights: np.ndarray) -> np.ndarray:
    """Visiting probabilities of the walk source -> sink that leaves every node along
    its outgoing edges in proportion to ``weights`` (uniformly where they vanish).
    The result is an exact unit flow through the elements (up to rounding), computed
    level by level of height, so in ``O(m)`` array work plus one step per level."""
    n, tails, heads = prob.n, prob.tails, prob.heads
    weights = np.where(np.isfinite(weights), np.maximum(weights, 0.0), 0.0)
    key = tails + 1  # 0: the source
    total = np.bincount(key, weights, n + 1)
    count = np.bincount(key, minlength=n + 1)
    safe = np.where(total > 0, total, 1.0)
    frac = np.where(total[key] > 0, weights / safe[key], 1.0 / count[key])
    nu = np.zeros(n)
    src = tails < 0
    np.add.at(nu, heads[src], frac[src])
    rows = np.flatnonzero(~src & (heads < n))
    level = prob.height[heads[rows]]
    rows = rows[np.argsort(level, kind="stable")]
    cuts = np.searchsorted(np.sort(level), np.arange(2, prob.depth + 1))
    for chunk in np.split(rows, cuts):
        np.add.at(nu, heads[chunk], frac[chunk] * nu[tails[chunk]])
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
    cov, _ = hasse_covers(num_elements, covers)
    prob = Problem(int(num_elements), np.array(cov, dtype=np.int64).reshape(-1, 2))
    w = np.zeros(prob.m)
    if flow:
        index = {(int(a), int(b)): i for i, (a, b) in enumerate(zip(prob.tails, prob.heads, strict=False))}
        for key, val in flow.items():
            if key in index:
                w[index[key]] = float(val)
    return float(np.sum(np.sqrt(walk_flow(prob, w))))


def lower_bound(prob: Problem, weights: np.ndarray) -> float:
    return float(np.sum(np.sqrt(walk_flow(prob, weights))))
