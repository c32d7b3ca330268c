"""The picture of a plan: one panel per state, or the compact view of long plans.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.planner import plan
>>> p = plan(make_arm("strip", 5), "home", "{1,4}")
>>> len(plan_figure(p).axes) == p.num_steps + 1
True
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from ..errors import InvalidInputError
from ..models.base import Move
from ..models.geometry import arm_points
from ..planning.planner import Plan
from .artist import StateArtist, panel_frame, plan_geometry, plan_header
from .pyramid_panel import draw_pyramid, pyramid_height
from .style import (
    ARM_COLOR,
    BORDER_COLOR,
    FIG_MAX_HEIGHT,
    Extent,
    FIG_MAX_WIDTH,
    MAX_PANEL_LINKS,
    MAX_PANELS,
    MOVE_COLOR,
    PARTICLE_COLORS,
    ellipsize,
    int_locator,
    is_tall,
    legend_columns,
    new_figure,
    vertical_text,
)


# -------------------------------------------------------------- plans
def plan_figure(p: Plan, *, compact: bool | None = None, pyramid: bool = False) -> Figure:
    """The picture of a plan: one panel (axes) per state, or the compact view (3 axes)
    when the plan has more than :data:`MAX_PANELS` states or the arm more than
    :data:`MAX_PANEL_LINKS` links (``compact`` forces either).  ``pyramid`` (strip arm
    only): under each state's panel its F-path in ``Pyr_n``
    (:mod:`~robot_pip_planner.draw.pyramid_panel`); in the compact view an extra row of
    two axes, the start's and the goal's.  A plan of a model without geometry (a system)
    is an :class:`InvalidInputError`."""
    geometry = plan_geometry(p)
    extent = geometry.extent
    if pyramid and geometry.width != 1:
        raise InvalidInputError(f"the pyramid view unfolds the strip arm into the pyramid, not the {p.model_name[:60]} "
                                "arm (Proposition prop:model2)")
    if compact is None:
        compact = len(p.states) > MAX_PANELS or p.size > MAX_PANEL_LINKS
    return _compact_figure(p, extent, pyramid) if compact else _panels_figure(p, extent, pyramid)


def _panel_width(p: Plan, extent: Extent) -> tuple[float, float]:
    """Preferred and smallest panel width (inches)."""
    if is_tall(extent):
        return min(4.2, max(2.4, 0.28 * p.size + 1.2)), 2.4
    return min(7.6, max(3.0, 0.32 * p.size + 1.0)), 3.0


class _Layout(NamedTuple):
    """Sizes (inches) of the panels view."""

    panel_w: float
    panel_h: float
    pyr_h: float  # the pyramid panel under each state's (0: none)
    cols: int
    rows: int
    width: float
    height: float


_TITLE_H, _GAP_W, _GAP_H, _MARGIN, _HEADER_H, _LEGEND_H = 0.28, 0.22, 0.12, 0.25, 0.62, 0.3


def _panels_layout(p: Plan, extent: Extent, pyramid: bool) -> _Layout:
    """Shrink the panels (down to the smallest width) until the figure is at most
    :data:`FIG_MAX_HEIGHT` high."""
    fr = panel_frame(extent)
    panel_w, smallest = _panel_width(p, extent)
    count = len(p.states)
    while True:
        panel_h = panel_w / (fr.xmax - fr.xmin) * (fr.ymax - fr.ymin)
        pyr_h = panel_w * (pyramid_height(p.size) + 0.8) / (p.size + 0.8) if pyramid else 0.0
        cols = max(1, min(count, int((FIG_MAX_WIDTH - 2 * _MARGIN + _GAP_W) // (panel_w + _GAP_W))))
        rows = math.ceil(count / cols)
        cols = math.ceil(count / rows)
        height = (_HEADER_H + _LEGEND_H + rows * (panel_h + pyr_h + _TITLE_H) + (rows - 1) * _GAP_H
                  + _MARGIN)
        if height <= FIG_MAX_HEIGHT or panel_w <= smallest:
            break
        panel_w = max(smallest, panel_w * 0.94)
    width = max(2 * _MARGIN + cols * panel_w + (cols - 1) * _GAP_W, 6.0)
    return _Layout(panel_w, panel_h, pyr_h, cols, rows, width, height)


def _panel_title(p: Plan, k: int, step: Sequence[Move], title_chars: int) -> str:
    word = p.states[k]
    what = "start" if k == 0 else "goal" if k == len(p.states) - 1 else f"after step {k}"
    nxt = f"   \u2192 {len(step)} move{'s' if len(step) != 1 else ''}" if step else ""
    return f"{k}: {what}  " + ellipsize(vertical_text(word), title_chars - len(what) - len(nxt)) + nxt


def _panels_figure(p: Plan, extent: Extent, pyramid: bool = False) -> Figure:
    lay = _panels_layout(p, extent, pyramid)
    width, height = lay.width, lay.height
    fig = new_figure(width, height)
    left0 = (width - (lay.cols * lay.panel_w + (lay.cols - 1) * _GAP_W)) / 2
    line1, line2 = plan_header(p)
    fig.text(_MARGIN / width, 1 - 0.12 / height, line1, ha="left", va="top", fontsize=11, weight="bold")
    fig.text(_MARGIN / width, 1 - 0.38 / height, line2, ha="left", va="top", fontsize=9.5)
    _plan_legend(fig, _MARGIN / width, 1 - (_HEADER_H + 0.08) / height, p)
    title_chars = max(8, int(lay.panel_w * 72 / 5.2) - 6)
    for k, word in enumerate(p.states):
        r, c = divmod(k, lay.cols)
        left = (left0 + c * (lay.panel_w + _GAP_W)) / width
        top = _HEADER_H + _LEGEND_H + r * (lay.panel_h + lay.pyr_h + _TITLE_H + _GAP_H) + _TITLE_H
        ax = fig.add_axes((left, 1 - (top + lay.panel_h) / height, lay.panel_w / width, lay.panel_h / height))
        step = p.steps[k] if k < len(p.steps) else ()
        StateArtist(ax, extent, p.size).draw(word, step)
        ax.set_title(_panel_title(p, k, step, title_chars), fontsize=8, loc="left", pad=3)
        if pyramid:
            bottom = 1 - (top + lay.panel_h + lay.pyr_h) / height
            pax = fig.add_axes((left, bottom, lay.panel_w / width, lay.pyr_h / height), gid="pyramid")
            draw_pyramid(pax, word, p.size)
            pax.text(p.size, pyramid_height(p.size), f"F-path in Pyr_{p.size}", ha="right", va="top",
                     fontsize=7, color="#495057")
    return fig


def _points_down(p: Plan) -> bool:
    """Whether the plan's arm may turn a link down (S), so that particles come in two kinds."""
    return "S" in plan_geometry(p).directions


