"""Pictures of plans and PIPs: PNG (or SVG/PDF) figures and GIF animations.

Drawn with matplotlib on its Agg canvas (no display, no pyplot state), so it runs
headless anywhere; only this module needs matplotlib, and the command line imports
it only when ``--render`` is given.  The geometry comes from
:mod:`robot_pip_planner.geometry`, the same code as the RViz markers.

``render_plan(plan, "plan.png")``
    one panel per state of the plan: the grid, the arm as a thick line from the
    base (black square), the links that move in the next step in orange (dashed:
    where they go), and under the grid the particle view (slot ``a`` holds a
    particle when link ``a`` is vertical; arrows show the next step's hops).  Up to
    :data:`MAX_PANELS` panels and :data:`MAX_PANEL_LINKS` links; beyond that a
    compact view: start and goal arms and the particle board over time.
``render_plan(plan, "plan.gif")``
    an animation: the moves of a step run simultaneously and are drawn part-done
    (:func:`~robot_pip_planner.geometry.interpolated_points`), one step per
    ``plan.move_duration`` seconds.
``render_pip(arm, "pip.png", root=None, goal=None)``
    the Hasse diagram of the PIP (solid covers, dotted minimal inconsistent pairs),
    rerooted at ``root``; with ``goal``, the ideal ``B`` of the goal in the rerooted
    PIP is highlighted and layered by the steps of the normal cube path.

Examples
--------
>>> from robot_pip_planner.arms import make_arm
>>> from robot_pip_planner.planner import plan
>>> p = plan(make_arm("strip", 5), "home", "{1,4}")
>>> fig = plan_figure(p)
>>> len(fig.axes) == p.num_steps + 1
True
>>> len(gif_frames(p, fps=4)) == 1 + 4 * p.num_steps
True
"""
from __future__ import annotations

import bisect
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

try:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import EllipseCollection, LineCollection
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle
except ImportError as exc:  # pragma: no cover - matplotlib is in requirements.txt
    raise ImportError("drawing pictures needs matplotlib (pip install matplotlib)") from exc

from .arms import Arm
from .errors import InvalidInputError
from .geometry import arm_points, grid_extent, interpolated_points, moving_links, particle_positions
from .ideals import longest_chain_layers
from .moves import Move
from .paths import interval, normal_cube_path
from .planner import Plan

__all__ = [
    "render_plan",
    "render_pip",
    "plan_figure",
    "pip_figure",
    "gif_frames",
    "save_figure",
    "cli_render_plan",
    "cli_render_pip",
    "MAX_PANELS",
    "MAX_PANEL_LINKS",
    "FIGURE_FORMATS",
]

#: Plans with more states than this are drawn in the compact view.
MAX_PANELS = 21
#: Arms with more links than this are drawn in the compact view.
MAX_PANEL_LINKS = 30
#: Most frames of an animation (long plans get fewer frames per step).
MAX_GIF_FRAMES = 400
#: Most steps an animation shows.
MAX_GIF_STEPS = 2000
#: Most elements a Hasse diagram draws.
MAX_PIP_ELEMENTS = 20000
#: File name endings of still pictures (``.gif`` is the animation).
FIGURE_FORMATS = (".png", ".svg", ".pdf")

ARM_COLOR = "#1c3f8c"
MOVE_COLOR = "#f08c00"
GRID_COLOR = "#d5d9e0"
BORDER_COLOR = "#868e96"
PARTICLE_COLORS = {"N": "#1971c2", "S": "#c2255c"}
DO_COLOR = "#2f9e44"
UNDO_COLOR = "#9c36b5"
INCONSISTENT_COLOR = "#e03131"
FIG_MAX_WIDTH = 17.0  # inches
FIG_MAX_HEIGHT = 20.0


# ---------------------------------------------------------------- files
def _suffix(path: str | Path, allowed: Sequence[str]) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise InvalidInputError(
            f"cannot draw {str(path)!r}: the file name must end in {', '.join(allowed)}"
        )
    return suffix


def save_figure(fig: Figure, path: str | Path, dpi: float = 100) -> Path:
    """Write ``fig`` to ``path`` (format from its ending) at exactly its size x ``dpi``."""
    path = Path(path)
    _suffix(path, FIGURE_FORMATS)
    if path.parent and not path.parent.exists():
        raise InvalidInputError(f"cannot write {str(path)!r}: the folder {str(path.parent)!r} does not exist")
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi, facecolor="white")
    return path


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), facecolor="white")
    FigureCanvasAgg(fig)
    return fig


