"""Breadth-first search, for the tests' brute forces."""
from __future__ import annotations

from collections import deque
from collections.abc import Callable, Hashable, Iterable, Mapping


def bfs(adj: Mapping, source: Hashable) -> dict:
    """Distances from ``source`` in the graph ``adj`` (vertex -> neighbours)."""
    return reachable(source, adj.__getitem__)


def reachable(source: Hashable, neighbours: Callable[[Hashable], Iterable[Hashable]]) -> dict:
    """Every vertex reachable from ``source``, with its distance."""
    dist, queue = {source: 0}, deque([source])
    while queue:
        u = queue.popleft()
        for v in neighbours(u):
            if v not in dist:
                dist[v] = dist[u] + 1
                queue.append(v)
    return dist
