"""The explicit state complex of a reconfigurable system, by breadth-first search.

:func:`explore` visits every state reachable from the home state, layer by layer.
States are rows of label indices (``uint8``) and are looked up through an integer
key (the row packed into 64 bits when it fits, its bytes otherwise); generators are
tested on a whole layer at once with numpy.  Edges are stored once per direction in
compressed arrays sorted by ``(state, generator)``.  Cubes are not stored: a
``k``-cube is ``k`` pairwise commuting generators admissible at a state, and it is
counted once at its *low corner*, the vertex where all ``k`` show local state ``u0``.

Examples
--------
Hopping particles on three slots (equivalent to the quadrant arm ``QR_3``):

>>> from robot_pip_planner.systems.library import hopping_particles
>>> X = explore(hopping_particles(3))
>>> X.num_states, X.num_edges, X.f_vector, X.euler_characteristic
(8, 8, (8, 8, 1), 1)
>>> explore(hopping_particles(12), max_states=100)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robot_pip_planner.systems.complex.StateLimitError: the state complex of 'hopping particles on 12 slots' has more than 100 ...
"""
from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import cached_property
from typing import TypeAlias

import numpy as np
import numpy.typing as npt

from ..errors import InvalidInputError, InvalidStateError

from ..text import excerpt
from .model import CompiledGenerators, ReconfigurableSystem, State, SystemDefinitionError
from .rows import Key, RowPacker, Rows

__all__ = ["StateComplex", "StateLimitError", "explore", "DEFAULT_MAX_STATES", "MAX_STATE_CELLS"]

#: Default bound on the number of states :func:`explore` visits.
DEFAULT_MAX_STATES = 300_000
#: Most labels (states times vertices) the search holds: with ``--max-states`` it bounds memory.
MAX_STATE_CELLS = 30_000_000
#: Most passes of a generator over a layer of the search (generators times layers): time.
MAX_SEARCH_PASSES = 100_000
#: Candidate states (edges) one layer of the search may hold, per state that fits.
CANDIDATES_PER_STATE = 4


#: The edges found by one layer of the search: candidate rows, sources, generators, sides.
_Step: TypeAlias = tuple[Rows, npt.NDArray[np.int64], npt.NDArray[np.int32], npt.NDArray[np.int8]]


class StateLimitError(InvalidInputError):
    """The state complex has more states than the limit allows."""


