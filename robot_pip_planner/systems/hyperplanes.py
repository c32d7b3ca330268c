"""The hyperplanes of a state complex and the PIP they form (the paper's way,
Theorem ``th:poset``): see :mod:`.cat0` for the decision built on it.

Edges opposite in a square are equivalent; the classes are the hyperplanes
(:func:`hyperplanes`).  Walking the BFS tree gives each state the set ``phi`` of
hyperplanes crossed from home; hyperplanes ordered by inclusion of their far
halfspaces and inconsistent when disjoint form a PIP (:func:`hyperplane_pip`), whose
``X(P)`` is the complex exactly when the complex is CAT(0).

Examples
--------
>>> from robot_pip_planner.systems.library import arm_system
>>> from robot_pip_planner.systems.complex import explore
>>> X = explore(arm_system("strip", 4))
>>> hyperplanes(X)[1], len(hyperplane_pip(X).pip)
(6, 6)
"""
from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import TypeAlias

import numpy as np
import numpy.typing as npt

from ..poset.pip import PIP
from .complex import StateComplex

__all__ = ["ExtractedPIP", "Witness", "cycle_message", "fundamental_cycle", "hyperplane_pip", "hyperplanes"]

#: Rows of the state-by-hyperplane matrix processed at once (bounds temporary memory).
CHUNK = 8192

#: Integer arrays: the hyperplane of each edge entry, state and generator numbers.
Ints: TypeAlias = npt.NDArray[np.int64]
#: Positions found by ``np.nonzero`` (edge entries).
Entries: TypeAlias = npt.NDArray[np.intp]
#: Boolean matrices: ``phi`` (state by hyperplane), hyperplane relations.
Bools: TypeAlias = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class Witness:
    """Why a complex is not CAT(0): ``kind`` and a sentence; ``states`` (indices) and
    ``cycle`` (state strings) when the reason is a cycle."""

    kind: str
    message: str
    states: tuple[int, ...] = ()

    def __str__(self) -> str:
        return self.message



def cycle_message(cx: StateComplex, cycle: list[int], why: str) -> str:
    shown = [cx.format(i) for i in cycle]
    if len(shown) > 12:
        shown = shown[:6] + ["..."] + shown[-6:]
    return f"the cycle of {len(cycle) - 1} edges {' -> '.join(shown)} {why}"


def fundamental_cycle(cx: StateComplex, u: int, v: int) -> list[int]:
    """home -> u, the edge u - v, v -> home, as states (closed)."""
    return cx.path_from_home(u) + cx.path_from_home(v)[::-1]



def hyperplanes(cx: StateComplex) -> tuple[Ints, int]:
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
    twin = np.searchsorted(cx.edge_keys, nbr * G + cx.gen)
    eid = np.minimum(np.arange(E2), twin)
    pa, pb = _square_pairs(cx, src)
    # opposite edges: (v, g) ~ (h[v], g) and (v, h) ~ (g[v], h)
    hv = nbr[pb]
    gv = nbr[pa]
    ga, gb = cx.gen[pa], cx.gen[pb]
    opp_a = np.searchsorted(cx.edge_keys, hv * G + ga)
    opp_b = np.searchsorted(cx.edge_keys, gv * G + gb)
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


def _square_pairs(cx: StateComplex, src: Ints) -> tuple[Entries, Entries]:
    """Pairs of edge entries at one state (both generators in local state ``u0``) spanning
    a square: each square once, at its low corner."""
    up = np.nonzero(cx.side == 0)[0]
    s = src[up]
    g = cx.gen[up]
    com = cx.commute
    pa: list[Entries] = []
    pb: list[Entries] = []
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
    phi: Bools
    generator: Ints
    side: npt.NDArray[np.int8]
    gate: Ints

    def ideal(self, i: int) -> frozenset[int]:
        """The consistent order ideal of state ``i``."""
        return frozenset(np.nonzero(self.phi[i])[0].tolist())



