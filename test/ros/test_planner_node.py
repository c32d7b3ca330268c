"""The planner node and the simulated arm as separate processes, driven over DDS."""
from __future__ import annotations

import math

import pytest
from ros_support import Execution, plan_request, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.joint_motion import joint_values
from robot_pip_planner.models.kinematics import joint_names, movable_joints, state_positions
from robot_pip_planner.planning.planner import METRICS, plan
from robot_pip_planner.planning.trajectory import DEFAULT_POINTS_PER_STEP, trajectory_points
from robot_pip_planner.poset.reroot import reroot

ARM = make_arm("strip", links=9)
PAPER_STATE = "{1,4,7,9}"
SLOTS = [j.slot for j in movable_joints(ARM.geometry)]


def positions(word):
    return state_positions(word, ARM.geometry).tolist()


def _as_core(response):
    return [[(tuple(m.links), m.from_directions, m.to_directions) for m in step.moves]
            for step in response.steps]


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("start, goal", [("home", PAPER_STATE), (PAPER_STATE, "home"),
                                         ("NEEEEEEES", "EENESEENE"), ("home", "home")])
def test_plan_service_answers_what_the_core_answers(ros, strip_pair, start, goal, metric):
    response = plan_request(ros, strip_pair, goal, start=start, metric=metric)
    assert response.success, response.message
    expected = plan(ARM, start, goal, metric, move_duration=0.02)
    assert (response.start, response.goal, response.metric) == (expected.start, expected.goal, metric)
    assert (response.num_moves, response.num_steps) == (expected.num_moves, expected.num_steps)
    assert response.duration == pytest.approx(expected.duration)
    assert _as_core(response) == [[tuple(m) for m in step] for step in expected.steps]
    assert [s.state for s in response.steps] == list(expected.states[1:])
    if expected.euclidean_length is None:
        assert math.isnan(response.euclidean_length)
    else:
        assert response.euclidean_length == pytest.approx(expected.euclidean_length)
    traj = response.trajectory
    assert traj.joint_names == joint_names("joint", ARM.geometry)
    assert len(traj.points) == trajectory_points(expected)
    if metric == "euclidean":  # test_euclidean_trajectory_...
        return
    for k, (word, t) in enumerate(zip(expected.states, expected.times, strict=True)):
        point = traj.points[k * DEFAULT_POINTS_PER_STEP]  # every state, at its time
        assert list(point.positions) == pytest.approx(positions(word), abs=1e-12)
        assert point.time_from_start.sec + point.time_from_start.nanosec * 1e-9 == pytest.approx(t)
    assert all(len(p.velocities) == len(SLOTS) for p in traj.points)


def _seconds(duration):
    return duration.sec + duration.nanosec * 1e-9


def test_euclidean_trajectory_passes_every_breakpoint_timed_by_arc_length(ros, strip_pair):
    response = plan_request(ros, strip_pair, PAPER_STATE, start="home", metric="euclidean")
    assert response.success, response.message
    expected = plan(ARM, "home", PAPER_STATE, "euclidean", move_duration=0.02)
    e = expected.euclidean
    points = response.trajectory.points
    assert len(points) == trajectory_points(expected) > len(e.times) > 2
    times = [_seconds(p.time_from_start) for p in points]
    assert times == sorted(times) and times[-1] == pytest.approx(response.duration)
    assert list(points[0].positions) == positions(expected.start)
    assert list(points[-1].positions) == pytest.approx(positions(expected.goal), abs=1e-12)
    partial = [k for k, vertex in enumerate(e.vertices) if not vertex]
    assert partial, "the geodesic of this plan crosses a square diagonally"
    for k, s in enumerate(e.times):  # every breakpoint is a point, at its time (arc length)
        i = min(range(len(times)), key=lambda i: abs(times[i] - s * response.duration))
        assert times[i] == pytest.approx(s * response.duration, abs=2e-9)
        moving = e.in_progress(k)
        want = joint_values(e.base_states[k], [m for m, _ in moving], [f for _, f in moving])[SLOTS]
        assert list(points[i].positions) == pytest.approx(want.tolist(), abs=1e-9)
        if k in partial:  # between states: not any state's values
            assert all(list(points[i].positions) != pytest.approx(positions(w)) for w in e.base_states)


