"""Deciding whether a state complex is CAT(0), two independent ways, and extracting its PIP.

**Gromov** (:func:`gromov_decision`): a cube complex is CAT(0) iff it is simply
connected and every vertex link is a flag complex.

* Links.  In a state complex the link of a state is the clique complex of the
  commuting relation on its admissible generators (a cube is *defined* by pairwise
  commuting generators), so it is flag: this is Theorem ``th:NPC`` (Abrams--Ghrist,
  Ghrist--Peterson).  :func:`link_flag_witness` checks links of any
  :class:`ExplicitCubeComplex` (e.g. the hollow cube, whose links are empty triangles).
* Simple connectivity.  Take the breadth-first tree from home.  An edge inside one
  BFS layer closes an odd cycle, which no union of squares can fill.  Every other
  non-tree edge ``u - v`` (``u`` one layer below ``v``, ``p`` the parent of ``v``) is
  killed by a square ``w, p, v, u`` with ``w`` two layers below ``v``: its other
  sides are tree edges or edges killed before (layer by layer).  In a CAT(0) complex
  such a square always exists (the 1-skeleton is a median graph), so the sweep
  succeeds.  If it finds no square, the fundamental cycle of the edge is tested
  directly with the Abrams--Ghrist rewriting (:mod:`~robot_pip_planner.systems.shorten`):
  since links are flag, the universal cover is CAT(0), where the rewriting turns any
  edge path into a geodesic; so the cycle is null-homotopic iff it rewrites to
  nothing.  A cycle that does not is the witness.

**Hyperplanes and the PIP** (:func:`hyperplane_decision`, the paper's way): edges
opposite in a square are equivalent; the classes are the hyperplanes.  Walking the
BFS tree gives each state ``v`` the set ``phi(v)`` of hyperplanes crossed from home.
Order the hyperplanes by ``H1 <= H2`` iff every state beyond ``H2`` is beyond ``H1``,
and call them inconsistent when no state is beyond both: this is a PIP ``P``
(Theorem ``th:poset``).  The complex is CAT(0) iff ``v -> phi(v)`` is an isomorphism
onto ``X(P)``; this is checked as: across every edge ``phi`` changes by exactly that
edge's hyperplane, ``phi`` is injective, every consistent ideal one element larger
than some ``phi(v)`` is ``phi`` of a neighbour (so ``phi`` is onto), and the f-vectors
of the complex and of ``X(P)`` agree (so cubes correspond).

Examples
--------
>>> from robot_pip_planner.systems.library import arm_system, snake
>>> from robot_pip_planner.systems.complex import explore
>>> X = explore(arm_system("strip", 4))
>>> gromov_decision(X).cat0, hyperplane_decision(X).cat0, len(extract_pip(X).pip)
(True, True, 6)
>>> d = gromov_decision(explore(snake(1, 1, 1)))
>>> d.cat0, d.witness.kind
(False, 'unfilled cycle')
"""
from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TypeAlias

import numpy as np

from ..errors import NoPlanError
from .complex import StateComplex
from .hyperplanes import ExtractedPIP, Witness, cycle_message, fundamental_cycle, hyperplane_pip, hyperplanes

__all__ = [
    "Decision",
    "ExplicitCubeComplex",
    "ExtractedPIP",
    "NotCAT0Error",
    "Witness",
    "decide",
    "extract_pip",
    "gromov_decision",
    "hyperplane_decision",
    "hyperplanes",
    "link_flag_witness",
]


@dataclass(frozen=True)
class Decision:
    """The answer of one method."""

    method: str
    cat0: bool
    witness: Witness | None = None


class NotCAT0Error(NoPlanError):
    """The state complex is not CAT(0), so it has no PIP and the planner cannot be used."""

    def __init__(self, message: str, witness: Witness | None = None) -> None:
        super().__init__(message)
        self.witness = witness


# ----------------------------------------------------------------- links
#: A cube of an :class:`ExplicitCubeComplex`: its vertices and their 0/1 coordinates.
Cube: TypeAlias = Mapping[Hashable, tuple[int, ...]]
#: A simplex of a vertex link: the neighbours spanning a cube at the vertex.
Simplex: TypeAlias = frozenset[Hashable]


@dataclass
class ExplicitCubeComplex:
    """A cube complex given by its cubes, each as the tuple of its vertices' names, listed
    with their coordinates: a ``k``-cube is a mapping ``{vertex: (0/1, ..., 0/1)}``.
    Only what the link test needs."""

    cubes: Sequence[Cube]
    _links: dict[Hashable, set[Simplex]] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        for cube in self.cubes:
            coords = list(cube.values())
            k = len(coords[0]) if coords else 0
            for v, c in cube.items():
                # the link simplex at v: the edges from v inside this cube
                edges: list[Hashable] = []
                for j in range(k):
                    c2 = tuple(b ^ (1 if i == j else 0) for i, b in enumerate(c))
                    w = next(u for u, cu in cube.items() if tuple(cu) == c2)
                    edges.append(w)
                self._links.setdefault(v, set()).add(frozenset(edges))

    def vertices(self) -> list[Hashable]:
        return sorted(self._links, key=str)

    def link(self, v: Hashable) -> set[Simplex]:
        """Simplices of the link of ``v``: sets of neighbours spanning a cube at ``v``."""
        return self._links.get(v, set())