def hyperplane_pip(cx: StateComplex) -> ExtractedPIP | Witness:
    """The PIP of the hyperplanes of ``cx`` and its embedding, or a :class:`Witness` of
    why ``v -> phi(v)`` is not an isomorphism onto ``X(P)`` (then ``cx`` is not CAT(0))."""
    hyp, h = hyperplanes(cx)
    tree = np.nonzero((cx.parent[cx.nbr] == cx.edge_sources()) & (cx.parent_gen[cx.nbr] == cx.gen))[0]
    phi = _phi(cx, hyp, h, tree)
    why = _separation_witness(cx, hyp, phi) or _injectivity_witness(cx, phi)
    if why is not None:
        return why
    order = _halfspace_order(phi, h)
    if isinstance(order, Witness):
        return order
    covers, minimal, inc = order
    gen_of, side_of, gate, names = _crossings(cx, hyp, h, tree)
    pip = PIP(h, np.argwhere(covers), np.argwhere(np.triu(minimal, 1)), names=names, validate=h <= 3000)
    why = _onto_witness(cx, phi, covers, inc)
    if why is not None:
        return why
    return ExtractedPIP(pip=pip, phi=phi, generator=gen_of, side=side_of, gate=gate)


def _phi(cx: StateComplex, hyp: Ints, h: int, tree: Entries) -> Bools:
    """``phi`` along the BFS tree, layer by layer: the hyperplanes between each state and home."""
    phi = np.zeros((cx.num_states, h), dtype=bool)
    tree_h = np.zeros(cx.num_states, dtype=np.int64)
    tree_h[cx.nbr[tree]] = hyp[tree]
    order = np.argsort(cx.depth, kind="stable")
    bounds = np.searchsorted(cx.depth[order], np.arange(int(cx.depth.max()) + 2))
    for d in range(1, len(bounds) - 1):
        lay = order[bounds[d]:bounds[d + 1]]
        phi[lay] = phi[cx.parent[lay]]
        phi[lay, tree_h[lay]] ^= True
    return phi


def _separation_witness(cx: StateComplex, hyp: Ints, phi: Bools) -> Witness | None:
    """Check 1: across every edge ``phi`` changes by exactly the edge's hyperplane (in chunks)."""
    src, nbr = cx.edge_sources(), cx.nbr
    for lo in range(0, len(src), CHUNK):
        sl = slice(lo, lo + CHUNK)
        diff = phi[src[sl]] ^ phi[nbr[sl]]
        own = diff[np.arange(len(diff)), hyp[sl]]
        bad = np.nonzero(~own | (diff.sum(axis=1) != 1))[0]
        if len(bad):
            k = int(bad[0]) + lo
            u, v = int(src[k]), int(nbr[k])
            cycle = fundamental_cycle(cx, u, v)
            g = cx.system.generators[int(cx.gen[k])].name
            return Witness("hyperplane does not separate",
                           f"the hyperplane of the edge {cx.format(u)} - {cx.format(v)} (generator {g!r}) does "
                           "not separate the complex: "
                           + cycle_message(cx, cycle, "crosses it an odd number of times"), tuple(cycle))
    return None


def _injectivity_witness(cx: StateComplex, phi: Bools) -> Witness | None:
    """Check 2: ``phi`` is injective."""
    packed = np.packbits(phi, axis=1)
    _, first, counts = np.unique(packed, axis=0, return_index=True, return_counts=True)
    if not (counts > 1).any():
        return None
    row = packed[first[np.nonzero(counts > 1)[0][0]]]
    a, b = (int(x) for x in np.nonzero((packed == row).all(axis=1))[0][:2])
    return Witness("two states, one ideal",
                   f"states {cx.format(a)} and {cx.format(b)} are separated from home by the same hyperplanes",
                   (a, b))