def _plan_legend(fig: Figure, x: float, y: float, p: Plan) -> None:
    handles = [
        Line2D([], [], color=ARM_COLOR, lw=4, label="arm (black square: base)"),
        Line2D([], [], color=MOVE_COLOR, lw=4, label="moves in the next step"),
        Line2D([], [], color=MOVE_COLOR, lw=1.2, ls=(0, (2, 1.5)), label="where they go"),
        Line2D([], [], ls="none", marker="o", ms=7, mfc=PARTICLE_COLORS["N"], mec="white",
               label="particle: link up (N)" if _points_down(p) else "particle: vertical link"),
    ]
    if _points_down(p):
        handles.append(Line2D([], [], ls="none", marker="o", ms=7, mfc=PARTICLE_COLORS["S"], mec="white",
                              label="particle: link down (S)"))
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(x, y),
               ncol=legend_columns(handles, fig.get_figwidth() - 0.5, 8), frameon=False,
               fontsize=8, handlelength=2.0, columnspacing=1.4, borderaxespad=0, borderpad=0)


def _compact_figure(p: Plan, extent: Extent, pyramid: bool = False) -> Figure:
    square = is_tall(extent)
    width = 14.0
    arm_h = 5.0 if square else 2.9  # side by side (square grids) or one above the other
    board_h = 5.5
    pyr_h = min(6.0, 6.5 * (pyramid_height(p.size) + 0.8) / (p.size + 0.8)) + 0.5 if pyramid else 0.0
    height = 0.95 + arm_h + 0.55 + pyr_h + board_h + 0.5
    fig = new_figure(width, height)
    line1, line2 = plan_header(p)
    fig.text(0.25 / width, 1 - 0.12 / height, line1 + "   (compact view)", ha="left", va="top", fontsize=11,
             weight="bold")
    fig.text(0.25 / width, 1 - 0.4 / height, line2, ha="left", va="top", fontsize=9.5)
    for j, (word, name) in enumerate([(p.start, "start"), (p.goal, "goal")]):
        _compact_arm(fig, p, extent, j, word, name, arm_h)
        if pyramid:  # the row between the arms (top-aligned) and the board (bottom-aligned)
            box = (0.4 + j * 6.9, 0.95 + arm_h + 0.55 + pyr_h - 0.2, 6.4, pyr_h - 0.5)
            pax = fig.add_axes((box[0] / width, 1 - box[1] / height, box[2] / width, box[3] / height),
                               gid="pyramid")
            draw_pyramid(pax, word, p.size)
            pax.set_title(f"{name}: F-path in Pyr_{p.size}", fontsize=8.5, loc="left")
    _compact_board(fig, p, board_h)
    return fig