def _label(word: str) -> str:
    slots = [i for i, d in enumerate(word, 1) if d != "E"]
    return "{" + ",".join(map(str, slots)) + "}" if slots else "home {}"


def _short(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: max(1, limit - 1)] + "\u2026"


# ------------------------------------------------------------ one state
class _Frame(NamedTuple):
    """Where things go in a panel, in data units."""

    xmin: float
    xmax: float
    ymin: float
    ymax: float
    board_y: float  # bottom of the particle board
    top: float  # top of the grid


def _frame(extent: tuple[int, int, int, int]) -> _Frame:
    x0, x1, y0, y1 = extent
    board_y = y0 - 1.9
    return _Frame(x0 - 0.6, x1 + 1.4, board_y - 0.75, y1 + 0.35, board_y, y1)


def _points_per_unit(ax) -> float:
    fig = ax.figure
    width_in = ax.get_position().width * fig.get_figwidth()
    lo, hi = ax.get_xlim()
    return width_in * 72.0 / (hi - lo)


class _StateArtist:
    """Draws a state of an arm into an axes and can redraw it part-way through a step."""

    def __init__(self, ax, extent: tuple[int, int, int, int], links: int, *, slot_numbers: bool = True) -> None:
        self.ax = ax
        self.links = links
        self.frame = fr = _frame(extent)
        ax.set_xlim(fr.xmin, fr.xmax)
        ax.set_ylim(fr.ymin, fr.ymax)
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()
        ppu = _points_per_unit(ax)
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
        self.hops: list = []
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
        self.particles.set_facecolors([PARTICLE_COLORS.get(p.direction, ARM_COLOR) for p in parts])
        self.particles.set_edgecolors(["white"] * n)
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
                src, dst = _hop(m, self.links)
                ya = y + 0.62  # just above the board, bending upwards
                arrow = self.ax.annotate(
                    "", xy=(dst - 0.5, ya), xytext=(src - 0.5, ya),
                    arrowprops=dict(arrowstyle="-|>", color=MOVE_COLOR, lw=lw, shrinkA=1, shrinkB=1,
                                    mutation_scale=max(4, min(10, self.ppu * 0.5)),
                                    connectionstyle="arc3,rad=0.55" if dst < src else "arc3,rad=-0.55"),
                    zorder=6)
                self.hops.append(arrow)


def _hop(m: Move, n: int) -> tuple[int, int]:
    """The slots a move carries its particle from and to (``n + 1``: off the board)."""
    if len(m.links) == 1:
        return (n + 1, n) if m.from_dirs == "E" else (n, n + 1)
    i, j = m.links
    return (j, i) if m.from_dirs[0] == "E" else (i, j)


def _header(p: Plan) -> tuple[str, str]:
    x0, x1, y0, y1 = grid_extent(p.arm, p.links, p.width)
    line1 = (f"{p.arm} arm, {p.links} links in a {y1 - y0} \u00d7 {x1 - x0} grid   \u2014   "
             f"metric: {p.metric}")
    line2 = (f"{_short(_label(p.start), 60)}  \u2192  {_short(_label(p.goal), 60)}:   "
             f"{p.num_moves} moves in {p.num_steps} steps, {p.duration:g} s")
    length = getattr(p, "euclidean_length", None)
    if length is not None:
        line2 += f";   geodesic length {length:.4g} (shown: the states of the normal cube path)"
    return line1, line2


# -------------------------------------------------------------- plans
def plan_figure(p: Plan, *, compact: bool | None = None) -> Figure:
    """The picture of a plan: one panel (axes) per state, or the compact view (3 axes)
    when the plan has more than :data:`MAX_PANELS` states or the arm more than
    :data:`MAX_PANEL_LINKS` links (``compact`` forces either)."""
    if compact is None:
        compact = len(p.states) > MAX_PANELS or p.links > MAX_PANEL_LINKS
    return _compact_figure(p) if compact else _panels_figure(p)


def _tall(extent) -> bool:
    """Whether the grid is about as high as long (the quadrant) rather than a strip."""
    x0, x1, y0, y1 = extent
    return y1 - y0 > 2 and 2 * (y1 - y0) >= x1 - x0


