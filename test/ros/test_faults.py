"""Faults around a running goal: the arm killed, the planner killed and restarted, two
arms on one topic, an arm that starts long after the planner.  Real nodes in real
processes; the bounds asserted are the behavioural ones (a dead arm ends a goal within
5 s), measured generously from the test's side."""
from __future__ import annotations

import time

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from ros_support import Execution, Pair, first_execution, plan_request, start_pair, wait_planner_follows, wait_until

ARM = make_arm("strip", links=9)
GOAL = "{1,4,7,9}"
#: The issue's bound: a goal ends this soon after its arm dies.
DEAD_ARM_BOUND = 5.0


def _aborted(run, timeout: float = 30.0):
    from action_msgs.msg import GoalStatus

    status, result = run.result(timeout=timeout)
    assert status == GoalStatus.STATUS_ABORTED and not result.success, (result.message, run.pair.logs())
    return result


def test_a_killed_arm_ends_the_goal_within_5_s_naming_its_topic(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/fault_kill", move_duration=0.5)
    run = Execution(ros, pair, GOAL)
    wait_until(lambda: run.feedback, 15, what="the first step")
    pair.sim.proc.kill()  # SIGKILL: no goodbye on the wire
    killed = time.monotonic()
    result = _aborted(run)
    took = time.monotonic() - killed
    assert took <= DEAD_ARM_BOUND, (took, pair.planner.output())
    assert "/fault_kill/arm/state" in result.message and "alive" in result.message, result.message
    # A goal now fails at once with the reason.
    assert _aborted(Execution(ros, pair, "home"), timeout=5).message.startswith(
        "no arm is alive on /fault_kill/arm/state")
    # Plans from the arm's state say it is stale.
    stale = plan_request(ros, pair, "home")
    assert stale.success and f"start {pair.word()} stale: the arm on /fault_kill/arm/state " \
        "is not alive (last report" in stale.message, stale.message
    assert pair.planner.alive()


def test_a_planner_killed_mid_goal_and_restarted_takes_over(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/fault_planner", move_duration=0.3)
    expected = set(plan(ARM, pair.word(), GOAL).states)
    run = Execution(ros, pair, GOAL)
    wait_until(lambda: len(run.feedback) >= 2, 15, what="two steps")
    pair.planner.proc.kill()
    # The arm finishes the step it was given and stays in a state of the plan.
    time.sleep(1.0)
    stopped = pair.word()
    assert stopped in expected and stopped != ARM.parse_state(GOAL)
    pair.planner = node_processes("planner_node", "--ros-args", "-r", "__ns:=/fault_planner",
                                  "-p", "move_duration:=0.02")
    from robot_pip_planner_interfaces.srv import PlanPath

    client = ros._client(PlanPath, pair.planner_name("plan"))
    answer = wait_planner_follows(client, pair.check_alive)
    assert answer.start == stopped  # the new planner starts from where the arm is
    status, result = Execution(ros, pair, GOAL).result()
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state(GOAL)
    wait_until(lambda: pair.word() == ARM.parse_state(GOAL), 5, what="the arm at the goal")


def test_two_arms_in_one_namespace_are_refused_with_the_count(ros, node_processes):
    # steps of 2 s: the goal runs for 20 s, long enough to see the second arm start
    pair = start_pair(node_processes, ros, ns="/fault_two", move_duration=2.0)
    run = Execution(ros, pair, GOAL)
    wait_until(lambda: run.feedback, 15, what="the first step")
    second = node_processes("sim_arm_node", "--ros-args", "-r", "__ns:=/fault_two")
    wait_until(lambda: "in state" in second.output(), 15, what="the second arm")
    result = _aborted(run)
    assert "2 arms" in result.message and "/fault_two/arm/" in result.message, (result.message, pair.logs())
    refused = _aborted(Execution(ros, pair, "home"), timeout=10)
    assert refused.message.startswith("2 arms publish /fault_two/arm/state; expected exactly one"), \
        (refused.message, pair.logs())
    second.stop()  # one arm again: goals run
    ok = None
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        status, ok = Execution(ros, pair, "home").result()
        if ok.success or "2 arms" not in ok.message:
            break
        time.sleep(0.5)  # until DDS has told the planner that the second arm left
    assert ok is not None and ok.success, (ok and ok.message, pair.logs())


def test_an_arm_started_10_s_after_the_planner_is_used(ros, node_processes):
    planner = node_processes("planner_node", "--ros-args", "-r", "__ns:=/fault_late",
                             "-p", "move_duration:=0.02")
    pair = Pair("/fault_late", planner, planner)
    refused = _aborted(first_execution(ros, pair, GOAL), timeout=5)  # no arm: nothing changes
    assert refused.message == "no arm is alive on /fault_late/arm/state"
    assert "assumed" in plan_request(ros, pair, GOAL).message
    time.sleep(10.0)
    pair.sim = node_processes("sim_arm_node", "--ros-args", "-r", "__ns:=/fault_late")
    from robot_pip_planner_interfaces.srv import PlanPath

    wait_planner_follows(ros._client(PlanPath, pair.planner_name("plan")), pair.check_alive)
    status, result = Execution(ros, pair, GOAL).result()
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state(GOAL)


def test_ctrl_c_shuts_the_planner_down_cleanly_even_mid_goal(ros, node_processes):
    """SIGINT while idle and while a goal runs: exit 0, the goal gets its result (aborted,
    saying why), and nothing on the output but the node's own log lines (no traceback,
    no 'exception was never retrieved' from an abandoned future)."""
    import signal

    from action_msgs.msg import GoalStatus

    idle = start_pair(node_processes, ros, ns="/ctrl_c_idle", time_scale=1.0)
    idle.planner.proc.send_signal(signal.SIGINT)
    assert idle.planner.proc.wait(10) == 0
    pair = start_pair(node_processes, ros, ns="/ctrl_c_goal", time_scale=1.0, move_duration=0.5)
    run = first_execution(ros, pair, "{1,4,7,9}")
    wait_until(lambda: len(run.feedback) >= 2, 20, what="two steps of the goal")
    pair.planner.proc.send_signal(signal.SIGINT)
    status, result = run.result(timeout=10)
    assert status == GoalStatus.STATUS_ABORTED and result.message.startswith("the planner is shutting down after")
    assert pair.planner.proc.wait(10) == 0
    for node in (idle.planner, pair.planner):
        text = node.output()
        assert all(line.startswith(("[INFO]", "[WARN]")) for line in text.splitlines() if line.strip()), text
