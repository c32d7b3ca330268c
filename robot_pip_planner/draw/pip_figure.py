"""The Hasse diagram of a PIP (solid covers, dotted minimal inconsistent pairs),
rerooted, with the ideal B of a goal layered by the steps of the normal cube path.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> len(pip_figure(make_arm("strip", 4), "{2}", "home").axes) >= 1
True
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..errors import InvalidInputError
from ..models.base import AnyModel, Feature, rooted_pip
from ..poset.ideals import longest_chain_layers
from ..poset.intervals import interval, normal_cube_path
from ..poset.pip import PIP
from .style import (
    DO_COLOR,
    INCONSISTENT_COLOR,
    MAX_DIAGRAM_ELEMENTS,
    UNDO_COLOR,
    ellipsize,
    int_locator,
    legend_columns,
    new_figure,
    vertical_text,
)


# ----------------------------------------------------------------- PIPs
def _pip_positions(arm: AnyModel, pip: PIP, rank: dict[int, int]) -> dict[int, tuple[float, float]]:
    """``(x, y)``: ``y`` the rank; ``x`` the slot the element's move brings its particle
    to (:meth:`~robot_pip_planner.models.base.Model.element_slot`) or a barycentre
    ordering of each rank."""
    n = len(pip)
    pos: dict[int, tuple[float, float]] = {}
    slots = _slots(arm, n)
    if slots is not None:
        for i, slot in enumerate(slots):
            pos[i] = (float(slot), float(rank[i]))
    else:
        layers: dict[int, list[int]] = {}
        for i in range(n):
            layers.setdefault(rank[i], []).append(i)
        for r in sorted(layers):
            elems = layers[r]
            if r:
                def bary(i: int) -> float:
                    low = [pos[j][0] for j in pip.lower_covers(i) if j in pos]
                    return sum(low) / len(low) if low else 0.0
                elems.sort(key=bary)
            width = len(elems)
            for j, i in enumerate(elems):
                pos[i] = (j - (width - 1) / 2, float(r))
    # spread elements that landed on the same point
    spots: dict[tuple[float, float], list[int]] = {}
    for i, xy in pos.items():
        spots.setdefault(xy, []).append(i)
    for (x, y), same in spots.items():
        if len(same) > 1:
            for j, i in enumerate(sorted(same)):
                pos[i] = (x + 0.5 * (j - (len(same) - 1) / 2), y)
    return pos


def hasse_layout(arm: AnyModel, pip: PIP) -> dict[int, tuple[float, float]]:
    """Where :func:`pip_figure` puts each element of ``pip`` (``y``: its rank)."""
    return _pip_positions(arm, pip, _ranks(pip))


def _slots(arm: AnyModel, n: int) -> list[int] | None:
    """The slot of every element, or ``None`` if the model's elements are not particle moves."""
    slots = [arm.element_slot(i) for i in range(n)]
    return None if any(s is None for s in slots) else [s for s in slots if s is not None]


def _node_text(arm: AnyModel, i: int) -> str:
    return ellipsize(arm.element_name(i).strip("()"), 7)


def _ranks(pip: PIP) -> dict[int, int]:
    layers = longest_chain_layers(range(len(pip)), lambda x: pip.lower_covers(x))
    return {x: r for r, layer in enumerate(layers) for x in layer}


def _curve(a: tuple[float, float], b: tuple[float, float], bend: float = 0.18,
           samples: int = 16) -> npt.NDArray[np.float64]:
    """``samples`` points of a bent curve from ``a`` to ``b`` (a quadratic Bezier curve)."""
    p, q = np.asarray(a, float), np.asarray(b, float)
    d = q - p
    ctrl = (p + q) / 2 + bend * np.array([-d[1], d[0]])
    t = np.linspace(0, 1, samples)[:, None]
    curve: npt.NDArray[np.float64] = (1 - t) ** 2 * p + 2 * (1 - t) * t * ctrl + t ** 2 * q
    return curve


@dataclass
class _Diagram:
    """What the parts of :func:`pip_figure` share: the rooted PIP, B and the layout."""

    arm: AnyModel
    root: str
    root_ideal: frozenset[int]
    pip: PIP
    goal: str | None = None
    B: set[int] = field(default_factory=set)
    steps: list[list[int]] = field(default_factory=list)
    pos: dict[int, tuple[float, float]] = field(default_factory=dict)
    box: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # xlo, xhi, ylo, yhi
    unit: tuple[float, float] = (0.0, 0.0)  # inches per unit in x and y
    show_labels: bool = True

    @property
    def n(self) -> int:
        return len(self.pip)


