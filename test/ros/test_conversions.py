"""Core values -> messages: joint angles, trajectories, steps and arm states."""
from __future__ import annotations

import math

import pytest

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.base import Move
from robot_pip_planner.models.geometry import ArmGeometry
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.ros.conversions import arm_state_msg, duration_msg, joint_angles, move_from_msg, move_to_msg, plan_to_trajectory, steps_to_msgs
from robot_pip_planner.ros.markers import arm_markers, link_points

HALF = math.pi / 2


@pytest.mark.parametrize("word, angles", [
    ("EEE", [0.0, 0.0, 0.0]),
    ("NEE", [HALF, -HALF, 0.0]),
    ("ENE", [0.0, HALF, -HALF]),
    ("NES", [HALF, -HALF, -HALF]),
    ("ESEN", [0.0, -HALF, HALF, HALF]),
])
def test_joint_angle_is_the_turn_from_the_previous_link(word, angles):
    assert joint_angles(word) == pytest.approx(angles)
    # summing the turns gives back every link's direction
    total, directions = 0.0, []
    for a in joint_angles(word):
        total += a
        directions.append(total)
    assert directions == pytest.approx([{"E": 0, "N": HALF, "S": -HALF}[d] for d in word])


def test_bad_directions_are_reported():
    with pytest.raises(InvalidInputError, match=r"'W' in 'ENW' is not a direction"):
        joint_angles("ENW")


def test_duration_msg_splits_seconds_and_nanoseconds():
    d = duration_msg(2.25)
    assert (d.sec, d.nanosec) == (2, 250_000_000)
    assert (duration_msg(0.0).sec, duration_msg(0.0).nanosec) == (0, 0)


def test_moves_round_trip():
    for move in (Move((3, 4), "NE", "EN"), Move((9,), "E", "S")):
        arm = make_arm("strip", 9)
        msg = move_to_msg(move, arm)
        assert list(msg.links) == list(move.links)
        assert move_from_msg(msg, arm) == move


@pytest.mark.parametrize("name, links, goal", [("strip", 9, "{1,4,7,9}"), ("quadrant", 6, "{2,3,6}")])
def test_trajectory_and_steps_follow_the_plan(name, links, goal):
    arm = make_arm(name, links)
    p = plan(arm, "home", goal, "time", move_duration=0.5)
    traj = plan_to_trajectory(p, "arm_joint_", arm)
    assert traj.joint_names == [f"arm_joint_{i}" for i in range(1, links + 1)]
    assert len(traj.points) == len(p.steps) + 1
    assert list(traj.points[0].positions) == [0.0] * links
    for k, point in enumerate(traj.points):
        assert list(point.positions) == pytest.approx(joint_angles(p.states[k]))
        t = point.time_from_start
        assert t.sec + t.nanosec * 1e-9 == pytest.approx(0.5 * k)
    steps = steps_to_msgs(p.steps, p.states, arm)
    assert [s.state for s in steps] == list(p.states[1:])
    assert [[move_from_msg(m, arm) for m in s.moves] for s in steps] == [list(step) for step in p.steps]


def test_arm_state_carries_the_vertical_set():
    arm = make_arm("strip", 9)
    msg = arm_state_msg(arm, "NEESEENES", last_command=42)
    assert (msg.arm, msg.links, msg.width, msg.word, msg.last_command) == ("strip", 9, 1, "NEESEENES", 42)
    assert list(msg.vertical) == [1, 4, 7, 9]


def test_markers_draw_the_arm_inside_its_grid():
    from builtin_interfaces.msg import Time

    word = "NEESEENES"
    assert link_points(word)[-1] == (5, 0)
    assert all(0 <= y <= 1 for _x, y in link_points(word))
    markers = arm_markers(word, ArmGeometry(len(word), 1), frame_id="world", stamp=Time(sec=1)).markers
    assert [m.id for m in markers] == [0, 1, 2, 3]
    assert len(markers[0].points) == len(word) + 1
    assert all(m.header.frame_id == "world" for m in markers)
    grid = markers[2].points
    assert len(grid) == 2 * ((len(word) + 1) + (1 + 1))