@dataclass(eq=False)
class StateComplex:
    """The state complex ``S(R)``: states, edges (by generator) and cube counts.

    Attributes
    ----------
    system : ReconfigurableSystem
    labels : ndarray (N, V) uint8
        State ``i`` as label indices; state 0 is the home state.
    depth, parent, parent_gen : ndarray (N,)
        Breadth-first distance from home, the BFS parent (-1 at home) and the generator
        of the edge from the parent.
    ptr, nbr, gen, side : ndarray
        Edges: ``nbr[ptr[i]:ptr[i+1]]`` are the neighbours of ``i``, reached by the
        generators ``gen[...]`` (sorted) which show local state ``side[...]`` at ``i``.
    """

    system: ReconfigurableSystem
    labels: Rows
    depth: npt.NDArray[np.int32]
    parent: npt.NDArray[np.int64]
    parent_gen: npt.NDArray[np.int32]
    ptr: npt.NDArray[np.int64]
    nbr: npt.NDArray[np.int64]
    gen: npt.NDArray[np.int32]
    side: npt.NDArray[np.int8]
    _index: dict[Key, int] = field(repr=False)
    _packer: RowPacker = field(repr=False)

    # ------------------------------------------------------------ basics
    @property
    def num_states(self) -> int:
        return len(self.labels)

    @property
    def num_edges(self) -> int:
        return len(self.nbr) // 2

    @property
    def num_generators(self) -> int:
        return len(self.system.generators)

    @property
    def commute(self) -> npt.NDArray[np.bool_]:
        """``(G, G)`` boolean matrix of commuting generators."""
        return self.system.compiled.commute

    def __repr__(self) -> str:
        return f"StateComplex({self.system.name!r}: {self.num_states} states, {self.num_edges} edges)"

    def state(self, i: int) -> State:
        """State ``i`` as labels in vertex order."""
        lab = self.system.labels
        return tuple(lab[k] for k in self.labels[i].tolist())

    def format(self, i: int) -> str:
        """State ``i`` as text (:meth:`ReconfigurableSystem.format_state`)."""
        return self.system.format_state(self.state(i))

    def index(self, state: State) -> int:
        """The index of a state (labels in vertex order); :class:`InvalidStateError`
        if it is not reachable from the home state."""
        row = np.array([[self.system.label_index(a) for a in state]], dtype=np.uint8)
        i = self._index.get(self._packer.keys(row)[0])
        if i is None:
            raise InvalidStateError(
                f"state {self.system.format_state(state)} is not reachable from the home state of {self.system.name!r}"
            )
        return i

    def neighbors(self, i: int) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int32]]:
        """Neighbour states of ``i`` and the generators leading there."""
        a, b = self.ptr[i], self.ptr[i + 1]
        return self.nbr[a:b], self.gen[a:b]

    def step(self, i: int, g: int) -> int:
        """The state ``g[i]`` (``g`` must be admissible at ``i``)."""
        a, b = int(self.ptr[i]), int(self.ptr[i + 1])
        k = a + int(np.searchsorted(self.gen[a:b], g))
        if k >= b or self.gen[k] != g:
            raise InvalidInputError(
                f"generator {self.system.generators[g].name!r} is not admissible at state {self.format(i)}"
            )
        return int(self.nbr[k])

    def steps(self, states: npt.NDArray[np.int64], gens: npt.NDArray[np.int32]) -> npt.NDArray[np.int64]:
        """Vectorised :meth:`step`: ``gens[j][states[j]]`` for every ``j`` (all admissible)."""
        G = self.num_generators
        keys = self.edge_keys
        q = states.astype(np.int64) * G + gens
        k = np.searchsorted(keys, q)
        if len(q) and (k.max(initial=0) >= len(keys) or not np.array_equal(keys[np.minimum(k, len(keys) - 1)], q)):
            raise InvalidInputError("a generator is not admissible at its state")
        return self.nbr[k]

    @cached_property
    def edge_keys(self) -> npt.NDArray[np.int64]:
        """``source * G + generator`` of every directed edge entry, ascending (entries
        are sorted by source, then generator): ``searchsorted`` finds an edge."""
        src = np.repeat(np.arange(self.num_states, dtype=np.int64), np.diff(self.ptr))
        return src * self.num_generators + self.gen

    def edge_sources(self) -> npt.NDArray[np.int64]:
        """The source state of every directed edge entry (parallel to ``nbr``)."""
        return np.repeat(np.arange(self.num_states, dtype=np.int64), np.diff(self.ptr))

    def path_from_home(self, i: int) -> list[int]:
        """States of the BFS-tree path from home to ``i``."""
        out = [int(i)]
        while self.parent[out[-1]] >= 0:
            out.append(int(self.parent[out[-1]]))
        return out[::-1]

    def generators_from_home(self, i: int) -> list[int]:
        """Generators along the BFS-tree path from home to ``i``."""
        path = self.path_from_home(i)
        return [int(self.parent_gen[v]) for v in path[1:]]

    # ------------------------------------------------------------- cubes
    @cached_property
    def _commute_masks(self) -> list[int]:
        com = self.commute
        return [sum(1 << int(j) for j in np.nonzero(com[g])[0]) for g in range(len(com))]

    def up_masks(self) -> Iterator[int]:
        """Per state, the bitmask of generators admissible there in local state ``u0``."""
        up = self.side == 0
        src = self.edge_sources()[up]
        gens = self.gen[up]
        bounds = np.searchsorted(src, np.arange(self.num_states + 1))
        gl = gens.tolist()
        for i in range(self.num_states):
            m = 0
            for g in gl[bounds[i]:bounds[i + 1]]:
                m |= 1 << g
            yield m

    @cached_property
    def f_vector(self) -> tuple[int, ...]:
        """Number of ``k``-cubes for ``k = 0, 1, ...``: cliques of commuting generators
        admissible in state ``u0`` at each vertex (each cube counted at its low corner)."""
        counter = _CliqueCounter(self._commute_masks)
        total: list[int] = []
        for m in self.up_masks():
            c = counter.count(m)
            if len(c) > len(total):
                total.extend([0] * (len(c) - len(total)))
            for k, x in enumerate(c):
                total[k] += x
        return tuple(total)

    @property
    def euler_characteristic(self) -> int:
        """Alternating sum of the f-vector (1 for every finite CAT(0) cube complex)."""
        return sum((-1) ** k * f for k, f in enumerate(self.f_vector))

    @property
    def dimension(self) -> int:
        return len(self.f_vector) - 1

    def cubes_at(self, i: int) -> Iterator[tuple[int, ...]]:
        """Every cube having ``i`` as a vertex, as its generator set (including ``()``)."""
        _, gens = self.neighbors(i)
        gl = [int(g) for g in gens]
        com = self.commute

        def rec(start: int, chosen: tuple[int, ...]) -> Iterator[tuple[int, ...]]:
            yield chosen
            for j in range(start, len(gl)):
                g = gl[j]
                if all(com[g, h] for h in chosen):
                    yield from rec(j + 1, chosen + (g,))

        yield from rec(0, ())


