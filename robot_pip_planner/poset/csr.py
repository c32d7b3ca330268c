"""Array helpers for posets held as compressed adjacency (CSR) arrays.

A relation on the positions ``0 .. m-1`` is held as ``ptr, adj``: the targets of
``v`` are ``adj[ptr[v]:ptr[v+1]]``.  :func:`gather` reads the rows of many sources
at once, :func:`from_pairs` builds a CSR relation from edge arrays and
:func:`kahn_layers` splits a poset into the layers of Kahn's algorithm in rounds
(the steps of the normal cube path), all without a Python loop over elements.

Examples
--------
The chain ``0 < 1`` and a lone ``2`` (lower covers of each position):

>>> import numpy as np
>>> ptr, low = from_pairs(3, np.array([1]), np.array([0]))
>>> ptr.tolist(), low.tolist()
([0, 0, 1, 1], [0])
>>> order, bounds = kahn_layers(ptr, low)
>>> order.tolist(), bounds.tolist()
([0, 2, 1], [0, 2, 3])
"""
from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError

__all__ = ["gather", "from_pairs", "kahn_layers"]


def gather(ptr: np.ndarray, adj: np.ndarray, sources: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(which, targets)``: every target of every source, ``which[j]`` the index into
    ``sources`` of the source of ``targets[j]`` (sources in order, rows in order).

    >>> gather(np.array([0, 2, 3]), np.array([5, 6, 7]), np.array([1, 0]))
    (array([0, 1, 1]), array([7, 5, 6]))
    """
    starts = ptr[sources]
    counts = ptr[sources + 1] - starts
    which = np.repeat(np.arange(len(sources)), counts)
    before = np.cumsum(counts) - counts
    idx = np.arange(int(counts.sum()), dtype=np.int64) - np.repeat(before - starts, counts)
    return which, adj[idx]


def from_pairs(m: int, owners: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A CSR relation on ``0 .. m-1`` from its edges ``owners[j] -> targets[j]``
    (each row keeps the edges' order)."""
    order = np.argsort(owners, kind="stable")
    ptr = np.zeros(m + 1, dtype=np.int64)
    np.cumsum(np.bincount(owners, minlength=m), out=ptr[1:])
    return ptr, np.asarray(targets, dtype=np.int64)[order]


def kahn_layers(low_ptr: np.ndarray, low: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kahn's algorithm in rounds on the poset whose lower covers are ``low_ptr, low``.

    Returns ``(order, bounds)``: round ``k`` is ``order[bounds[k]:bounds[k+1]]``, in
    increasing position; it holds exactly the positions whose longest chain from a
    minimal element has ``k + 1`` elements.  Raises :class:`InvalidInputError` on a cycle.
    """
    m = len(low_ptr) - 1
    indeg = np.diff(low_ptr)
    owners = np.repeat(np.arange(m, dtype=np.int64), indeg)
    up_ptr, up = from_pairs(m, low, owners)
    indeg = indeg.copy()
    frontier = np.flatnonzero(indeg == 0)
    layers = []
    while len(frontier):
        layers.append(frontier)
        _, succ = gather(up_ptr, up, frontier)
        if not len(succ):
            break
        cand, hits = np.unique(succ, return_counts=True)
        indeg[cand] -= hits
        frontier = cand[indeg[cand] == 0]
    order = np.concatenate(layers) if layers else np.zeros(0, dtype=np.int64)
    if len(order) != m:
        raise InvalidInputError("the order relation has a cycle")
    bounds = np.zeros(len(layers) + 1, dtype=np.int64)
    np.cumsum([len(x) for x in layers], out=bounds[1:])
    return order.astype(np.int64), bounds
