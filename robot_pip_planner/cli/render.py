"""``--render FILE`` of ``plan`` and ``pip``: draw, say where, turn OS errors into one line."""
from __future__ import annotations

import sys

from ..draw.render import render_pip, render_plan
from ..errors import InvalidInputError
from ..models.base import AnyModel
from ..planning.planner import Plan


def _cannot_write(path: str, exc: OSError) -> InvalidInputError:
    return InvalidInputError(f"cannot write {path!r}: {exc.strerror or exc}")


def cli_render_plan(plan: Plan, path: str) -> None:
    """``plan --render FILE``: draw and say where (on stderr, so JSON output stays clean)."""
    try:
        out = render_plan(plan, path)
    except OSError as exc:
        raise _cannot_write(path, exc) from exc
    print(f"wrote {out}", file=sys.stderr)


def cli_render_pip(arm: AnyModel, root: str | None, goal: str | None, path: str | None) -> None:
    """``pip --render FILE [--goal G]``: draw and say where."""
    if path is None:
        raise InvalidInputError("--goal only changes the picture: give --render FILE with it")
    try:
        out = render_pip(arm, path, root=root, goal=goal)
    except OSError as exc:
        raise _cannot_write(path, exc) from exc
    print(f"wrote {out}", file=sys.stderr)
