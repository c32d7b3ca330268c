"""A planner and a simulated arm on any PIP from a file (``pip_file``)."""
from __future__ import annotations

import json
import subprocess

import pytest
from ros_support import BIN_DIR, Execution, plan_request, start_pair, wait_until

from robot_pip_planner.models.pip_file import load_pip_file
from robot_pip_planner.planning.planner import plan

#: a < b, a < c, b < d; c and d inconsistent (and so, upward, nothing else).
PIP_DATA = {"elements": ["a", "b", "c", "d", "e"], "less": [["a", "b"], ["a", "c"], ["b", "d"]],
            "inconsistent": [["c", "d"]]}
GOAL = "{a,b,d,e}"


@pytest.fixture(scope="module")
def pip_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("pip") / "p.json"
    path.write_text(json.dumps(PIP_DATA))
    return path


@pytest.fixture(scope="module")
def pip_pair(module_processes, ros, pip_path):
    params = ("-p", f"pip_file:={pip_path}")
    return start_pair(module_processes, ros, ns="/pipfile", planner_args=params,
                      sim_args=(*params, "-p", "time_scale:=0.0", "-p", "initial_state:='{a,c}'"))


def test_a_pair_on_a_pip_file_plans_and_executes(ros, pip_pair, pip_path):
    from action_msgs.msg import GoalStatus

    model = load_pip_file(pip_path)
    wait_until(lambda: pip_pair.word() == "{a,c}", 10, what="the arm's first state")
    state = pip_pair.states[-1]
    assert (state.arm, state.links, state.width, list(state.vertical)) == ("pip", 5, 0, [])
    response = plan_request(ros, pip_pair, GOAL)
    assert response.success, response.message
    expected = plan(model, "{a,c}", GOAL, move_duration=0.02)
    assert (response.num_steps, response.num_moves) == (expected.num_steps, expected.num_moves) == (2, 4)
    assert [s.state for s in response.steps] == list(expected.states[1:])
    first = [(list(m.links), m.from_directions, m.to_directions) for m in response.steps[0].moves]
    assert sorted(first) == [([2], "out", "in"), ([3], "in", "out"), ([5], "out", "in")]
    status, result = Execution(ros, pip_pair, GOAL).result()
    assert status == GoalStatus.STATUS_SUCCEEDED and result.final_state == GOAL, pip_pair.logs()
    wait_until(lambda: pip_pair.word() == GOAL, 5, what="the arm at the goal")


def _run(entry: str, *params: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN_DIR / entry), "--ros-args", *params],
                          capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("entry", ["planner_node", "sim_arm_node"])
def test_a_bad_pip_file_stops_the_node_with_one_error_line(tmp_path, entry):
    f = tmp_path / "p.json"
    f.write_text(json.dumps({"elements": ["a", "b"], "less": [["a", "b"], ["b", "a"]]}))
    done = _run(entry, "-p", f"pip_file:={f}")
    assert done.returncode == 2, done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("error: parameter 'pip_file': PIP file") and "cycle: a < b < a" in last, done.stderr


def test_get_pip_of_a_pip_file(ros, pip_pair):
    from robot_pip_planner_interfaces.srv import GetPip

    response = ros.call(GetPip, pip_pair.planner_name("get_pip"), GetPip.Request())
    assert response.success, response.message
    assert list(response.elements) == PIP_DATA["elements"]
