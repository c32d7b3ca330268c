"""Reconfigurable systems: a graph, a label set and generators (section ``sec:prelim``).

A *state* labels every vertex of a graph ``G`` with an element of a label set ``A``.
A *generator* ``phi`` has a *support* ``SUP(phi)``, a *trace* ``TR(phi)`` inside it and
two *local states* ``u0, u1`` labelling the support and agreeing outside the trace.
It is *admissible* at a state ``u`` when ``u`` restricted to the support is ``u0`` or
``u1``, and then *acts* by switching to the other local state.  Generators *commute*
when ``TR(phi_i)`` and ``SUP(phi_j)`` are disjoint for ``i != j``.  The state complex
(Definition ``def:state complex``) has the reachable states as vertices and a
``k``-cube for every ``k`` pairwise commuting generators admissible at one state.

Guards (an extension)
---------------------
A generator may also carry a *guard*: vertices outside its support where the label
must lie in a given set (of two or more labels) for the generator to be admissible.
The tunnel arm needs this: a corner switch forbids ``S`` on the next link but allows
both ``E`` and ``N``, and another move may switch that link between ``E`` and ``N``
while the first one stays possible.  With guards, ``phi_i`` and ``phi_j`` commute when
``TR(phi_i)`` misses ``SUP(phi_j)``, and ``TR(phi_i)`` meets the guard of ``phi_j`` only
at vertices where both local labels of ``phi_i`` are allowed by that guard (and the
same with ``i, j`` exchanged).  Commuting generators still keep each other admissible,
so the state complex is built exactly as in the paper; without guards this is the
paper's definition word for word.

Examples
--------
Two particles on a board of three slots that may hop to an empty neighbour:

>>> hop = [Generator(f"hop{i}", cells=(i, i + 1), local0=(1, 0), local1=(0, 1)) for i in (0, 1)]
>>> R = ReconfigurableSystem("board", vertices=[0, 1, 2], labels=[0, 1], generators=hop, home=(1, 0, 1))
>>> [g.name for g in R.admissible_generators(R.home)]
['hop0', 'hop1']
>>> R.act(R.home, R.generator("hop0"))
(0, 1, 1)
>>> R.commute(R.generator("hop0"), R.generator("hop1"))
False
"""
from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TypeAlias

import numpy as np
import numpy.typing as npt

from ..errors import InvalidInputError, InvalidStateError, SystemDefinitionError

from ..text import excerpt
from ..models.notation import check_state_length, max_state_chars
from .spec import state_values_from_text

__all__ = ["Generator", "ReconfigurableSystem", "SystemDefinitionError", "State", "StateSpec", "GuardSpec",
           "CompiledGenerators"]

#: A state: one label per vertex, in the system's vertex order.
State: TypeAlias = tuple[Hashable, ...]
#: A state as given: labels in vertex order, or a mapping vertex -> label.
StateSpec: TypeAlias = Sequence[Hashable] | Mapping[Hashable, Hashable]
#: A guard as given: vertex -> allowed labels, as a mapping or as pairs.
GuardSpec: TypeAlias = Mapping[Hashable, Iterable[Hashable]] | Iterable[tuple[Hashable, Iterable[Hashable]]]


#: Most generators of a system whose state complex is built (a G x G commutation table).
MAX_GENERATORS = 10_000


def _show(x: Hashable) -> str:
    return excerpt(x)


