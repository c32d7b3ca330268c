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
import sys
from typing import TYPE_CHECKING

from ..errors import InvalidInputError
from ..inputs import show_path, MAX_INPUT_BYTES, load_json, read_stream, read_text
from ..text import excerpt
from ..models.base import Move
from ..systems.shorten import MAX_SHORTEN_MOVES, MAX_SHORTEN_WORK, shorten
from .common import add_model_arguments, model_from_args, print_json

if TYPE_CHECKING:
    from ..systems.system_model import SystemMove


#: Longest ``from``, ``to`` or ``generator`` text of a move in a moves file.
MAX_MOVE_CHARS = 1000


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("shorten", help="shorten a path of moves by local rewrites (no PIP needed)")
    add_model_arguments(p)
    p.add_argument("--start", default=None, help="start state (default: the file's start, else home)")
    p.add_argument("--moves", required=True, metavar="FILE", help="JSON file of moves or steps ('-': stdin); at most "
                        f"{MAX_SHORTEN_MOVES} moves, {MAX_SHORTEN_WORK} moves x links (letters), {MAX_INPUT_BYTES} bytes")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def read_moves(text: str, *, where: str = "moves file") -> tuple[list[list[Move | SystemMove]], str | None]:
    """Steps and the start state (if the file names one) from a moves file's text."""
    data = load_json(text, where)
    start = None
    if isinstance(data, dict):
        if "steps" not in data:
            raise InvalidInputError(f"{where}: a JSON object must be a plan with 'steps'")
        start = data.get("start")
        if start is not None and not isinstance(start, str):
            raise InvalidInputError(f"{where}: 'start' must be a state written as a string, got {excerpt(start)}")
        data = data["steps"]
    if not isinstance(data, list):
        raise InvalidInputError(f"{where}: expected a list of moves or of steps")
    steps: list[list[Move | SystemMove]] = []
    for k, item in enumerate(data, 1):
        items = item if isinstance(item, list) else [item]
        steps.append([_move(x, f"{where}: step {k}") for x in items])
    return steps, start


def _move(x: object, where: str) -> Move | SystemMove:
    if not isinstance(x, dict) or "from" not in x or "to" not in x:
        raise InvalidInputError(f"{where}: a move is {{\"links\": [...], \"from\": ..., \"to\": ...}} "
                                f"or {{\"generator\": ..., \"from\": ..., \"to\": ...}}, got {excerpt(x)}")
    if not all(isinstance(x[key], str) for key in ("from", "to")):
        raise InvalidInputError(f"{where}: 'from' and 'to' of a move are strings, got {excerpt(x)}")
    if any(isinstance(x.get(key), str) and len(x[key]) > MAX_MOVE_CHARS for key in ("from", "to", "generator")):
        raise InvalidInputError(f"{where}: a move's 'from', 'to' or 'generator' has more than "
                                f"MAX_MOVE_CHARS = {MAX_MOVE_CHARS} characters")
    if "generator" in x:
        from ..systems.system_model import SystemMove

        if not isinstance(x["generator"], str):
            raise InvalidInputError(f"{where}: 'generator' is a generator's name, got {excerpt(x)}")
        return SystemMove(x["generator"], x["from"], x["to"])
    if "links" not in x:
        raise InvalidInputError(f"{where}: move {excerpt(x)} names neither links nor a generator")
    links = x["links"]
    if not isinstance(links, list) or not all(isinstance(i, int) and not isinstance(i, bool) for i in links):
        raise InvalidInputError(f"{where}: 'links' of a move is a list of integers, got {excerpt(links)}")
    if len(links) > 2:
        raise InvalidInputError(f"{where}: a move names one link or two consecutive links, got {excerpt(links)}")
    return Move(tuple(links), x["from"], x["to"])


def run(args: argparse.Namespace) -> int:
    arm = model_from_args(args)
    if args.moves == "-":
        where = "moves from stdin"
        text = read_stream(sys.stdin.buffer, where)
    else:
        where = f"moves file {show_path(args.moves)}"
        text = read_text(args.moves, "moves file")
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
