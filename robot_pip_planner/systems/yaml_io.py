"""Reconfigurable systems defined in YAML files.

The format
----------
A YAML mapping with these keys (``description``, ``trace``, ``guard`` and ``at``
are optional)::

    name: two hopping particles          # any text
    description: particles hop to an empty slot; they enter and leave at slot 3
    labels: [0, 1]                       # the label set A (numbers or strings)
    vertices:                            # the vertices of the graph G: a list of
      grid: [[1, 3]]                     #   names, or of integer points [x, y, ...], or
                                         #   grid: [[x0, x1], [y0, y1], ...] (inclusive box)
    home: {default: 0, where: {1: [[3]]}}   # a list of labels in vertex order, a word
                                         #   (one character per vertex), or default/where
    generators:
      - name: hop                        # names must be unique once placed
        cells: [[0], [1]]                # the support minus the guard
        from: [1, 0]                     # local state u0 on the cells (list, or a word)
        to: [0, 1]                       # local state u1; the trace is where they differ
      - name: enter
        cells: [[3]]
        from: [0]
        to: [1]
        at: [[0]]                        # place only at these offsets (default: everywhere)

On integer-point vertices, ``cells`` (and ``guard``'s ``at``) are *offsets*: the
generator is placed at every translation that lands all of its support on vertices,
and the placed copy is named ``name@(x, y)``.  ``at`` restricts the translations.  On
named vertices the cells are vertex names and the generator is placed once.
``trace`` may list the trace explicitly (it must contain every cell where the local
states differ).  ``guard`` is a list of ``{at: vertex, allowed: [labels]}``: the
generator is admissible only where those vertices carry allowed labels (see
:mod:`robot_pip_planner.systems.model` for how guards commute).  The graph's edges play
no role in the state complex, so they are not part of the format.

The shipped example ``hexagonal_robot.yaml`` (in ``robot_pip_planner/systems/data``) is
the paper's metamorphic robot of five hexagonal cells in a tunnel of width 3.

Examples
--------
>>> text = '''
... name: hopping particles on 3 slots
... labels: [0, 1]
... vertices: {grid: [[1, 3]]}
... home: [0, 0, 0]
... generators:
...   - {name: hop, cells: [[0], [1]], from: [1, 0], to: [0, 1]}
...   - {name: enter, cells: [[3]], from: [0], to: [1], at: [[0]]}
... '''
>>> R = load_system_text(text)
>>> [g.name for g in R.generators]
['hop@(1,)', 'hop@(2,)', 'enter@(0,)']
>>> load_system_text("name: x\\nlabels: [0, 1]\\nvertices: [a]\\nhome: [0]\\ngenerators: []")
Traceback (most recent call last):
...
robot_pip_planner.errors.SystemDefinitionError: system 'x': it has no generators
"""
from __future__ import annotations

import math
import os
from collections.abc import Hashable, Sequence
from pathlib import Path
from typing import Any, TypeAlias

from ..errors import InvalidInputError, SystemDefinitionError
from ..inputs import load_yaml, read_text, show_path
from ..text import excerpt
from .model import Generator, ReconfigurableSystem
from .spec import MAX_NAME_CHARS, labels_list, state_values, vertex

__all__ = ["load_system", "load_system_text", "parse_system", "DATA_DIR", "example_path",
           "MAX_SYSTEM_VERTICES", "MAX_PLACEMENTS"]

#: Most vertices of a YAML system (a ``grid`` is counted before it is expanded).
MAX_SYSTEM_VERTICES = 100_000
#: Most cell placements tried for the generators of a YAML system (cells times offsets).
MAX_PLACEMENTS = 1_000_000

#: Directory of the shipped YAML systems.
DATA_DIR = Path(__file__).with_name("data")

#: An integer-point vertex, or an offset between two of them.
Point: TypeAlias = tuple[int, ...]
#: A guard of a generator being read: vertex (or offset) -> allowed labels.
_Guard: TypeAlias = list[tuple[Hashable, list[Hashable]]]