@dataclass(frozen=True, init=False)
class Generator:
    """One generator: local states on ``cells`` (the support without the guard).

    ``trace`` defaults to the cells where ``local0`` and ``local1`` differ.  ``guard``
    maps vertices outside ``cells`` to the labels allowed there.  The support is
    ``cells`` plus the guard's vertices.  Invalid definitions raise
    :class:`SystemDefinitionError` naming the generator.

    >>> Generator("g", cells=("a", "b"), local0=(1, 0), local1=(1, 0))
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.SystemDefinitionError: generator 'g': its two local states are equal, so it moves nothing
    """

    name: str
    cells: tuple[Hashable, ...]
    local0: tuple[Hashable, ...]
    local1: tuple[Hashable, ...]
    trace: tuple[Hashable, ...]
    guard: tuple[tuple[Hashable, frozenset[Hashable]], ...]

    def __init__(self, name: str, cells: Iterable[Hashable], local0: Iterable[Hashable],
                 local1: Iterable[Hashable], trace: Iterable[Hashable] | None = None,
                 guard: GuardSpec = ()) -> None:
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "cells", tuple(cells))
        object.__setattr__(self, "local0", tuple(local0))
        object.__setattr__(self, "local1", tuple(local1))
        pairs = guard.items() if isinstance(guard, Mapping) else guard
        object.__setattr__(self, "guard", tuple((v, frozenset(a)) for v, a in pairs))
        where = f"generator {self.name!r}"
        self._check_local_states(where)
        changed = tuple(c for c, a, b in zip(self.cells, self.local0, self.local1) if a != b)
        if not changed:
            raise SystemDefinitionError(f"{where}: its two local states are equal, so it moves nothing")
        object.__setattr__(self, "trace", changed if trace is None else tuple(trace))
        if trace is not None:
            self._check_trace(where, changed)
        self._check_guard(where)

    def _check_local_states(self, where: str) -> None:
        """A name, a support without repeats, and local states of one label per cell."""
        if not isinstance(self.name, str) or not self.name:
            raise SystemDefinitionError(f"a generator needs a non-empty name, got {self.name!r}")
        if not self.cells:
            raise SystemDefinitionError(f"{where}: its support is empty")
        if len(set(self.cells)) != len(self.cells):
            dup = next(c for c in self.cells if self.cells.count(c) > 1)
            raise SystemDefinitionError(f"{where}: vertex {_show(dup)} appears twice in its support")
        for side, loc in (("first", self.local0), ("second", self.local1)):
            if len(loc) != len(self.cells):
                raise SystemDefinitionError(
                    f"{where}: its {side} local state has {len(loc)} labels for {len(self.cells)} support vertices"
                )

    def _check_trace(self, where: str, changed: tuple[Hashable, ...]) -> None:
        """A given trace lies in the cells and holds every cell where the local states differ."""
        for v in self.trace:
            if v not in self.cells:
                raise SystemDefinitionError(f"{where}: trace vertex {_show(v)} is not in its support")
        for c in changed:
            if c not in self.trace:
                raise SystemDefinitionError(
                    f"{where}: the local states differ at {_show(c)}, outside the trace "
                    "(they must agree outside the trace)"
                )

    def _check_guard(self, where: str) -> None:
        """Guard vertices lie outside the cells, once each, and allow two labels or more."""
        for v, allowed in self.guard:
            if v in self.cells:
                raise SystemDefinitionError(f"{where}: guard vertex {_show(v)} is also in its local states")
            if len(allowed) < 2:
                raise SystemDefinitionError(
                    f"{where}: the guard at {_show(v)} allows {len(allowed)} label(s); a guard allows at "
                    "least two (put a single required label into the local states instead)"
                )
        gv = [v for v, _ in self.guard]
        if len(set(gv)) != len(gv):
            raise SystemDefinitionError(f"{where}: a guard vertex is listed twice")

    @property
    def support(self) -> tuple[Hashable, ...]:
        """``SUP(phi)``: the cells, then the guard's vertices."""
        return self.cells + tuple(v for v, _ in self.guard)

    def local(self, side: int) -> dict[Hashable, Hashable]:
        """Local state ``side`` (0 or 1) as a mapping on the cells."""
        return dict(zip(self.cells, self.local1 if side else self.local0))

    def identity(self) -> _Identity:
        """What makes two generators the same move (name aside)."""
        pair = frozenset([tuple(zip(self.cells, self.local0)), tuple(zip(self.cells, self.local1))])
        return (frozenset(self.cells), pair, frozenset(self.trace), frozenset(self.guard))