def pip_figure(arm: AnyModel, root: str | None = None, goal: str | None = None) -> Figure:
    """The Hasse diagram of the PIP of ``arm`` rooted at ``root`` (default: home), as
    one axes.  With ``goal`` the ideal ``B`` of the goal is highlighted (green: moves
    to do, purple: moves of the root undone) and the bands mark the steps of the
    normal cube path."""
    if arm.pip.size > MAX_DIAGRAM_ELEMENTS:
        raise InvalidInputError(f"the PIP has {arm.pip.size} elements; the diagram draws at most {MAX_DIAGRAM_ELEMENTS}")
    d = _diagram(arm, root, goal)
    fig, ax, width, top = _axes(d)
    _draw_title(fig, d, width, fig.get_figheight())
    _draw_relations(ax, d)
    _draw_elements(ax, d)
    _annotate_axes(ax, d)
    _draw_legend(fig, d, width, fig.get_figheight(), top)
    return fig


def _diagram(arm: AnyModel, root: str | None, goal: str | None) -> _Diagram:
    a = arm.parse_state(root) if root is not None else arm.home
    d = _Diagram(arm, a, arm.ideal(a), rooted_pip(arm, a))
    rank = _ranks(d.pip)
    if goal is not None:
        d.goal = arm.parse_state(goal)
        iv = interval(arm.pip, d.root_ideal, arm.ideal(d.goal))
        d.B = set(iv.elements)
        d.steps = normal_cube_path(iv)
        for s, layer in enumerate(d.steps):  # B is an ideal of P_a: its ranks are the steps
            for x in layer:
                assert rank[x] == s, (x, rank[x], s)
    d.pos = _pip_positions(arm, d.pip, rank)
    xs = [xy[0] for xy in d.pos.values()] or [0.0]
    ys = [xy[1] for xy in d.pos.values()] or [0.0]
    xlo, xhi, ylo, yhi = min(xs) - 0.8, max(xs) + 0.8, min(ys) - 0.8, max(ys) + 0.8
    show_labels = d.n <= 400
    ux = 0.62 if show_labels else max(0.05, min(0.4, 14.0 / (xhi - xlo)))
    uy = 0.5 if show_labels else max(0.05, min(0.35, 12.0 / (yhi - ylo)))
    scale = min(1.0, 15.5 / ((xhi - xlo) * ux), 14.0 / ((yhi - ylo) * uy))
    d.box, d.unit = (xlo, xhi, ylo, yhi), (ux * scale, uy * scale)
    d.show_labels = show_labels and d.unit[0] >= 0.38
    return d


def _axes(d: _Diagram) -> tuple[Figure, Axes, float, float]:
    """The figure, its one axes, the figure's width and the space above the axes (inches)."""
    xlo, xhi, ylo, yhi = d.box
    ux, uy = d.unit
    axis_w, axis_h = (xhi - xlo) * ux, (yhi - ylo) * uy
    left, bottom = 0.75, 0.55
    right = 0.25 if d.goal is None else 0.7
    top = 1.15 if d.goal is None else 1.35
    width, height = max(axis_w + left + right, 7.5), axis_h + top + bottom
    fig = new_figure(width, height)
    left = max(left, (width - axis_w - right + left) / 2)
    ax = fig.add_axes((left / width, bottom / height, axis_w / width, axis_h / height))
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ylo, yhi)
    for s in ax.spines.values():
        s.set_visible(False)
    ax.tick_params(labelsize=7, length=2)
    return fig, ax, width, top


def _draw_title(fig: Figure, d: _Diagram, width: float, height: float) -> None:
    if Feature.GRID not in d.arm.features:
        title = f"PIP of {ellipsize(d.arm.title, 60)}, rooted at {ellipsize(d.arm.describe_state(d.root), 30)}"
    else:
        rooted = "home (all links E)" if not d.root_ideal else ellipsize(vertical_text(d.root), 50)
        title = f"PIP of the {d.arm.name} arm, {d.arm.size} links, rooted at {rooted}"
    sub = (f"{d.n} elements, {len(d.pip.covers())} covers, {len(d.pip.minimal_inconsistent_pairs())} "
           "minimal inconsistent pairs")
    if d.goal is not None:
        goal = ellipsize(vertical_text(d.goal) if Feature.GRID in d.arm.features else d.arm.describe_state(d.goal), 40)
        sub += (f"\nB = the ideal of the goal {goal}: {len(d.B)} moves in "
                f"{len(d.steps)} step{'s' if len(d.steps) != 1 else ''} of the normal cube path")
    fig.text(0.2 / width, 1 - 0.12 / height, title, ha="left", va="top", fontsize=11, weight="bold")
    fig.text(0.2 / width, 1 - 0.4 / height, sub, ha="left", va="top", fontsize=8.5, linespacing=1.4)