_KEYS = {"name", "description", "labels", "vertices", "home", "generators"}
_GEN_KEYS = {"name", "cells", "from", "to", "trace", "guard", "at"}


def example_path(name: str) -> Path:
    """Path of a shipped YAML system, e.g. ``example_path("hexagonal_robot")``."""
    return DATA_DIR / f"{name}.yaml"


def load_system(path: str | os.PathLike[str]) -> ReconfigurableSystem:
    """A system from the YAML file at ``path`` (always a path: YAML text goes to
    :func:`load_system_text`).

    The file is read with the bounds of :mod:`robot_pip_planner.inputs` (size, nesting,
    no aliases).  Errors (unreadable file, malformed YAML, missing or ill-typed keys,
    ill-formed generators) raise :class:`SystemDefinitionError` with the file and the key.
    """
    try:
        text = read_text(path, "system file")
    except InvalidInputError as exc:
        raise SystemDefinitionError(str(exc)) from None
    return load_system_text(text, where=f"system file {show_path(os.fspath(path))}")


def load_system_text(text: str, *, where: str = "<yaml text>") -> ReconfigurableSystem:
    """A system from YAML text (see the module docstring for the format)."""
    try:
        data = load_yaml(text, where)
    except InvalidInputError as exc:
        raise SystemDefinitionError(str(exc)) from None
    return parse_system(data, where=where)


def _err(where: str, msg: str) -> SystemDefinitionError:
    return SystemDefinitionError(f"{where}: {msg}")


def _vertices(spec: Any, where: str) -> Sequence[Hashable]:
    if isinstance(spec, dict):
        if set(spec) != {"grid"}:
            raise _err(where, f"'vertices' as a mapping takes only the key 'grid', got {excerpt(sorted(map(str, spec)))}")
        box = spec["grid"]
        if not isinstance(box, list) or not box or not all(
            isinstance(r, list) and len(r) == 2 and all(isinstance(c, int) and not isinstance(c, bool) for c in r)
            and r[0] <= r[1] for r in box
        ):
            raise _err(where, f"'grid' must be a list of [low, high] integer ranges, got {excerpt(box)}")
        _check_vertex_count(math.prod(hi - lo + 1 for lo, hi in box), where)
        return _order_grid(box)
    if not isinstance(spec, list) or not spec:
        raise _err(where, "'vertices' must be a non-empty list or {grid: [[x0, x1], ...]}")
    _check_vertex_count(len(spec), where)
    return [vertex(v, f"{where}: vertices[{i}]") for i, v in enumerate(spec)]


def _check_vertex_count(n: int, where: str) -> None:
    if n > MAX_SYSTEM_VERTICES:
        raise _err(where, f"{n} vertices; at most MAX_SYSTEM_VERTICES = {MAX_SYSTEM_VERTICES}")


def _check_name(x: Any, what: str, where: str) -> None:
    if isinstance(x, str) and len(x) > MAX_NAME_CHARS:
        raise _err(where, f"{what} of {len(x)} characters; at most MAX_NAME_CHARS = {MAX_NAME_CHARS}")


def _placement_work(gs: Any, num_vertices: int) -> int:
    """Cells a generator entry places and checks: (cells + guard) x (offsets or vertices)."""
    if not isinstance(gs, dict):
        return 0
    def count(key: str) -> int:
        return len(gs[key]) if isinstance(gs.get(key), list) else 0
    return (count("cells") + count("guard")) * (count("at") or num_vertices)


def _order_grid(box: list[list[int]]) -> list[Point]:
    """Grid points with the first coordinate varying fastest (row by row for 2-d)."""
    pts: list[Point] = [()]
    for lo, hi in box:
        pts = [p + (c,) for c in range(lo, hi + 1) for p in pts]
    return pts


