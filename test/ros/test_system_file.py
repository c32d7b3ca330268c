"""A planner and a simulated arm on a reconfigurable system from YAML (``system_file``)."""
from __future__ import annotations

import subprocess

import pytest

from robot_pip_planner.planning.planner import plan
from robot_pip_planner.systems.system_model import load_system_model
from ros_support import BIN_DIR, Execution, plan_request, start_pair, wait_until

SYSTEM = load_system_model("hexagonal_robot")
GOAL = "000000110000011100000000"

#: A system whose state complex is a cycle of three edges: not simply connected.
CYCLE = """\
name: three labels in a cycle
labels: [0, 1, 2]
vertices: [v]
home: [0]
generators:
  - {name: a, cells: [v], from: [0], to: [1]}
  - {name: b, cells: [v], from: [1], to: [2]}
  - {name: c, cells: [v], from: [2], to: [0]}
"""


@pytest.fixture(scope="module")
def hex_pair(module_processes, ros):
    system = ("-p", "system_file:=hexagonal_robot")
    return start_pair(module_processes, ros, ns="/hex", planner_args=system,
                      sim_args=(*system, "-p", "time_scale:=0.0"))


def test_a_pair_on_a_yaml_system_plans_and_executes(ros, hex_pair):
    from action_msgs.msg import GoalStatus

    assert hex_pair.word() == SYSTEM.home
    state = hex_pair.states[-1]
    assert (state.arm, state.links, state.width, list(state.vertical)) == (SYSTEM.name, 24, 0, [])
    response = plan_request(ros, hex_pair, GOAL, start="home")
    assert response.success, response.message
    expected = plan(SYSTEM, "home", GOAL, move_duration=0.02)
    assert (response.num_steps, response.num_moves) == (expected.num_steps, expected.num_moves)
    assert [s.state for s in response.steps] == list(expected.states[1:])
    assert list(response.trajectory.joint_names) == [] and list(response.trajectory.points) == []
    # the moves travel as the generators' cells and local states, and the arm applies them
    status, result = Execution(ros, hex_pair, GOAL).result()
    assert status == GoalStatus.STATUS_SUCCEEDED and result.final_state == GOAL, hex_pair.logs()
    wait_until(lambda: hex_pair.word() == GOAL, 5, what="the system at the goal")
    assert plan_request(ros, hex_pair, "home").num_steps == plan(SYSTEM, GOAL, "home").num_steps


def test_get_pip_of_a_system(ros, hex_pair):
    from robot_pip_planner_interfaces.srv import GetPip

    response = ros.call(GetPip, hex_pair.planner_name("get_pip"), GetPip.Request())
    assert response.success, response.message
    assert len(response.elements) == len(SYSTEM.pip)
    assert response.element_moves == [str(SYSTEM.describe_element(i)) for i in range(len(SYSTEM.pip))]


def _run(entry: str, *params: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN_DIR / entry), "--ros-args", *params],
                          capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("entry, text, message", [
    ("planner_node", CYCLE, "is not CAT(0), so it has no PIP"),
    ("sim_arm_node", CYCLE, "is not CAT(0), so it has no PIP"),
    ("planner_node", "name: [x\n", "not valid YAML"),
])
def test_a_bad_system_file_stops_the_node_with_one_error_line(tmp_path, entry, text, message):
    f = tmp_path / "system.yaml"
    f.write_text(text)
    done = _run(entry, "-p", f"system_file:={f}")
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert lines[-1].startswith("error: parameter 'system_file': ") and message in lines[-1], done.stderr