def link_flag_witness(cx: ExplicitCubeComplex) -> Witness | None:
    """The first vertex whose link is not flag, with a minimal empty simplex."""
    for v in cx.vertices():
        simplices = cx.link(v)
        nbrs = sorted({w for s in simplices for w in s}, key=str)
        adj = {w: {u for s in simplices if len(s) == 2 and w in s for u in s if u != w} for w in nbrs}
        # grow cliques one vertex at a time; each must be a simplex
        frontier = [frozenset([w]) for w in nbrs]
        while frontier:
            nxt: set[Simplex] = set()
            for s in frontier:
                if s not in simplices:
                    names = ", ".join(sorted(map(str, s)))
                    return Witness("link not flag",
                                   f"the link of vertex {v} is not flag: the edges to {names} pairwise span "
                                   f"squares but no {len(s)}-cube (an empty simplex)", ())
                for w in nbrs:
                    if w not in s and all(w in adj[u] for u in s):
                        nxt.add(s | {w})
            frontier = [s for s in nxt if len(s) <= len(nbrs)]
    return None


# --------------------------------------------------------------- Gromov
def gromov_decision(cx: StateComplex) -> Decision:
    """CAT(0) by Gromov's criterion (links flag by Theorem ``th:NPC``; simple connectivity
    by the square sweep, with the rewriting test on the first cycle it cannot fill)."""
    w = _simple_connectivity_witness(cx)
    return Decision("gromov", w is None, w)


def _simple_connectivity_witness(cx: StateComplex) -> Witness | None:
    from .shorten import complex_loop_rewrites_to_nothing

    depth = cx.depth
    src = cx.edge_sources()
    nbr = cx.nbr
    same = np.nonzero(depth[src] == depth[nbr])[0]
    if len(same):
        k = int(same[0])
        u, v = int(src[k]), int(nbr[k])
        cycle = fundamental_cycle(cx, u, v)
        return Witness("odd cycle", cycle_message(cx, cycle, "has odd length, so no squares fill it"),
                       tuple(cycle))
    com = cx.commute
    # entries from v down to u (depth[u] = depth[v] - 1) that are not the tree edge
    down = np.nonzero((depth[nbr] == depth[src] - 1) & (nbr != cx.parent[src]))[0]
    if not len(down):
        return None
    vs = src[down]
    us = nbr[down]
    g_par = cx.parent_gen[vs]
    h = cx.gen[down]
    ok = com[g_par, h]
    # the square's fourth corner w = h[p] must lie two layers below v
    idx = np.nonzero(ok)[0]
    if len(idx):
        p = cx.parent[vs[idx]]
        wv = cx.steps(p, h[idx])
        good = depth[wv] == depth[vs[idx]] - 2
        ok[idx[~good]] = False
    for k in np.nonzero(~ok)[0].tolist():
        vv, uu = int(vs[k]), int(us[k])
        gens = cx.generators_from_home(vv) + [int(h[k])] + cx.generators_from_home(uu)[::-1]
        if not complex_loop_rewrites_to_nothing(cx, gens):
            cycle = fundamental_cycle(cx, vv, uu)
            return Witness("unfilled cycle", cycle_message(cx, cycle, "is not filled by squares (not null-homotopic)"),
                           tuple(cycle))
    return None


def hyperplane_decision(cx: StateComplex) -> Decision:
    """CAT(0) by building the PIP of the hyperplanes and checking ``X(P)`` is the complex."""
    res = hyperplane_pip(cx)
    if isinstance(res, Witness):
        return Decision("hyperplanes", False, res)
    return Decision("hyperplanes", True, None)


def extract_pip(cx: StateComplex) -> ExtractedPIP:
    """The PIP of the complex rooted at the home state; :class:`NotCAT0Error` with the
    witness if the complex is not CAT(0)."""
    res = hyperplane_pip(cx)
    if isinstance(res, Witness):
        raise NotCAT0Error(f"the state complex of {cx.system.name!r} is not CAT(0), so it has no PIP: {res}", res)
    return res


def decide(cx: StateComplex) -> tuple[Decision, Decision]:
    """Both decisions; an :class:`AssertionError` if they disagree (that would be a bug)."""
    a = gromov_decision(cx)
    b = hyperplane_decision(cx)
    if a.cat0 != b.cat0:  # pragma: no cover - a bug in one of the methods
        raise AssertionError(f"the CAT(0) methods disagree on {cx.system.name!r}: {a} vs {b}")
    return a, b