def _compact_arm(fig: Figure, p: Plan, extent: Extent, j: int, word: str, name: str, arm_h: float) -> None:
    """The start (``j = 0``) or goal arm of the compact view, in its grid."""
    width, height = fig.get_figwidth(), fig.get_figheight()
    x0, x1, y0, y1 = extent
    square = is_tall(extent)
    top = 0.95
    if square:
        box = (0.4 + j * 6.9, top + arm_h, 6.4, arm_h - 0.3)
    else:
        box = (0.7, top + (j + 1) * arm_h / 2, width - 1.0, arm_h / 2 - 0.5)
    ax = fig.add_axes((box[0] / width, 1 - box[1] / height, box[2] / width, box[3] / height))
    ax.set_xlim(x0 - 0.02 * (x1 - x0), x1 + 0.02 * (x1 - x0))
    ax.set_ylim(y0 - 0.05 * (y1 - y0) - 0.1, y1 + 0.05 * (y1 - y0) + 0.1)
    if square:
        ax.set_aspect("equal", adjustable="box")
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec=BORDER_COLOR, lw=1))
    pts = np.asarray(arm_points(word), dtype=float)
    ax.plot(pts[:, 0], pts[:, 1], color=ARM_COLOR, lw=2 if p.size <= 200 else 1.2, solid_joinstyle="round")
    ax.plot([0], [0], marker="s", color="black", ms=5)
    ax.set_title(f"{name}: " + ellipsize(vertical_text(word), 120), fontsize=8.5, loc="left")
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(int_locator())
    ax.yaxis.set_major_locator(int_locator())
    for s in ax.spines.values():
        s.set_visible(False)


def _compact_board(fig: Figure, p: Plan, board_h: float) -> None:
    """The particles over the plan: one row of the board per state (at most 1500 rows)."""
    width, height = fig.get_figwidth(), fig.get_figheight()
    ax = fig.add_axes((0.7 / width, 0.5 / height, (width - 1.0) / width, (board_h - 0.45) / height))
    states = p.states
    stride = max(1, math.ceil(len(states) / 1500))
    rows = list(range(0, len(states), stride))
    if rows[-1] != len(states) - 1:
        rows.append(len(states) - 1)
    code = {"E": 0, "N": 1, "S": 2}
    img = np.array([[code[d] for d in states[r]] for r in rows], dtype=np.int8)
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap(["#f1f3f5", PARTICLE_COLORS["N"], PARTICLE_COLORS["S"]])
    ax.imshow(img, cmap=cmap, vmin=0, vmax=2, aspect="auto", interpolation="nearest",
              extent=(0.5, p.size + 0.5, len(states) - 0.5, -0.5))
    ax.set_xlabel("slot (= link from the base)", fontsize=8.5)
    ax.set_ylabel("state (0 = start, k = after step k)", fontsize=8.5)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(int_locator())
    ax.yaxis.set_major_locator(int_locator())
    extra = "" if stride == 1 else f", every {stride}th state"
    colours = "blue: link up, red: link down" if _points_down(p) else "blue: vertical link"
    ax.set_title(f"particles on the board over the plan (a row per state; {colours}{extra})",
                 fontsize=8.5, loc="left")
