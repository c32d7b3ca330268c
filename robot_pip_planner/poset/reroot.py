"""Rerooting a PIP at another vertex (Proposition ``prop:reroot``, Corollary ``cor:reroot``).

If ``I`` is the consistent ideal of a vertex ``a`` in ``P_u`` and ``J = P_u - I``, the
Hasse diagram of ``P_a`` is that of ``P_u`` with ``I`` turned upside down and the
edges between ``I`` and ``J`` switched: a cover ``i < j`` becomes a minimal
inconsistent pair and a minimal inconsistent pair ``{i, j}`` becomes a cover
``i' < j'``.  Pairs inside ``J`` stay minimal: a pair that became non-minimal would
need ``i`` with ``i`` inconsistent with ``j1`` and ``i < j2``, which already makes
``{j1, j2}`` non-minimal in ``P_u``.  The work is linear in covers plus pairs.

Examples
--------
A chain ``0 < 1 < 2`` rerooted at the ideal ``{0}``: ``0`` is now inconsistent with
``1`` (you cannot both undo move 0 and do move 1), and ``2`` stays above ``1``.

>>> from robot_pip_planner.poset.pip import PIP
>>> Q = reroot(PIP(3, [(0, 1), (1, 2)]), {0})
>>> Q.covers(), Q.minimal_inconsistent_pairs()
([(1, 2)], [(0, 1)])
"""
from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from .ideals import check_consistent_ideal
from .pip import PIP

__all__ = ["reroot"]


def reroot(pip: PIP, ideal: Iterable[int], *, validate: bool = False) -> PIP:
    """The PIP ``P_a`` of the vertex whose consistent ideal in ``pip`` is ``ideal``.

    Element ``p`` of the result is the element ``p'`` of the paper: the same index
    and name.  The ideal is checked (an :class:`~robot_pip_planner.errors.InvalidInputError`
    says why it is not a consistent order ideal).
    """
    ideal_set = check_consistent_ideal(pip, ideal)
    in_i = np.zeros(len(pip), dtype=bool)
    if ideal_set:
        in_i[np.fromiter(ideal_set, dtype=np.int64)] = True
    cov = pip.cover_array()
    inc = pip.inconsistent_array()
    lo_i, hi_i = in_i[cov[:, 0]], in_i[cov[:, 1]]
    both_i = lo_i & hi_i
    cross = lo_i & ~hi_i  # i < j: becomes an inconsistent pair
    new_covers = np.concatenate(
        [
            cov[both_i][:, ::-1],  # I turned upside down
            cov[~lo_i & ~hi_i],  # J unchanged
            _orient(inc, in_i),  # i <-> j becomes i' < j'
        ]
    )
    a_i, b_i = in_i[inc[:, 0]], in_i[inc[:, 1]]
    new_inc = np.concatenate([inc[~a_i & ~b_i], cov[cross]])
    return PIP(len(pip), new_covers, new_inc, names=pip.names, validate=validate)


def _orient(inc: np.ndarray, in_i: np.ndarray) -> np.ndarray:
    """Cross pairs (one end in I) as (i, j) rows."""
    a_i, b_i = in_i[inc[:, 0]], in_i[inc[:, 1]]
    rows = inc[a_i ^ b_i]
    flip = ~in_i[rows[:, 0]]
    rows[flip] = rows[flip][:, ::-1]
    out: np.ndarray = rows.reshape(-1, 2)
    return out