def parse_system(data: Any, *, where: str = "<yaml>") -> ReconfigurableSystem:
    """A system from already-parsed YAML data (see the module docstring for the format)."""
    _check_keys(data, where)
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise _err(where, "'name' must be a non-empty string")
    _check_name(name, "'name'", where)
    labels = _labels(data["labels"], where)
    vertices = _vertices(data["vertices"], where)
    tuples = [v for v in vertices if isinstance(v, tuple)]
    grid = tuples if len(tuples) == len(vertices) else None
    if grid is not None and len({len(v) for v in grid}) != 1:
        raise _err(where, "all point vertices must have the same dimension")
    gens_spec = data["generators"]
    if not isinstance(gens_spec, list):
        raise _err(where, "'generators' must be a list")
    generators: list[Generator] = []
    work = 0
    for i, gs in enumerate(gens_spec):
        work += _placement_work(gs, len(vertices)) if grid is not None else 0
        if work > MAX_PLACEMENTS:
            raise _err(f"{where}: generators[{i}]", f"placing the generators takes more than MAX_PLACEMENTS = "
                                                   f"{MAX_PLACEMENTS} cell placements (cells x offsets)")
        generators.extend(_generators(gs, f"{where}: generators[{i}]", labels, grid))
    home = state_values(data["home"], vertices, labels, f"{where}: home")
    try:
        return ReconfigurableSystem(name.strip(), vertices, list(labels.values()), generators, home,
                                    description=str(data.get("description") or ""))
    except SystemDefinitionError as exc:
        raise SystemDefinitionError(str(exc) if where.startswith("<") else f"{where}: {exc}") from None


def _check_keys(data: Any, where: str) -> None:
    if not isinstance(data, dict):
        raise _err(where, f"a system file must be a YAML mapping with keys {sorted(_KEYS)}, got {type(data).__name__}")
    unknown = set(map(str, data)) - _KEYS
    if unknown:
        raise _err(where, f"unknown key(s) {sorted(unknown)}; the keys are {sorted(_KEYS)}")
    for key in ("name", "labels", "vertices", "home", "generators"):
        if key not in data:
            raise _err(where, f"missing key '{key}'")


def _labels(raw_labels: Any, where: str) -> dict[str, Hashable]:
    """The labels by their text."""
    if not isinstance(raw_labels, list) or not all(isinstance(a, (str, int)) and not isinstance(a, bool) for a in raw_labels):
        raise _err(where, "'labels' must be a list of strings or integers")
    for a in raw_labels:
        _check_name(a, "a label", where)
    labels = {str(a): a for a in raw_labels}
    if len(labels) != len(raw_labels):
        raise _err(where, "'labels' lists a label twice")
    return labels


def _generators(gs: Any, gw: str, labels: dict[str, Hashable], grid: list[Point] | None) -> list[Generator]:
    """The generators of one entry of ``generators`` (one per placement on the point
    vertices ``grid``, once on named vertices: ``grid`` is ``None``)."""
    if not isinstance(gs, dict):
        raise _err(gw, "a generator must be a mapping with keys name, cells, from, to")
    _check_name(gs.get("name"), "a generator name", gw)
    if isinstance(gs.get("name"), str):
        gw += f" ({excerpt(gs['name'])})"
    bad = set(map(str, gs)) - _GEN_KEYS
    if bad:
        raise _err(gw, f"unknown key(s) {sorted(bad)}; a generator has {sorted(_GEN_KEYS)}")
    for key in ("name", "cells", "from", "to"):
        if key not in gs:
            raise _err(gw, f"missing key '{key}'")
    if not isinstance(gs["cells"], list) or not gs["cells"]:
        raise _err(gw, "'cells' must be a non-empty list of vertices")
    cells = [vertex(c, gw) for c in gs["cells"]]
    l0 = labels_list(gs["from"], len(cells), labels, f"{gw}: 'from'")
    l1 = labels_list(gs["to"], len(cells), labels, f"{gw}: 'to'")
    trace = [vertex(c, gw) for c in gs["trace"]] if "trace" in gs else None
    guard = _guard(gs, gw, labels)
    if grid is None:
        if "at" in gs:
            raise _err(gw, "'at' (placement offsets) needs integer-point vertices")
        return [_make(gw, str(gs["name"]), cells, l0, l1, trace, guard)]
    dim = len(grid[0])
    offsets = _offsets(cells, dim, gw)
    guard_offsets = list(zip(_offsets([v for v, _ in guard], dim, gw), (a for _, a in guard)))
    trace_offsets = None if trace is None else _offsets(trace, dim, gw)
    return _placed(gs, gw, offsets, l0, l1, trace_offsets, guard_offsets, grid)


