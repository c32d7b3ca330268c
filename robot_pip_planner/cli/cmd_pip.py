"""``robot-pip-planner pip``: the PIP of an arm, optionally rerooted at a state."""
from __future__ import annotations

import argparse
from typing import Any, TypedDict

from ..errors import InvalidInputError
from ..models.base import AnyModel, rooted_pip
from ..poset.pip import PIP
from .common import add_arm_arguments, arm_from_args, print_json
from .progress import add_quiet_argument


#: Most elements of a PIP that ``pip`` prints or draws.
MAX_PIP_ELEMENTS = 200_000


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("pip", help="print the PIP (elements, covers, minimal inconsistent pairs)",
                       description=f"Print the PIP of an arm or system (at most {MAX_PIP_ELEMENTS} elements).")
    add_arm_arguments(p, pip=True)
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


def pip_description(arm: AnyModel, root: str | None) -> tuple[str, PIP, list[PipElement], list[str]]:
    """The root's word, the (rerooted) PIP, each element's id, name, move (JSON) and
    whether it is undone, and each element's move for people."""
    word = arm.parse_state(root) if root is not None else arm.home
    ideal = arm.ideal(word)
    pip = rooted_pip(arm, word)
    elements: list[PipElement] = []
    texts: list[str] = []
    for i in range(len(pip)):
        move = arm.describe_element(i)
        if i in ideal:
            move = move.inverse()
        elements.append({"id": i, "name": arm.element_name(i), "move": move.to_json(), "undo": i in ideal})
        texts.append(str(move))
    return word, pip, elements, texts


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    if arm.pip.size > MAX_PIP_ELEMENTS:  # (a lazy PIP knows its size without being built)
        raise InvalidInputError(f"the PIP of {arm.name} of size {arm.size} has {arm.pip.size} "
                                f"elements; at most MAX_PIP_ELEMENTS = {MAX_PIP_ELEMENTS} are printed or drawn")
    if args.render or args.goal:
        from .render import cli_render_pip  # matplotlib only when a picture is asked for

        cli_render_pip(arm, args.root, args.goal, args.render, force=args.force, quiet=args.quiet)
    word, pip, elements, texts = pip_description(arm, args.root)
    if args.json:
        print_json(
            {
                "arm": arm.name,
                arm.size_unit: arm.size,
                "width": arm.width,
                "root": word,
                "elements": elements,
                "covers": [list(c) for c in pip.covers()],
                "inconsistent_pairs": [list(c) for c in pip.minimal_inconsistent_pairs()],
            }
        )
    elif args.dot:
        title = arm.title if arm.geometry is None else f"{arm.name} n={arm.size}"
        print(to_dot(pip, elements, texts, title=f"{title} rooted at {word}"))
    else:
        what = (f"{arm.title}, PIP rooted at {arm.describe_state(word)}" if arm.geometry is None
                else f"PIP of the {arm.name} arm with {arm.size} links, rooted at {word}")
        print(f"{what}: "
              f"{len(pip)} elements, {len(pip.covers())} covers, "
              f"{len(pip.minimal_inconsistent_pairs())} minimal inconsistent pairs")
        for e, text in zip(elements, texts):
            print(f"  {e['id']:>4} {e['name']:>9}  {text}")
        print("covers (lower < upper): " + ", ".join(f"{a}<{b}" for a, b in pip.covers()))
        pairs = pip.minimal_inconsistent_pairs()
        print("minimal inconsistent pairs: " + (", ".join(f"{a}~{b}" for a, b in pairs) or "none"))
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