def _draw_relations(ax: Axes, d: _Diagram) -> None:
    """The step bands, the covers (inside and outside B) and the minimal inconsistent pairs."""
    for s in range(len(d.steps)):
        ax.axhspan(s - 0.5, s + 0.5, color="#ebfbee" if s % 2 == 0 else "#d3f9d8", zorder=0, lw=0)
        ax.text(d.box[1] + 0.05, s, f"step {s + 1}", fontsize=7, color=DO_COLOR, va="center", ha="left",
                zorder=1, clip_on=False)
    cov = d.pip.covers()
    in_b = [(d.goal is None or (u in d.B and v in d.B)) for u, v in cov]
    segs = [(d.pos[u], d.pos[v]) for u, v in cov]
    lw = 1.1 if d.show_labels else 0.5
    ax.add_collection(LineCollection([s for s, hit in zip(segs, in_b) if not hit], colors="#adb5bd",
                                     linewidths=lw, zorder=1, gid="covers-outside-B"))
    ax.add_collection(LineCollection([s for s, hit in zip(segs, in_b) if hit], colors="#343a40",
                                     linewidths=lw * (1.4 if d.goal is not None else 1.0), zorder=1.5,
                                     gid="covers"))
    curves = [_curve(d.pos[u], d.pos[v]) for u, v in d.pip.minimal_inconsistent_pairs()]
    ax.add_collection(LineCollection(curves, colors=INCONSISTENT_COLOR, linewidths=lw * 1.2,
                                     linestyles=(0, (1, 1.6)), zorder=1.2, gid="inconsistent"))


def _colours(d: _Diagram, i: int) -> tuple[str, str]:
    """Face and edge colour of element ``i``."""
    undo = d.root_ideal
    if d.goal is not None:
        face = (UNDO_COLOR if i in undo else DO_COLOR) if i in d.B else "white"
        return face, "#343a40" if i in d.B else UNDO_COLOR if i in undo else "#adb5bd"
    return ("#f3d9fa" if i in undo else "white"), (UNDO_COLOR if i in undo else "#343a40")


def _draw_elements(ax: Axes, d: _Diagram) -> None:
    n, (ux, uy) = d.n, d.unit
    face, edge = zip(*(_colours(d, i) for i in range(n))) if n else ((), ())
    pts = np.array([d.pos[i] for i in range(n)]).reshape(n, 2)
    size = (0.42 * min(ux, uy * 1.2) * 72) ** 2 if d.show_labels else max(2.0, (0.5 * min(ux, uy) * 72) ** 2)
    ax.scatter(pts[:, 0], pts[:, 1], s=size, c=list(face), edgecolors=list(edge),
               linewidths=0.9 if d.show_labels else 0.3, zorder=3, gid="elements")
    if d.show_labels:
        fs = max(5.0, min(7.0, ux * 11))
        for i in range(n):
            color = "white" if (d.goal is not None and i in d.B) else "#212529"
            ax.text(pts[i, 0], pts[i, 1], _node_text(d.arm, i), fontsize=fs, ha="center",
                    va="center", color=color, zorder=4)


def _annotate_axes(ax: Axes, d: _Diagram) -> None:
    particles = _slots(d.arm, d.n) is not None
    ax.set_xlabel("slot the move brings its particle to (labels k,t: particle k's t-th move)" if particles
                  else "elements of each rank, ordered by their lower covers", fontsize=8)
    ax.set_ylabel("rank in the PIP" + (" = step of the normal cube path inside B" if d.goal is not None else ""),
                  fontsize=8)
    size = d.arm.size
    if particles:
        step = 1 if size <= 20 else 5 * math.ceil(size / 100)
        ax.set_xticks([1] + list(range(step, size + 1, step)) if step > 1 else list(range(1, size + 1)))
    else:
        ax.set_xticks([])
    ax.yaxis.set_major_locator(int_locator())


def _draw_legend(fig: Figure, d: _Diagram, width: float, height: float, top: float) -> None:
    handles: list[Artist] = [Line2D([], [], color="#343a40", lw=1.2, label="cover (lower < upper)")]
    if d.pip.minimal_inconsistent_pairs():
        handles.append(Line2D([], [], color=INCONSISTENT_COLOR, lw=1.4, ls=(0, (1, 1.6)),
                              label="minimal inconsistent pair"))
    if d.goal is not None:
        handles += [Patch(fc=DO_COLOR, ec="#343a40", label="in B: move to do"),
                    Patch(fc=UNDO_COLOR, ec="#343a40", label="in B: root's move undone"),
                    Patch(fc="white", ec="#adb5bd", label="not in B")]
        if d.root_ideal - d.B:
            handles.append(Patch(fc="white", ec=UNDO_COLOR, label="root's move, kept"))
    elif d.root_ideal:
        handles += [Patch(fc="#f3d9fa", ec=UNDO_COLOR, label="move of the root's ideal (undone going up)")]
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.2 / width, 1 - (top - 0.45) / height),
               ncol=legend_columns(handles, width - 0.4, 7.5), frameon=False, fontsize=7.5, borderaxespad=0,
               borderpad=0, columnspacing=1.2)
