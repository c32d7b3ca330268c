"""Two planner + arm pairs side by side in one domain, each in its own namespace."""
from __future__ import annotations

import pytest
from ros_support import Execution, plan_request, start_pair, wait_ready, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.kinematics import joint_names
from robot_pip_planner.planning.planner import plan

STRIP = make_arm("strip", links=9)
QUADRANT = make_arm("quadrant", links=5)


@pytest.fixture(scope="module")
def pairs(module_processes, ros):
    robot1 = start_pair(module_processes, ros, ns="/robot1", arm="strip", links=9, wait=False)
    robot2 = start_pair(module_processes, ros, ns="/robot2", arm="quadrant", links=5, wait=False)
    wait_ready(ros, robot1)
    wait_ready(ros, robot2)
    return robot1, robot2


def test_names_resolve_under_each_namespace(ros, pairs):
    node = ros.node
    expected = {("robot_pip_planner", "/robot1"), ("sim_arm", "/robot1"),
                ("robot_pip_planner", "/robot2"), ("sim_arm", "/robot2")}
    wait_until(lambda: expected <= set(node.get_node_names_and_namespaces()), 10,
               what="the nodes in the graph")
    for ns in ("/robot1", "/robot2"):
        assert node.count_publishers(f"{ns}/arm/state") == 1
        assert node.count_subscribers(f"{ns}/arm/move_command") == 1
        assert node.count_publishers(f"{ns}/robot_pip_planner/state") == 1
        assert node.count_publishers(f"{ns}/joint_states") == 1
        services = dict(node.get_service_names_and_types_by_node("robot_pip_planner", ns))
        assert services[f"{ns}/robot_pip_planner/plan"] == ["robot_pip_planner_interfaces/srv/PlanPath"]
        assert services[f"{ns}/robot_pip_planner/get_pip"] == ["robot_pip_planner_interfaces/srv/GetPip"]


def test_each_planner_plans_for_its_own_arm(ros, pairs):
    robot1, robot2 = pairs
    r1 = plan_request(ros, robot1, "{1,4,7,9}")
    r2 = plan_request(ros, robot2, "{1,2,5}")
    assert r1.success and r2.success, (r1.message, r2.message)
    assert r1.goal == STRIP.parse_state("{1,4,7,9}") and list(r1.trajectory.joint_names) == joint_names("joint", STRIP.geometry)
    assert r2.goal == QUADRANT.parse_state("{1,2,5}") and list(r2.trajectory.joint_names) == joint_names("joint", QUADRANT.geometry)
    assert r2.num_moves == plan(QUADRANT, "home", "{1,2,5}").num_moves
    # a strip vertical set the quadrant cannot have
    bad = plan_request(ros, robot2, "ENENENENE")
    assert not bad.success and "has 9 links; this quadrant arm has 5" in bad.message


def test_both_execute_at_once_without_crosstalk(ros, pairs):
    robot1, robot2 = pairs
    n1, n2 = len(robot1.states), len(robot2.states)
    run1 = Execution(ros, robot1, "{1,4,7,9}")
    run2 = Execution(ros, robot2, "{1,2,5}")
    from action_msgs.msg import GoalStatus

    (s1, res1), (s2, res2) = run1.result(), run2.result()
    assert s1 == s2 == GoalStatus.STATUS_SUCCEEDED
    assert res1.success and res2.success, (res1.message, res2.message)
    assert res1.final_state == STRIP.parse_state("{1,4,7,9}")
    assert res2.final_state == QUADRANT.parse_state("{1,2,5}")
    wait_until(lambda: robot1.word() == res1.final_state and robot2.word() == res2.final_state, 5,
               what="both arms at their goals")
    # every state each arm published belongs to it
    assert all(s.arm == "strip" and s.links == 9 for s in robot1.states[n1:])
    assert all(s.arm == "quadrant" and s.links == 5 for s in robot2.states[n2:])
    # (arm/state keeps only the latest state, so a slow reader may skip some)
    assert [f.step for f in run1.feedback] == list(range(1, len(run1.feedback) + 1))
    assert [f.step for f in run2.feedback] == list(range(1, len(run2.feedback) + 1))
