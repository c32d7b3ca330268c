"""RViz markers of an arm: its links as a line strip, its joints, and the grid it lives in.

The geometry is :mod:`robot_pip_planner.models.geometry`'s (the pictures use the same code):
the base sits at the origin of ``frame_id``, the lower-left corner of the grid; a link
facing E goes +x, N +y, S -y, one unit (``scale`` metres) each.  Partly done moves
(``moves`` with their ``fraction``) draw the arm between two states.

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

from ..models.geometry import HasGeometry, arm_points, grid_extent, interpolated_points

__all__ = ["link_points", "arm_markers"]

#: The base, every joint and the tip of a direction word (the shared geometry).
link_points = arm_points


def _point(x: float, y: float, scale: float) -> Point:
    return Point(x=float(x) * scale, y=float(y) * scale, z=0.0)


def arm_markers(word: str, width: int | HasGeometry, *, frame_id: str, stamp: Time, ns: str = "arm",
                scale: float = 0.1, moves: Sequence = (),
                fraction: float | Sequence[float] = 0.0) -> MarkerArray:
    """The arm (line strip + joint spheres) and its grid.

    ``width`` is the grid's height (the grid is ``len(word) x width``) or an arm
    (:func:`~robot_pip_planner.models.geometry.grid_extent` of it).  ``moves`` done to
    ``fraction`` (one number, or one per move) draw the arm in motion.
    """
    xmin, xmax, ymin, ymax = grid_extent(len(word), width) if isinstance(width, int) else grid_extent(width)
    pts = interpolated_points(word, moves, fraction) if moves else arm_points(word)
    arm = Marker(ns=ns, id=0, type=Marker.LINE_STRIP, action=Marker.ADD)
    arm.points = [_point(x, y, scale) for x, y in pts]
    arm.scale.x = 0.15 * scale
    arm.color = ColorRGBA(r=0.1, g=0.4, b=0.9, a=1.0)
    joints = Marker(ns=ns, id=1, type=Marker.SPHERE_LIST, action=Marker.ADD)
    joints.points = arm.points[:-1]
    joints.scale.x = joints.scale.y = joints.scale.z = 0.3 * scale
    joints.color = ColorRGBA(r=0.9, g=0.5, b=0.1, a=1.0)
    grid = Marker(ns=ns, id=2, type=Marker.LINE_LIST, action=Marker.ADD)
    lines = []
    for x in range(xmin, xmax + 1):
        lines += [_point(x, ymin, scale), _point(x, ymax, scale)]
    for y in range(ymin, ymax + 1):
        lines += [_point(xmin, y, scale), _point(xmax, y, scale)]
    grid.points = lines
    grid.scale.x = 0.03 * scale
    grid.color = ColorRGBA(r=0.6, g=0.6, b=0.6, a=0.8)
    out = MarkerArray(markers=[arm, joints, grid])
    for m in out.markers:
        m.header.frame_id = frame_id
        m.header.stamp = stamp
        m.pose.orientation.w = 1.0
    return out