def test_empty_start_means_the_arms_current_state(ros, strip_pair):
    response = plan_request(ros, strip_pair, PAPER_STATE)
    assert response.success, response.message
    assert response.start == strip_pair.word()
    assert response.metric == "steps"


@pytest.mark.parametrize("start, goal, metric, message", [
    ("", "EEX", "", r"'X' at link 3 is not a direction"),
    ("", "EEEE", "", r"has 4 links; this strip arm has 9"),
    ("{1,2}", "home", "", r"adjacent"),
    ("", "home", "fastest", r"unknown metric 'fastest' \(choose from: moves, steps, time"),
    ("", "{12}", "steps", r"outside 1\.\.9"),
])
def test_bad_plan_requests_answer_success_false_and_the_node_keeps_serving(
        ros, strip_pair, start, goal, metric, message):
    import re

    response = plan_request(ros, strip_pair, goal, start=start, metric=metric)
    assert not response.success
    assert re.search(message, response.message), response.message
    assert plan_request(ros, strip_pair, "home", start=PAPER_STATE).success
    strip_pair.check_alive()


def test_get_pip_returns_the_core_pip_with_the_current_ideal(ros, strip_pair):
    from robot_pip_planner_interfaces.srv import GetPip

    response = ros.call(GetPip, strip_pair.planner_name("get_pip"), GetPip.Request())
    assert response.success, response.message
    pip = ARM.pip
    assert response.root == ARM.home
    assert len(response.elements) == len(pip) == len(response.element_moves)
    assert list(zip(response.cover_lower, response.cover_upper, strict=True)) == [tuple(c) for c in pip.covers()]
    assert list(zip(response.inconsistent_a, response.inconsistent_b, strict=True)) == []
    assert response.element_moves == [str(ARM.describe_element(i)) for i in range(len(pip))]
    assert response.current_state == strip_pair.word()
    assert set(response.current_ideal) == set(ARM.ideal(strip_pair.word()))


def test_get_pip_rerooted_at_a_state(ros, strip_pair):
    from robot_pip_planner_interfaces.srv import GetPip

    from robot_pip_planner.poset.ideals import is_consistent_ideal

    response = ros.call(GetPip, strip_pair.planner_name("get_pip"), GetPip.Request(root=PAPER_STATE))
    assert response.success, response.message
    root = ARM.parse_state(PAPER_STATE)
    rerooted = reroot(ARM.pip, ARM.ideal(root))
    assert response.root == root
    assert list(zip(response.cover_lower, response.cover_upper, strict=True)) == [tuple(c) for c in rerooted.covers()]
    pairs = list(zip(response.inconsistent_a, response.inconsistent_b, strict=True))
    assert pairs == [tuple(p) for p in rerooted.minimal_inconsistent_pairs()] and pairs
    # The current state's ideal in P_root is the set of elements separating it from the root.
    assert is_consistent_ideal(rerooted, set(response.current_ideal))
    assert len(response.current_ideal) == len(ARM.ideal(root) ^ ARM.ideal(response.current_state))
    # Leaving the root across element i is its home move, undone if i is in the root's ideal.
    for i in ARM.ideal(root):
        assert response.element_moves[i] == str(ARM.describe_element(i).inverse())

    bad = ros.call(GetPip, strip_pair.planner_name("get_pip"), GetPip.Request(root="NN"))
    assert not bad.success and "has 2 links" in bad.message


def test_execute_reaches_the_goal_with_one_feedback_per_step(ros, strip_pair):
    from action_msgs.msg import GoalStatus

    for goal in (PAPER_STATE, "home"):
        start = strip_pair.word()
        expected = plan(ARM, start, goal)
        run = Execution(ros, strip_pair, goal)
        assert run.handle.accepted
        status, result = run.result()
        assert status == GoalStatus.STATUS_SUCCEEDED, result.message
        assert result.success and result.final_state == expected.goal
        assert [f.step for f in run.feedback] == list(range(1, expected.num_steps + 1))
        assert {f.num_steps for f in run.feedback} == {expected.num_steps}
        assert [f.state for f in run.feedback] == list(expected.states[1:])
        wait_until(lambda goal=expected.goal: strip_pair.word() == goal, 5, what="arm/state at the goal")
        assert list(strip_pair.states[-1].vertical) == list(ARM.vertical(expected.goal))