def _offsets(cells: list[Hashable], dim: int, gw: str, what: str = "the cells are offsets") -> list[Point]:
    """Cells (or placements) of a generator on ``dim``-dimensional point vertices: offsets."""
    out: list[Point] = []
    for c in cells:
        if not isinstance(c, tuple) or len(c) != dim:
            raise _err(gw, f"on {dim}-dimensional point vertices {what} [dx, ...] of length {dim}, got {excerpt(c)}")
        out.append(c)
    return out


def _guard(gs: dict[str, Any], gw: str, labels: dict[str, Hashable]) -> _Guard:
    guard: _Guard = []
    for j, gd in enumerate(gs.get("guard") or []):
        if not isinstance(gd, dict) or set(gd) != {"at", "allowed"} or not isinstance(gd["allowed"], list):
            raise _err(gw, f"guard[{j}] must be {{at: vertex, allowed: [labels]}}")
        allowed: list[Hashable] = []
        for a in gd["allowed"]:
            if str(a) not in labels:
                raise _err(gw, f"guard[{j}]: {excerpt(a)} is not one of the labels {excerpt(list(labels.values()))}")
            allowed.append(labels[str(a)])
        guard.append((vertex(gd["at"], gw), allowed))
    return guard


def _placed(gs: dict[str, Any], gw: str, cells: list[Point], l0: list[Hashable], l1: list[Hashable],
            trace: list[Point] | None, guard: list[tuple[Point, list[Hashable]]],
            vertices: list[Point]) -> list[Generator]:
    """A generator on point vertices, at every offset of ``at`` (or wherever it fits)."""
    vset = set(vertices)
    if "at" in gs:
        if not isinstance(gs["at"], list) or not gs["at"]:
            raise _err(gw, "'at' must be a non-empty list of offsets")
        offsets = _offsets([vertex(o, gw) for o in gs["at"]], len(vertices[0]), gw, "'at' lists offsets")
    else:
        offsets = _translations(cells + [v for v, _ in guard], vertices)
    out = []
    for off in offsets:
        def mv(c: Point, off: Point = off) -> Point:
            return tuple(a + b for a, b in zip(c, off))
        placed = [mv(c) for c in cells] + [mv(v) for v, _ in guard]
        outside = [p for p in placed if p not in vset]
        if outside:
            if "at" in gs:
                raise _err(gw, f"placed at {list(off)} its support vertex {list(outside[0])} is not a vertex")
            continue
        out.append(_make(gw, f"{gs['name']}@{_fmt(off)}", [mv(c) for c in cells], l0, l1,
                         None if trace is None else [mv(c) for c in trace], [(mv(v), a) for v, a in guard]))
    return out


def _fmt(p: Point) -> str:
    return "(" + ",".join(map(str, p)) + ("," if len(p) == 1 else "") + ")"


def _translations(cells: list[Point], vertices: list[Point]) -> list[Point]:
    """Offsets moving every cell onto a vertex (candidates: vertex minus first cell)."""
    vset = set(vertices)
    first = cells[0]
    out = []
    for v in vertices:
        off = tuple(a - b for a, b in zip(v, first))
        if all(tuple(a + b for a, b in zip(c, off)) in vset for c in cells):
            out.append(off)
    return out


def _make(where: str, name: str, cells: Sequence[Hashable], l0: list[Hashable], l1: list[Hashable],
          trace: Sequence[Hashable] | None, guard: Sequence[tuple[Hashable, list[Hashable]]]) -> Generator:
    try:
        return Generator(name, cells, l0, l1, trace, guard)
    except SystemDefinitionError as exc:
        raise SystemDefinitionError(f"{where}: {exc}") from None
