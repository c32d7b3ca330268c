"""The arm as a URDF robot model (for ``robot_state_publisher``, RViz, MoveIt).

:func:`arm_urdf` writes the model of an arm (a model whose
:attr:`~robot_pip_planner.models.base.Model.geometry` is an
:class:`~robot_pip_planner.models.geometry.ArmGeometry`):

* a root link named ``frame`` (default ``world``, the frame of the simulated arm's
  markers) with two fixed children: ``walls`` (the four walls around the grid, visual
  and collision boxes) and ``base_link`` (a disc at the lower-left corner of the grid);
* ``link1 .. linkN``: unit links (:data:`~robot_pip_planner.models.geometry.UNIT`
  metres) lying along their frame's ``+x``, a box each (visual and collision) and a
  cylinder at the joint;
* between link ``i - 1`` (``base_link`` for ``i = 1``) and link ``i``, at the end of link
  ``i - 1``, the revolute joints of the chain of
  :mod:`robot_pip_planner.models.kinematics`, joined by massless links
  ``link<i>_<axis>``: ``<joint_prefix><i>_ne`` and ``<joint_prefix><i>_nw`` (about the
  two diagonals of link ``i - 1``'s frame) for ``i < N``, and ``<joint_prefix>N_roll``,
  ``_pitch``, ``_yaw`` for the last one, named like the simulated arm's
  ``joint_states``; a joint that no move of the arm turns is left out (the quadrant arm
  never turns about ``nw``);
* a fixed ``tip`` frame at the end of link ``N``.

All values zero is the horizontal arm (every link facing E).  The values of a state and
during every move are :func:`robot_pip_planner.models.kinematics.joint_values`; their
forward kinematics puts every link where the motion model
(:mod:`robot_pip_planner.models.motion`) has it, the joints of a state on their lattice
points.  Limits are the range of the values over every state and move
(:func:`~robot_pip_planner.models.kinematics.joint_limits`).  Sizes and walls come from
:mod:`robot_pip_planner.models.geometry`, like the markers'.  Models without a
geometry (reconfigurable systems) have no URDF: :func:`arm_urdf` refuses them with
:class:`~robot_pip_planner.errors.InvalidInputError`, as it refuses a root frame named
like one of the model's own links.

:func:`params_file_urdf` builds the model the simulated arm would publish from a ROS 2
parameters file (what the launch file hands to ``robot_state_publisher``).

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> text = arm_urdf(make_arm("strip", 3), joint_prefix="j")
>>> text.splitlines()[1]
'<robot name="strip_arm_3x1">'
>>> [j.get("name") for j in ET.fromstring(text).iter("joint") if j.get("type") == "revolute"]
['j1_ne', 'j2_ne', 'j3_roll', 'j3_pitch', 'j3_yaw']
>>> link_names(make_arm("strip", 3).geometry)
['walls', 'base_link', 'link1', 'link2', 'link3_roll', 'link3_pitch', 'link3', 'tip']
"""
from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from typing import Any

from ..errors import InvalidInputError
from ..text import excerpt
from .arms import make_arm
from .base import AnyModel, Geometry
from .geometry import JOINT_DIAMETER, LINK_WIDTH, UNIT, WALL_HEIGHT, grid_walls
from .kinematics import AXIS_VECTORS, ChainJoint, movable_joints

__all__ = [
    "BASE_DIAMETER",
    "DEFAULT_FRAME",
    "DEFAULT_JOINT_PREFIX",
    "JOINT_EFFORT",
    "JOINT_VELOCITY",
    "SIM_ARM_NODE",
    "arm_urdf",
    "check_frame",
    "link_names",
    "params_file_urdf",
    "robot_name",
]

#: Nominal effort limit of every joint (N m): the model is kinematic, URDF needs one.
JOINT_EFFORT = 1.0
#: Velocity limit of every joint (rad/s): the fastest joint turns by at most 2 pi per
#: move, so a plan whose moves take a second (the planner's default ``move_duration``)
#: stays within it; shorter moves are proportionally faster.
JOINT_VELOCITY = 2 * math.pi
#: Diameter of the base's disc, in grid units.
BASE_DIAMETER = 0.5
#: Name of the root link when none is given (the simulated arm's default ``frame_id``).
DEFAULT_FRAME = "world"
#: Joint names are ``<prefix>1 .. <prefix>N``; this prefix when none is given.
DEFAULT_JOINT_PREFIX = "joint"

#: Name of the simulated arm's node (whose sections of a parameters file count).
SIM_ARM_NODE = "sim_arm"

_COLOURS = {"link": "0.1 0.4 0.9 1", "joint": "0.9 0.5 0.1 1", "base": "0.3 0.3 0.3 1",
            "wall": "0.4 0.3 0.2 0.9"}


