"""One state of an arm drawn into an axes: the grid, the arm, the moving links and
the particle board; redrawn part-way through a step for animations.

Examples
--------
>>> from robot_pip_planner.models.base import Move
>>> particle_hop(Move((9,), "E", "N"), 9), particle_hop(Move((3, 4), "EN", "NE"), 9)
((10, 9), (4, 3))
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.patches import Rectangle
from matplotlib.text import Annotation

from ..errors import InvalidInputError
from ..models.base import Feature, Geometry, Move
from ..models.geometry import (
    arm_points,
    interpolated_points,
    moving_links,
    particle_hop,
    particle_positions,
)
from ..planning.planner import Plan
from .style import (
    ARM_COLOR,
    BORDER_COLOR,
    GRID_COLOR,
    MOVE_COLOR,
    PARTICLE_COLORS,
    Extent,
    ellipsize,
    vertical_text,
)


# ------------------------------------------------------------ one state
class PanelFrame(NamedTuple):
    """Where things go in a panel, in data units."""

    xmin: float
    xmax: float
    ymin: float
    ymax: float
    board_y: float  # bottom of the particle board
    top: float  # top of the grid


def panel_frame(extent: Extent) -> PanelFrame:
    x0, x1, y0, y1 = extent
    board_y = y0 - 1.9
    return PanelFrame(x0 - 0.6, x1 + 1.4, board_y - 0.75, y1 + 0.35, board_y, y1)


def points_per_unit(ax: Axes) -> float:
    fig = ax.get_figure(root=True)
    if fig is None:
        raise InvalidInputError("the axes is in no figure")
    width_in: float = ax.get_position().width * fig.get_figwidth()
    lo, hi = ax.get_xlim()
    return width_in * 72.0 / (hi - lo)


class StateArtist:
    """Draws a state of an arm into an axes and can redraw it part-way through a step."""

    def __init__(self, ax: Axes, extent: Extent, links: int, *, slot_numbers: bool = True) -> None:
        self.ax = ax
        self.links = links
        self.frame = fr = panel_frame(extent)
        ax.set_xlim(fr.xmin, fr.xmax)
        ax.set_ylim(fr.ymin, fr.ymax)
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()
        ppu = points_per_unit(ax)
        self.ppu = ppu
        x0, x1, y0, y1 = extent
        # grid
        if x1 - x0 <= 80 and y1 - y0 <= 80:
            segs = [[(x, y0), (x, y1)] for x in range(x0, x1 + 1)]
            segs += [[(x0, y), (x1, y)] for y in range(y0, y1 + 1)]
            ax.add_collection(LineCollection(segs, colors=GRID_COLOR, linewidths=max(0.3, min(0.8, ppu / 40))))
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec=BORDER_COLOR, lw=max(0.5, min(1.2, ppu / 25))))
        # board
        by = fr.board_y
        ax.add_patch(Rectangle((0, by), links, 1, fill=False, ec=BORDER_COLOR, lw=max(0.5, min(1.0, ppu / 25))))
        ax.add_collection(LineCollection([[(a, by), (a, by + 1)] for a in range(1, links)], colors=GRID_COLOR,
                                         linewidths=max(0.3, min(0.8, ppu / 40))))
        if slot_numbers:
            fs = max(4.0, min(7.0, ppu * 0.55))
            every = 1 if ppu >= 14 else 5
            for a in range(1, links + 1):
                if a == 1 or a == links or a % every == 0:
                    ax.text(a - 0.5, by - 0.12, str(a), ha="center", va="top", fontsize=fs, color="#495057")
        # arm
        lw = max(1.6, min(7.0, ppu * 0.24))
        self.arm_line, = ax.plot([], [], color=ARM_COLOR, lw=lw, solid_capstyle="round", solid_joinstyle="round", zorder=3)
        self.moving = LineCollection([], colors=MOVE_COLOR, linewidths=lw, capstyle="round", zorder=4, gid="moving")
        ax.add_collection(self.moving)
        self.ghost = LineCollection([], colors=MOVE_COLOR, linewidths=max(0.8, lw * 0.35), linestyles=(0, (2, 1.5)), zorder=2)
        ax.add_collection(self.ghost)
        ms = max(1.0, min(5.0, ppu * 0.18))
        self.joints, = ax.plot([], [], ls="none", marker="o", ms=ms, mfc="white", mec=ARM_COLOR,
                               mew=max(0.5, ms / 4), zorder=5)
        base = max(0.25, min(0.45, 6 / max(ppu, 1)))
        ax.add_patch(Rectangle((-base / 2, -base / 2), base, base, color="black", zorder=6))
        # particles
        self.particles = EllipseCollection([], [], [], units="xy", offsets=np.zeros((0, 2)),
                                           offset_transform=ax.transData, zorder=5, gid="particles")
        ax.add_collection(self.particles)
        self.hops: list[Annotation] = []
        self.outside = EllipseCollection([], [], [], units="xy", offsets=np.zeros((0, 2)),
                                         offset_transform=ax.transData, facecolors="none",
                                         edgecolors=MOVE_COLOR, linestyles="dashed", zorder=4)
        ax.add_collection(self.outside)

    def draw(self, word: str, step: Sequence[Move] = (), fraction: float | Sequence[float] = 0.0, *,
             ghost: bool = True, hops: bool = True) -> None:
        """Show ``word`` with the moves ``step`` done to ``fraction`` (one number or one
        per move) and highlight them; before they start, also where they go."""
        pts = np.asarray(interpolated_points(word, step, fraction) if step else arm_points(word), dtype=float)
        at_rest = np.all(np.asarray(fraction, dtype=float) == 0.0)
        self.arm_line.set_data(pts[:, 0], pts[:, 1])
        self.joints.set_data(pts[1:, 0], pts[1:, 1])
        moving = sorted(moving_links(step))
        self.moving.set_segments([pts[i - 1:i + 1] for i in moving])
        if ghost and step and at_rest:
            after = np.asarray(interpolated_points(word, step, 1.0))
            self.ghost.set_segments([after[i - 1:i + 1] for i in moving])
        else:
            self.ghost.set_segments([])
        # particles
        parts = particle_positions(word, step, fraction)
        if at_rest:  # a particle about to enter is not on the board yet
            parts = [q for q in parts if q.slot <= self.links]
        y = self.frame.board_y + 0.5
        n = len(parts)
        self.particles.set_offsets(np.array([(p.slot - 0.5, y) for p in parts]).reshape(n, 2))
        self.particles.set_widths(np.full(n, 0.78))
        self.particles.set_heights(np.full(n, 0.78))
        self.particles.set_angles(np.zeros(n))
        self.particles.set_facecolor([PARTICLE_COLORS.get(p.direction, ARM_COLOR) for p in parts])
        self.particles.set_edgecolor(["white"] * n)
        self.particles.stale = True
        for h in self.hops:
            h.remove()
        self.hops = []
        entering = [m for m in step if len(m.links) == 1 and m.from_dirs == "E"]
        k = len(entering) if at_rest else 0
        self.outside.set_offsets(np.array([(self.links + 0.5, y)] * k).reshape(k, 2))
        self.outside.set_widths(np.full(k, 0.78))
        self.outside.set_heights(np.full(k, 0.78))
        self.outside.set_angles(np.zeros(k))
        self.outside.stale = True
        if hops and at_rest:
            lw = max(0.6, min(1.5, self.ppu / 18))
            for m in step:
                src, dst = particle_hop(m, self.links)
                ya = y + 0.62  # just above the board, bending upwards
                arrow = self.ax.annotate(
                    "", xy=(dst - 0.5, ya), xytext=(src - 0.5, ya),
                    arrowprops=dict(arrowstyle="-|>", color=MOVE_COLOR, lw=lw, shrinkA=1, shrinkB=1,
                                    mutation_scale=max(4, min(10, self.ppu * 0.5)),
                                    connectionstyle="arc3,rad=0.55" if dst < src else "arc3,rad=-0.55"),
                    zorder=6)
                self.hops.append(arrow)


def plan_geometry(p: Plan) -> Geometry:
    """The arm geometry of ``p``; an :class:`InvalidInputError` for a plan of a model
    without one (a system)."""
    if p.geometry is None or Feature.GRID not in p.features:
        raise InvalidInputError(f"cannot draw a plan of {p.model_name!r}: it has no arm geometry to draw")
    return p.geometry


def plan_header(p: Plan) -> tuple[str, str]:
    x0, x1, y0, y1 = plan_geometry(p).extent
    line1 = (f"{p.model_name} arm, {p.size} links in a {y1 - y0} \u00d7 {x1 - x0} grid   \u2014   "
             f"metric: {p.metric}")
    line2 = (f"{ellipsize(vertical_text(p.start), 60)}  \u2192  {ellipsize(vertical_text(p.goal), 60)}:   "
             f"{p.num_moves} moves in {p.num_steps} steps, {p.duration:g} s")
    length = p.euclidean_length
    if length is not None:
        line2 += f";   geodesic length {length:.4g} (shown: the states of the normal cube path)"
    return line1, line2
