"""Parameters: the shipped params file, overrides, and start-up validation."""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from ros_support import BIN_DIR, Execution, plan_request, start_pair, wait_until

from robot_pip_planner.app.model_options import ARM_KINDS

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "config" / "robot_pip_planner.yaml"


def _get_parameters(ros, node: str, names: list[str]) -> dict:
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python

    answer = ros.call(GetParameters, f"{node}/get_parameters", GetParameters.Request(names=names))
    return {n: parameter_value_to_python(v) for n, v in zip(names, answer.values, strict=True)}


def test_shipped_params_file_configures_both_nodes(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/cfg",
                      planner_args=("--params-file", str(CONFIG), "-p", "move_duration:=0.05"),
                      sim_args=("--params-file", str(CONFIG), "-p", "time_scale:=0.0"))
    planner = _get_parameters(ros, "/cfg/robot_pip_planner",
                              ["arm", "links", "width", "initial_state", "joint_prefix",
                               "move_duration", "step_timeout", "max_replans"])
    assert planner == {"arm": "strip", "links": 9, "width": 0, "initial_state": "home",
                       "joint_prefix": "joint", "move_duration": 0.05,  # a later -p beats the file
                       "step_timeout": 10.0, "max_replans": 3}
    sim = _get_parameters(ros, "/cfg/sim_arm", ["arm", "links", "time_scale", "publish_rate",
                                                "frame_id"])
    assert sim == {"arm": "strip", "links": 9, "time_scale": 0.0, "publish_rate": 10.0,
                   "frame_id": "world"}
    _status, result = Execution(ros, pair, "{1,4,7,9}").result()
    assert result.success, pair.logs()


def test_a_params_file_sets_the_arm(ros, node_processes, tmp_path):
    params = tmp_path / "quadrant.yaml"
    params.write_text(
        "/**:\n"
        "  ros__parameters:\n"
        "    arm: quadrant\n"
        "    links: 4\n"
        "    initial_state: '{2,4}'\n"
        "    joint_prefix: q\n"
        "/**/robot_pip_planner:\n"
        "  ros__parameters:\n"
        "    move_duration: 0.5\n")
    pair = start_pair(node_processes, ros, ns="/cfg2", arm="quadrant", links=4,
                      planner_args=("--params-file", str(params)),
                      sim_args=("--params-file", str(params), "-p", "time_scale:=0.0"))
    wait_until(lambda: pair.word() == "ENEN", 10, what="the arm in {2,4}")
    response = plan_request(ros, pair, "home")
    assert response.success, response.message
    assert response.start == "ENEN"
    assert response.trajectory.joint_names == ["q1_ne", "q2_ne", "q3_ne", "q4_roll", "q4_pitch", "q4_yaw"]
    assert response.duration == pytest.approx(0.5 * len(response.steps))


def _run(entry: str, *params: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN_DIR / entry), "--ros-args", *params],
                          capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("entry", ["planner_node", "sim_arm_node"])
@pytest.mark.parametrize("params, message", [
    (("-p", "arm:=hexapod"),
     f"error: parameter 'arm': unknown arm 'hexapod' (choose from: {', '.join(ARM_KINDS)})"),
    (("-p", "links:=0"), "error: parameter 'links':"),
    (("-p", "links:=nine"), "error: parameter 'links':"),
    (("-p", "arm:=strip", "-p", "width:=3"),
     "error: parameters 'arm'/'links'/'width': the strip arm with 9 links has width 1, not 3"),
    (("-p", "initial_state:=NNEEEEEEE"),
     "error: parameter 'initial_state': state 'NNEEEEEEE': link 2 leaves the grid"),
    (("-p", "initial_state:='{3,4}'"), "error: parameter 'initial_state': vertical positions 3 and 4"),
])
def test_bad_parameters_stop_the_node_with_one_error_line(entry, params, message):
    done = _run(entry, *params)
    assert done.returncode == 2, done.stderr
    assert message in done.stderr.strip().splitlines()[-1], done.stderr


def test_bad_time_scale_and_move_duration():
    done = _run("sim_arm_node", "-p", "time_scale:=-1.0")
    assert done.returncode == 2 and "parameter 'time_scale'" in done.stderr
    done = _run("planner_node", "-p", "move_duration:=0.0")
    assert done.returncode == 2 and "parameter 'move_duration'" in done.stderr
    done = _run("planner_node", "-p", "move_duration:=1")
    assert done.returncode == 2 and "parameter 'move_duration'" in done.stderr
