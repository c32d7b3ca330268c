"""The pyramid panel of a plan picture: a strip state's F-path in ``Pyr_n``.

Proposition ``prop:model2``: the strip arm ``SR_n`` is the positive arm in the pyramid
``Pyr_n``; a state unfolds to its F-path (:func:`~robot_pip_planner.paper.pyramid.unfold`),
drawn here as a polyline from the lower-left corner on the lattice of ``Pyr_n`` (row
``r`` spans ``[r, n - r] x [r, r + 1]``).

Examples
--------
>>> fpath_points("NEESE")
[(0, 0), (0, 1), (1, 1), (2, 1), (2, 2), (3, 2)]
>>> pyramid_rows(5)
[(0, 5), (1, 4), (2, 3)]
"""
from __future__ import annotations

from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.patches import Polygon

from ..paper.pyramid import unfold
from .style import ARM_COLOR, BORDER_COLOR, GRID_COLOR

__all__ = ["draw_pyramid", "fpath_points", "pyramid_height", "pyramid_rows"]


def pyramid_rows(n: int) -> list[tuple[int, int]]:
    """The x-span ``(r, n - r)`` of each row ``r`` of ``Pyr_n``, bottom up."""
    return [(r, n - r) for r in range((n + 1) // 2)]


def pyramid_height(n: int) -> int:
    """How many rows ``Pyr_n`` has (its height in lattice units)."""
    return len(pyramid_rows(n))


def fpath_points(word: str) -> list[tuple[int, int]]:
    """The lattice points of the F-path a strip state unfolds to, from ``(0, 0)``."""
    x = y = 0
    out = [(0, 0)]
    for d in unfold(word):
        x, y = (x + 1, y) if d == "E" else (x, y + 1)
        out.append((x, y))
    return out


def _outline(n: int) -> list[tuple[int, int]]:
    """The boundary of ``Pyr_n``, a staircase on both sides."""
    left, right = [], []
    for r, (a, b) in enumerate(pyramid_rows(n)):
        left += [(a, r), (a, r + 1)]
        right += [(b, r), (b, r + 1)]
    return left + right[::-1]


def draw_pyramid(ax: Axes, word: str, n: int, *, color: str = ARM_COLOR, lattice: bool = True,
                 ls: str = "-", legend: str | None = None) -> None:
    """Draw ``Pyr_n`` (with its lattice) and the F-path of ``word`` into ``ax``; the
    path is the line with gid ``"fpath"`` (in the legend as ``legend``, if given)."""
    rows = pyramid_rows(n)
    if lattice:
        ax.add_patch(Polygon(_outline(n), closed=True, fc="#f8f9fa", ec=BORDER_COLOR, lw=0.8))
        segs = [[(x, r), (x, r + 1)] for r, (a, b) in enumerate(rows) for x in range(a, b + 1)]
        segs += [[(a, r), (b, r)] for r, (a, b) in enumerate(rows)]
        ax.add_collection(LineCollection(segs, colors=GRID_COLOR, linewidths=0.5))
        ax.set_xlim(-0.4, n + 0.4)
        ax.set_ylim(-0.4, len(rows) + 0.4)
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()
    xs, ys = zip(*fpath_points(word), strict=True)
    ax.plot(xs, ys, color=color, lw=2.0, ls=ls, marker="o", ms=2.5, solid_joinstyle="round",
            gid="fpath", label=legend, zorder=3)
