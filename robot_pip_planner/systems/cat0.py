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

from collections.abc import Sequence
from dataclasses import dataclass, field
from math import comb

import numpy as np

from ..errors import NoPlanError
from ..poset.pip import PIP
from .complex import StateComplex

#: Rows of the state-by-hyperplane matrix processed at once (bounds temporary memory).
_CHUNK = 8192

__all__ = [
    "Witness",
    "Decision",
    "NotCAT0Error",
    "ExtractedPIP",
    "ExplicitCubeComplex",
    "gromov_decision",
    "hyperplane_decision",
    "decide",
    "extract_pip",
    "link_flag_witness",
    "hyperplanes",
]


@dataclass(frozen=True)
class Witness:
    """Why a complex is not CAT(0): ``kind`` and a sentence; ``states`` (indices) and
    ``cycle`` (state strings) when the reason is a cycle."""

    kind: str
    message: str
    states: tuple[int, ...] = ()

    def __str__(self) -> str:
        return self.message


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
@dataclass
class ExplicitCubeComplex:
    """A cube complex given by its cubes, each as the tuple of its vertices' names, listed
    with their coordinates: a ``k``-cube is a mapping ``{vertex: (0/1, ..., 0/1)}``.
    Only what the link test needs."""

    cubes: Sequence[dict]
    _links: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        for cube in self.cubes:
            coords = list(cube.values())
            k = len(coords[0]) if coords else 0
            for v, c in cube.items():
                # the link simplex at v: the edges from v inside this cube
                edges = []
                for j in range(k):
                    c2 = tuple(b ^ (1 if i == j else 0) for i, b in enumerate(c))
                    w = next(u for u, cu in cube.items() if tuple(cu) == c2)
                    edges.append(w)
                self._links.setdefault(v, set()).add(frozenset(edges))

    def vertices(self) -> list:
        return sorted(self._links, key=str)

    def link(self, v) -> set[frozenset]:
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
            nxt = set()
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


def _cycle_message(cx: StateComplex, cycle: list[int], why: str) -> str:
    shown = [cx.format(i) for i in cycle]
    if len(shown) > 12:
        shown = shown[:6] + ["..."] + shown[-6:]
    return f"the cycle of {len(cycle) - 1} edges {' -> '.join(shown)} {why}"


def _simple_connectivity_witness(cx: StateComplex) -> Witness | None:
    from .shorten import complex_loop_rewrites_to_nothing

    depth = cx.depth
    src = cx.edge_sources()
    nbr = cx.nbr
    same = np.nonzero(depth[src] == depth[nbr])[0]
    if len(same):
        k = int(same[0])
        u, v = int(src[k]), int(nbr[k])
        cycle = _fundamental_cycle(cx, u, v)
        return Witness("odd cycle", _cycle_message(cx, cycle, "has odd length, so no squares fill it"),
                       tuple(cycle))
    com = cx.commute
    # entries from v down to u (depth[u] = depth[v] - 1) that are not the tree edge
    down = np.nonzero((depth[nbr] == depth[src] - 1) & (nbr != cx.parent[src]))[0]
    if not len(down):
        return None
    v = src[down]
    u = nbr[down]
    g_par = cx.parent_gen[v]
    h = cx.gen[down]
    ok = com[g_par, h]
    # the square's fourth corner w = h[p] must lie two layers below v
    idx = np.nonzero(ok)[0]
    if len(idx):
        p = cx.parent[v[idx]]
        wv = cx.steps(p, h[idx])
        good = depth[wv] == depth[v[idx]] - 2
        ok[idx[~good]] = False
    for k in np.nonzero(~ok)[0].tolist():
        vv, uu = int(v[k]), int(u[k])
        gens = cx.generators_from_home(vv) + [int(h[k])] + cx.generators_from_home(uu)[::-1]
        if not complex_loop_rewrites_to_nothing(cx, gens):
            cycle = _fundamental_cycle(cx, vv, uu)
            return Witness("unfilled cycle", _cycle_message(cx, cycle, "is not filled by squares (not null-homotopic)"),
                           tuple(cycle))
    return None


def _fundamental_cycle(cx: StateComplex, u: int, v: int) -> list[int]:
    """home -> u, the edge u - v, v -> home, as states (closed)."""
    return cx.path_from_home(u) + cx.path_from_home(v)[::-1]


