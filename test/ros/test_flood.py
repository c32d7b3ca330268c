"""A flood of rejected commands from a separate publisher process (``flood_publisher.py``,
as fast as it can, 50 commanders) while the planner runs a goal: real nodes in real
processes over DDS.

On the shared ``arm/move_command`` the flood fills only that topic's queue; the
planner's own ``arm/planner/move_command`` stays free, so its goal succeeds without a
replan.  Afterwards ``/diagnostics`` counts the rejections, their answers stay within
the budget, and the log sums them up in a few lines whose counts add up to the
diagnostics' count.  Flooding the planner's topic too guarantees less: no node dies,
the goal ends (succeeds, or aborts with the arm's reason), and once the flood stops the
next goal succeeds.
"""
from __future__ import annotations

import re
import sys
import time
from pathlib import Path

from action_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from ros_support import Execution, ProcessGroup, RosClient, start_pair, wait_until

from robot_pip_planner.app.simulated_arm import DEFAULT_ANSWERS_PER_SECOND
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.ros.command_intake import COMMAND_TOPICS, PLANNER_COMMAND_TOPIC
from robot_pip_planner.ros.diagnostics import DIAGNOSTICS_TOPIC, values
from robot_pip_planner.ros.sim_arm_node import REJECTION_LOG_PERIOD

ARM = make_arm("strip", links=9)
#: The issue's flood: 25 s from one publisher, a goal of a few steps during it.
FLOOD_SECONDS = 25.0
GOAL = "{1,4,7,9}"
#: Seconds of flood before the goal is sent (the arm's queue is full by then).
LEAD = 3.0
PUBLISHER = Path(__file__).with_name("flood_publisher.py")
SUMMARY = re.compile(r"rejected (\d+) commands? \(")


def _flood(group: ProcessGroup, ns: str, topics: list[str]):
    flood = group([sys.executable, str(PUBLISHER)], *(f"{ns}/{t}" for t in topics),
                  "--seconds", str(FLOOD_SECONDS))
    wait_until(lambda: "flooding" in flood.output() or not flood.alive(), 40, what=f"the flood\n{flood.output()}")
    assert flood.alive(), flood.output()
    return flood


def _published(flood) -> int:
    assert flood.proc.wait(FLOOD_SECONDS + 30) == 0, flood.output()
    found = re.search(r"published (\d+) commands", flood.output())
    assert found, flood.output()
    return int(found.group(1))


def _arm_values(ros: RosClient, name: str, after: float) -> dict[str, str]:
    """The arm's diagnostics, the first published later than ``after`` (monotonic)."""
    latest: list[dict[str, str]] = []

    def on_array(msg: DiagnosticArray) -> None:
        latest.extend(values(s) for s in msg.status if s.name == name and time.monotonic() > after)

    sub = ros.node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_array, 10)
    try:
        return wait_until(lambda: latest and latest[-1], 20, interval=0.1, what=f"{name} on /diagnostics")
    finally:
        ros.node.destroy_subscription(sub)


def _summaries(output: str) -> list[int]:
    return [int(m.group(1)) for m in SUMMARY.finditer(output)]


def test_a_goal_during_a_flood_of_the_shared_topic_succeeds_without_a_replan(ros, node_processes):
    ns = "/flood_shared"
    pair = start_pair(node_processes, ros, ns=ns, move_duration=0.3)
    started = time.monotonic()
    steps = len(plan(ARM, pair.word(), GOAL).steps)
    assert steps >= 3
    flood = _flood(node_processes, ns, ["arm/move_command"])
    time.sleep(LEAD)
    status, result = Execution(ros, pair, GOAL).result(timeout=FLOOD_SECONDS)
    assert flood.alive(), "the goal must run during the flood"
    assert status == GoalStatus.STATUS_SUCCEEDED and result.success, (result.message, pair.logs())
    assert result.message == f"reached {ARM.parse_state(GOAL)} in {steps} steps", result.message
    assert "replan" not in pair.planner.output(), pair.planner.output()
    assert pair.word() == ARM.parse_state(GOAL)

    published = _published(flood)
    ended = time.monotonic()
    time.sleep(REJECTION_LOG_PERIOD + 1.0)  # the last summary line
    arm = _arm_values(ros, f"{ns}/sim_arm", after=time.monotonic())
    rejected, unanswered = int(arm["commands rejected"]), int(arm["rejections unanswered"])
    assert 0 < rejected <= published, (rejected, published)
    assert unanswered > 0, arm  # the budget ran out
    # Answers are spent from one budget per topic: at most its rate, and as many at once.
    answered = rejected - unanswered
    assert answered <= DEFAULT_ANSWERS_PER_SECOND * (ended - started + 1.0), (answered, ended - started)
    log = pair.sim.output()
    counts = _summaries(log)
    assert sum(counts) == rejected, (counts, rejected)
    lines = log.count("\n")
    assert lines <= (time.monotonic() - started) / REJECTION_LOG_PERIOD + 20, log[-3000:]
    pair.check_alive()


def test_a_flood_of_both_topics_locks_nobody_out(ros, node_processes):
    ns = "/flood_both"
    pair = start_pair(node_processes, ros, ns=ns, move_duration=0.3)
    assert PLANNER_COMMAND_TOPIC in COMMAND_TOPICS
    flood = _flood(node_processes, ns, list(COMMAND_TOPICS))
    time.sleep(LEAD)
    status, result = Execution(ros, pair, GOAL).result(timeout=FLOOD_SECONDS * 3)
    if status != GoalStatus.STATUS_SUCCEEDED:  # the planner's commands may be lost with the flood's
        assert status == GoalStatus.STATUS_ABORTED, (status, result.message)
        assert "internal error" not in result.message and re.search(r"command \d+|arm", result.message), \
            result.message
    published = _published(flood)
    pair.check_alive()
    # Once the flood is over the planner commands the arm again.
    status, result = Execution(ros, pair, "home").result(timeout=30)
    assert status == GoalStatus.STATUS_SUCCEEDED and result.success, (result.message, pair.logs())
    assert pair.word() == ARM.parse_state("home")
    arm = _arm_values(ros, f"{ns}/sim_arm", after=time.monotonic())
    assert 0 < int(arm["commands rejected"]) <= published + 50, arm
    pair.check_alive()
