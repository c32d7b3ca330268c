"""RViz markers of an arm: its links as a line strip, its joints, and the grid it lives in.

The base sits at the origin of ``frame_id``; a link facing E goes +x, N +y, S -y,
one unit (``scale`` metres) each.

Examples
--------
>>> link_points("NES")
[(0, 0), (0, 1), (1, 1), (1, 0)]
"""
from __future__ import annotations

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

__all__ = ["link_points", "arm_markers"]

_STEP = {"E": (1, 0), "N": (0, 1), "S": (0, -1)}


def link_points(word: str) -> list[tuple[int, int]]:
    """Grid points of the base and of every joint and the tip."""
    pts = [(0, 0)]
    for d in word:
        dx, dy = _STEP[d]
        x, y = pts[-1]
        pts.append((x + dx, y + dy))
    return pts


def _point(x: float, y: float, scale: float) -> Point:
    return Point(x=float(x) * scale, y=float(y) * scale, z=0.0)


def arm_markers(word: str, width: int, *, frame_id: str, stamp: Time, ns: str = "arm",
                scale: float = 0.1) -> MarkerArray:
    """The arm (line strip + joint spheres) and its ``len(word) x width`` grid."""
    n = len(word)
    pts = link_points(word)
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
    for x in range(n + 1):
        lines += [_point(x, 0, scale), _point(x, width, scale)]
    for y in range(width + 1):
        lines += [_point(0, y, scale), _point(n, y, scale)]
    grid.points = lines
    grid.scale.x = 0.03 * scale
    grid.color = ColorRGBA(r=0.6, g=0.6, b=0.6, a=0.8)
    out = MarkerArray(markers=[arm, joints, grid])
    for m in out.markers:
        m.header.frame_id = frame_id
        m.header.stamp = stamp
        m.pose.orientation.w = 1.0
    return out
