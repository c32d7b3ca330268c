"""A Gantt chart of a least-time schedule (:class:`~robot_pip_planner.planning.timed.TimedPlan`).

The top axes shows the moves as bars over time, on the rows of the links they turn (an
arm: a corner switch spans its two links, an end flip the last one) or, for a model
without links (a PIP file, a system), one row per element of ``B`` in order of start;
the critical chain is orange, linked by dotted lines from each of its moves to the next.
The bottom axes shows the same plan executed step by step (the normal cube path, each
step as long as its slowest move), and both mark the least time and the step-by-step
time.  Up to :data:`MAX_GANTT_BARS` moves and :data:`MAX_GANTT_ROWS` rows each move is
a bar; beyond that the *compact view* draws, per row and per slice of time, the fraction
of the time the row is busy (:data:`COMPACT_COLUMNS` slices, at most
:data:`COMPACT_ROWS` rows: more are pooled), with the critical chain drawn over it.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.duration_forms import parse_durations
>>> from robot_pip_planner.planning.timed import plan_least_time
>>> tp = plan_least_time(make_arm("strip", 9), "home", "{1,4,7,9}", parse_durations("linear:2..1"))
>>> fig = schedule_figure(tp)
>>> [ax.get_gid() for ax in fig.axes]
['gantt', 'steps']
>>> busy = busy_fractions(gantt_rows(tp), tp.schedule, columns=13)
>>> busy.shape, float(busy.max()) <= 1.0
((9, 13), True)
"""
from __future__ import annotations

import os
from itertools import pairwise
from pathlib import Path
from typing import NamedTuple

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from ..models.moves import MoveArrays
from ..outputs import write_new_file
from ..planning.schedule import Schedule
from ..planning.timed import TimedPlan
from .style import (
    ARM_COLOR,
    BORDER_COLOR,
    DO_COLOR,
    FIGURE_FORMATS,
    MOVE_COLOR,
    UNDO_COLOR,
    check_suffix,
    ellipsize,
    new_figure,
    save_figure,
)

__all__ = ["COMPACT_COLUMNS", "COMPACT_ROWS", "MAX_GANTT_BARS", "MAX_GANTT_ROWS", "GanttRows", "busy_fractions",
           "gantt_rows", "render_schedule", "schedule_figure"]

#: Most moves drawn as bars, one each; more are drawn in the compact view.
MAX_GANTT_BARS = 1500
#: Most rows (links, elements) drawn with bars; more are drawn in the compact view.
MAX_GANTT_ROWS = 60
#: Slices of time of the compact view.
COMPACT_COLUMNS = 1200
#: Most rows of the compact view; more rows are pooled (their busy times averaged).
COMPACT_ROWS = 1000
#: Moves up to which each bar carries its letters (when it is wide enough).
LABELLED_BARS = 60

FLIP_COLOR = "#3bc9db"
CRITICAL_COLOR = MOVE_COLOR


class GanttRows(NamedTuple):
    """Where each move of a schedule goes: rows ``first[p] .. first[p] + span[p] - 1``
    (positions of ``B``), and the rows' labels (row 0 on top)."""

    first: np.ndarray
    span: np.ndarray
    labels: list[str]
    #: What a row is: ``link`` or ``element``.
    noun: str
    #: Per position: the kind of move, 0 or 1, named by ``kinds``.
    kind: np.ndarray
    kinds: tuple[str, str]


def gantt_rows(tp: TimedPlan) -> GanttRows:
    """An arm's rows are its links (link 1, at the base, on top); other models get a row per
    element of ``B``, in order of start."""
    if isinstance(tp.moves, MoveArrays):
        n = tp.model.size
        labels = [f"{i}" for i in range(1, n + 1)]
        labels[0] += " (base)"
        return GanttRows(tp.moves.link - 1, tp.moves.nl.astype(np.int64), labels, "link",
                         (tp.moves.nl == 1).astype(np.int8), ("corner switch", "end flip"))
    order = tp.schedule.by_start()
    first = np.empty(len(order), dtype=np.int64)
    first[order] = np.arange(len(order))
    el = tp.interval.elements
    names = [ellipsize(tp.model.element_name(el[p]), 24) for p in order.tolist()]
    return GanttRows(first, np.ones(len(order), dtype=np.int64), names, "element",
                     tp.interval.undo_mask.astype(np.int8), ("added", "removed"))