def robot_name(name: str, geometry: Geometry) -> str:
    """The model's name: ``<arm>_arm_<links>x<width>``.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> robot_name("tunnel", ArmGeometry(links=6, width=3))
    'tunnel_arm_6x3'
    """
    return f"{name}_arm_{geometry.links}x{geometry.width}"


def _links_of(geometry: Geometry) -> list[tuple[int, list[ChainJoint]]]:
    """Every joint ``i`` with its movable joints, in the order of the chain."""
    joints = movable_joints(geometry)
    return [(i, [j for j in joints if j.joint == i]) for i in range(1, geometry.links + 1)]


def link_names(geometry: Geometry) -> list[str]:
    """The links of the model under its root frame, in the order they are written: the
    walls, the base, every link (after the massless links of its joint's chain) and the
    tip."""
    names = ["walls", "base_link"]
    for i, joints in _links_of(geometry):
        names += [f"link{i}_{j.axis}" for j in joints[:-1]] + [f"link{i}"]
    return names + ["tip"]


def arm_urdf(model: AnyModel, *, joint_prefix: str = DEFAULT_JOINT_PREFIX,
             frame: str = DEFAULT_FRAME) -> str:
    """The URDF (XML text) of the arm ``model`` (see the module docstring).

    Raises :class:`InvalidInputError` for a model without geometry (a reconfigurable
    system) or a ``joint_prefix`` or ``frame`` that is empty or has spaces.
    """
    name = model.name
    geometry = model.geometry
    if geometry is None:
        raise InvalidInputError(f"{excerpt(name)} is a reconfigurable system without arm geometry "
                                "(no joints, no grid): it has no URDF")
    if not joint_prefix or any(c.isspace() for c in joint_prefix):
        raise InvalidInputError(f"the joint prefix must be a non-empty name without spaces, got {excerpt(joint_prefix)}")
    check_frame(geometry, frame)
    return _urdf(name, geometry, joint_prefix, frame)


def check_frame(geometry: Geometry, frame: str) -> str:
    """``frame`` if it can be the root link of the model of ``geometry``: a non-empty name
    without spaces that is not one of the model's own links (:func:`link_names`), or the
    model would not be a tree; else an :class:`InvalidInputError`.

    >>> from robot_pip_planner.models.geometry import ArmGeometry
    >>> check_frame(ArmGeometry(2, 1), "map")
    'map'
    >>> check_frame(ArmGeometry(2, 1), "base_link")
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidInputError: the frame 'base_link' is a link of the robot model: choose another root frame (default world)
    """
    if not frame or any(c.isspace() for c in frame):
        raise InvalidInputError(f"the frame must be a non-empty name without spaces, got {excerpt(frame)}")
    if frame in link_names(geometry):
        raise InvalidInputError(f"the frame {excerpt(frame)} is a link of the robot model: "
                                "choose another root frame (default world)")
    return frame


def params_file_urdf(path: str | os.PathLike[str], *, node: str = SIM_ARM_NODE) -> str | None:
    """The URDF of the arm a ROS 2 parameters file gives the node ``node`` (its ``arm``,
    ``links``, ``width``, ``joint_prefix`` and ``frame_id``, from the sections for every
    node, ``/**``, then those for ``node``), or ``None`` if it sets a ``system_file``
    (no geometry).  Raises :class:`InvalidInputError` for a file without ``arm`` and
    ``links``.

    >>> import tempfile
    >>> with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
    ...     _ = f.write("/**:\\n  ros__parameters: {arm: quadrant, links: 2, joint_prefix: q}\\n")
    ...     f.flush()
    ...     params_file_urdf(f.name) == arm_urdf(make_arm("quadrant", 2), joint_prefix="q")
    True
    """
    import yaml

    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f) or {}
    values: dict[str, Any] = {}
    for wanted in ("**", node):
        for key, section in data.items():
            if str(key).rstrip("/").rsplit("/", 1)[-1] == wanted and isinstance(section, dict):
                values.update(section.get("ros__parameters") or {})
    if str(values.get("system_file") or "").strip():
        return None
    missing = [k for k in ("arm", "links") if k not in values]
    if missing:
        raise InvalidInputError(f"{os.fspath(path)!r} sets no {' or '.join(missing)} for {node}")
    arm = make_arm(str(values["arm"]), values["links"], int(values.get("width") or 0) or None)
    return arm_urdf(arm, joint_prefix=str(values.get("joint_prefix", DEFAULT_JOINT_PREFIX)),
                    frame=str(values.get("frame_id", DEFAULT_FRAME)))


