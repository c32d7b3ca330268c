"""``robot-pip-planner pip``: the PIP of an arm, optionally rerooted at a state."""
from __future__ import annotations

import argparse
from typing import Any, TypedDict

from ..app.requests import MAX_DESCRIBED_ELEMENTS, RootedPip, check_describable, describe_rooted_pip
from ..models.base import AnyModel, Feature
from ..poset.pip import PIP
from .common import add_model_arguments, model_from_args, print_json
from .progress import add_quiet_argument


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("pip", help="print the PIP (elements, covers, minimal inconsistent pairs)",
                       description=f"Print the PIP of an arm or system (at most {MAX_DESCRIBED_ELEMENTS} elements).")
    add_model_arguments(p, pip=True)
    p.add_argument("--root", default=None, help="reroot at this state (default: home)")
    p.add_argument("--render", metavar="FILE", default=None,
                   help="also draw the Hasse diagram (.png, .svg, .pdf): solid covers, dotted minimal inconsistent "
                        "pairs; an existing FILE only with --force")
    p.add_argument("--force", action="store_true", help="with --render: replace an existing file")
    add_quiet_argument(p)
    p.add_argument("--goal", default=None,
                   help="with --render: highlight the ideal B of this state in the PIP rooted at --root, "
                        "layered by the steps of the normal cube path")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print one JSON object")
    fmt.add_argument("--dot", action="store_true", help="print a Graphviz digraph")
    p.set_defaults(func=run)


class PipElement(TypedDict):
    """One element of ``pip --json``: its id, name, move (JSON) and whether the root
    undoes it."""

    id: int
    name: str
    move: dict[str, Any]
    undo: bool


def pip_elements(d: RootedPip, model: AnyModel) -> list[PipElement]:
    """Each element of the described PIP as ``pip --json`` writes it."""
    return [{"id": i, "name": d.names[i], "move": m.to_json(), "undo": d.undone[i]} for i, m in enumerate(d.moves)]


def run(args: argparse.Namespace) -> int:
    model = model_from_args(args)
    check_describable(model)  # (before drawing too)
    if args.render or args.goal:
        from .render import cli_render_pip  # matplotlib only when a picture is asked for

        cli_render_pip(model, args.root, args.goal, args.render, force=args.force, quiet=args.quiet)
    d = describe_rooted_pip(model, args.root)
    elements = pip_elements(d, model)
    texts = [str(m) for m in d.moves]
    grid = Feature.GRID in model.features
    if args.json:
        print_json(
            {
                "arm": model.name,
                model.size_unit: model.size,
                "width": model.width,
                "root": d.root,
                "elements": elements,
                "covers": [list(c) for c in d.covers],
                "inconsistent_pairs": [list(c) for c in d.pairs],
            }
        )
    elif args.dot:
        title = f"{model.name} n={model.size}" if grid else model.title
        print(to_dot(d.pip, elements, texts, title=f"{title} rooted at {d.root}"))
    else:
        what = (f"PIP of the {model.name} arm with {model.size} links, rooted at {d.root}" if grid
                else f"{model.title}, PIP rooted at {model.describe_state(d.root)}")
        print(f"{what}: {len(d.pip)} elements, {len(d.covers)} covers, {len(d.pairs)} minimal inconsistent pairs")
        for e, text in zip(elements, texts, strict=True):
            print(f"  {e['id']:>4} {e['name']:>9}  {text}")
        print("covers (lower < upper): " + ", ".join(f"{a}<{b}" for a, b in d.covers))
        print("minimal inconsistent pairs: " + (", ".join(f"{a}~{b}" for a, b in d.pairs) or "none"))
    return 0


def _dot_string(text: str) -> str:
    """A Graphviz double-quoted string.

    >>> print(_dot_string('say "hi"'))
    "say \\"hi\\""
    """
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(pip: PIP, elements: list[PipElement], texts: list[str], title: str) -> str:
    """Graphviz source: solid cover edges upward, dotted minimal inconsistent pairs;
    ``texts`` are the elements' moves (tooltips)."""
    lines = ["digraph PIP {", f"  label={_dot_string(title)};", "  rankdir=BT;", "  node [shape=circle, fontsize=10];"]
    for e, text in zip(elements, texts):
        tip = text.removeprefix("links ")
        lines.append(f"  {e['id']} [label={_dot_string(e['name'])}, tooltip={_dot_string(tip)}];")
    lines += [f"  {a} -> {b};" for a, b in pip.covers()]
    lines += [f"  {a} -> {b} [style=dotted, dir=none, constraint=false];" for a, b in pip.minimal_inconsistent_pairs()]
    lines.append("}")
    return "\n".join(lines)
