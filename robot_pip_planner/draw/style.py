"""Colours, sizes and limits of the pictures, and writing figures to files.

Examples
--------
>>> vertical_text("ENEEN"), ellipsize("abcdef", 4)
('{2,5}', 'abc\u2026')
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from ..errors import InvalidInputError
from ..models.base import format_vertical, vertical_positions

try:
    from matplotlib.artist import Artist
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
except ImportError as exc:  # pragma: no cover - matplotlib is in requirements.txt
    raise ImportError("drawing pictures needs matplotlib (pip install matplotlib)") from exc

__all__ = ["FIGURE_FORMATS", "MAX_PANELS", "MAX_PANEL_LINKS", "save_figure"]

#: Plans with more states than this are drawn in the compact view.
MAX_PANELS = 21
#: Arms with more links than this are drawn in the compact view.
MAX_PANEL_LINKS = 30
#: Most frames of an animation (long plans get fewer frames per step).
MAX_GIF_FRAMES = 400
#: Most steps an animation shows.
MAX_GIF_STEPS = 2000
#: Most elements a Hasse diagram draws.
MAX_DIAGRAM_ELEMENTS = 20000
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

#: The grid of an arm, ``(xmin, xmax, ymin, ymax)`` (:attr:`Geometry.extent
#: <robot_pip_planner.models.base.Geometry.extent>`).
Extent = tuple[int, int, int, int]


# ---------------------------------------------------------------- files
def check_suffix(path: str | Path, allowed: Sequence[str]) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise InvalidInputError(
            f"cannot draw {str(path)!r}: the file name must end in {', '.join(allowed)}"
        )
    return suffix


def save_figure(fig: Figure, path: str | Path, dpi: float = 100) -> Path:
    """Write ``fig`` to ``path`` (format from its ending) at exactly its size x ``dpi``."""
    path = Path(path)
    check_suffix(path, FIGURE_FORMATS)
    if path.parent and not path.parent.exists():
        raise InvalidInputError(f"cannot write {str(path)!r}: the folder {str(path.parent)!r} does not exist")
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi, facecolor="white")
    return path


def new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), facecolor="white")
    FigureCanvasAgg(fig)
    return fig


def vertical_text(word: str) -> str:
    """The vertical set of an arm's state, ``home {}`` for the horizontal arm."""
    slots = vertical_positions(word)
    return format_vertical(slots) if slots else "home {}"


def ellipsize(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: max(1, limit - 1)] + "\u2026"


def is_tall(extent: Extent) -> bool:
    """Whether the grid is about as high as long (the quadrant) rather than a strip."""
    x0, x1, y0, y1 = extent
    return y1 - y0 > 2 and 2 * (y1 - y0) >= x1 - x0


def legend_columns(handles: Sequence[Artist], width_in: float, fontsize: float) -> int:
    """As many columns as fit in ``width_in`` (a rough estimate of the text widths)."""
    item = [0.55 + len(str(h.get_label())) * fontsize * 0.55 / 72 for h in handles]
    for rows in range(1, len(handles) + 1):
        cols = math.ceil(len(handles) / rows)
        widest = sum(max(item[c::cols]) for c in range(cols))
        if widest <= width_in:
            return cols
    return 1


def int_locator() -> MaxNLocator:
    """Ticks at integers only (at most 12 intervals)."""
    return MaxNLocator(integer=True, nbins=12)

