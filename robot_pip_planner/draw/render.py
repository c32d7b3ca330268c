"""Pictures of plans and PIPs: PNG (or SVG/PDF) figures and GIF animations.

Drawn with matplotlib on its Agg canvas (no display, no pyplot state), so it runs
headless anywhere; only this module needs matplotlib, and the command line imports
it only when ``--render`` is given.  The geometry comes from
:mod:`robot_pip_planner.models.geometry`, the same code as the RViz markers.

``render_plan(plan, "plan.png")``
    one panel per state of the plan: the grid, the arm as a thick line from the
    base (black square), the links that move in the next step in orange (dashed:
    where they go), and under the grid the particle view (slot ``a`` holds a
    particle when link ``a`` is vertical; arrows show the next step's hops).  Up to
    :data:`MAX_PANELS` panels and :data:`MAX_PANEL_LINKS` links; beyond that a
    compact view: start and goal arms and the particle board over time.
``render_plan(plan, "plan.gif")``
    an animation: the moves of a step run simultaneously and are drawn part-done
    (:func:`~robot_pip_planner.models.geometry.interpolated_points`), one step per
    ``plan.move_duration`` seconds.
``render_pip(arm, "pip.png", root=None, goal=None)``
    the Hasse diagram of the PIP (solid covers, dotted minimal inconsistent pairs),
    rerooted at ``root``; with ``goal``, the ideal ``B`` of the goal in the rerooted
    PIP is highlighted and layered by the steps of the normal cube path.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.planner import plan
>>> p = plan(make_arm("strip", 5), "home", "{1,4}")
>>> fig = plan_figure(p)
>>> len(fig.axes) == p.num_steps + 1
True
>>> len(gif_frames(p, fps=4)) == 1 + 4 * p.num_steps
True
"""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..errors import InvalidInputError
from ..models.base import AnyModel, Feature
from ..planning.planner import Plan
from .animation import GifFrame, gif_frames, write_gif
from .pip_figure import pip_figure
from .plan_figure import plan_figure
from .style import FIGURE_FORMATS, MAX_PANEL_LINKS, MAX_PANELS, check_suffix, save_figure

__all__ = [
    "FIGURE_FORMATS",
    "MAX_PANELS",
    "MAX_PANEL_LINKS",
    "GifFrame",
    "gif_frames",
    "pip_figure",
    "plan_figure",
    "render_pip",
    "render_plan",
    "save_figure",
]


def render_plan(plan: Plan, path: str | Path, *, dpi: float | None = None, fps: float = 10.0,
                compact: bool | None = None, on_frame: Callable[[int, int], None] | None = None,
                model: AnyModel | None = None, pyramid: bool = False) -> Path:
    """Draw ``plan`` into ``path``: a picture (``.png``, ``.svg``, ``.pdf``) or an
    animation (``.gif``; ``on_frame(frames drawn, frames)`` after each).  Returns the path
    written.  A plan of a model without arm geometry (``model``: the one it was planned
    on) is drawn in the ideal view
    (:func:`~robot_pip_planner.draw.ideal_figure.ideal_plan_figure`), as a picture only.
    ``pyramid``: a strip plan's picture with each state's F-path in ``Pyr_n`` too (see
    :func:`plan_figure`), not an animation."""
    path = Path(path)
    suffix = check_suffix(path, FIGURE_FORMATS + (".gif",))
    if path.parent and not path.parent.exists():
        raise InvalidInputError(f"cannot write {str(path)!r}: the folder {str(path.parent)!r} does not exist")
    if Feature.GRID not in plan.features:
        if suffix == ".gif" or model is None:
            raise InvalidInputError(f"cannot animate a plan of {plan.model_name[:60]!r}: it has no arm geometry; "
                                    "draw its ideal view into a picture (.png, .svg, .pdf)")
        from .ideal_figure import ideal_plan_figure

        return save_figure(ideal_plan_figure(plan, model), path, dpi=100 if dpi is None else dpi)
    if pyramid and suffix == ".gif":
        raise InvalidInputError("the pyramid view is drawn in pictures (.png, .svg, .pdf), not in animations")
    if suffix == ".gif":
        return write_gif(plan, path, fps=fps, dpi=80 if dpi is None else dpi, on_frame=on_frame)
    return save_figure(plan_figure(plan, compact=compact, pyramid=pyramid), path, dpi=100 if dpi is None else dpi)


def render_pip(arm: AnyModel, path: str | Path, *, root: str | None = None, goal: str | None = None,
               dpi: float = 100) -> Path:
    """Draw the Hasse diagram of ``arm``'s PIP (see :func:`pip_figure`) into ``path``."""
    check_suffix(path, FIGURE_FORMATS)
    return save_figure(pip_figure(arm, root, goal), path, dpi=dpi)
