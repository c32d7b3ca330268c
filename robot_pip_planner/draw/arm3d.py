"""The arm in space, drawn in 3D: every link as its robot model's box at the pose of the
motion model (:mod:`robot_pip_planner.models.motion`), the joints, the grid, the walls
and the arm's shadow on the plane, at rest or part-way through moves.

``pose_figure(word, geometry, moves, fraction)`` draws one pose into a figure;
``render_pose(path, ...)`` writes it to a picture (``.png``, ``.svg``, ``.pdf``).  The
links the moves turn are drawn in the colour of moving links, the others in the arm's.

Examples
--------
>>> from robot_pip_planner.models.base import Move
>>> from robot_pip_planner.models.geometry import ArmGeometry
>>> fig = pose_figure("EEN", ArmGeometry(3, 1), [Move((2, 3), "EN", "NE")], 0.5)
>>> len(fig.axes), len(link_boxes("EEN", [Move((2, 3), "EN", "NE")], 0.5))
(1, 3)
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import cast

import numpy as np
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
from mpl_toolkits.mplot3d.axes3d import Axes3D

from ..models.base import Geometry
from ..models.geometry import LINK_WIDTH, WALL_HEIGHT, MoveLike, grid_lines, grid_walls, moving_links
from ..models.motion import arm_pose
from .style import ARM_COLOR, BORDER_COLOR, FIGURE_FORMATS, GRID_COLOR, MOVE_COLOR, check_suffix, new_figure, save_figure

__all__ = ["WALL_COLOR", "box_corners", "link_boxes", "pose_figure", "render_pose"]

#: The walls' colour (drawn translucent).
WALL_COLOR = "#a08060"

#: The corners of a unit cube centred at the origin, and its six faces (corner indices).
_SIGNS = np.array([(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
_FACES = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]


def box_corners(centre: np.ndarray, axes: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The 8 corners of the box at ``centre`` with ``axes`` (its columns) and ``half`` sizes."""
    corners: np.ndarray = centre + (_SIGNS * half) @ axes.T
    return corners


def _faces(corners: np.ndarray) -> list[np.ndarray]:
    return [corners[list(face)] for face in _FACES]


def link_boxes(word: str, moves: Sequence[MoveLike] = (), fraction: float | Sequence[float] = 0.0) -> list[np.ndarray]:
    """The 8 corners (grid units) of every link's box: a link long, :data:`LINK_WIDTH`
    thick, along the link from its joint (the robot model's collision box)."""
    pose = arm_pose(word, moves, fraction)
    half = np.array([0.5, LINK_WIDTH / 2, LINK_WIDTH / 2])
    return [box_corners(pose.points[i] + frame[:, 0] * 0.5, frame, half) for i, frame in enumerate(pose.frames)]


def pose_figure(word: str, geometry: Geometry, moves: Sequence[MoveLike] = (), fraction: float | Sequence[float] = 0.0,
                *, title: str | None = None, size: tuple[float, float] = (7.0, 5.0)) -> Figure:
    """A figure of the arm ``word`` of ``geometry`` with ``moves`` done to ``fraction``."""
    pose = arm_pose(word, moves, fraction)
    fig = new_figure(*size)
    ax = cast(Axes3D, fig.add_axes((0.0, 0.0, 1.0, 0.9 if title else 1.0), projection="3d"))
    moving = moving_links(moves)
    for i, corners in enumerate(link_boxes(word, moves, fraction)):
        colour = MOVE_COLOR if i + 1 in moving else ARM_COLOR
        ax.add_collection3d(Poly3DCollection(_faces(corners), facecolors=colour, edgecolors="black", linewidths=0.3))
    ax.scatter(*pose.points[:-1].T, color="black", s=12, depthshade=False)
    ax.plot(pose.points[:, 0], pose.points[:, 1], np.zeros(len(pose.points)), color=BORDER_COLOR,
            linestyle="--", linewidth=1.0)
    lines = [[(x0, y0, 0.0), (x1, y1, 0.0)] for (x0, y0), (x1, y1) in grid_lines(geometry.extent)]
    ax.add_collection3d(Line3DCollection(lines, colors=GRID_COLOR, linewidths=0.6))
    for wall in grid_walls(geometry.extent):
        (cx, cy), (sx, sy) = wall.centre, wall.size
        corners = box_corners(np.array([cx, cy, 0.0]), np.eye(3), np.array([sx / 2, sy / 2, WALL_HEIGHT]))
        ax.add_collection3d(Poly3DCollection(_faces(corners), facecolors=WALL_COLOR, alpha=0.1, edgecolors="none"))
    _frame_axes(ax, geometry.extent, float(pose.points[:, 2].max()))
    if title:
        fig.suptitle(title, fontsize=10, y=0.97)
    return fig


def _frame_axes(ax: Axes3D, extent: tuple[int, int, int, int], top: float) -> None:
    """Equal units on the three axes around the grid, seen from the front and above,
    without the axes' panes (the grid and the walls show the frame)."""
    x0, x1, y0, y1 = extent
    z1 = max(top + 0.1, WALL_HEIGHT)
    ax.set_xlim(x0 - 0.3, x1 + 0.3)
    ax.set_ylim(y0 - 0.3, y1 + 0.3)
    ax.set_zlim(-WALL_HEIGHT, z1)
    ax.set_box_aspect((x1 - x0 + 0.6, y1 - y0 + 0.6, z1 + WALL_HEIGHT), zoom=0.95)
    ax.view_init(elev=30, azim=-70)
    ax.set_axis_off()


def render_pose(path: str | Path, word: str, geometry: Geometry, moves: Sequence[MoveLike] = (),
                fraction: float | Sequence[float] = 0.0, *, title: str | None = None, dpi: float = 100) -> Path:
    """Draw :func:`pose_figure` into ``path`` (``.png``, ``.svg`` or ``.pdf``)."""
    check_suffix(path, FIGURE_FORMATS)
    return save_figure(pose_figure(word, geometry, moves, fraction, title=title), path, dpi=dpi)