def test_late_subscriber_gets_the_current_state(ros, strip_pair):
    from robot_pip_planner_interfaces.msg import ArmState

    from robot_pip_planner.ros.qos import STATE_QOS

    _status, result = Execution(ros, strip_pair, "{2,5}").result()
    assert result.success, result.message
    late_arm = ros.collect(ArmState, strip_pair.topic("arm/state"), STATE_QOS)
    late_view = ros.collect(ArmState, strip_pair.planner_name("state"), STATE_QOS)
    wait_until(lambda: late_arm and late_view, 10, what="transient-local states")
    assert late_arm[-1].word == late_view[-1].word == ARM.parse_state("{2,5}")
    assert late_arm[-1].arm == "strip" and late_arm[-1].links == 9 and late_arm[-1].width == 1
    assert late_arm[-1].last_command > 0


def test_invalid_goals_are_aborted_with_a_message(ros, strip_pair):
    from action_msgs.msg import GoalStatus

    status, result = Execution(ros, strip_pair, "{3,4}").result()
    assert status == GoalStatus.STATUS_ABORTED
    assert not result.success and "adjacent" in result.message, strip_pair.logs()
    status, result = Execution(ros, strip_pair, "home", metric="shortest").result()
    assert status == GoalStatus.STATUS_ABORTED and "unknown metric" in result.message
    assert result.final_state == strip_pair.word()


def _set_parameter(ros, pair, name, value):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
    response = ros.call(SetParameters, pair.planner_name("set_parameters"),
                        SetParameters.Request(parameters=[Parameter(name=name, value=pv)]))
    return response.results[0]


def test_move_duration_is_validated_at_run_time(ros, strip_pair):
    result = _set_parameter(ros, strip_pair, "move_duration", -1.0)
    assert not result.successful
    assert _set_parameter(ros, strip_pair, "move_duration", 0.02).successful


def test_cancel_stops_between_steps(ros, strip_pair):
    from action_msgs.msg import GoalStatus

    Execution(ros, strip_pair, "home").result()
    wait_until(lambda: strip_pair.word() == ARM.home, 5, what="home")
    assert _set_parameter(ros, strip_pair, "move_duration", 0.25).successful
    try:
        expected = plan(ARM, "home", PAPER_STATE)
        run = Execution(ros, strip_pair, PAPER_STATE)
        wait_until(lambda: run.feedback, 10, what="the first feedback")
        cancel = run.cancel()
        assert len(cancel.goals_canceling) == 1
        status, result = run.result()
        assert status == GoalStatus.STATUS_CANCELED
        assert not result.success and "canceled after" in result.message
        done = len(run.feedback)
        assert 1 <= done < expected.num_steps
        # The arm stopped at a state of the plan, after a whole step.
        assert result.final_state == expected.states[done]
        wait_until(lambda: strip_pair.word() == expected.states[done], 5, what="the arm to stop")
    finally:
        assert _set_parameter(ros, strip_pair, "move_duration", 0.02).successful


def test_a_second_goal_is_aborted_with_the_reason_while_one_runs(ros, strip_pair):
    from action_msgs.msg import GoalStatus

    assert _set_parameter(ros, strip_pair, "move_duration", 0.1).successful
    try:
        goal = "home" if strip_pair.word() != ARM.home else PAPER_STATE
        first = Execution(ros, strip_pair, goal)
        second = Execution(ros, strip_pair, goal)
        assert first.handle.accepted and second.handle.accepted
        status, result = second.result()
        assert status == GoalStatus.STATUS_ABORTED and not result.success
        assert result.message == "another goal is executing"
        assert first.result()[1].success
    finally:
        assert _set_parameter(ros, strip_pair, "move_duration", 0.02).successful
