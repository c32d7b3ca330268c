"""RViz markers of an arm: its links as a line strip, its joints, the grid it lives in
and the walls around it.

The geometry is :mod:`robot_pip_planner.models.geometry`'s (the pictures and the URDF robot
model, :mod:`robot_pip_planner.models.urdf`, use the same code and sizes): the base sits at the
origin of ``frame_id``, the lower-left corner of the grid; a link facing E goes +x, N +y,
S -y, one unit (``scale`` metres, :data:`~robot_pip_planner.models.geometry.UNIT` by default)
each.  Partly done moves (``moves`` with their ``fraction``) draw the arm between two
states.

Examples
--------
>>> link_points("NES")
[(0, 0), (0, 1), (1, 1), (1, 0)]
"""
from __future__ import annotations

from collections.abc import Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from ..models.base import Geometry, Move
from ..models.geometry import JOINT_DIAMETER, LINK_WIDTH, UNIT, arm_points, grid_lines, grid_walls, interpolated_points

__all__ = ["GRID_LINE_WIDTH", "arm_markers", "link_points"]

#: Width of the grid's lines, in grid units.
GRID_LINE_WIDTH = 0.03

#: The base, every joint and the tip of a direction word (the shared geometry).
link_points = arm_points


def _point(x: float, y: float, scale: float) -> Point:
    return Point(x=float(x) * scale, y=float(y) * scale, z=0.0)


def arm_markers(word: str, geometry: Geometry, *, frame_id: str, stamp: Time, ns: str = "arm",
                scale: float = UNIT, moves: Sequence[Move] = (),
                fraction: float | Sequence[float] = 0.0) -> MarkerArray:
    """The arm (line strip + joint spheres), its grid and its walls (flat rectangles).

    ``geometry`` is the arm's (:attr:`Model.geometry <robot_pip_planner.models.base.Model.geometry>`,
    or an :class:`~robot_pip_planner.models.geometry.ArmGeometry`): the grid is its
    :attr:`~robot_pip_planner.models.geometry.ArmGeometry.extent`.  ``moves`` done to
    ``fraction`` (one number, or one per move) draw the arm in motion.
    """
    extent = geometry.extent
    pts = interpolated_points(word, moves, fraction) if moves else arm_points(word)
    arm = _marker(ns, 0, Marker.LINE_STRIP, LINK_WIDTH * scale, (0.1, 0.4, 0.9, 1.0),
                  [_point(x, y, scale) for x, y in pts])
    joints = _marker(ns, 1, Marker.SPHERE_LIST, JOINT_DIAMETER * scale, (0.9, 0.5, 0.1, 1.0),
                     arm.points[:-1])
    joints.scale.y = joints.scale.z = joints.scale.x
    grid = _marker(ns, 2, Marker.LINE_LIST, GRID_LINE_WIDTH * scale, (0.6, 0.6, 0.6, 0.8),
                   [_point(x, y, scale) for segment in grid_lines(extent) for x, y in segment])
    walls = _marker(ns, 3, Marker.TRIANGLE_LIST, 1.0, (0.4, 0.3, 0.2, 0.9),
                    [_point(x, y, scale) for w in grid_walls(extent)
                     for x, y in ((w.xmin, w.ymin), (w.xmax, w.ymin), (w.xmax, w.ymax),
                                  (w.xmin, w.ymin), (w.xmax, w.ymax), (w.xmin, w.ymax))])
    walls.scale.y = walls.scale.z = 1.0
    out = MarkerArray(markers=[arm, joints, grid, walls])
    for m in out.markers:
        m.header.frame_id = frame_id
        m.header.stamp = stamp
        m.pose.orientation.w = 1.0
    return out


def _marker(ns: str, marker_id: int, kind: int, size: float, rgba: tuple[float, float, float, float],
            points: list[Point]) -> Marker:
    """A marker of ``kind`` with its ``points``, ``scale.x = size`` and colour ``rgba``."""
    m = Marker(ns=ns, id=marker_id, type=kind, action=Marker.ADD)
    m.points = points
    m.scale.x = size
    m.color = ColorRGBA(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])
    return m
