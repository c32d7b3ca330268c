"""The planner's ``durations`` parameter: the text form of the command line's
``--durations``, for the metric ``time`` only; a bad text stops the node at start-up with
one error line, and is refused at run time with the old model kept."""
from __future__ import annotations

import subprocess

import pytest
from ros_support import BIN_DIR, plan_request, start_pair

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.planner import plan

ARM = make_arm("strip", 9)
GOAL = "{1,4,7,9}"


def least_time(text):
    return plan(ARM, "home", ARM.parse_state(GOAL), "time", durations=parse_durations(text)).duration


def set_durations(ros, pair, text):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    value = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=text)
    response = ros.call(SetParameters, pair.planner_name("set_parameters"),
                        SetParameters.Request(parameters=[Parameter(name="durations", value=value)]))
    return response.results[0]


@pytest.mark.parametrize("text", ["linear:2..0", "kind:corner=1", "x" * 5000])
def test_a_bad_duration_model_stops_the_planner_with_one_error_line(text):
    done = subprocess.run([str(BIN_DIR / "planner_node"), "--ros-args", "-p", f"durations:={text}"],
                          capture_output=True, text=True, timeout=30)
    last = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 2 and last.startswith("error: parameter 'durations': durations "), done.stderr
    assert len(last) < 300


def test_the_duration_model_times_the_time_metric_and_is_checked_when_set(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/durations", move_duration=0.5,
                      planner_args=("-p", "durations:=linear:2..1"))
    answer = plan_request(ros, pair, GOAL, start="home", metric="time")
    assert answer.success and answer.duration == pytest.approx(least_time("linear:2..1")), answer.message
    steps = plan_request(ros, pair, GOAL, start="home", metric="steps")
    assert steps.duration == pytest.approx(0.5 * steps.num_steps)  # the other metrics keep move_duration
    result = set_durations(ros, pair, "linear:2..1*kind:corner=1,flip=0.5")
    assert result.successful
    answer = plan_request(ros, pair, GOAL, start="home", metric="time")
    assert answer.duration == pytest.approx(least_time("linear:2..1*kind:corner=1,flip=0.5"))
    result = set_durations(ros, pair, "linear:-1..1")
    assert not result.successful and result.reason.startswith("parameter 'durations': durations 'linear:-1..1'")
    again = plan_request(ros, pair, GOAL, start="home", metric="time")
    assert again.duration == answer.duration  # the old model stays
    assert set_durations(ros, pair, "").successful
    plain = plan_request(ros, pair, GOAL, start="home", metric="time")
    assert plain.duration == pytest.approx(0.5 * plain.num_steps)  # empty: move_duration per move