def _panel_width(p: Plan, extent) -> tuple[float, float]:
    """Preferred and smallest panel width (inches)."""
    if _tall(extent):
        return min(4.2, max(2.4, 0.28 * p.links + 1.2)), 2.4
    return min(7.6, max(3.0, 0.32 * p.links + 1.0)), 3.0


def _panels_figure(p: Plan) -> Figure:
    extent = grid_extent(p.arm, p.links, p.width)
    fr = _frame(extent)
    panel_w, smallest = _panel_width(p, extent)
    title_h, gap_w, gap_h = 0.28, 0.22, 0.12
    margin, header_h, legend_h = 0.25, 0.62, 0.3
    count = len(p.states)
    while True:  # shrink the panels (down to ``smallest``) until the figure is at most 20 in high
        unit = panel_w / (fr.xmax - fr.xmin)
        panel_h = unit * (fr.ymax - fr.ymin)
        cols = max(1, min(count, int((FIG_MAX_WIDTH - 2 * margin + gap_w) // (panel_w + gap_w))))
        rows = math.ceil(count / cols)
        cols = math.ceil(count / rows)
        height = header_h + legend_h + rows * (panel_h + title_h) + (rows - 1) * gap_h + margin
        if height <= FIG_MAX_HEIGHT or panel_w <= smallest:
            break
        panel_w = max(smallest, panel_w * 0.94)
    width = 2 * margin + cols * panel_w + (cols - 1) * gap_w
    width = max(width, 6.0)
    fig = _new_figure(width, height)
    left0 = (width - (cols * panel_w + (cols - 1) * gap_w)) / 2
    line1, line2 = _header(p)
    fig.text(margin / width, 1 - 0.12 / height, line1, ha="left", va="top", fontsize=11, weight="bold")
    fig.text(margin / width, 1 - 0.38 / height, line2, ha="left", va="top", fontsize=9.5)
    _plan_legend(fig, margin / width, 1 - (header_h + 0.08) / height, p)
    label_chars = max(8, int(panel_w * 72 / 5.2) - 6)
    for k, word in enumerate(p.states):
        r, c = divmod(k, cols)
        left = left0 + c * (panel_w + gap_w)
        top = header_h + legend_h + r * (panel_h + title_h + gap_h) + title_h
        ax = fig.add_axes((left / width, 1 - (top + panel_h) / height, panel_w / width, panel_h / height))
        art = _StateArtist(ax, extent, p.links)
        step = p.steps[k] if k < len(p.steps) else ()
        art.draw(word, step)
        if k == 0:
            what = "start"
        elif k == len(p.states) - 1:
            what = "goal"
        else:
            what = f"after step {k}"
        nxt = f"   \u2192 {len(step)} move{'s' if len(step) != 1 else ''}" if step else ""
        ax.set_title(f"{k}: {what}  " + _short(_label(word), label_chars - len(what) - len(nxt)) + nxt,
                     fontsize=8, loc="left", pad=3)
    return fig


def _plan_legend(fig: Figure, x: float, y: float, p: Plan) -> None:
    handles = [
        Line2D([], [], color=ARM_COLOR, lw=4, label="arm (black square: base)"),
        Line2D([], [], color=MOVE_COLOR, lw=4, label="moves in the next step"),
        Line2D([], [], color=MOVE_COLOR, lw=1.2, ls=(0, (2, 1.5)), label="where they go"),
        Line2D([], [], ls="none", marker="o", ms=7, mfc=PARTICLE_COLORS["N"], mec="white",
               label="particle: link up (N)" if p.arm != "quadrant" else "particle: vertical link"),
    ]
    if p.arm != "quadrant":
        handles.append(Line2D([], [], ls="none", marker="o", ms=7, mfc=PARTICLE_COLORS["S"], mec="white",
                              label="particle: link down (S)"))
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(x, y),
               ncol=_legend_columns(handles, fig.get_figwidth() - 0.5, 8), frameon=False,
               fontsize=8, handlelength=2.0, columnspacing=1.4, borderaxespad=0, borderpad=0)


def _compact_figure(p: Plan) -> Figure:
    extent = grid_extent(p.arm, p.links, p.width)
    x0, x1, y0, y1 = extent
    square = _tall(extent)
    width = 14.0
    arm_h = 5.0 if square else 2.9  # side by side (square grids) or one above the other
    board_h = 5.5
    height = 0.95 + arm_h + 0.55 + board_h + 0.5
    fig = _new_figure(width, height)
    line1, line2 = _header(p)
    fig.text(0.25 / width, 1 - 0.12 / height, line1 + "   (compact view)", ha="left", va="top", fontsize=11,
             weight="bold")
    fig.text(0.25 / width, 1 - 0.4 / height, line2, ha="left", va="top", fontsize=9.5)
    top = 0.95
    for j, (word, name) in enumerate([(p.start, "start"), (p.goal, "goal")]):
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
        ax.plot(pts[:, 0], pts[:, 1], color=ARM_COLOR, lw=2 if p.links <= 200 else 1.2, solid_joinstyle="round")
        ax.plot([0], [0], marker="s", color="black", ms=5)
        ax.set_title(f"{name}: " + _short(_label(word), 120), fontsize=8.5, loc="left")
        ax.tick_params(labelsize=7)
        ax.xaxis.set_major_locator(_int_locator())
        ax.yaxis.set_major_locator(_int_locator())
        for s in ax.spines.values():
            s.set_visible(False)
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
              extent=(0.5, p.links + 0.5, len(states) - 0.5, -0.5))
    ax.set_xlabel("slot (= link from the base)", fontsize=8.5)
    ax.set_ylabel("state (0 = start, k = after step k)", fontsize=8.5)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(_int_locator())
    ax.yaxis.set_major_locator(_int_locator())
    extra = "" if stride == 1 else f", every {stride}th state"
    colours = "blue: link up, red: link down" if p.arm != "quadrant" else "blue: vertical link"
    ax.set_title(f"particles on the board over the plan (a row per state; {colours}{extra})",
                 fontsize=8.5, loc="left")
    return fig


# --------------------------------------------------------- animations
class GifFrame(NamedTuple):
    """One frame of an animation.

    ``step``: the piece of the motion shown (a step of the plan; for the ``euclidean``
    metric, the piece of the geodesic between two breakpoints, inside one cube);
    ``fraction``: how far into it; ``duration_ms``: how long the frame shows;
    ``time``: seconds into the motion.
    """

    step: int
    fraction: float
    duration_ms: int
    time: float = 0.0


def _durations(total_ms: float, count: int) -> list[int]:
    """``count`` frame times adding up to ``total_ms``: GIF frame times are multiples of
    10 ms, so the running time is rounded, not each frame."""
    ends = [int(round(total_ms * j / count, -1)) for j in range(count + 1)]
    return [max(10, b - a) for a, b in zip(ends, ends[1:])]


def gif_frames(p: Plan, *, fps: float = 10.0, max_frames: int = MAX_GIF_FRAMES,
               hold_ms: int = 800) -> list[GifFrame]:
    """The frames of the animation of ``p``: the start, then ``F`` frames per step
    (``F = round(fps * move_duration)``, fewer if the total would pass
    ``max_frames``), each step lasting ``move_duration``; the first frame is held
    ``hold_ms``, the last ``hold_ms + 400`` longer.

    For the ``euclidean`` metric the arm follows the geodesic at unit speed (no move
    runs faster than one per ``move_duration``): ``length * move_duration`` seconds in
    evenly spaced frames.
    """
    if _geodesic(p):
        return _geodesic_frames(p, fps=fps, max_frames=max_frames, hold_ms=hold_ms)
    k = len(p.steps)
    if k > MAX_GIF_STEPS:
        raise InvalidInputError(f"{k} steps are too many to animate (at most {MAX_GIF_STEPS}); draw a PNG instead")
    per = max(1, round(fps * p.move_duration))
    if k and k * per > max_frames:
        per = max(1, max_frames // k)
    durations = _durations(1000 * p.move_duration, per)
    frames = [GifFrame(0, 0.0, hold_ms, 0.0)]
    for s in range(k):
        for j in range(1, per + 1):
            frames.append(GifFrame(s, j / per, durations[j - 1], (s + j / per) * p.move_duration))
    if k:
        frames[-1] = frames[-1]._replace(duration_ms=frames[-1].duration_ms + hold_ms + 400)
    return frames


def _geodesic(p: Plan) -> bool:
    e = getattr(p, "euclidean", None)
    return e is not None and len(e.times) >= 2


def _geodesic_frames(p: Plan, *, fps: float, max_frames: int, hold_ms: int) -> list[GifFrame]:
    e = p.euclidean
    times = e.times
    total_s = e.length * p.move_duration
    count = max(1, min(max_frames, round(fps * total_s)))
    durations = _durations(1000 * total_s, count)
    frames = [GifFrame(0, 0.0, hold_ms, 0.0)]
    last = len(times) - 2
    for j in range(1, count + 1):
        tau = times[0] + (times[-1] - times[0]) * j / count
        k = min(last, max(0, bisect.bisect_right(times, tau) - 1))
        span = times[k + 1] - times[k]
        w = 1.0 if span <= 0 else min(1.0, max(0.0, (tau - times[k]) / span))
        frames.append(GifFrame(k, w, durations[j - 1], total_s * j / count))
    frames[-1] = frames[-1]._replace(duration_ms=frames[-1].duration_ms + hold_ms + 400)
    return frames


def _pose(p: Plan, fm: GifFrame) -> tuple[str, list[Move], list[float], str]:
    """The state, the moves under way with their fractions, and a caption for a frame."""
    if _geodesic(p):
        e = p.euclidean
        k, w = fm.step, fm.fraction
        tau = (1 - w) * e.times[k] + w * e.times[k + 1]

        def done(t: float) -> list[float]:  # every move runs evenly through [start, end]
            return [min(1.0, max(0.0, (t - a) / (b - a))) for a, b in zip(e.starts, e.ends)]

        under_way = [(m, f) for m, f, before in zip(e.moves, done(tau), done(e.times[k]))
                     if before < 1.0 and f > 0.0]
        if fm.time == 0.0:
            return p.start, [], [], f"geodesic of length {e.length:.4g}"
        if k == len(e.times) - 2 and w == 1.0:
            return p.goal, [], [], f"goal reached: geodesic of length {e.length:.4g}"
        n = len(under_way)
        return (e.base_states[k], [m for m, _ in under_way], [f for _, f in under_way],
                ("1 move under way" if n == 1 else f"{n} moves under way, each at its own pace")
                + f"   (geodesic, length {e.length:.4g})")
    if not p.steps:
        return p.states[0], [], [], "start = goal: nothing to do"
    step = list(p.steps[fm.step])
    if fm.fraction == 1.0 and fm.step == len(p.steps) - 1:
        what = "goal reached"
    else:
        what = f"step {fm.step + 1} of {len(p.steps)}: {len(step)} move{'s' if len(step) != 1 else ''} at once"
    return p.states[fm.step], step, [fm.fraction] * len(step), what


def _gif(p: Plan, path: Path, *, fps: float = 10.0, dpi: float = 80, max_frames: int = MAX_GIF_FRAMES) -> Path:
    from PIL import Image

    frames = gif_frames(p, fps=fps, max_frames=max_frames)
    extent = grid_extent(p.arm, p.links, p.width)
    fr = _frame(extent)
    square = _tall(extent)
    panel_w = min(8.0, max(4.5, 0.4 * p.links + 1.5)) if square else min(12.0, max(5.5, 0.45 * p.links + 1.0))
    unit = panel_w / (fr.xmax - fr.xmin)
    panel_h = unit * (fr.ymax - fr.ymin)
    head = 0.75
    width, height = panel_w + 0.4, panel_h + head + 0.2
    fig = _new_figure(width, height)
    line1, _ = _header(p)
    fig.text(0.2 / width, 1 - 0.08 / height, line1, ha="left", va="top", fontsize=9, weight="bold")
    status = fig.text(0.2 / width, 1 - 0.38 / height, "", ha="left", va="top", fontsize=8.5)
    ax = fig.add_axes((0.2 / width, 0.2 / height, panel_w / width, panel_h / height))
    art = _StateArtist(ax, extent, p.links)
    canvas = fig.canvas
    images = []
    for fm in frames:
        word, moves, fractions, caption = _pose(p, fm)
        art.draw(word, moves, fractions)
        status.set_text(f"t = {fm.time:5.2f} s   {caption}")
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3].copy()).convert("P", palette=Image.Palette.ADAPTIVE, colors=64))
    images[0].save(path, save_all=True, append_images=images[1:], duration=[f.duration_ms for f in frames],
                   loop=0, disposal=1)
    return path


