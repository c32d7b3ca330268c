"""RViz markers of an arm: its links in space, its joints, its shadow on the plane, the
grid it lives in and the walls around it.

The poses are the motion model's (:mod:`robot_pip_planner.models.motion`: the robot
model, :mod:`robot_pip_planner.models.urdf`, and the pictures use the same code and
sizes): the base sits at the origin of ``frame_id``, the lower-left corner of the grid; a
link facing E goes +x, N +y, S -y, one unit (``scale`` metres,
:data:`~robot_pip_planner.models.geometry.UNIT` by default) each.  Partly done moves
(``moves`` with their ``fraction``) draw the arm between two states, in 3D: the middle
joint of a corner switch rises over the plane.

Markers (namespace ``ns``): 0 the arm (a line strip through the base, the joints and the
tip, in space), 1 the joints (spheres), 2 the grid, 3 the walls, 4 the arm's shadow on
the plane (a flat line strip).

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

from ..models.base import Geometry
from ..models.geometry import JOINT_DIAMETER, LINK_WIDTH, UNIT, MoveLike, arm_points, grid_lines, grid_walls
from ..models.motion import arm_pose

__all__ = ["GRID_LINE_WIDTH", "SHADOW_LINE_WIDTH", "arm_markers", "link_points"]

#: Width of the grid's lines, in grid units.
GRID_LINE_WIDTH = 0.03
#: Width of the shadow's line, in grid units.
SHADOW_LINE_WIDTH = 0.06

#: The base, every joint and the tip of a direction word (the shared geometry).
link_points = arm_points


def _point(x: float, y: float, scale: float, z: float = 0.0) -> Point:
    return Point(x=float(x) * scale, y=float(y) * scale, z=float(z) * scale)


def arm_markers(word: str, geometry: Geometry, *, frame_id: str, stamp: Time, ns: str = "arm",
                scale: float = UNIT, moves: Sequence[MoveLike] = (),
                fraction: float | Sequence[float] = 0.0) -> MarkerArray:
    """The arm (line strip and joint spheres, in space), its grid, its walls (flat
    rectangles) and its shadow on the plane.

    ``geometry`` is the arm's (:attr:`Model.geometry <robot_pip_planner.models.base.Model.geometry>`,
    or an :class:`~robot_pip_planner.models.geometry.ArmGeometry`): the grid is its
    :attr:`~robot_pip_planner.models.geometry.ArmGeometry.extent`.  ``moves`` done to
    ``fraction`` (one number, or one per move) draw the arm in motion.
    """
    extent = geometry.extent
    points = arm_pose(word, moves, fraction).points if moves else [(x, y, 0.0) for x, y in arm_points(word)]
    arm = _marker(ns, 0, Marker.LINE_STRIP, LINK_WIDTH * scale, (0.1, 0.4, 0.9, 1.0),
                  [_point(x, y, scale, z) for x, y, z in points])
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
    shadow = _marker(ns, 4, Marker.LINE_STRIP, SHADOW_LINE_WIDTH * scale, (0.2, 0.2, 0.2, 0.4),
                     [_point(x, y, scale) for x, y, _z in points])
    out = MarkerArray(markers=[arm, joints, grid, walls, shadow])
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
