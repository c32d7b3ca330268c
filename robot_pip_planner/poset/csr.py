"""Array helpers for posets held as compressed adjacency (CSR) arrays.

A relation on the positions ``0 .. m-1`` is held as ``ptr, adj``: the targets of
``v`` are ``adj[ptr[v]:ptr[v+1]]``.  :func:`gather` reads the rows of many sources
at once and :func:`from_pairs` builds a CSR relation from edge arrays, both without
a Python loop over elements (Kahn's algorithm on such arrays:
:func:`robot_pip_planner.poset.order.kahn_layers`).

Examples
--------
The chain ``0 < 1`` and a lone ``2`` (lower covers of each position):

>>> import numpy as np
>>> ptr, low = from_pairs(3, np.array([1]), np.array([0]))
>>> ptr.tolist(), low.tolist()
([0, 0, 1, 1], [0])
"""
from __future__ import annotations

import numpy as np

__all__ = ["from_pairs", "gather"]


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
