"""``robot-pip-planner shorten``: shorten a path of moves without the PIP (Abrams--Ghrist).

The moves file (``--moves FILE``, or ``-`` for standard input) is JSON, one of:

* a list of steps, each a list of simultaneous moves -- exactly the ``steps`` of
  ``plan --json``: ``[[{"links": [9], "from": "E", "to": "N"}], [...], ...]``;
* a list of moves, one per step: ``[{"links": [9], "from": "E", "to": "N"}, ...]``;
* a whole ``plan --json`` object (its ``steps``; its ``start`` if ``--start`` is not given).

A move of an arm is ``{"links": [i] or [i, i+1], "from": DIRS, "to": DIRS}``; a move of
a ``--system`` is ``{"generator": NAME, "from": LOCAL, "to": LOCAL}``.  The path is
validated step by step, then rewritten by cancelling a move against its inverse in
the next step and sliding moves into the previous step when they span a cube with it.
On a CAT(0) state complex the result is the normal cube path: fewest moves and steps.
"""
from __future__ import annotations

import argparse
import json
import sys

from ..errors import InvalidInputError
from ..models.base import Move
from ..systems.shorten import shorten
from .common import add_arm_arguments, arm_from_args, print_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shorten", help="shorten a path of moves by local rewrites (no PIP needed)")
    add_arm_arguments(p)
    p.add_argument("--start", default=None, help="start state (default: the file's start, else home)")
    p.add_argument("--moves", required=True, metavar="FILE", help="JSON file of moves or steps ('-': stdin)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def read_moves(text: str, *, where: str = "moves file") -> tuple[list[list], str | None]:
    """Steps and the start state (if the file names one) from a moves file's text."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InvalidInputError(f"{where}: not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    start = None
    if isinstance(data, dict):
        if "steps" not in data:
            raise InvalidInputError(f"{where}: a JSON object must be a plan with 'steps'")
        start = data.get("start")
        data = data["steps"]
    if not isinstance(data, list):
        raise InvalidInputError(f"{where}: expected a list of moves or of steps")
    steps = []
    for k, item in enumerate(data, 1):
        items = item if isinstance(item, list) else [item]
        steps.append([_move(x, f"{where}: step {k}") for x in items])
    return steps, start


def _move(x: object, where: str):
    if not isinstance(x, dict) or "from" not in x or "to" not in x:
        raise InvalidInputError(f"{where}: a move is {{\"links\": [...], \"from\": ..., \"to\": ...}} "
                                f"or {{\"generator\": ..., \"from\": ..., \"to\": ...}}, got {x!r}")
    if "generator" in x:
        from ..models.system import SystemMove

        return SystemMove.from_json(x)
    if "links" not in x:
        raise InvalidInputError(f"{where}: move {x!r} names neither links nor a generator")
    try:
        return Move.from_json(x)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{where}: move {x!r} is malformed") from None


def run(args: argparse.Namespace) -> int:
    arm = arm_from_args(args)
    if args.moves == "-":
        text, where = sys.stdin.read(), "moves from stdin"
    else:
        try:
            with open(args.moves) as fh:
                text = fh.read()
        except OSError as exc:
            raise InvalidInputError(f"cannot read moves file {args.moves}: {exc.strerror or exc}") from None
        where = f"moves file {args.moves}"
    steps, file_start = read_moves(text, where=where)
    start = args.start if args.start is not None else (file_start or "home")
    res = shorten(arm, start, steps)
    if args.json:
        print_json({"arm": arm.name, "links": arm.size, "width": arm.width, **res.to_json()})
    else:
        print(f"{arm.name}: {res.input_moves} moves in {res.input_steps} steps -> "
              f"{res.num_moves} moves in {res.num_steps} steps")
        print(f"  0  {res.states[0]}")
        for k, (step, state) in enumerate(zip(res.steps, res.states[1:]), 1):
            print(f"{k:>3}  {state}  " + "; ".join(str(m) for m in step))
    return 0