def _halfspace_order(phi: Bools, h: int) -> tuple[Bools, Bools, Bools] | Witness:
    """Check 3 and the PIP: order by inclusion of halfspaces, inconsistency by
    disjointness; the covers, the minimal inconsistent pairs and all inconsistent pairs
    as ``(h, h)`` boolean matrices."""
    co = np.zeros((h, h), dtype=np.float64)  # co[x, y] = number of states beyond both
    for lo in range(0, len(phi), CHUNK):
        pf = phi[lo:lo + CHUNK].astype(np.float32)
        co += pf.T @ pf
    size = np.diag(co)
    leq = co == size[None, :]  # leq[x, y]: every state beyond y is beyond x
    np.fill_diagonal(leq, True)
    sym = leq & leq.T
    np.fill_diagonal(sym, False)
    if sym.any():
        x, y = (int(t) for t in np.argwhere(sym)[0])
        return Witness("equal halfspaces", f"hyperplanes {x} and {y} have the same states beyond them")
    inc = co == 0
    strict = leq.copy()
    np.fill_diagonal(strict, False)
    sf = strict.astype(np.float32)
    covers = strict & ~((sf @ sf) > 0)
    incf = inc.astype(np.float32)
    minimal = inc & ~((sf.T @ incf) > 0) & ~((incf @ sf) > 0)
    return covers, minimal, inc


def _crossings(cx: StateComplex, hyp: Ints, h: int,
               tree: Entries) -> tuple[Ints, npt.NDArray[np.int8], Ints, list[tuple[str, int]]]:
    """Generator, side and gate of every hyperplane (the gate: the state beyond it closest
    to home, whose ideal is its down-set), and the element names ``(generator name, k)``."""
    gen_of = np.zeros(h, dtype=np.int64)
    side_of = np.zeros(h, dtype=np.int8)
    gate = np.zeros(h, dtype=np.int64)
    for k in tree[np.argsort(cx.depth[cx.nbr[tree]], kind="stable")[::-1]].tolist():
        x = int(hyp[k])
        gate[x] = int(cx.nbr[k])
        gen_of[x] = int(cx.gen[k])
        side_of[x] = int(cx.side[k])
    gens = cx.system.generators
    names: list[tuple[str, int]] = []
    seen: dict[str, int] = {}
    for x in range(h):
        nm = gens[int(gen_of[x])].name
        seen[nm] = seen.get(nm, 0) + 1
        names.append((nm, seen[nm]))
    return gen_of, side_of, gate, names


def _onto_witness(cx: StateComplex, phi: Bools, covers: Bools, inc: Bools) -> Witness | None:
    """Checks 4 and 5: every consistent ideal one element larger than ``phi(v)`` is ``phi``
    of an up-neighbour, and the f-vector of ``X(P)`` (maximal elements of each ideal) is
    the complex's."""
    N, src, nbr = cx.num_states, cx.edge_sources(), cx.nbr
    cf = covers.astype(np.float32)  # cf[y, x]: y is covered by x
    incf = inc.astype(np.float32)
    n_low = cf.sum(axis=0)
    sizes = phi.sum(axis=1)
    up_edges = np.bincount(src[sizes[nbr] > sizes[src]], minlength=N)
    maxc = np.zeros(N, dtype=np.int64)
    for lo in range(0, N, CHUNK):
        rows = phi[lo:lo + CHUNK]
        rf = rows.astype(np.float32)
        addable = (~rows) & ((rf @ cf) == n_low[None, :]) & ~((rf @ incf) > 0)
        miss = np.nonzero(addable.sum(axis=1) != up_edges[lo:lo + CHUNK])[0]
        if len(miss):
            v = lo + int(miss[0])
            return Witness("X(P) is larger",
                           f"at state {cx.format(v)} the PIP allows {int(addable[miss[0]].sum())} moves away from "
                           f"home but the complex has {int(up_edges[v])}")
        maxc[lo:lo + CHUNK] = (rows & ~((rf @ cf.T) > 0)).sum(axis=1)
    top = int(maxc.max(initial=0))
    fx = tuple(int(sum(comb(int(m), k) * int(c) for m, c in zip(*np.unique(maxc, return_counts=True), strict=True)))
               for k in range(top + 1))
    if fx != cx.f_vector:
        return Witness("f-vectors differ", f"X(P) has f-vector {list(fx)} but the complex has {list(cx.f_vector)}")
    return None
