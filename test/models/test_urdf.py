"""The URDF of the arm, read by an independent parser (urdf_parser_py) and moved by the
forward kinematics of ``oracles.urdf_kinematics``: fed the joint values of a state
(:func:`robot_pip_planner.models.kinematics.rest_joint_values`), every joint lands on the
arm's lattice point and every link lies in the plane along its link, for every state of
small arms of each kind (enumerated by the geometric model of ``oracles.reference``, and
checked against the project's state graph); no link touches a wall; the model uses
standard joint types only, and urdfdom's ``check_urdf`` accepts it where it is installed.
The moves themselves are checked in ``test_motion.py``."""
from __future__ import annotations

import math
import shutil
import subprocess

import numpy as np
import pytest
from oracles.plan_moves import reference
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.kinematics import joint_names, movable_joints, rest_joint_values
from robot_pip_planner.models.urdf import arm_urdf, link_names
from robot_pip_planner.paper.stategraph import state_graph

#: (arm, width, largest number of links tried).
KINDS = [("quadrant", None, 4), ("strip", None, 6), ("tunnel", 2, 5), ("tunnel", 3, 5)]
CASES = [(a, w, n) for a, w, top in KINDS for n in range(1, top + 1)]
#: Unit vector of each direction (what a link's frame x axis must be).
VECTOR = {"E": (1, 0), "N": (0, 1), "S": (0, -1)}


def model(arm, prefix: str = "joint"):
    return parse(arm_urdf(arm, joint_prefix=prefix))


def angles(arm, word: str, prefix: str = "joint") -> dict[str, float]:
    q = rest_joint_values(word)
    return {j.name(prefix): float(q[j.slot]) for j in movable_joints(arm.geometry)}


def link_box_corners(robot, link: str, pose: np.ndarray) -> np.ndarray:
    """Corners (x, y, z) in the root frame of the collision box of ``link``."""
    col = robot.link_map[link].collisions[0]
    sx, sy, sz = col.geometry.size
    local = [(col.origin.xyz[0] + a * sx / 2, col.origin.xyz[1] + b * sy / 2, c * sz / 2, 1.0)
             for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]
    return (pose @ np.array(local).T).T[:, :3]


@pytest.mark.parametrize("name,width,links", CASES)
def test_forward_kinematics_puts_every_joint_on_its_lattice_point(name, width, links):
    arm = make_arm(name, links, width)
    geometric = reference(arm)
    states = geometric.states()
    assert set(states) == set(state_graph(arm).nodes)
    robot = model(arm, prefix="q")
    assert {j.type for j in robot.joints} == {"revolute", "fixed"}
    revolute = [j for j in robot.joints if j.type == "revolute"]
    assert [j.name for j in revolute] == joint_names("q", arm.geometry)
    seen = {j.name: set() for j in revolute}
    for word in states:
        values = angles(arm, word, "q")
        for j in revolute:
            assert j.limit.lower - 1e-12 <= values[j.name] <= j.limit.upper + 1e-12, (word, j.name)
            seen[j.name].add(round(values[j.name], 9))
        poses = forward_kinematics(robot, values)
        points = geometric.points(word)
        for i in range(1, links + 1):
            at = poses[f"link{i}"][:3, 3]
            assert at == pytest.approx([UNIT * points[i - 1][0], UNIT * points[i - 1][1], 0.0], abs=1e-12), (word, i)
            # the link's box lies along the link, in the plane: its frame's x axis faces the link's direction
            assert poses[f"link{i}"][:3, 0] == pytest.approx([*VECTOR[word[i - 1]], 0.0], abs=1e-12)
            assert abs(poses[f"link{i}"][2, 2]) == pytest.approx(1.0, abs=1e-12)
        tip = poses["tip"][:3, 3]
        assert tip == pytest.approx([UNIT * points[-1][0], UNIT * points[-1][1], 0.0], abs=1e-12)
    # the limits of the diagonal joints and of the last roll are what the arm's states reach
    for j in revolute:
        if j.name.rsplit("_", 1)[1] in ("ne", "nw", "roll"):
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
        poses = forward_kinematics(robot, angles(arm, word))
        for i in range(1, links + 1):
            corners = link_box_corners(robot, f"link{i}", poses[f"link{i}"])
            assert (corners[:, 0] > x0).all() and (corners[:, 0] < x1).all(), (word, i)
            assert (corners[:, 1] > y0).all() and (corners[:, 1] < y1).all(), (word, i)


def test_the_joints_are_named_and_bounded_as_documented():
    strip = make_arm("strip", 6)
    names = joint_names("j", strip.geometry)
    assert names == ["j1_ne", "j2_ne", "j3_ne", "j3_nw", "j4_ne", "j4_nw", "j5_ne", "j5_nw",
                     "j6_roll", "j6_pitch", "j6_yaw"]
    # the quadrant never turns about nw, and with 2 links the last joint only turns in the plane
    assert joint_names("j", make_arm("quadrant", 2).geometry) == ["j1_ne", "j2_yaw"]
    bounds = {j.name("j"): (j.lower / math.pi, j.upper / math.pi) for j in movable_joints(make_arm("tunnel", 7, 3).geometry)}
    assert bounds["j1_ne"] == (-1, 0) and bounds["j2_ne"] == (-2, 0) and bounds["j3_nw"] == (-1, 0)
    assert bounds["j5_nw"] == (-2, 0) and bounds["j7_roll"] == (0, 3) and bounds["j7_pitch"] == (-0.25, 0.25)
    assert bounds["j7_yaw"] == (-0.5, 0.5)


@pytest.mark.parametrize("arm", [make_arm("quadrant", 3), make_arm("strip", 5), make_arm("tunnel", 6, 3)])
def test_urdfdom_accepts_the_model(arm, tmp_path):
    check = shutil.which("check_urdf")
    if check is None:
        pytest.skip("check_urdf (Debian package liburdfdom-tools) is not installed")
    path = tmp_path / "arm.urdf"
    path.write_text(arm_urdf(arm))
    done = subprocess.run([check, str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "Successfully Parsed XML" in done.stdout, done.stdout + done.stderr
    assert "root Link: world has 2 child(ren)" in done.stdout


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
    from robot_pip_planner.systems.system_model import load_system_model

    with pytest.raises(InvalidInputError, match="reconfigurable system without arm geometry"):
        arm_urdf(load_system_model("hexagonal_robot"))
    with pytest.raises(InvalidInputError, match="joint prefix must be a non-empty name"):
        arm_urdf(make_arm("strip", 3), joint_prefix="a b")


@pytest.mark.parametrize("frame", ["base_link", "walls", "tip", "link2", "link3_pitch"])
def test_a_root_frame_named_like_a_link_of_the_model_is_refused(frame):
    arm = make_arm("strip", 3)
    assert frame in link_names(arm.geometry)
    with pytest.raises(InvalidInputError, match=f"the frame '{frame}' is a link of the robot model"):
        arm_urdf(arm, frame=frame)
    assert parse(arm_urdf(arm, frame="link4")).get_root() == "link4"  # not a link of this arm
