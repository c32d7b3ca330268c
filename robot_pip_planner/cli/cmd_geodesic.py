"""``robot-pip-planner geodesic``: the CAT(0) geodesic through the complex of a poset.

The poset file is JSON: ``{"elements": [names...], "covers": [[lower, upper], ...]}``
(``covers`` may be omitted for an antichain; relations implied by transitivity are
allowed).  The output is the geodesic from the empty ideal to the whole poset in
its interval complex: ``length``, ``certified_gap`` (length minus a certified lower
bound) and ``breakpoints``, each a map element -> progress in [0, 1], at the
fractions ``times`` of the length where the path bends.

``--pip FILE --start S --goal G`` takes any PIP file instead
(:mod:`robot_pip_planner.models.pip_file`): the poset is then the interval ``B`` of the
goal in the PIP rerooted at the start, and its elements are the elements toggled.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING, TypedDict

from ..errors import InvalidInputError
from ..inputs import MAX_INPUT_BYTES, load_json, read_text, show_path
from ..planning.geodesic import Geodesic, geodesic
from ..text import excerpt
from .common import add_pip_argument, print_json

if TYPE_CHECKING:
    from ..models.pip_file import PipMove

__all__ = ["format_geodesic", "geodesic_to_json", "load_poset", "register", "run"]

_KEYS = ("elements", "covers")

#: Most elements of a poset file (the solver's work limits bound it further:
#: ``MAX_SOLVE_SECONDS``, ``MAX_FACTOR_NONZEROS`` of :mod:`robot_pip_planner.planning.geodesic`).
MAX_POSET_ELEMENTS = 250_000
#: Most covers of a poset file (each one a constraint of the convex program).
MAX_POSET_COVERS = 2_000_000
#: Most progress values printed as breakpoints (breakpoints x elements); beyond, the
#: breakpoints are left out (``null`` in JSON): the intervals determine them.
MAX_BREAKPOINT_CELLS = 10_000_000


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "geodesic",
        help="exact Euclidean (CAT(0)) geodesic through the cube complex of a poset",
        description="The shortest path from the empty ideal to the whole poset B in the "
        "cube complex of its order ideals, with a certified lower bound.",
    )
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--poset", metavar="FILE.json",
                      help='JSON file {"elements": [names], "covers": [[lower, upper], ...]}; at most '
                           f'{MAX_POSET_ELEMENTS} elements, {MAX_POSET_COVERS} covers, {MAX_INPUT_BYTES} bytes')
    add_pip_argument(what)
    p.add_argument("--start", default=None, help="with --pip: the start state (default: root)")
    p.add_argument("--goal", default=None, help="with --pip: the goal state (required)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def load_poset(path: str | Path) -> tuple[list[str], list[tuple[int, int]]]:
    """Read a poset file; return the element names and the covers as index pairs.

    Every problem with the file is an :class:`InvalidInputError` naming it.
    """
    where = f"poset file {show_path(os.fspath(path))}"
    data = load_json(read_text(path, "poset file"), where)
    if not isinstance(data, dict):
        raise InvalidInputError(f"{where}: expected a JSON object with keys 'elements' and 'covers'")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise InvalidInputError(f"{where}: unknown key {excerpt(unknown[0])} (expected 'elements' and 'covers')")
    if "elements" not in data:
        raise InvalidInputError(f"{where}: missing key 'elements'")
    elements = data["elements"]
    if not isinstance(elements, list):
        raise InvalidInputError(f"{where}: 'elements' must be a list of names")
    if len(elements) > MAX_POSET_ELEMENTS:
        raise InvalidInputError(f"{where}: {len(elements)} elements; at most MAX_POSET_ELEMENTS = {MAX_POSET_ELEMENTS}")
    names: list[str] = []
    index: dict[str, int] = {}
    for k, name in enumerate(elements):
        if not isinstance(name, str):
            raise InvalidInputError(f"{where}: element #{k} must be a string name, got {excerpt(name)}")
        if name in index:
            raise InvalidInputError(f"{where}: element {excerpt(name)} is listed twice")
        index[name] = len(names)
        names.append(name)
    covers_data = data.get("covers", [])
    if not isinstance(covers_data, list):
        raise InvalidInputError(f"{where}: 'covers' must be a list of [lower, upper] pairs")
    if len(covers_data) > MAX_POSET_COVERS:
        raise InvalidInputError(f"{where}: {len(covers_data)} covers; at most MAX_POSET_COVERS = {MAX_POSET_COVERS}")
    covers: list[tuple[int, int]] = []
    for k, pair in enumerate(covers_data):
        if not isinstance(pair, list) or len(pair) != 2:
            raise InvalidInputError(f"{where}: cover #{k} must be a pair [lower, upper], got {excerpt(pair)}")
        ends = []
        for name in pair:
            if not isinstance(name, str) or name not in index:
                raise InvalidInputError(f"{where}: cover #{k} {excerpt(pair)}: unknown element {excerpt(name)}")
            ends.append(index[name])
        covers.append((ends[0], ends[1]))
    return names, covers


def geodesic_to_json(g: Geodesic, names: list[str]) -> dict[str, object]:
    """The geodesic as the CLI's JSON object."""
    return {
        "elements": list(names),
        "length": g.length,
        "lower_bound": g.lower_bound,
        "certified_gap": g.certified_gap,
        "intervals": {name: [float(g.starts[i]), float(g.ends[i])] for i, name in enumerate(names)},
        "times": [float(t) for t in g.times],
        "breakpoints": [{name: float(row[i]) for i, name in enumerate(names)} for row in g.breakpoints]
        if _breakpoints_fit(g) else None,
    }