# ----------------------------------------------------------------- PIPs
def _pip_positions(arm: Arm, pip, rank: dict[int, int]) -> dict[int, tuple[float, float]]:
    """``(x, y)``: ``y`` the rank; ``x`` the slot the element's move brings its particle
    to (arms with particle labels ``(k, t)``) or a barycentre ordering of each rank."""
    n = len(pip)
    pos: dict[int, tuple[float, float]] = {}
    if _particle_labels(pip):
        for i, (k, t) in enumerate(pip.label(i) for i in range(n)):
            pos[i] = (float(arm.links + 1 - t), float(rank[i]))
    else:
        layers: dict[int, list[int]] = {}
        for i in range(n):
            layers.setdefault(rank[i], []).append(i)
        for r in sorted(layers):
            elems = layers[r]
            if r:
                def bary(i: int) -> float:
                    low = [pos[j][0] for j in pip.lower_covers(i).tolist() if j in pos]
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


def _particle_labels(pip) -> bool:
    """Whether every element is labelled ``(k, t)``: particle ``k``'s ``t``-th move."""
    return all(isinstance(lab, tuple) and len(lab) == 2 and all(isinstance(v, (int, np.integer)) for v in lab)
               for lab in (pip.label(i) for i in range(len(pip))))


def _node_text(arm: Arm, pip, i: int) -> str:
    try:
        text = arm.element_name(i)
    except Exception:  # an arm without particle names
        text = str(pip.label(i))
    return _short(text.strip("()"), 7)