def test_point_joint_angles_agree_with_the_direction_words():
    from robot_pip_planner.models.geometry import arm_points
    from robot_pip_planner.ros.conversions import point_joint_angles

    for word in ("EEE", "NES", "ESEN", "NEESEENES"):
        assert point_joint_angles(arm_points(word)) == joint_angles(word)


def test_euclidean_trajectory_interpolates_partial_moves():
    from robot_pip_planner.ros.conversions import point_joint_angles

    arm = make_arm("strip", 9)
    p = plan(arm, "home", "{1,4,7,9}", "euclidean", move_duration=0.5)
    e = p.euclidean
    traj = plan_to_trajectory(p, "j", arm)
    assert len(traj.points) == len(e.times)
    times = [pt.time_from_start.sec + pt.time_from_start.nanosec * 1e-9 for pt in traj.points]
    assert times == pytest.approx([t * p.duration for t in e.times], abs=1e-9)
    assert list(traj.points[0].positions) == joint_angles(p.start)
    assert list(traj.points[-1].positions) == joint_angles(p.goal)
    k = e.vertices.index(False)
    (_m1, f1), (_m2, f2) = e.in_progress(k)  # two corner switches half done
    assert (f1, f2) == pytest.approx((0.5, 0.5))
    # links 1 and 2 both at 45 degrees (the corner half switched), link 3 back to E
    assert list(traj.points[k].positions)[:3] == pytest.approx([HALF / 2, 0.0, -HALF / 2])
    assert point_joint_angles([(0, 0), (1, 1)]) == pytest.approx([HALF / 2])


def test_a_system_has_no_trajectory_and_its_moves_round_trip():
    from robot_pip_planner.systems.system_model import load_system_model

    arm = load_system_model("hexagonal_robot")
    p = plan(arm, "home", "000000110000011100000000", "euclidean")
    traj = plan_to_trajectory(p, "j", arm)
    assert list(traj.joint_names) == [] and list(traj.points) == []
    steps = steps_to_msgs(p.steps, p.states, arm)
    assert [[move_from_msg(m, arm) for m in s.moves] for s in steps] == [list(s) for s in p.steps]
    g = arm.system.generator(p.steps[0][0].generator)
    assert list(steps[0].moves[0].links) == [arm.system.vertex_index(v) + 1 for v in g.cells]
    msg = arm_state_msg(arm, p.goal)
    assert (msg.width, list(msg.vertical), msg.links) == (0, [], 24)
    bad = move_to_msg(p.steps[0][0], arm)
    bad.to_directions = "111111"
    with pytest.raises(InvalidInputError, match="no generator of system"):
        move_from_msg(bad, arm)


def test_markers_use_the_shared_geometry():
    from builtin_interfaces.msg import Time

    from robot_pip_planner.models.geometry import arm_points, grid_extent, interpolated_points

    arm = make_arm("quadrant", 4)
    word = "ENEN"
    markers = arm_markers(word, arm.geometry, frame_id="map", stamp=Time()).markers
    assert [(round(q.x / 0.1), round(q.y / 0.1)) for q in markers[0].points] == arm_points(word)
    xmin, xmax, ymin, ymax = grid_extent(arm)
    grid = markers[2].points
    assert len(grid) == 2 * ((xmax - xmin + 1) + (ymax - ymin + 1))
    assert max(q.y for q in grid) == pytest.approx(0.1 * ymax)
    move = Move((4,), "N", "E")
    moving = arm_markers(word, arm.geometry, frame_id="map", stamp=Time(), moves=[move], fraction=0.5).markers
    expected = [c for xy in interpolated_points(word, [move], 0.5) for c in xy]
    assert [c / 0.1 for q in moving[0].points for c in (q.x, q.y)] == pytest.approx(expected)