# ----------------------------------------------------------- hyperplanes
def hyperplanes(cx: StateComplex) -> tuple[np.ndarray, int]:
    """The hyperplane of every directed edge entry (parallel to ``cx.nbr``) and their number.

    Classes are numbered in order of their first edge from the BFS tree."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    src = cx.edge_sources()
    nbr = cx.nbr
    E2 = len(nbr)
    if not E2:
        return np.zeros(0, dtype=np.int64), 0
    # undirected edge id: the entry with the smaller source; the twin entry maps to it
    G = cx.num_generators
    twin = np.searchsorted(cx._edge_keys, nbr * G + cx.gen)
    eid = np.minimum(np.arange(E2), twin)
    pa, pb = _square_pairs(cx, src)
    # opposite edges: (v, g) ~ (h[v], g) and (v, h) ~ (g[v], h)
    hv = nbr[pb]
    gv = nbr[pa]
    ga, gb = cx.gen[pa], cx.gen[pb]
    opp_a = np.searchsorted(cx._edge_keys, hv * G + ga)
    opp_b = np.searchsorted(cx._edge_keys, gv * G + gb)
    rows = np.concatenate([eid[pa], eid[pb], eid])
    cols = np.concatenate([eid[opp_a], eid[opp_b], eid[twin]])
    graph = coo_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(E2, E2))
    _, comp = connected_components(graph, directed=False)
    comp = comp[eid]
    # renumber: classes in order of their first tree edge, i.e. by BFS order of the far end
    first: dict[int, int] = {}
    tree_entries = np.nonzero((cx.parent[nbr] == src) & (cx.parent_gen[nbr] == cx.gen))[0]
    tree_entries = tree_entries[np.argsort(nbr[tree_entries], kind="stable")]
    for k in tree_entries.tolist():
        c = int(comp[k])
        if c not in first:
            first[c] = len(first)
    for c in np.unique(comp).tolist():
        if c not in first:
            first[c] = len(first)
    lut = np.zeros(int(comp.max()) + 1, dtype=np.int64)
    for c, i in first.items():
        lut[c] = i
    return lut[comp], len(first)


def _square_pairs(cx: StateComplex, src: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of edge entries at one state (both generators in local state ``u0``) spanning
    a square: each square once, at its low corner."""
    up = np.nonzero(cx.side == 0)[0]
    s = src[up]
    g = cx.gen[up]
    com = cx.commute
    pa, pb = [], []
    for off in range(1, cx.num_generators):
        if off >= len(up):
            break
        same = s[off:] == s[:-off]
        if not same.any():
            break
        i = np.nonzero(same)[0]
        ok = com[g[i], g[i + off]]
        pa.append(up[i[ok]])
        pb.append(up[i[ok] + off])
    if not pa:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    return np.concatenate(pa), np.concatenate(pb)


@dataclass(frozen=True)
class ExtractedPIP:
    """The PIP of a CAT(0) state complex rooted at home, and how it sits in the complex.

    ``phi`` is the ``(N, h)`` boolean matrix of hyperplanes separating each state from
    home (row ``i`` is the consistent ideal of state ``i``); element ``x`` is crossed by
    generator ``generator[x]`` going from local state ``side[x]`` to the other.
    """

    pip: PIP
    phi: np.ndarray
    generator: np.ndarray
    side: np.ndarray
    gate: np.ndarray

    def ideal(self, i: int) -> frozenset[int]:
        """The consistent order ideal of state ``i``."""
        return frozenset(np.nonzero(self.phi[i])[0].tolist())


def hyperplane_decision(cx: StateComplex) -> Decision:
    """CAT(0) by building the PIP of the hyperplanes and checking ``X(P)`` is the complex."""
    res = _hyperplane_pip(cx)
    if isinstance(res, Witness):
        return Decision("hyperplanes", False, res)
    return Decision("hyperplanes", True, None)


def extract_pip(cx: StateComplex) -> ExtractedPIP:
    """The PIP of the complex rooted at the home state; :class:`NotCAT0Error` with the
    witness if the complex is not CAT(0)."""
    res = _hyperplane_pip(cx)
    if isinstance(res, Witness):
        raise NotCAT0Error(f"the state complex of {cx.system.name!r} is not CAT(0), so it has no PIP: {res}", res)
    return res