def _ranks(pip) -> dict[int, int]:
    layers = longest_chain_layers(range(len(pip)), lambda x: pip.lower_covers(x).tolist())
    return {x: r for r, layer in enumerate(layers) for x in layer}


def _curve(a, b, bend: float = 0.18, samples: int = 16) -> np.ndarray:
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = b - a
    ctrl = (a + b) / 2 + bend * np.array([-d[1], d[0]])
    t = np.linspace(0, 1, samples)[:, None]
    return (1 - t) ** 2 * a + 2 * (1 - t) * t * ctrl + t ** 2 * b


def pip_figure(arm: Arm, root: str | None = None, goal: str | None = None) -> Figure:
    """The Hasse diagram of the PIP of ``arm`` rooted at ``root`` (default: home), as
    one axes.  With ``goal`` the ideal ``B`` of the goal is highlighted (green: moves
    to do, purple: moves of the root undone) and the bands mark the steps of the
    normal cube path."""
    if len(arm.pip) > MAX_PIP_ELEMENTS:
        raise InvalidInputError(f"the PIP has {len(arm.pip)} elements; the diagram draws at most {MAX_PIP_ELEMENTS}")
    a = arm.parse_state(root) if root is not None else arm.home
    ia = arm.ideal(a)
    pip = arm.pip.reroot(ia) if ia else arm.pip
    rank = _ranks(pip)
    B: set[int] = set()
    steps: list[list[int]] = []
    b = None
    if goal is not None:
        b = arm.parse_state(goal)
        iv = interval(arm.pip, ia, arm.ideal(b))
        B = set(iv.elements)
        steps = normal_cube_path(iv)
        for s, layer in enumerate(steps):  # B is an ideal of P_a: its ranks are the steps
            for x in layer:
                assert rank[x] == s, (x, rank[x], s)
    pos = _pip_positions(arm, pip, rank)
    n = len(pip)
    xs = [xy[0] for xy in pos.values()] or [0.0]
    ys = [xy[1] for xy in pos.values()] or [0.0]
    xlo, xhi, ylo, yhi = min(xs) - 0.8, max(xs) + 0.8, min(ys) - 0.8, max(ys) + 0.8
    show_labels = n <= 400
    ux = 0.62 if show_labels else max(0.05, min(0.4, 14.0 / (xhi - xlo)))
    uy = 0.5 if show_labels else max(0.05, min(0.35, 12.0 / (yhi - ylo)))
    scale = min(1.0, 15.5 / ((xhi - xlo) * ux), 14.0 / ((yhi - ylo) * uy))
    ux, uy = ux * scale, uy * scale
    show_labels = show_labels and ux >= 0.38
    axis_w, axis_h = (xhi - xlo) * ux, (yhi - ylo) * uy
    left, bottom = 0.75, 0.55
    right = 0.25 if goal is None else 0.7
    top = 1.15 if b is None else 1.35
    width, height = max(axis_w + left + right, 7.5), axis_h + top + bottom
    fig = _new_figure(width, height)
    left = max(left, (width - axis_w - right + left) / 2)
    ax = fig.add_axes((left / width, bottom / height, axis_w / width, axis_h / height))
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ylo, yhi)
    for s in ax.spines.values():
        s.set_visible(False)
    ax.tick_params(labelsize=7, length=2)
    # title
    rooted = "home (all links E)" if not ia else _short(_label(a), 50)
    title = f"PIP of the {arm.name} arm, {arm.links} links, rooted at {rooted}"
    sub = (f"{n} elements, {len(pip.covers())} covers, {len(pip.minimal_inconsistent_pairs())} "
           "minimal inconsistent pairs")
    if b is not None:
        sub += (f"\nB = the ideal of the goal {_short(_label(b), 40)}: {len(B)} moves in {len(steps)} "
                f"step{'s' if len(steps) != 1 else ''} of the normal cube path")
    fig.text(0.2 / width, 1 - 0.12 / height, title, ha="left", va="top", fontsize=11, weight="bold")
    fig.text(0.2 / width, 1 - 0.4 / height, sub, ha="left", va="top", fontsize=8.5, linespacing=1.4)
    # step bands
    for s in range(len(steps)):
        ax.axhspan(s - 0.5, s + 0.5, color="#ebfbee" if s % 2 == 0 else "#d3f9d8", zorder=0, lw=0)
        ax.text(xhi + 0.05, s, f"step {s + 1}", fontsize=7, color=DO_COLOR, va="center", ha="left", zorder=1,
                clip_on=False)
    # covers
    cov = pip.covers()
    in_b = [(b is None or (u in B and v in B)) for u, v in cov]
    segs = [(pos[u], pos[v]) for u, v in cov]
    lw = 1.1 if show_labels else 0.5
    ax.add_collection(LineCollection([s for s, hit in zip(segs, in_b) if not hit], colors="#adb5bd",
                                     linewidths=lw, zorder=1, gid="covers-outside-B"))
    ax.add_collection(LineCollection([s for s, hit in zip(segs, in_b) if hit], colors="#343a40",
                                     linewidths=lw * (1.4 if b is not None else 1.0), zorder=1.5, gid="covers"))
    # minimal inconsistent pairs
    pairs = pip.minimal_inconsistent_pairs()
    curves = [_curve(pos[u], pos[v]) for u, v in pairs]
    ax.add_collection(LineCollection(curves, colors=INCONSISTENT_COLOR, linewidths=lw * 1.2,
                                     linestyles=(0, (1, 1.6)), zorder=1.2, gid="inconsistent"))
    # nodes
    undo = set(ia)
    face = []
    edge = []
    for i in range(n):
        if b is not None:
            face.append((UNDO_COLOR if i in undo else DO_COLOR) if i in B else "white")
            edge.append("#343a40" if i in B else UNDO_COLOR if i in undo else "#adb5bd")
        else:
            face.append("#f3d9fa" if i in undo else "white")
            edge.append(UNDO_COLOR if i in undo else "#343a40")
    pts = np.array([pos[i] for i in range(n)]).reshape(n, 2)
    size = (0.42 * min(ux, uy * 1.2) * 72) ** 2 if show_labels else max(2.0, (0.5 * min(ux, uy) * 72) ** 2)
    ax.scatter(pts[:, 0], pts[:, 1], s=size, c=face, edgecolors=edge, linewidths=0.9 if show_labels else 0.3,
               zorder=3, gid="elements")
    if show_labels:
        fs = max(5.0, min(7.0, ux * 11))
        for i in range(n):
            color = "white" if (b is not None and i in B) else "#212529"
            ax.text(pts[i, 0], pts[i, 1], _node_text(arm, pip, i), fontsize=fs, ha="center",
                    va="center", color=color, zorder=4)
    particles = _particle_labels(pip)
    ax.set_xlabel("slot the move brings its particle to (labels k,t: particle k's t-th move)" if particles
                  else "elements of each rank, ordered by their lower covers", fontsize=8)
    ax.set_ylabel("rank in the PIP" + (" = step of the normal cube path inside B" if b is not None else ""),
                  fontsize=8)
    if particles:
        step = 1 if arm.links <= 20 else 5 * math.ceil(arm.links / 100)
        ax.set_xticks([1] + list(range(step, arm.links + 1, step)) if step > 1 else list(range(1, arm.links + 1)))
    else:
        ax.set_xticks([])
    ax.yaxis.set_major_locator(_int_locator())
    # legend
    handles = [Line2D([], [], color="#343a40", lw=1.2, label="cover (lower < upper)")]
    if pairs:
        handles.append(Line2D([], [], color=INCONSISTENT_COLOR, lw=1.4, ls=(0, (1, 1.6)),
                              label="minimal inconsistent pair"))
    if b is not None:
        handles += [Patch(fc=DO_COLOR, ec="#343a40", label="in B: move to do"),
                    Patch(fc=UNDO_COLOR, ec="#343a40", label="in B: root's move undone"),
                    Patch(fc="white", ec="#adb5bd", label="not in B")]
        if undo - B:
            handles.append(Patch(fc="white", ec=UNDO_COLOR, label="root's move, kept"))
    elif ia:
        handles += [Patch(fc="#f3d9fa", ec=UNDO_COLOR, label="move of the root's ideal (undone going up)")]
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.2 / width, 1 - (top - 0.45) / height),
               ncol=_legend_columns(handles, width - 0.4, 7.5), frameon=False, fontsize=7.5, borderaxespad=0,
               borderpad=0, columnspacing=1.2)
    return fig


