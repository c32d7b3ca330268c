"""``--render FILE`` of ``plan`` and ``pip``: draw, say where, turn OS errors into one line.

The picture is written with :func:`robot_pip_planner.outputs.write_new_file`: an existing
file is replaced only with ``--force``, and never through a symlink.  A plan with the
moves' own durations (:attr:`~robot_pip_planner.planning.planner.Plan.timed`) is drawn as
the Gantt chart of its schedule (:mod:`robot_pip_planner.draw.schedule_figure`), a
picture only.  While it draws, a
progress line on a terminal (:mod:`robot_pip_planner.cli.progress`) says what it draws
(the frames of an animation counted); ``quiet`` turns it off.
"""
from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

from ..draw.render import render_pip, render_plan
from ..draw.schedule_figure import schedule_figure
from ..draw.style import FIGURE_FORMATS, check_suffix, save_figure
from ..errors import InvalidInputError
from ..models.base import AnyModel
from ..outputs import check_new_file, write_new_file
from ..planning.planner import Plan
from .progress import Progress


def _write(path: str, draw: Callable[[Path], object], force: bool, formats: tuple[str, ...], progress: Progress) -> None:
    check_suffix(path, formats)
    check_new_file(path, force=force)
    with progress:
        progress.show(f"drawing {path}", now=True)
        out = write_new_file(path, draw, force=force)
    print(f"wrote {out}", file=sys.stderr)


def cli_render_plan(plan: Plan, path: str, *, force: bool = False, quiet: bool = False,
                    model: AnyModel | None = None, pyramid: bool = False) -> None:
    """``plan --render FILE``: draw and say where (on stderr, so JSON output stays clean);
    ``model``: the one planned on (drawn in the ideal view if it has no arm geometry);
    ``pyramid``: with each state's F-path (``--view pyramid``, strip arm); a plan with
    durations: the Gantt chart of its schedule."""
    progress = Progress("render", quiet=quiet)
    timed = plan.timed
    if timed is not None:
        _write(path, lambda tmp: save_figure(schedule_figure(timed), tmp), force, FIGURE_FORMATS, progress)
        return
    _write(path, lambda tmp: render_plan(plan, tmp, on_frame=lambda k, n: progress.count(k, n, "frames"),
                                         model=model, pyramid=pyramid),
           force, FIGURE_FORMATS + (".gif",), progress)


def cli_render_pip(arm: AnyModel, root: str | None, goal: str | None, path: str | None, *,
                   force: bool = False, quiet: bool = False) -> None:
    """``pip --render FILE [--goal G]``: draw and say where."""
    if path is None:
        raise InvalidInputError("--goal only changes the picture: give --render FILE with it")
    _write(path, lambda tmp: render_pip(arm, tmp, root=root, goal=goal), force, FIGURE_FORMATS,
           Progress("render", quiet=quiet))