def _breakpoints_fit(g: Geodesic) -> bool:
    return len(g.times) * g.num_elements <= MAX_BREAKPOINT_CELLS


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def format_geodesic(g: Geodesic, names: list[str]) -> str:
    """The geodesic as text for people."""
    lines = [
        f"poset of {len(names)} elements",
        f"length: {g.length!r}",
        f"certified_gap: {g.certified_gap:.3g} (lower bound {g.lower_bound!r})",
    ]
    if names:
        lines.append("intervals (fraction of the length during which each element moves):")
        width = max(len(n) for n in names)
        for i, name in enumerate(names):
            lines.append(f"  {name:<{width}}  [{_fmt(g.starts[i])}, {_fmt(g.ends[i])}]")
    if not _breakpoints_fit(g):
        lines.append(f"breakpoints: {len(g.times)} x {g.num_elements} progress values, more than "
                     f"MAX_BREAKPOINT_CELLS = {MAX_BREAKPOINT_CELLS}: left out (each element moves "
                     "linearly over its interval)")
        return "\n".join(lines)
    lines.append("breakpoints (fraction t of the length: progress of every element):")
    for t, row in zip(g.times, g.breakpoints, strict=False):
        cells = "  ".join(f"{name}={_fmt(row[i])}" for i, name in enumerate(names))
        lines.append(f"  t={_fmt(t):<10} {cells}".rstrip())
    return "\n".join(lines)


class IntervalAbout(TypedDict):
    """What ``geodesic --pip`` says of the interval: the PIP file's title, the start
    and goal states, the moves toggling ``B``, and the JSON keys for all that."""

    title: str
    start: str
    goal: str
    moves: list[PipMove]
    json: dict[str, object]


def pip_interval(path: str, start: str | None, goal: str | None) -> tuple[IntervalAbout, list[str], list[tuple[int, int]]]:
    """The interval ``B`` from ``start`` to ``goal`` in a PIP file: a description (title,
    start, goal, moves), the names of its elements and its covers as index pairs."""
    from ..models.pip_file import load_pip_file
    from ..planning.planner import plan_interval

    model = load_pip_file(path)
    a, b, iv = plan_interval(model, model.home if start is None else start, goal or model.home)
    moves = [model.describe_element(x) for x in iv.elements]
    moves = [m.inverse() if x in iv.undo else m for x, m in zip(iv.elements, moves, strict=False)]
    about: IntervalAbout = {"title": model.title, "start": a, "goal": b, "moves": moves,
             "json": {"pip": model.source, "start": model.state_json(a), "goal": model.state_json(b),
                      "moves": [m.to_json() for m in moves]}}
    return about, [model.element_name(x) for x in iv.elements], iv.positional_covers()


def run(args: argparse.Namespace) -> int:
    if args.pip is None and (args.start is not None or args.goal is not None):
        raise InvalidInputError("--start and --goal go with --pip")
    if args.pip is not None and args.goal is None:
        raise InvalidInputError("--pip needs --goal (and --start, default: root)")
    about: IntervalAbout | None = None
    if args.pip is not None:
        about, names, covers = pip_interval(args.pip, args.start, args.goal)
    else:
        names, covers = load_poset(args.poset)
    g = geodesic(len(names), covers, names=names)
    if args.json:
        out = geodesic_to_json(g, names)
        if about is not None:
            out = {**about["json"], **out}
        print_json(out)
    else:
        if about is not None:
            print(f"{about['title']}: {about['start']} -> {about['goal']}: "
                  + (", ".join(map(str, about["moves"])) or "no moves"))
        print(format_geodesic(g, names))
    return 0
