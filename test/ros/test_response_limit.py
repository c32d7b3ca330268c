"""Bounded ROS responses: the size estimate against real serialized messages, and the
planner's ``max_response_mb`` refusing larger plans (PlanPath and ExecutePlan)."""
from __future__ import annotations

import random

import pytest
from ros_support import Execution, plan_request, start_pair

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.ros.conversions import DEFAULT_MAX_RESPONSE_MB, plan_to_trajectory, response_bytes, steps_to_msgs
from robot_pip_planner.systems.system_model import load_system_model


def _serialized_size(p, arm, prefix: str) -> int:
    from rclpy.serialization import serialize_message
    from robot_pip_planner_interfaces.srv import PlanPath

    r = PlanPath.Response(success=True, message=f"{p.num_moves} moves in {len(p.steps)} steps, 1 s ({p.metric})",
                          metric=p.metric, start=p.start, goal=p.goal, num_moves=p.num_moves,
                          num_steps=p.num_steps, duration=float(p.duration))
    r.steps = steps_to_msgs(p.steps, p.states, arm)
    r.trajectory = plan_to_trajectory(p, prefix, arm)
    return len(serialize_message(r))


@pytest.mark.parametrize("name,n,w", [("strip", 9, None), ("quadrant", 30, None), ("tunnel", 20, 3),
                                      ("tunnel", 40, 2)])
@pytest.mark.parametrize("metric", ["moves", "steps", "euclidean"])
def test_the_estimate_bounds_the_serialized_response_closely(name, n, w, metric):
    arm = make_arm(name, n, w)
    rng = random.Random(n)
    for _ in range(3):
        p = plan(arm, arm.random_state(rng), arm.random_state(rng), metric)
        real = _serialized_size(p, arm, "joint")
        assert real <= response_bytes(p, "joint", arm) <= 1.1 * real + 512


def test_the_estimate_of_a_system_plan():
    arm = load_system_model("hexagonal_robot")
    p = plan(arm, "home", "000000110000011100000000", "moves")
    real = _serialized_size(p, arm, "joint")
    assert real <= response_bytes(p, "joint", arm) <= 1.1 * real + 512


@pytest.fixture(scope="module")
def small_pair(module_processes, ros):
    """A quadrant arm of 40 links whose planner answers at most 1 MB."""
    return start_pair(module_processes, ros, ns="/small", arm="quadrant", links=40,
                      planner_args=("-p", "max_response_mb:=1.0"))


def test_the_default_bound(ros, strip_pair):
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python

    answer = ros.call(GetParameters, strip_pair.planner_name("get_parameters"),
                      GetParameters.Request(names=["max_response_mb"]))
    assert DEFAULT_MAX_RESPONSE_MB == 64.0 and parameter_value_to_python(answer.values[0]) == 64.0


def test_a_plan_over_the_bound_is_refused_with_its_size(ros, small_pair):
    arm = make_arm("quadrant", 40)
    big = plan(arm, "home", "N" * 40, "moves")
    size = response_bytes(big, "joint", arm)
    assert size > 1e6 > response_bytes(plan(arm, "home", "N" * 40, "steps"), "joint", arm)
    r = plan_request(ros, small_pair, "N" * 40, metric="moves")
    assert not r.success and list(r.steps) == [] and list(r.trajectory.points) == []
    assert f"{size / 1e6:.1f} MB" in r.message and "max_response_mb = 1" in r.message
    assert "steps metric" in r.message and "robot-pip-planner plan" in r.message
    ok = plan_request(ros, small_pair, "N" * 40, metric="steps")
    assert ok.success and len(ok.steps) == ok.num_steps == 79


def test_execute_refuses_the_same_plans(ros, small_pair):
    from action_msgs.msg import GoalStatus

    before = small_pair.word()
    status, result = Execution(ros, small_pair, "N" * 40, metric="moves").result()
    assert status == GoalStatus.STATUS_ABORTED and not result.success
    assert "max_response_mb" in result.message and small_pair.word() == before
