"""Explicit state graphs of arms and the poset of states (Definition ``def:posetR``).

Everything here is exponential in the number of links: it is for checking the PIP
machinery against the robot itself on small cases, and for benchmarks.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> g = state_graph(make_arm("strip", 4))
>>> g.number_of_nodes(), g.number_of_edges()
(8, 8)
>>> H = state_poset(g, "EEEE")
>>> is_distributive_lattice(H), len(join_irreducibles(H))
(True, 6)
"""
from __future__ import annotations

from collections.abc import Hashable
from itertools import combinations

import networkx as nx

from ..errors import InvalidInputError
from ..models.arms import Arm

__all__ = ["is_distributive_lattice", "join_irreducibles", "state_graph", "state_poset"]


def state_graph(arm: Arm, *, max_states: int = 200_000) -> nx.Graph:
    """The transition graph: states reachable from home, an edge per single move
    (attribute ``move``, oriented from the smaller word)."""
    g = nx.Graph()
    g.add_node(arm.home)
    stack = [arm.home]
    while stack:
        w = stack.pop()
        for m in arm.moves_at(w):
            v = arm.advance(w, (m,))
            if v not in g:
                if g.number_of_nodes() >= max_states:
                    raise InvalidInputError(f"more than max_states = {max_states} states")
                g.add_node(v)
                stack.append(v)
            g.add_edge(w, v, move=m if w < v else m.inverse())
    return g


def state_poset(graph: nx.Graph, home: Hashable) -> nx.DiGraph:
    """Hasse diagram of ``R_u``: ``p <= q`` iff some shortest path from ``home`` to
    ``q`` passes through ``p``; the covers are the edges that go one step further."""
    dist = nx.single_source_shortest_path_length(graph, home)
    h = nx.DiGraph()
    h.add_nodes_from(graph)
    h.add_edges_from((p, q) if dist[p] < dist[q] else (q, p) for p, q in graph.edges if dist[p] != dist[q])
    return h


def is_distributive_lattice(hasse: nx.DiGraph) -> bool:
    """Brute force: every pair has a join and a meet, and joins distribute over meets."""
    nodes = list(hasse)
    up = {v: nx.descendants(hasse, v) | {v} for v in nodes}
    down = {v: nx.ancestors(hasse, v) | {v} for v in nodes}

    def least(cands: set[Hashable], above: dict[Hashable, set[Hashable]]) -> Hashable | None:
        """The element of ``cands`` below all of ``cands`` (``above[c]`` = elements >= c)."""
        best = [c for c in cands if cands <= above[c]]
        return best[0] if len(best) == 1 else None

    join: dict[tuple[Hashable, Hashable], Hashable] = {}
    meet: dict[tuple[Hashable, Hashable], Hashable] = {}
    for a, b in combinations(nodes, 2):
        j = least(up[a] & up[b], up)
        m = least(down[a] & down[b], down)
        if j is None or m is None:
            return False
        join[a, b] = join[b, a] = j
        meet[a, b] = meet[b, a] = m
    for a in nodes:
        join[a, a] = meet[a, a] = a

    for x in nodes:
        for y in nodes:
            for z in nodes:
                if join[x, meet[y, z]] != meet[join[x, y], join[x, z]]:
                    return False
    return True


def join_irreducibles(hasse: nx.DiGraph) -> list[Hashable]:
    """Elements covering exactly one element (for a finite lattice: the join-irreducibles)."""
    return [v for v in hasse if hasse.in_degree(v) == 1]
