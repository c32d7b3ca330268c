"""The ideal view of a plan, for models without an arm geometry (systems, PIP files).

Every state is a consistent order ideal of the model's PIP (Theorem ``th:poset``), so
any plan can be drawn as one panel per state: the Hasse diagram of the PIP rooted at
home, the elements of the state's ideal filled, the elements the next step toggles
ringed in orange.  Up to :data:`MAX_IDEAL_PANELS` states and
:data:`MAX_IDEAL_ELEMENTS` elements; beyond that one error says so.

Examples
--------
>>> from robot_pip_planner.systems.system_model import load_system_model
>>> from robot_pip_planner.planning.planner import plan
>>> p = plan(load_system_model("hexagonal_robot"), "home", "000000110000011100000000")
>>> model = load_system_model("hexagonal_robot")
>>> len(ideal_plan_figure(p, model).axes) == p.num_steps + 1
True
"""
from __future__ import annotations

import math

from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from ..models.base import AnyModel
from ..planning.planner import Plan
from ..poset.pip import PIP
from .pip_figure import hasse_layout
from .style import ARM_COLOR, BORDER_COLOR, GRID_COLOR, INCONSISTENT_COLOR, MOVE_COLOR, ellipsize, new_figure

__all__ = ["ideal_plan_figure", "MAX_IDEAL_PANELS", "MAX_IDEAL_ELEMENTS"]

#: Most states the ideal view draws (one panel each).
MAX_IDEAL_PANELS = 21
#: Most PIP elements the ideal view draws.
MAX_IDEAL_ELEMENTS = 120
#: Elements up to which each node carries its name.
_NAMED = 40


def _check(p: Plan, model: AnyModel) -> None:
    what = f"cannot draw a plan of {ellipsize(model.title, 60)!r} (no arm geometry: the ideal view)"
    if model.pip.size > MAX_IDEAL_ELEMENTS:
        raise InvalidInputError(f"{what}: its PIP has {model.pip.size} elements, more than {MAX_IDEAL_ELEMENTS}")
    if len(p.states) > MAX_IDEAL_PANELS:
        raise InvalidInputError(f"{what}: the plan has {len(p.states)} states, more than {MAX_IDEAL_PANELS}")


def ideal_plan_figure(p: Plan, model: AnyModel) -> Figure:
    """One panel per state of ``p``: the state's ideal in the PIP of ``model`` (see the
    module docstring)."""
    _check(p, model)
    pip = model.pip.materialize()
    pos = hasse_layout(model, pip)
    xs, ys = [x for x, _ in pos.values()] or [0.0], [y for _, y in pos.values()] or [0.0]
    box = (min(xs) - 0.7, max(xs) + 0.7, min(ys) - 0.7, max(ys) + 0.7)
    unit = min(0.55, 3.6 / (box[1] - box[0]), 3.2 / (box[3] - box[2]))
    panel_w, panel_h = max(2.4, (box[1] - box[0]) * unit), max(1.2, (box[3] - box[2]) * unit)
    states = list(p.states)
    cols = max(1, min(len(states), int(16.0 // (panel_w + 0.3))))
    rows = math.ceil(len(states) / cols)
    width, height = max(6.0, cols * (panel_w + 0.3) + 0.3), 0.9 + rows * (panel_h + 0.6)
    fig = new_figure(width, height)
    fig.text(0.2 / width, 1 - 0.1 / height, f"{model.title}   \u2014   metric: {p.metric}   (the ideal view)",
             ha="left", va="top", fontsize=10.5, weight="bold")
    fig.text(0.2 / width, 1 - 0.38 / height,
             f"{ellipsize(model.describe_state(p.start), 50)}  \u2192  {ellipsize(model.describe_state(p.goal), 50)}:"
             f"   {p.num_moves} moves in {p.num_steps} steps   (filled: in the state's ideal; "
             "orange ring: toggled by the next step)", ha="left", va="top", fontsize=8.5)
    ideals = [model.ideal(w) for w in states]
    for k, word in enumerate(states):
        r, c = divmod(k, cols)
        left, top = 0.3 + c * (panel_w + 0.3), 0.9 + r * (panel_h + 0.6) + 0.45
        ax = fig.add_axes((left / width, 1 - (top + panel_h) / height, panel_w / width, panel_h / height))
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
        ax.set_axis_off()
        moving = ideals[k] ^ ideals[k + 1] if k + 1 < len(ideals) else frozenset()
        _draw_ideal(ax, model, pip, pos, ideals[k], moving)
        what = "start" if k == 0 else ("goal" if k == len(states) - 1 else f"after step {k}")
        chars = int(panel_w * 72 / 4.6)
        ax.set_title(f"{k}: {what}\n" + ellipsize(model.describe_state(word), chars), fontsize=7.5, loc="left",
                     pad=2)
    return fig


def _draw_ideal(ax: Axes, model: AnyModel, pip: PIP, pos: dict[int, tuple[float, float]], ideal: frozenset[int],
                moving: frozenset[int]) -> None:
    ax.add_collection(LineCollection([[pos[a], pos[b]] for a, b in pip.covers()], colors=GRID_COLOR,
                                     linewidths=1.0, zorder=1))
    ax.add_collection(LineCollection([[pos[a], pos[b]] for a, b in pip.minimal_inconsistent_pairs()],
                                     colors=INCONSISTENT_COLOR, linewidths=0.8, linestyles="dotted", zorder=1))
    n = len(pip)
    xy = [pos[i] for i in range(n)]
    ax.scatter([x for x, _ in xy], [y for _, y in xy], s=90, zorder=2,
               c=[ARM_COLOR if i in ideal else "white" for i in range(n)],
               edgecolors=[MOVE_COLOR if i in moving else BORDER_COLOR for i in range(n)],
               linewidths=[2.2 if i in moving else 0.8 for i in range(n)])
    if n <= _NAMED:
        for i, (x, y) in enumerate(xy):
            ax.text(x, y - 0.32, ellipsize(model.element_name(i), 10), ha="center", va="top", fontsize=5.5,
                    color="#343a40", zorder=3)
