"""GIF animations of plans: the moves of a step slide together, one step per move
duration (for the ``euclidean`` metric, the pieces of the geodesic).

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.planner import plan
>>> p = plan(make_arm("strip", 5), "home", "{1,4}")
>>> len(gif_frames(p, fps=4)) == 1 + 4 * p.num_steps
True
"""
from __future__ import annotations

import bisect
import itertools
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple, Protocol

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

from ..errors import InvalidInputError
from ..models.base import Move
from ..planning.euclidean import EuclideanPath
from ..planning.planner import Plan
from .artist import StateArtist, panel_frame, plan_geometry, plan_header
from .style import MAX_GIF_FRAMES, MAX_GIF_STEPS, is_tall, new_figure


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


class _PixelCanvas(Protocol):
    """What an animation reads of its canvas (matplotlib's Agg canvas, whose methods are
    not annotated): drawing the figure and the RGBA pixels drawn."""

    def draw(self) -> None: ...

    def buffer_rgba(self) -> memoryview: ...


def _durations(total_ms: float, count: int) -> list[int]:
    """``count`` frame times adding up to ``total_ms``: GIF frame times are multiples of
    10 ms, so the running time is rounded, not each frame."""
    ends = [int(round(total_ms * j / count, -1)) for j in range(count + 1)]
    return [max(10, b - a) for a, b in itertools.pairwise(ends)]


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
    e = _geodesic(p)
    if e is not None:
        return _geodesic_frames(p, e, fps=fps, max_frames=max_frames, hold_ms=hold_ms)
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


def _geodesic(p: Plan) -> EuclideanPath | None:
    """The geodesic the animation of ``p`` follows, if any (a path of at least one piece)."""
    e = p.euclidean
    return e if e is not None and len(e.times) >= 2 else None


def _geodesic_frames(p: Plan, e: EuclideanPath, *, fps: float, max_frames: int, hold_ms: int) -> list[GifFrame]:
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
    e = _geodesic(p)
    if e is not None:
        k, w = fm.step, fm.fraction
        tau = (1 - w) * e.times[k] + w * e.times[k + 1]
        under_way = [(m, f) for m, f, before in zip(e.moves, e.progress_at(tau), e.progress(k), strict=True)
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


def write_gif(p: Plan, path: Path, *, fps: float = 10.0, dpi: float = 80, max_frames: int = MAX_GIF_FRAMES,
              on_frame: Callable[[int, int], None] | None = None) -> Path:
    """Animate ``p`` into ``path`` (``on_frame(frames drawn, frames)`` after each frame)."""
    from PIL import Image

    frames = gif_frames(p, fps=fps, max_frames=max_frames)
    extent = plan_geometry(p).extent
    fr = panel_frame(extent)
    square = is_tall(extent)
    panel_w = min(8.0, max(4.5, 0.4 * p.size + 1.5)) if square else min(12.0, max(5.5, 0.45 * p.size + 1.0))
    unit = panel_w / (fr.xmax - fr.xmin)
    panel_h = unit * (fr.ymax - fr.ymin)
    head = 0.75
    width, height = panel_w + 0.4, panel_h + head + 0.2
    fig = new_figure(width, height)
    fig.set_dpi(dpi)
    line1, _ = plan_header(p)
    fig.text(0.2 / width, 1 - 0.08 / height, line1, ha="left", va="top", fontsize=9, weight="bold")
    status = fig.text(0.2 / width, 1 - 0.38 / height, "", ha="left", va="top", fontsize=8.5)
    ax = fig.add_axes((0.2 / width, 0.2 / height, panel_w / width, panel_h / height))
    art = StateArtist(ax, extent, p.size)
    canvas: _PixelCanvas = FigureCanvasAgg(fig)
    images = []
    for count, fm in enumerate(frames, 1):
        word, moves, fractions, caption = _pose(p, fm)
        art.draw(word, moves, fractions)
        status.set_text(f"t = {fm.time:5.2f} s   {caption}")
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3].copy()).convert("P", palette=Image.Palette.ADAPTIVE, colors=64))
        if on_frame is not None:
            on_frame(count, len(frames))
    images[0].save(path, save_all=True, append_images=images[1:], duration=[f.duration_ms for f in frames],
                   loop=0, disposal=1)
    return path