#: What :meth:`Generator.identity` returns: cells, the two local states, trace and guard.
_Identity: TypeAlias = tuple[frozenset[Hashable], frozenset[tuple[tuple[Hashable, Hashable], ...]],
                             frozenset[Hashable], frozenset[tuple[Hashable, frozenset[Hashable]]]]


@dataclass
class CompiledGenerators:
    """Generators as integer arrays over vertex and label indices."""

    cells: list[npt.NDArray[np.intp]]
    loc0: list[npt.NDArray[np.uint8]]
    loc1: list[npt.NDArray[np.uint8]]
    guard_cells: list[npt.NDArray[np.intp]]
    guard_ok: list[npt.NDArray[np.bool_]]  # (len(guard), num_labels)
    commute: npt.NDArray[np.bool_]  # (G, G)


@dataclass(init=False)
class ReconfigurableSystem:
    """A reconfigurable system: vertices, labels, generators and a home state.

    ``home`` is a sequence of labels in vertex order or a mapping vertex -> label.
    The states are those reachable from ``home`` (the explicit complex is built by
    :func:`robot_pip_planner.systems.explore`).
    """

    name: str
    vertices: tuple[Hashable, ...]
    labels: tuple[Hashable, ...]
    generators: tuple[Generator, ...]
    home: State
    description: str = ""
    _vindex: dict[Hashable, int] = field(init=False, repr=False)
    _lindex: dict[Hashable, int] = field(init=False, repr=False)

    def __init__(self, name: str, vertices: Iterable[Hashable], labels: Iterable[Hashable],
                 generators: Iterable[Generator], home: StateSpec, description: str = "") -> None:
        self.name = name
        self.vertices = tuple(vertices)
        self.labels = tuple(labels)
        self.generators = tuple(generators)
        self.description = description
        where = f"system {self.name!r}"
        if not self.vertices:
            raise SystemDefinitionError(f"{where}: it has no vertices")
        if len(self.labels) < 2:
            raise SystemDefinitionError(f"{where}: it needs at least two labels, got {list(self.labels)}")
        if len(self.labels) > 255:
            raise SystemDefinitionError(f"{where}: at most 255 labels are supported, got {len(self.labels)}")
        self._vindex = _positions(self.vertices, f"{where}: vertex")
        self._lindex = _positions(self.labels, f"{where}: label")
        if not self.generators:
            raise SystemDefinitionError(f"{where}: it has no generators")
        self._names = self._check_generators(where)
        self.home = self.state_from(home, what="home state")

    def _check_generators(self, where: str) -> dict[str, Generator]:
        """The generators by name, each checked against the vertices and labels."""
        names: dict[str, Generator] = {}
        seen: dict[_Identity, str] = {}
        for g in self.generators:
            if not isinstance(g, Generator):
                raise SystemDefinitionError(f"{where}: {g!r} is not a Generator")
            if g.name in names:
                raise SystemDefinitionError(f"{where}: two generators are named {g.name!r}")
            names[g.name] = g
            for v in g.support:
                if v not in self._vindex:
                    raise SystemDefinitionError(f"generator {g.name!r}: vertex {_show(v)} is not a vertex of {where}")
            for a in g.local0 + g.local1 + tuple(x for _, s in g.guard for x in s):
                if a not in self._lindex:
                    raise SystemDefinitionError(
                        f"generator {g.name!r}: label {_show(a)} is not one of the labels {list(self.labels)}"
                    )
            ident = g.identity()
            if ident in seen:
                raise SystemDefinitionError(
                    f"generators {seen[ident]!r} and {g.name!r} are the same move; list it once"
                )
            seen[ident] = g.name
        return names

    # ----------------------------------------------------------------- states
    def __repr__(self) -> str:
        return (f"ReconfigurableSystem({self.name!r}, {len(self.vertices)} vertices, "
                f"{len(self.labels)} labels, {len(self.generators)} generators)")

    def state_from(self, data: StateSpec, *, what: str = "state") -> State:
        """A state from labels in vertex order or a mapping vertex -> label (all vertices)."""
        if isinstance(data, Mapping):
            missing = [v for v in self.vertices if v not in data]
            extra = [v for v in data if v not in self._vindex]
            if extra:
                raise InvalidStateError(f"{what}: {_show(extra[0])} is not a vertex of system {self.name!r}")
            if missing:
                raise InvalidStateError(f"{what}: no label for vertex {_show(missing[0])}")
            data = [data[v] for v in self.vertices]
        state = tuple(data)
        if len(state) != len(self.vertices):
            raise InvalidStateError(f"{what} has {len(state)} labels; system {self.name!r} has {len(self.vertices)} vertices")
        for v, a in zip(self.vertices, state):
            if a not in self._lindex:
                raise InvalidStateError(f"{what}: label {_show(a)} at vertex {_show(v)} is not one of {list(self.labels)}")
        return state

    def vertex_index(self, v: Hashable) -> int:
        """Position of vertex ``v`` in the vertex order."""
        return self._vindex[v]

    def label_index(self, a: Hashable) -> int:
        """Position of label ``a`` in the label order."""
        return self._lindex[a]

    def generator(self, name: str) -> Generator:
        """The generator called ``name``."""
        try:
            return self._names[name]
        except KeyError:
            raise InvalidInputError(f"system {self.name!r} has no generator {name!r}") from None

    # ------------------------------------------------------- the definitions
    def side(self, state: State, g: Generator) -> int | None:
        """``0`` or ``1`` if ``state`` shows local state ``u0`` or ``u1`` of ``g`` (and the
        guard holds), else ``None`` (``g`` is not admissible)."""
        for v, allowed in g.guard:
            if state[self._vindex[v]] not in allowed:
                return None
        here = tuple(state[self._vindex[c]] for c in g.cells)
        if here == g.local0:
            return 0
        if here == g.local1:
            return 1
        return None

    def act(self, state: State, g: Generator) -> State:
        """``g[state]``: switch the local state on the support."""
        s = self.side(state, g)
        if s is None:
            raise InvalidInputError(f"generator {g.name!r} is not admissible at state {self.format_state(state)}")
        new = list(state)
        for c, a in zip(g.cells, g.local0 if s else g.local1):
            new[self._vindex[c]] = a
        return tuple(new)

    def admissible_generators(self, state: State) -> list[Generator]:
        """The generators admissible at ``state``, in definition order."""
        return [g for g in self.generators if self.side(state, g) is not None]

    def commute(self, g: Generator, h: Generator) -> bool:
        """Whether ``g != h`` commute: each one's trace misses the other's support, except
        at guard vertices that allow both of the other's labels there."""
        if g is h:
            return False
        return _one_way(g, h) and _one_way(h, g)

    # ---------------------------------------------------------- formatting
    @cached_property
    def single_character_labels(self) -> bool:
        """Whether every label prints as one character (states then print as words)."""
        return all(len(str(a)) == 1 for a in self.labels) and len({str(a) for a in self.labels}) == len(self.labels)

    def format_state(self, state: State) -> str:
        """A state as text: a word if all labels are single characters, else labels joined by commas."""
        if self.single_character_labels:
            return "".join(str(a) for a in state)
        return ",".join(str(a) for a in state)

    def parse_state(self, text: str) -> State:
        """Read a state written by :meth:`format_state`, ``home``, or a mapping in the
        YAML home-state form ``{default: 0, where: {1: [[0, 0], [1, 0]]}}``."""
        self.check_state_text(text)
        s = text.strip()
        if s.lower() in ("", "home"):
            return self.home
        by_str = {str(a): a for a in self.labels}
        if s.startswith("{"):
            what = f"state {excerpt(text)}"
            vals = state_values_from_text(s, list(self.vertices), {str(a): a for a in self.labels}, what)
            return self.state_from(vals, what=what)
        parts = list(s) if self.single_character_labels and "," not in s else [p.strip() for p in s.split(",")]
        out: list[Hashable] = []
        for i, p in enumerate(parts):
            if p not in by_str:
                raise InvalidStateError(
                    f"state {excerpt(text)}: {excerpt(p)} at vertex {i + 1} is not a label of system {self.name!r} "
                    f"(labels: {', '.join(map(str, self.labels))})"
                )
            out.append(by_str[p])
        return self.state_from(out, what=f"state {excerpt(text)}")

    @cached_property
    def state_unit_chars(self) -> int:
        """Characters a state may spend per vertex in each of its ``max_state_chars``
        (:func:`~robot_pip_planner.models.notation.max_state_chars`): the longest label
        and vertex name (the mapping form names vertices)."""
        return max(len(str(a)) for a in self.labels) + max(len(str(v)) for v in self.vertices)

    @property
    def max_state_chars(self) -> int:
        """The longest state text :meth:`parse_state` reads."""
        return max_state_chars(len(self.vertices), self.state_unit_chars)

    def check_state_text(self, text: object) -> None:
        """Raise :class:`InvalidStateError` unless ``text`` is a string of at most
        :attr:`max_state_chars` characters."""
        if not isinstance(text, str):
            raise InvalidStateError(f"a state must be a string, got {type(text).__name__}")
        check_state_length(text, len(self.vertices), unit_chars=self.state_unit_chars, noun="vertices")

    # ------------------------------------------------------------ compiled
    @cached_property
    def compiled(self) -> CompiledGenerators:
        """Generators as integer arrays (used by the explicit state complex)."""
        L = len(self.labels)
        cells, loc0, loc1, gcells, gok = [], [], [], [], []
        for g in self.generators:
            cells.append(np.array([self._vindex[c] for c in g.cells], dtype=np.intp))
            loc0.append(np.array([self._lindex[a] for a in g.local0], dtype=np.uint8))
            loc1.append(np.array([self._lindex[a] for a in g.local1], dtype=np.uint8))
            gcells.append(np.array([self._vindex[v] for v, _ in g.guard], dtype=np.intp))
            ok = np.zeros((len(g.guard), L), dtype=bool)
            for j, (_, allowed) in enumerate(g.guard):
                ok[j, [self._lindex[a] for a in allowed]] = True
            gok.append(ok)
        return CompiledGenerators(cells, loc0, loc1, gcells, gok, self._commute_table())

    def _commute_table(self) -> npt.NDArray[np.bool_]:
        """``commute(g, h)`` for every pair; generators whose supports (cells and guard)
        are disjoint always commute, so only pairs sharing a vertex are checked."""
        gens = self.generators
        if len(gens) > MAX_GENERATORS:
            raise SystemDefinitionError(f"system {excerpt(self.name)}: {len(gens)} generators; at most "
                                        f"MAX_GENERATORS = {MAX_GENERATORS}")
        com = np.ones((len(gens), len(gens)), dtype=bool)
        np.fill_diagonal(com, False)
        at: dict[Hashable, list[int]] = {}
        for i, g in enumerate(gens):
            for v in set(g.cells) | {v for v, _ in g.guard}:
                at.setdefault(v, []).append(i)
        pairs = {(i, j) for share in at.values() for k, i in enumerate(share) for j in share[k + 1:]}
        for i, j in pairs:
            com[i, j] = com[j, i] = self.commute(gens[i], gens[j])
        return com


def _positions(items: tuple[Hashable, ...], what: str) -> dict[Hashable, int]:
    """Each item's position; :class:`SystemDefinitionError` (``what`` and the item) on a repeat."""
    out: dict[Hashable, int] = {}
    for i, x in enumerate(items):
        if x in out:
            raise SystemDefinitionError(f"{what} {_show(x)} is listed twice")
        out[x] = i
    return out


def _one_way(g: Generator, h: Generator) -> bool:
    """``TR(g)`` avoids ``SUP(h)`` except at guard vertices of ``h`` allowing both of ``g``'s labels."""
    hcells = set(h.cells)
    hguard = dict(h.guard)
    g0, g1 = g.local(0), g.local(1)
    for v in g.trace:
        if v in hcells:
            return False
        allowed = hguard.get(v)
        if allowed is not None and not (g0[v] in allowed and g1[v] in allowed):
            return False
    return True