def busy_fractions(rows: GanttRows, s: Schedule, *, columns: int = COMPACT_COLUMNS,
                   max_rows: int = COMPACT_ROWS) -> np.ndarray:
    """``out[r, c]``: the fraction of the ``c``-th of ``columns`` equal slices of
    ``[0, length]`` during which row ``r`` is busy (rows pooled into at most
    ``max_rows``).  Moves on one row never overlap, so a fraction is at most 1."""
    partial = np.zeros((len(rows.labels), columns + 1))
    marks = np.zeros_like(partial)  # +1 / -1 where a run of whole slices starts / ends
    if s.num_moves and s.length > 0:
        a, b = s.starts * (columns / s.length), s.ends * (columns / s.length)
        ia, ib = np.minimum(a.astype(np.int64), columns - 1), np.minimum(b.astype(np.int64), columns - 1)
        for k in range(int(rows.span.max())):  # a move on two rows counts on each
            on = rows.span > k
            r, ra, rb, fa, fb = rows.first[on] + k, ia[on], ib[on], a[on], b[on]
            same = ra == rb
            np.add.at(partial, (r[same], ra[same]), fb[same] - fa[same])
            d = ~same
            np.add.at(partial, (r[d], ra[d]), ra[d] + 1 - fa[d])
            np.add.at(partial, (r[d], rb[d]), fb[d] - rb[d])
            np.add.at(marks, (r[d], ra[d] + 1), 1.0)
            np.add.at(marks, (r[d], rb[d]), -1.0)
    busy = np.clip(partial + np.cumsum(marks, axis=1), 0.0, 1.0)[:, :columns]
    return _pooled(busy, max_rows)


def _pooled(busy: np.ndarray, max_rows: int) -> np.ndarray:
    if len(busy) <= max_rows:
        return busy
    groups = np.arange(len(busy)) * max_rows // len(busy)
    counts = np.bincount(groups, minlength=max_rows)[:, None]
    pooled: np.ndarray = np.zeros((max_rows, busy.shape[1]))
    np.add.at(pooled, groups, busy)
    out: np.ndarray = pooled / counts
    return out


# ------------------------------------------------------------- the chart
def _bars(ax: Axes, rows: GanttRows, tp: TimedPlan, horizon: float) -> None:
    s = tp.schedule
    colors = np.array([ARM_COLOR if rows.noun == "link" else DO_COLOR, FLIP_COLOR if rows.noun == "link" else UNDO_COLOR])
    faces = colors[rows.kind]
    faces[s.critical] = CRITICAL_COLOR
    boxes = [Rectangle((float(s.starts[p]), float(rows.first[p]) + 0.12), float(s.durations[p]), float(rows.span[p]) - 0.24)
             for p in range(s.num_moves)]
    ax.add_collection(PatchCollection(boxes, facecolors=faces.tolist(), edgecolors="white", linewidths=0.5, gid="bars"))
    if s.num_moves > LABELLED_BARS or rows.noun != "link":
        return
    for p in range(s.num_moves):
        if s.durations[p] >= horizon / 25:
            m = tp.move(p)
            ax.text(float(s.starts[p] + s.durations[p] / 2), float(rows.first[p] + rows.span[p] / 2),
                    f"{m.from_dirs}\u2192{m.to_dirs}", ha="center", va="center", fontsize=6.5, color="white")


def _compact(ax: Axes, rows: GanttRows, s: Schedule) -> float:
    """The busy fractions as an image; returns the height of a row in the image."""
    busy = busy_fractions(rows, s, columns=COMPACT_COLUMNS, max_rows=COMPACT_ROWS)
    ax.imshow(busy, aspect="auto", cmap="Blues", vmin=0.0, vmax=1.0, interpolation="nearest",
              extent=(0.0, max(s.length, 1e-300), len(busy), 0.0), gid="busy")
    return len(busy) / len(rows.labels)


def _critical(ax: Axes, rows: GanttRows, s: Schedule, scale: float, *, compact: bool) -> None:
    """Dotted links from each move of the critical chain to the next; in the compact view
    the chain's moves as orange strokes too."""
    chain = s.critical_chain.tolist()
    mid = (rows.first + rows.span / 2) * scale
    links = [[(float(s.ends[x]), float(mid[x])), (float(s.starts[y]), float(mid[y]))] for x, y in pairwise(chain)]
    ax.add_collection(LineCollection(links, colors=CRITICAL_COLOR, linewidths=1.0, linestyles=(0, (1, 1.5)),
                                     gid="critical"))
    if compact:
        strokes = [[(float(s.starts[x]), float(mid[x])), (float(s.ends[x]), float(mid[x]))] for x in chain]
        ax.add_collection(LineCollection(strokes, colors=CRITICAL_COLOR, linewidths=2.2, gid="critical_moves"))


