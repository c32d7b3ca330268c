"""The URDF of the arm, read by an independent parser (urdf_parser_py) and moved by the
forward kinematics of ``oracles.urdf_kinematics``: fed the joint angles the nodes publish
(:func:`robot_pip_planner.ros.conversions.joint_angles`), every joint lands on the arm's
lattice point, for every state of small arms of each kind (enumerated by the geometric
model of ``oracles.reference``, and checked against the project's state graph)."""
from __future__ import annotations

import numpy as np
import pytest
from oracles.reference import GeometricArm
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.urdf import arm_urdf
from robot_pip_planner.paper.stategraph import state_graph
from robot_pip_planner.ros.conversions import joint_angles, joint_names

#: (arm, width, largest number of links tried).
KINDS = [("quadrant", None, 4), ("strip", None, 6), ("tunnel", 2, 5), ("tunnel", 3, 5)]
CASES = [(a, w, n) for a, w, top in KINDS for n in range(1, top + 1)]
#: Unit vector of each direction (what a link's frame x axis must be).
VECTOR = {"E": (1, 0), "N": (0, 1), "S": (0, -1)}


def reference(arm) -> GeometricArm:
    """The geometric model of ``arm``: its grid and its directions."""
    return GeometricArm(arm.links, arm.width, "EN" if arm.name == "quadrant" else "ENS")


def model(arm, prefix: str = "joint"):
    return parse(arm_urdf(arm, joint_prefix=prefix))


def link_box_corners(robot, link: str, pose: np.ndarray) -> np.ndarray:
    """Corners (x, y) in the root frame of the collision box of ``link``."""
    col = robot.link_map[link].collisions[0]
    sx, sy, _ = col.geometry.size
    local = [(col.origin.xyz[0] + a * sx / 2, col.origin.xyz[1] + b * sy / 2, 0.0, 1.0)
             for a in (-1, 1) for b in (-1, 1)]
    return (pose @ np.array(local).T).T[:, :2]


@pytest.mark.parametrize("name,width,links", CASES)
def test_forward_kinematics_puts_every_joint_on_its_lattice_point(name, width, links):
    arm = make_arm(name, links, width)
    geometric = reference(arm)
    states = geometric.states()
    assert set(states) == set(state_graph(arm).nodes)
    robot = model(arm, prefix="q")
    revolute = [j for j in robot.joints if j.type == "revolute"]
    assert [j.name for j in revolute] == joint_names("q", links)
    assert all(list(j.axis) == [0.0, 0.0, 1.0] for j in revolute)
    seen = {j.name: set() for j in revolute}
    for word in states:
        angles = joint_angles(word)
        for j, q in zip(revolute, angles, strict=True):
            assert j.limit.lower - 1e-12 <= q <= j.limit.upper + 1e-12, (word, j.name, q)
            seen[j.name].add(round(q, 9))
        poses = forward_kinematics(robot, dict(zip(joint_names("q", links), angles, strict=True)))
        points = geometric.points(word)
        for i, j in enumerate(revolute):
            at = poses[j.child][:3, 3]
            assert at == pytest.approx([UNIT * points[i][0], UNIT * points[i][1], 0.0], abs=1e-12), (word, i)
            # the link's box lies along the link: its frame's x axis faces the link's direction
            assert poses[j.child][:2, 0] == pytest.approx(VECTOR[word[i]], abs=1e-12)
        tip = poses["tip"][:3, 3]
        assert tip == pytest.approx([UNIT * points[-1][0], UNIT * points[-1][1], 0.0], abs=1e-12)
    # the limits are what the arm allows: each bound is the angle of some state
    for j in revolute:
        assert {round(j.limit.lower, 9), round(j.limit.upper, 9)} <= seen[j.name], j.name


@pytest.mark.parametrize("name,width,links", KINDS)
def test_the_walls_close_the_grid_and_no_state_touches_them(name, width, links):
    arm = make_arm(name, links, width)
    robot = model(arm)
    assert robot.get_root() == "world"
    walls = {c.name: c for c in robot.link_map["walls"].collisions}
    assert set(walls) == {"floor", "ceiling", "back", "front"}

    def face(wall: str, axis: int, side: int) -> float:
        c = walls[wall]
        return c.origin.xyz[axis] + side * c.geometry.size[axis] / 2

    x0, x1 = face("back", 0, 1), face("front", 0, -1)
    y0, y1 = face("floor", 1, 1), face("ceiling", 1, -1)
    assert x0 < 0 < UNIT * links < x1 and y0 < 0 < UNIT * arm.width < y1
    for word in reference(arm).states():
        poses = forward_kinematics(robot, dict(zip(joint_names("joint", links), joint_angles(word), strict=True)))
        for i in range(1, links + 1):
            corners = link_box_corners(robot, f"link{i}", poses[f"link{i}"])
            assert (corners[:, 0] > x0).all() and (corners[:, 0] < x1).all(), (word, i)
            assert (corners[:, 1] > y0).all() and (corners[:, 1] < y1).all(), (word, i)


def test_markers_and_model_draw_the_same_walls():
    from builtin_interfaces.msg import Time

    from robot_pip_planner.ros.markers import arm_markers

    def box(xs, ys):
        return (round(min(xs), 9), round(min(ys), 9), round(max(xs), 9), round(max(ys), 9))

    arm = make_arm("tunnel", 5, 3)
    boxes = sorted(box([c.origin.xyz[0] + s * c.geometry.size[0] / 2 for s in (-1, 1)],
                       [c.origin.xyz[1] + s * c.geometry.size[1] / 2 for s in (-1, 1)])
                   for c in model(arm).link_map["walls"].visuals)
    walls = arm_markers(arm.home, arm.geometry, frame_id="world", stamp=Time()).markers[3]
    pts = [(p.x, p.y) for p in walls.points]
    rects = sorted(box([x for x, _ in pts[k:k + 6]], [y for _, y in pts[k:k + 6]])
                   for k in range(0, len(pts), 6))
    assert rects == boxes and len(boxes) == 4


def test_a_system_has_no_urdf():
    from robot_pip_planner.errors import InvalidInputError
    from robot_pip_planner.systems.system_model import load_system_model

    with pytest.raises(InvalidInputError, match="reconfigurable system without arm geometry"):
        arm_urdf(load_system_model("hexagonal_robot"))
    with pytest.raises(InvalidInputError, match="joint prefix must be a non-empty name"):
        arm_urdf(make_arm("strip", 3), joint_prefix="a b")