class _CliqueCounter:
    """Counts cliques of the commuting graph inside a generator bitmask, by size."""

    def __init__(self, nbr_masks: list[int]) -> None:
        self._nbr = nbr_masks
        self._memo: dict[int, tuple[int, ...]] = {0: (1,)}

    def count(self, mask: int) -> tuple[int, ...]:
        memo = self._memo
        got = memo.get(mask)
        if got is not None:
            return got
        low = mask & -mask
        g = low.bit_length() - 1
        rest = mask ^ low
        without = self.count(rest)
        within = self.count(rest & self._nbr[g])  # cliques through g: g plus a clique of its neighbours
        n = max(len(without), len(within) + 1)
        out = [0] * n
        for k, x in enumerate(without):
            out[k] += x
        for k, x in enumerate(within):
            out[k + 1] += x
        res = tuple(out)
        if len(memo) < 2_000_000:
            memo[mask] = res
        return res


class _StateBudget:
    """The limits of :func:`explore`: ``max_states`` states, and memory for at most
    :data:`MAX_STATE_CELLS` labels (states times vertices) of states and candidates, and
    time for :data:`MAX_SEARCH_PASSES` passes of a generator over a layer."""

    def __init__(self, system: ReconfigurableSystem, max_states: int, num_vertices: int) -> None:
        self.system, self.max_states, self.num_vertices = system, max_states, num_vertices
        self.fit = max(1, MAX_STATE_CELLS // max(1, num_vertices))
        self.pending = self.passes = 0

    def _fail(self, what: str) -> None:
        raise StateLimitError(
            f"the state complex of {excerpt(self.system.name)} has more than {what}; "
            "raise the limit (--max-states) or choose a smaller system")

    def layer(self) -> None:
        self.pending = 0
        self.passes += len(self.system.generators)
        if self.passes > MAX_SEARCH_PASSES:
            self._fail(f"MAX_SEARCH_PASSES = {MAX_SEARCH_PASSES} passes of a generator over a layer "
                       f"of the search ({len(self.system.generators)} generators)")

    def candidates(self, n: int) -> None:
        self.pending += n
        if self.pending > CANDIDATES_PER_STATE * self.fit:
            self._fail(f"{CANDIDATES_PER_STATE * self.fit} edges of {self.num_vertices} vertices in one layer "
                       f"of the search: {CANDIDATES_PER_STATE} x MAX_STATE_CELLS = {MAX_STATE_CELLS} labels")

    def states(self, total: int) -> None:
        if total > self.max_states:
            self._fail(f"{self.max_states} vertices (states)")
        if total > self.fit:
            self._fail(f"{self.fit} states of {self.num_vertices} vertices: MAX_STATE_CELLS = "
                       f"{MAX_STATE_CELLS} labels")


def explore(system: ReconfigurableSystem, *, max_states: int = DEFAULT_MAX_STATES,
            on_layer: Callable[[int], None] | None = None) -> StateComplex:
    """Build the state complex of ``system`` by breadth-first search from its home state
    (``on_layer(states found so far)`` after each layer, for a progress display).

    Raises :class:`StateLimitError` as soon as more than ``max_states`` states are
    found, and :class:`SystemDefinitionError` if two generators join the same two
    states (the complex would have a double edge).
    """
    if isinstance(max_states, bool) or not isinstance(max_states, (int, np.integer)) or max_states < 1:
        raise InvalidInputError(f"the state limit must be a positive integer, got {max_states!r}")
    comp = system.compiled
    V, L, G = len(system.vertices), len(system.labels), len(system.generators)
    limit = _StateBudget(system, max_states, V)
    packer = RowPacker(V, L)
    home = np.array([[system.label_index(a) for a in system.home]], dtype=np.uint8)
    index: dict[Key, int] = {packer.keys(home)[0]: 0}
    layers = [home]
    depth_l = [np.zeros(1, dtype=np.int32)]
    parent_l = [np.full(1, -1, dtype=np.int64)]
    pgen_l = [np.full(1, -1, dtype=np.int32)]
    e_src: list[npt.NDArray[np.int64]] = []
    e_gen: list[npt.NDArray[np.int32]] = []
    e_dst: list[npt.NDArray[np.int64]] = []
    e_side: list[npt.NDArray[np.int8]] = []
    frontier = home
    first = 0  # index of frontier[0]
    total = 1
    d = 0
    while len(frontier):
        limit.layer()
        step = _successors(comp, frontier, first, G, limit)
        if step is None:
            break
        cand, src, step_gen, step_side = step
        dst, fresh, total = _number(packer.keys(cand), index, total)
        limit.states(total)
        e_src.append(src)
        e_gen.append(step_gen)
        e_dst.append(dst)
        e_side.append(step_side)
        fr = np.array(fresh, dtype=np.int64)
        frontier = cand[fr]
        first = total - len(fr)
        d += 1
        layers.append(frontier)
        depth_l.append(np.full(len(fr), d, dtype=np.int32))
        parent_l.append(src[fr])
        pgen_l.append(e_gen[-1][fr])
        if on_layer is not None:
            on_layer(total)
    return _assemble(system, packer, index, total, layers, depth_l, parent_l, pgen_l,
                     (e_src, e_gen, e_dst, e_side))


def _successors(comp: CompiledGenerators, frontier: Rows, first: int, G: int, limit: _StateBudget) -> _Step | None:
    """Every state one generator away from the frontier (states ``first, first + 1, ...``):
    the candidate rows and, per row, its source, generator and side; ``None`` if none.
    ``limit`` counts the candidates as they are found."""
    rows: list[Rows] = []
    srcs: list[npt.NDArray[np.int64]] = []
    gens: list[npt.NDArray[np.int32]] = []
    sides: list[npt.NDArray[np.int8]] = []
    for g in range(G):
        cols = comp.cells[g]
        sub = frontier[:, cols]
        ok = np.ones(len(frontier), dtype=bool)
        for j, v in enumerate(comp.guard_cells[g].tolist()):
            ok &= comp.guard_ok[g][j][frontier[:, v]]
        for s, here, there in ((0, comp.loc0[g], comp.loc1[g]), (1, comp.loc1[g], comp.loc0[g])):
            hit = np.nonzero(ok & (sub == here).all(axis=1))[0]
            if len(hit):
                limit.candidates(len(hit))
                new = frontier[hit]
                new[:, cols] = there
                rows.append(new)
                srcs.append(hit + first)
                gens.append(np.full(len(hit), g, dtype=np.int32))
                sides.append(np.full(len(hit), s, dtype=np.int8))
    if not rows:
        return None
    return np.concatenate(rows), np.concatenate(srcs), np.concatenate(gens), np.concatenate(sides)


def _number(keys: list[Key], index: dict[Key, int], total: int) -> tuple[npt.NDArray[np.int64], list[int], int]:
    """The index of every candidate state (new ones numbered from ``total``), the
    positions of the new ones, and the new total."""
    dst = np.empty(len(keys), dtype=np.int64)
    fresh = []
    get = index.get
    for k, key in enumerate(keys):
        i = get(key)
        if i is None:
            i = total
            index[key] = i
            total += 1
            fresh.append(k)
        dst[k] = i
    return dst, fresh, total


#: The edges of every layer: sources, generators, targets and sides.
_Edges: TypeAlias = tuple[list[npt.NDArray[np.int64]], list[npt.NDArray[np.int32]], list[npt.NDArray[np.int64]],
                          list[npt.NDArray[np.int8]]]


def _assemble(system: ReconfigurableSystem, packer: RowPacker, index: dict[Key, int], total: int,
              layers: list[Rows], depth_l: list[npt.NDArray[np.int32]], parent_l: list[npt.NDArray[np.int64]],
              pgen_l: list[npt.NDArray[np.int32]], edges: _Edges) -> StateComplex:
    """The complex from the BFS layers and the edges found (sorted by source, generator)."""
    e_src, e_gen, e_dst, e_side = edges
    labels = np.concatenate(layers)
    src = np.concatenate(e_src) if e_src else np.zeros(0, dtype=np.int64)
    gen = np.concatenate(e_gen) if e_gen else np.zeros(0, dtype=np.int32)
    dst = np.concatenate(e_dst) if e_dst else np.zeros(0, dtype=np.int64)
    side = np.concatenate(e_side) if e_side else np.zeros(0, dtype=np.int8)
    order = np.lexsort((gen, src))
    src, gen, dst, side = src[order], gen[order], dst[order], side[order]
    _check_simple(system, labels, src, gen, dst)
    ptr = np.zeros(total + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=total), out=ptr[1:])
    return StateComplex(
        system=system, labels=labels, depth=np.concatenate(depth_l), parent=np.concatenate(parent_l),
        parent_gen=np.concatenate(pgen_l), ptr=ptr, nbr=dst, gen=gen, side=side,
        _index=index, _packer=packer,
    )


def _check_simple(system: ReconfigurableSystem, labels: Rows, src: npt.NDArray[np.int64],
                  gen: npt.NDArray[np.int32], dst: npt.NDArray[np.int64]) -> None:
    """No two generators may join the same pair of states."""
    if not len(src):
        return
    n = len(labels)
    pair = src * n + dst
    order = np.argsort(pair, kind="stable")
    ps = pair[order]
    dup = np.nonzero(ps[1:] == ps[:-1])[0]
    if len(dup):
        a, b = order[dup[0]], order[dup[0] + 1]
        g1, g2 = system.generators[int(gen[a])].name, system.generators[int(gen[b])].name
        lab = system.labels

        def fmt(i: int) -> str:
            return system.format_state(tuple(lab[k] for k in labels[i].tolist()))

        raise SystemDefinitionError(
            f"generators {g1!r} and {g2!r} both take state {fmt(int(src[a]))} to {fmt(int(dst[a]))}: "
            "a state complex has at most one edge between two states; merge them"
        )