def _hyperplane_pip(cx: StateComplex) -> ExtractedPIP | Witness:
    N = cx.num_states
    hyp, h = hyperplanes(cx)
    src = cx.edge_sources()
    nbr = cx.nbr
    # phi along the BFS tree, layer by layer
    phi = np.zeros((N, h), dtype=bool)
    tree = np.nonzero((cx.parent[nbr] == src) & (cx.parent_gen[nbr] == cx.gen))[0]
    tree_h = np.zeros(N, dtype=np.int64)
    tree_h[nbr[tree]] = hyp[tree]
    order = np.argsort(cx.depth, kind="stable")
    bounds = np.searchsorted(cx.depth[order], np.arange(int(cx.depth.max()) + 2))
    for d in range(1, len(bounds) - 1):
        lay = order[bounds[d]:bounds[d + 1]]
        phi[lay] = phi[cx.parent[lay]]
        phi[lay, tree_h[lay]] ^= True
    # 1. across every edge phi changes by exactly the edge's hyperplane (in chunks)
    bad = np.zeros(0, dtype=np.int64)
    for lo in range(0, len(src), _CHUNK):
        sl = slice(lo, lo + _CHUNK)
        diff = phi[src[sl]] ^ phi[nbr[sl]]
        own = diff[np.arange(len(diff)), hyp[sl]]
        b = np.nonzero(~own | (diff.sum(axis=1) != 1))[0]
        if len(b):
            bad = b + lo
            break
    if len(bad):
        k = int(bad[0])
        u, v = int(src[k]), int(nbr[k])
        cycle = _fundamental_cycle(cx, u, v)
        g = cx.system.generators[int(cx.gen[k])].name
        return Witness("hyperplane does not separate",
                       f"the hyperplane of the edge {cx.format(u)} - {cx.format(v)} (generator {g!r}) does not "
                       "separate the complex: " + _cycle_message(cx, cycle, "crosses it an odd number of times"),
                       tuple(cycle))
    # 2. phi injective
    packed = np.packbits(phi, axis=1)
    _, first, counts = np.unique(packed, axis=0, return_index=True, return_counts=True)
    if (counts > 1).any():
        row = packed[first[np.nonzero(counts > 1)[0][0]]]
        same = np.nonzero((packed == row).all(axis=1))[0][:2]
        a, b = (int(x) for x in same)
        return Witness("two states, one ideal",
                       f"states {cx.format(a)} and {cx.format(b)} are separated from home by the same hyperplanes",
                       (a, b))
    # 3. the PIP: order by inclusion of halfspaces, inconsistency by disjointness
    co = np.zeros((h, h), dtype=np.float64)  # co[x, y] = number of states beyond both
    for lo in range(0, N, _CHUNK):
        pf = phi[lo:lo + _CHUNK].astype(np.float32)
        co += pf.T @ pf
    size = np.diag(co)
    leq = co == size[None, :]  # leq[x, y]: every state beyond y is beyond x
    np.fill_diagonal(leq, True)
    sym = leq & leq.T
    np.fill_diagonal(sym, False)
    if sym.any():
        x, y = (int(t) for t in np.argwhere(sym)[0])
        return Witness("equal halfspaces",
                       f"hyperplanes {x} and {y} have the same states beyond them")
    inc = co == 0
    strict = leq.copy()
    np.fill_diagonal(strict, False)
    sf = strict.astype(np.float32)
    covers = strict & ~((sf @ sf) > 0)
    incf = inc.astype(np.float32)
    minimal = inc & ~((sf.T @ incf) > 0) & ~((incf @ sf) > 0)
    cov = np.argwhere(covers)
    mi = np.argwhere(np.triu(minimal, 1))
    gen_of = np.zeros(h, dtype=np.int64)
    side_of = np.zeros(h, dtype=np.int8)
    gate = np.zeros(h, dtype=np.int64)
    # the gate of x: the state beyond x closest to home (its ideal is the down-set of x)
    for k in tree[np.argsort(cx.depth[nbr[tree]], kind="stable")[::-1]].tolist():
        x = int(hyp[k])
        gate[x] = int(nbr[k])
        gen_of[x] = int(cx.gen[k])
        side_of[x] = int(cx.side[k])
    names = cx.system.generators
    labels = []
    seen: dict[str, int] = {}
    for x in range(h):
        nm = names[int(gen_of[x])].name
        seen[nm] = seen.get(nm, 0) + 1
        labels.append((nm, seen[nm]))
    pip = PIP(h, cov, mi, labels=labels, validate=h <= 3000)
    # 4. onto: every consistent ideal one element larger than phi(v) is phi of an up-neighbour
    # 5. cubes: the f-vector of X(P) (maximal elements of each ideal) against the complex
    cf = covers.astype(np.float32)  # cf[y, x]: y is covered by x
    n_low = cf.sum(axis=0)
    sizes = phi.sum(axis=1)
    up_edges = np.bincount(src[sizes[nbr] > sizes[src]], minlength=N)
    maxc = np.zeros(N, dtype=np.int64)
    for lo in range(0, N, _CHUNK):
        rows = phi[lo:lo + _CHUNK]
        rf = rows.astype(np.float32)
        addable = (~rows) & ((rf @ cf) == n_low[None, :]) & ~((rf @ incf) > 0)
        miss = np.nonzero(addable.sum(axis=1) != up_edges[lo:lo + _CHUNK])[0]
        if len(miss):
            v = lo + int(miss[0])
            return Witness("X(P) is larger",
                           f"at state {cx.format(v)} the PIP allows {int(addable[miss[0]].sum())} moves away from "
                           f"home but the complex has {int(up_edges[v])}")
        maxc[lo:lo + _CHUNK] = (rows & ~((rf @ cf.T) > 0)).sum(axis=1)
    top = int(maxc.max(initial=0))
    fx = tuple(int(sum(comb(int(m), k) * int(c) for m, c in zip(*np.unique(maxc, return_counts=True))))
               for k in range(top + 1))
    if fx != cx.f_vector:
        return Witness("f-vectors differ",
                       f"X(P) has f-vector {list(fx)} but the complex has {list(cx.f_vector)}")
    return ExtractedPIP(pip=pip, phi=phi, generator=gen_of, side=side_of, gate=gate)


def decide(cx: StateComplex) -> tuple[Decision, Decision]:
    """Both decisions; an :class:`AssertionError` if they disagree (that would be a bug)."""
    a = gromov_decision(cx)
    b = hyperplane_decision(cx)
    if a.cat0 != b.cat0:  # pragma: no cover - a bug in one of the methods
        raise AssertionError(f"the CAT(0) methods disagree on {cx.system.name!r}: {a} vs {b}")
    return a, b

