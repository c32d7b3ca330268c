"""A planner and a simulated arm for a long tunnel arm, whose coral PIP is huge."""
from __future__ import annotations

import pytest

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.app.requests import MAX_DESCRIBED_ELEMENTS
from ros_support import plan_request, start_pair

LINKS = 100
ARM = make_arm("tunnel", LINKS, 2)
GOAL = "NNEESS" + "E" * (LINKS - 6)


@pytest.fixture(scope="module")
def tunnel_pair(module_processes, ros):
    width = ("-p", "width:=2")
    return start_pair(module_processes, ros, ns="/tunnel", arm="tunnel", links=LINKS,
                      planner_args=width, sim_args=(*width, "-p", "time_scale:=0.0"))


def test_a_tunnel_arm_with_a_huge_pip_plans_and_refuses_to_list_it(ros, tunnel_pair):
    from robot_pip_planner_interfaces.srv import GetPip

    assert ARM.pip.size > MAX_DESCRIBED_ELEMENTS
    assert f"PIP of {ARM.pip.size} elements" in tunnel_pair.planner.output()
    assert tunnel_pair.states[-1].width == 2
    for metric in ("steps", "euclidean"):
        response = plan_request(ros, tunnel_pair, GOAL, start="home", metric=metric)
        assert response.success, response.message
        expected = plan(ARM, "home", GOAL, metric, move_duration=0.02)
        assert (response.num_moves, response.num_steps) == (expected.num_moves, expected.num_steps)
    pip = ros.call(GetPip, tunnel_pair.planner_name("get_pip"), GetPip.Request())
    assert not pip.success and list(pip.elements) == []
    assert f"has {ARM.pip.size} elements; at most MAX_DESCRIBED_ELEMENTS = {MAX_DESCRIBED_ELEMENTS}" in pip.message
    assert plan_request(ros, tunnel_pair, "home", start=GOAL).success
    tunnel_pair.check_alive()
