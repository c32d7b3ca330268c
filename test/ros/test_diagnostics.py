"""Both nodes publish their status on /diagnostics: subscribed to from this process while
real node processes run (a pair in a namespace, a planner without an arm)."""
from __future__ import annotations

import pytest
from action_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from ros_support import Execution, start_pair, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.ros.diagnostics import DIAGNOSTICS_TOPIC, values

NS = "/diag"
ARM = make_arm("strip", links=9)
ARM_KEYS = {"state", "activity", "commands accepted", "commands rejected", "rejections unanswered", "last command",
            "last command result", "state saved"}
PLANNER_KEYS = {"arm state topic", "arm alive", "arm last report age (s)", "goals run",
                "goals succeeded", "goals aborted", "goals canceled", "plans",
                "last plan latency (s)", "max plan latency (s)"}


@pytest.fixture(scope="module")
def diagnostics(ros):
    """Every DiagnosticArray received on /diagnostics (all namespaces)."""
    received = ros.collect(DiagnosticArray, DIAGNOSTICS_TOPIC)
    yield received
    ros.node.destroy_subscription(received.subscription)


@pytest.fixture(scope="module")
def pair(module_processes, ros, diagnostics):
    return start_pair(module_processes, ros, ns=NS, time_scale=0.0)


def statuses(received, name: str) -> list[DiagnosticStatus]:
    return [s for msg in list(received) for s in msg.status if s.name == name]


def next_status(received, name: str, pred=lambda s: True, what: str = "") -> DiagnosticStatus:
    """The first status named ``name`` received from now on that satisfies ``pred``."""
    seen = len(statuses(received, name))

    def found():
        fresh = statuses(received, name)[seen:]
        return next((s for s in fresh if pred(s)), None)

    return wait_until(found, 15, interval=0.05, what=f"{name} on /diagnostics {what}")


def test_each_node_reports_under_its_full_name(pair, diagnostics):
    arm = next_status(diagnostics, f"{NS}/sim_arm")
    planner = next_status(diagnostics, f"{NS}/robot_pip_planner",
                          lambda s: s.level == DiagnosticStatus.OK, "with level OK")
    assert set(values(arm)) == ARM_KEYS and set(values(planner)) == PLANNER_KEYS
    assert arm.hardware_id == planner.hardware_id == "strip arm, 9 links"
    a = values(arm)
    assert arm.level == DiagnosticStatus.OK, arm.message
    assert (a["state"], a["activity"], a["last command"]) == ("EEEEEEEEE", "idle", "none")
    assert a["commands accepted"] == a["commands rejected"] == "0"
    p = values(planner)
    assert p["arm alive"] == "yes" and p["arm state topic"] == f"{NS}/arm/state"
    assert float(p["arm last report age (s)"]) >= 0.0
    assert p["goals run"] == "0" and int(p["plans"]) >= 1  # start_pair's readiness calls
    assert float(p["last plan latency (s)"]) >= 0.0
    # the nodes of no other namespace use these names
    assert all(s.name.startswith(NS + "/") for s in statuses(diagnostics, arm.name) + [planner])


def test_counters_follow_a_goal(ros, pair, diagnostics):
    goal = ARM.parse_state("{1,4,7,9}")
    steps = plan(ARM, "home", goal).num_steps
    before = values(next_status(diagnostics, f"{NS}/robot_pip_planner"))
    status, result = Execution(ros, pair, "{1,4,7,9}").result()
    assert status == GoalStatus.STATUS_SUCCEEDED, (result.message, pair.logs())
    arm = values(next_status(diagnostics, f"{NS}/sim_arm",
                             lambda s: values(s)["state"] == goal, f"in state {goal}"))
    assert int(arm["commands accepted"]) == steps and arm["commands rejected"] == "0"
    assert arm["last command result"] == "accepted" and arm["activity"] == "idle"
    assert int(arm["last command"]) == pair.states[-1].last_command
    after = values(next_status(diagnostics, f"{NS}/robot_pip_planner",
                               lambda s: values(s)["goals run"] != before["goals run"],
                               "after the goal"))
    assert int(after["goals run"]) == int(before["goals run"]) + 1
    assert int(after["goals succeeded"]) == int(before["goals succeeded"]) + 1
    assert after["goals aborted"] == before["goals aborted"]
    assert int(after["plans"]) > int(before["plans"])
    assert float(after["max plan latency (s)"]) >= float(after["last plan latency (s)"]) >= 0.0


def test_a_rejected_command_warns(ros, pair, diagnostics):
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    from robot_pip_planner.ros.qos import COMMAND_QOS

    before = values(next_status(diagnostics, f"{NS}/sim_arm"))
    pub = ros.node.create_publisher(MoveCommand, pair.topic("arm/move_command"), COMMAND_QOS)
    try:
        wait_until(lambda: pub.get_subscription_count() > 0, 10, what="the arm's subscription")
        pub.publish(MoveCommand(sequence=42, expected_state="NNNNNNNNN", duration=0.0,
                                moves=[Move(links=[9], from_directions="E", to_directions="N")]))
        arm = next_status(diagnostics, f"{NS}/sim_arm", lambda s: values(s)["last command"] == "42",
                          "after command 42")
    finally:
        ros.node.destroy_publisher(pub)
    a = values(arm)
    assert arm.level == DiagnosticStatus.WARN and "last command 42 rejected" in arm.message
    assert int(a["commands rejected"]) == int(before["commands rejected"]) + 1
    assert a["commands accepted"] == before["commands accepted"]
    assert a["last command result"].startswith("rejected: expected state 'NNNNNNNNN'")
    assert a["state"] == before["state"]


def test_a_planner_without_arm_warns(node_processes, diagnostics):
    node_processes("planner_node", "--ros-args", "-r", "__ns:=/lonely")
    planner = next_status(diagnostics, "/lonely/robot_pip_planner")
    p = values(planner)
    assert planner.level == DiagnosticStatus.WARN
    assert planner.message == "no state from the arm on /lonely/arm/state yet"
    assert (p["arm alive"], p["arm last report age (s)"], p["goals run"]) == ("no", "never", "0")
