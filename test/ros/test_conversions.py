"""Core values -> messages: joint angles, trajectories, steps and arm states."""
from __future__ import annotations

import math

import pytest

from robot_pip_planner.arms import make_arm
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.moves import Move
from robot_pip_planner.planner import plan
from robot_pip_planner.ros.conversions import (arm_state_msg, duration_msg, joint_angles,
                                               move_from_msg, move_to_msg, plan_to_trajectory,
                                               steps_to_msgs)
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
        msg = move_to_msg(move)
        assert list(msg.links) == list(move.links)
        assert move_from_msg(msg) == move


@pytest.mark.parametrize("name, links, goal", [("strip", 9, "{1,4,7,9}"), ("quadrant", 6, "{2,3,6}")])
def test_trajectory_and_steps_follow_the_plan(name, links, goal):
    arm = make_arm(name, links)
    p = plan(arm, "home", goal, "time", move_duration=0.5)
    traj = plan_to_trajectory(p, "arm_joint_")
    assert traj.joint_names == [f"arm_joint_{i}" for i in range(1, links + 1)]
    assert len(traj.points) == len(p.steps) + 1
    assert list(traj.points[0].positions) == [0.0] * links
    for k, point in enumerate(traj.points):
        assert list(point.positions) == pytest.approx(joint_angles(p.states[k]))
        t = point.time_from_start
        assert t.sec + t.nanosec * 1e-9 == pytest.approx(0.5 * k)
    steps = steps_to_msgs(p.steps, p.states)
    assert [s.state for s in steps] == list(p.states[1:])
    assert [[move_from_msg(m) for m in s.moves] for s in steps] == [list(step) for step in p.steps]


def test_arm_state_carries_the_label():
    arm = make_arm("strip", 9)
    msg = arm_state_msg(arm, "NEESEENES", last_command=42)
    assert (msg.arm, msg.links, msg.width, msg.word, msg.last_command) == ("strip", 9, 1, "NEESEENES", 42)
    assert list(msg.vertical) == [1, 4, 7, 9]


def test_markers_draw_the_arm_inside_its_grid():
    from builtin_interfaces.msg import Time

    word = "NEESEENES"
    assert link_points(word)[-1] == (5, 0)
    assert all(0 <= y <= 1 for _x, y in link_points(word))
    markers = arm_markers(word, 1, frame_id="world", stamp=Time(sec=1)).markers
    assert [m.id for m in markers] == [0, 1, 2]
    assert len(markers[0].points) == len(word) + 1
    assert all(m.header.frame_id == "world" for m in markers)
    grid = markers[2].points
    assert len(grid) == 2 * ((len(word) + 1) + (1 + 1))