def _urdf(name: str, geometry: Geometry, joint_prefix: str, frame: str) -> str:
    robot = ET.Element("robot", name=robot_name(name, geometry))
    robot.append(ET.Comment(f" {name} arm, {geometry.links} links in a {geometry.links} x {geometry.width} grid; "
                            "the joints at the end of each link turn the next one about the diagonals of its frame "
                            "(the last one: roll, pitch, yaw); all zero: every link facing E "))
    for name, rgba in _COLOURS.items():
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=rgba)
    ET.SubElement(robot, "link", name=frame)
    _walls_link(robot, geometry)
    _fixed(robot, "walls_joint", frame, "walls", 0.0)
    base = ET.SubElement(robot, "link", name="base_link")
    _shape(base, "visual", "base", ("cylinder", BASE_DIAMETER * UNIT / 2, LINK_WIDTH * UNIT), (0.0, 0.0))
    _fixed(robot, "base_joint", frame, "base_link", 0.0)
    parent = "base_link"
    for i, joints in _links_of(geometry):
        _unit_link(robot, f"link{i}")
        for k, j in enumerate(joints):
            child = f"link{i}" if k == len(joints) - 1 else f"link{i}_{j.axis}"
            if child != f"link{i}":
                ET.SubElement(robot, "link", name=child)  # massless, between two joints
            _revolute(robot, j, joint_prefix, parent, child, UNIT if k == 0 and i > 1 else 0.0)
            parent = child
    ET.SubElement(robot, "link", name="tip")
    _fixed(robot, "tip_joint", parent, "tip", UNIT)
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def _revolute(robot: ET.Element, j: ChainJoint, prefix: str, parent: str, child: str, x: float) -> None:
    """The revolute joint ``j`` from ``parent`` to ``child``, ``x`` along the parent."""
    joint = ET.SubElement(robot, "joint", name=j.name(prefix), type="revolute")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_xyz(x, 0.0), rpy="0 0 0")
    ET.SubElement(joint, "axis", xyz=" ".join(repr(v) if v % 1 else str(int(v)) for v in AXIS_VECTORS[j.axis]))
    ET.SubElement(joint, "limit", lower=repr(j.lower), upper=repr(j.upper), effort=repr(JOINT_EFFORT),
                  velocity=repr(JOINT_VELOCITY))


def _unit_link(robot: ET.Element, name: str) -> None:
    """A link along its frame's ``+x``: a box (visual, collision) and the joint's cylinder."""
    link = ET.SubElement(robot, "link", name=name)
    box = ("box", UNIT, LINK_WIDTH * UNIT, LINK_WIDTH * UNIT)
    _shape(link, "visual", "link", box, (UNIT / 2, 0.0))
    _shape(link, "collision", None, box, (UNIT / 2, 0.0))
    _shape(link, "visual", "joint", ("cylinder", JOINT_DIAMETER * UNIT / 2, JOINT_DIAMETER * UNIT),
           (0.0, 0.0))


def _walls_link(robot: ET.Element, geometry: Geometry) -> None:
    """The fixed link of the workspace's walls (:func:`~robot_pip_planner.models.geometry.grid_walls`)."""
    link = ET.SubElement(robot, "link", name="walls")
    for wall in grid_walls(geometry.extent):
        (cx, cy), (sx, sy) = wall.centre, wall.size
        box = ("box", sx * UNIT, sy * UNIT, 2 * WALL_HEIGHT * UNIT)
        for kind in ("visual", "collision"):
            _shape(link, kind, "wall" if kind == "visual" else None, box, (cx * UNIT, cy * UNIT),
                   name=wall.name)


def _shape(link: ET.Element, kind: str, material: str | None, geometry: tuple[Any, ...], at: tuple[float, float],
           name: str | None = None) -> None:
    """A ``visual`` or ``collision`` of ``link``: ``("box", sx, sy, sz)`` or
    ``("cylinder", radius, length)`` centred at ``at`` in the plane."""
    element = ET.SubElement(link, kind, {"name": name} if name else {})
    ET.SubElement(element, "origin", xyz=_xyz(*at), rpy="0 0 0")
    shape = ET.SubElement(ET.SubElement(element, "geometry"), geometry[0])
    if geometry[0] == "box":
        shape.set("size", " ".join(_num(v) for v in geometry[1:]))
    else:
        shape.set("radius", _num(geometry[1]))
        shape.set("length", _num(geometry[2]))
    if material:
        ET.SubElement(element, "material", name=material)


def _fixed(robot: ET.Element, name: str, parent: str, child: str, x: float) -> None:
    joint = ET.SubElement(robot, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_xyz(x, 0.0), rpy="0 0 0")


def _xyz(x: float, y: float) -> str:
    return f"{_num(x)} {_num(y)} 0"


def _num(v: float) -> str:
    """A length in metres, without float noise (``0.30000000000000004`` -> ``0.3``)."""
    return format(round(float(v), 12) + 0.0, ".12g")