def _legend_columns(handles, width_in: float, fontsize: float) -> int:
    """As many columns as fit in ``width_in`` (a rough estimate of the text widths)."""
    item = [0.55 + len(h.get_label()) * fontsize * 0.55 / 72 for h in handles]
    for rows in range(1, len(handles) + 1):
        cols = math.ceil(len(handles) / rows)
        widest = sum(max(item[c::cols]) for c in range(cols))
        if widest <= width_in:
            return cols
    return 1


def _int_locator():
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(integer=True, nbins=12)


# ------------------------------------------------------------ entry points
def render_plan(plan: Plan, path: str | Path, *, dpi: float | None = None, fps: float = 10.0,
                compact: bool | None = None) -> Path:
    """Draw ``plan`` into ``path``: a picture (``.png``, ``.svg``, ``.pdf``) or an
    animation (``.gif``).  Returns the path written."""
    path = Path(path)
    suffix = _suffix(path, FIGURE_FORMATS + (".gif",))
    if path.parent and not path.parent.exists():
        raise InvalidInputError(f"cannot write {str(path)!r}: the folder {str(path.parent)!r} does not exist")
    if suffix == ".gif":
        return _gif(plan, path, fps=fps, dpi=80 if dpi is None else dpi)
    return save_figure(plan_figure(plan, compact=compact), path, dpi=100 if dpi is None else dpi)