def _steps(ax: Axes, s: Schedule) -> None:
    """The normal cube path step by step: step ``k`` from the end of step ``k-1``, as long as its slowest move."""
    ends = np.cumsum(s.step_seconds)
    spans = list(zip((ends - s.step_seconds).tolist(), s.step_seconds.tolist(), strict=True))
    colors = ["#adb5bd" if k % 2 else "#ced4da" for k in range(len(spans))]
    ax.broken_barh(spans, (0.15, 0.7), facecolors=colors, edgecolors="white", linewidth=0.4, gid="step_bars")
    if len(spans) <= 30:
        for k, (x, w) in enumerate(spans, 1):
            ax.text(x + w / 2, 0.5, str(k), ha="center", va="center", fontsize=6.5, color="#343a40")
    ax.set_ylim(0, 1)
    ax.set_yticks([0.5], ["step by step"])
    ax.set_xlabel("seconds")


def _row_ticks(ax: Axes, rows: GanttRows, scale: float) -> None:
    n = len(rows.labels)
    shown = range(n) if n <= MAX_GANTT_ROWS else sorted({0, n - 1, *range(0, n, max(1, n // 10))})
    ax.set_yticks([(r + 0.5) * scale for r in shown], [rows.labels[r] for r in shown], fontsize=7)
    ax.set_ylabel(rows.noun + "s")


def schedule_figure(tp: TimedPlan, *, compact: bool | None = None) -> Figure:
    """The Gantt chart of ``tp`` (module docstring); ``compact`` forces either view."""
    rows, s = gantt_rows(tp), tp.schedule
    if compact is None:
        compact = s.num_moves > MAX_GANTT_BARS or len(rows.labels) > MAX_GANTT_ROWS
    chart_h = 4.8 if compact else min(14.0, max(1.2, 0.24 * len(rows.labels)))
    width, height = 11.0, chart_h + 2.35
    fig = new_figure(width, height)
    ax = fig.add_axes((1.2 / width, 1.35 / height, 9.5 / width, chart_h / height), gid="gantt")
    low = fig.add_axes((1.2 / width, 0.45 / height, 9.5 / width, 0.35 / height), sharex=ax, gid="steps")
    horizon = max(s.step_by_step_time, s.length) or 1.0
    scale = _compact(ax, rows, s) if compact else 1.0
    if not compact:
        _bars(ax, rows, tp, horizon)
    _critical(ax, rows, s, scale, compact=compact)
    _steps(low, s)
    ax.set_xlim(0, horizon * 1.02)
    ax.set_ylim(len(rows.labels) * scale, 0)
    _row_ticks(ax, rows, scale)
    ax.tick_params(labelbottom=False)
    for a in (ax, low):
        a.axvline(s.length, color=CRITICAL_COLOR, lw=1.0, ls="--")
        a.axvline(s.step_by_step_time, color=BORDER_COLOR, lw=1.0, ls="--")
    _header(fig, tp, rows, compact, height)
    return fig


def _header(fig: Figure, tp: TimedPlan, rows: GanttRows, compact: bool, height: float) -> None:
    describe = tp.model.describe_state
    fig.text(1.2 / 11, 1 - 0.12 / height, f"{ellipsize(tp.title, 60)}:  {ellipsize(describe(tp.start), 40)}  \u2192  "
             f"{ellipsize(describe(tp.goal), 40)};  durations {ellipsize(str(tp.durations), 50)}",
             ha="left", va="top", fontsize=9.5, weight="bold")
    fig.text(1.2 / 11, 1 - 0.42 / height, tp.summary_lines()[0].replace("moves)", "moves, orange)"),
             ha="left", va="top", fontsize=8.5)
    view = ("compact view: shade = share of the time a row is busy" if compact else
            f"one bar per move on the {rows.noun}s it changes")
    handles: list[Artist] = [Patch(color=CRITICAL_COLOR, label="critical chain")]
    if not compact:
        colors = (ARM_COLOR, FLIP_COLOR) if rows.noun == "link" else (DO_COLOR, UNDO_COLOR)
        handles += [Patch(color=c, label=k) for c, k in zip(colors, rows.kinds, strict=True)]
    handles += [Line2D([], [], color=CRITICAL_COLOR, ls="--", lw=1.0, label="least time"),
                Line2D([], [], color=BORDER_COLOR, ls="--", lw=1.0, label="step by step")]
    fig.legend(handles=handles, loc="upper right", fontsize=7.5, ncols=len(handles), frameon=False,
               bbox_to_anchor=(1 - 0.3 / 11, 1 - 0.62 / height), title=view, title_fontsize=7.5)


def render_schedule(tp: TimedPlan, path: str | os.PathLike[str], *, force: bool = False, dpi: float = 100,
                    compact: bool | None = None) -> Path:
    """Draw the Gantt chart of ``tp`` into ``path`` (``.png``, ``.svg``, ``.pdf``) through
    :func:`~robot_pip_planner.outputs.write_new_file`: an existing file is replaced only
    with ``force``, never through a symlink."""
    check_suffix(os.fspath(path), FIGURE_FORMATS)
    fig = schedule_figure(tp, compact=compact)
    return write_new_file(path, lambda tmp: save_figure(fig, tmp, dpi=dpi), force=force)