def render_pip(arm: Arm, path: str | Path, *, root: str | None = None, goal: str | None = None,
               dpi: float = 100) -> Path:
    """Draw the Hasse diagram of ``arm``'s PIP (see :func:`pip_figure`) into ``path``."""
    _suffix(path, FIGURE_FORMATS)
    return save_figure(pip_figure(arm, root, goal), path, dpi=dpi)


def _cannot_write(path: str, exc: OSError) -> InvalidInputError:
    return InvalidInputError(f"cannot write {path!r}: {exc.strerror or exc}")


def cli_render_plan(plan: Plan, path: str) -> None:
    """``plan --render FILE``: draw and say where (on stderr, so JSON output stays clean)."""
    try:
        out = render_plan(plan, path)
    except OSError as exc:
        raise _cannot_write(path, exc) from exc
    print(f"wrote {out}", file=sys.stderr)


def cli_render_pip(arm: Arm, root: str | None, goal: str | None, path: str | None) -> None:
    """``pip --render FILE [--goal G]``: draw and say where."""
    if path is None:
        raise InvalidInputError("--goal only changes the picture: give --render FILE with it")
    try:
        out = render_pip(arm, path, root=root, goal=goal)
    except OSError as exc:
        raise _cannot_write(path, exc) from exc
    print(f"wrote {out}", file=sys.stderr)
