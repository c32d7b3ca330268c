"""The transport-free executor against a scripted in-process arm: success, rejections,
timeouts, replans, cancel, a lost arm, one goal at a time (the same behaviour over DDS is
in ``test/ros/test_executor_dds.py``)."""
from __future__ import annotations

import threading
import time

import pytest
from oracles.reference import reference_arm
from scripted_arm import ScriptedArm, wait_until

from robot_pip_planner.app.commander import MAX_RENEWALS, Commander, addressed_to
from robot_pip_planner.app.executor import ANOTHER_GOAL, ExecutionLimits, GoalExecutor
from robot_pip_planner.app.links import InProcessLink
from robot_pip_planner.app.tracker import ArmTracker
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.moves import WireMove
from robot_pip_planner.planning.planner import plan

ARM = make_arm("strip", 9)
HOME = ARM.home
GOAL = ARM.parse_state("{1,4,7,9}")  # 19 moves in 10 steps from home


def rig(script=None, *, word=HOME, time_scale=0.0, limits=None, start=True, book=None):
    link = InProcessLink()
    tracker = ArmTracker(HOME, accepts=lambda who: addressed_to("planner", who))
    link.attach(tracker)
    arm = ScriptedArm(link, reference_arm("strip", 9), word, script=script, time_scale=time_scale, book=book)
    if start:
        arm.start()
    warnings: list[str] = []
    commander = Commander("planner", link, tracker, first_sequence=100, warn=warnings.append)
    executor = GoalExecutor(
        commander, plan=lambda a, b, metric: plan(ARM, a, b, metric, move_duration=0.05),
        encode=lambda step: [WireMove(*ARM.encode_move(m)) for m in step],
        limits=lambda: limits or ExecutionLimits(step_timeout=0.5, max_replans=3, arm_lost_timeout=0.3),
        warn=warnings.append)
    return executor, arm, link, warnings


def test_a_goal_is_executed_step_by_step_with_feedback():
    executor, arm, link, warnings = rig()
    feedback = []
    out = executor.execute(GOAL, "steps", feedback=lambda k, n, state: feedback.append((k, n, state)))
    assert out.success and out.ending == "succeed" and out.message == f"reached {GOAL} in 10 steps"
    assert arm.word == GOAL and [k for k, _, _ in feedback] == list(range(1, 11))
    p = plan(ARM, HOME, GOAL, "steps")
    assert [state for _, _, state in feedback] == list(p.states[1:])
    assert [c.expected_state for c in link.sent] == list(p.states[:-1])
    assert [c.sequence for c in link.sent] == list(range(101, 111)) and not warnings


def test_a_goal_already_reached_sends_nothing():
    executor, _arm, link, _ = rig(word=GOAL)
    out = executor.execute(GOAL, "steps")
    assert out.success and out.message == f"reached {GOAL} in 0 steps" and not link.sent


@pytest.mark.parametrize("code", ["REJECTED_ILLEGAL_MOVE", "REJECTED_MALFORMED", "REJECTED_INTERNAL"])
def test_a_rejected_step_is_replanned_from_the_arms_state(code):
    executor, _arm, link, warnings = rig({3: f"reject:{code}"})
    out = executor.execute(GOAL, "steps")
    assert out.success and out.message == f"reached {GOAL} in 10 steps (1 replans)", out
    assert len(warnings) == 1 and "rejected by the arm: scripted rejection" in warnings[0]
    assert len(link.sent) == 11 and link.sent[3].expected_state == link.sent[2].expected_state


def test_a_disturbed_arm_is_replanned_from_where_it_is():
    other = ARM.parse_state("{2,5}")
    executor, arm, link, warnings = rig({4: f"disturb:{other}"})
    out = executor.execute(GOAL, "steps")
    assert out.success and "(1 replans)" in out.message and arm.word == GOAL
    assert f"replanning from {other}" in warnings[0]
    assert link.sent[4].expected_state == other  # the new plan starts where the arm is


def test_an_unanswered_step_times_out_and_replans_at_most_max_replans_times():
    limits = ExecutionLimits(step_timeout=0.2, max_replans=2, arm_lost_timeout=1.0)
    executor, _arm, link, warnings = rig({1: "silent", 2: "silent", 3: "silent"}, limits=limits)
    t0 = time.monotonic()
    out = executor.execute(GOAL, "steps")
    assert not out.success and out.ending == "abort"
    assert out.message.endswith("giving up after 2 replans") and "no answer from the arm within" in out.message
    assert len(link.sent) == 3 and len(warnings) == 2
    assert time.monotonic() - t0 < 3 * (2 * 0.05 + 0.2) + 1.0


def test_a_busy_arm_is_waited_for_then_replanned():
    executor, _arm, _link, warnings = rig({2: "busy"})
    out = executor.execute(GOAL, "steps")
    assert out.success and "(1 replans)" in out.message and "busy" in warnings[0]


def test_a_rejected_copy_of_a_command_does_not_stop_the_original():
    executor, arm, _link, warnings = rig({2: "duplicate"}, time_scale=1.0)
    out = executor.execute(GOAL, "steps")
    assert out.success and out.message == f"reached {GOAL} in 10 steps" and not warnings
    assert any(s.code == 12 for s in arm.statuses)


def test_cancel_between_steps():
    executor, _arm, link, _ = rig(time_scale=1.0)
    steps = []
    out = executor.execute(GOAL, "steps", cancelled=lambda: len(steps) >= 3,
                           feedback=lambda k, n, s: steps.append(k))
    assert not out.success and out.ending == "canceled" and out.message == "canceled after 3 steps"
    assert len(link.sent) == 3


def test_an_arm_lost_mid_goal_ends_it_within_the_lost_timeout():
    limits = ExecutionLimits(step_timeout=5.0, max_replans=3, arm_lost_timeout=0.3)
    executor, _arm, _link, _ = rig({4: "die"}, limits=limits)
    t0 = time.monotonic()
    out = executor.execute(GOAL, "steps")
    took = time.monotonic() - t0
    assert not out.success and out.ending == "abort" and took < 2.0, (took, out)
    assert out.message.startswith("the arm on in-process arm is not alive") and "after 3 steps" in out.message


def test_a_goal_without_a_live_arm_fails_at_once():
    executor, _arm, link, _ = rig()
    link.set_alive(False)
    out = executor.execute(GOAL, "steps")
    assert not out.success and out.message == "no arm is alive on in-process arm" and not link.sent


def test_a_goal_waits_for_the_first_report_at_most_step_timeout():
    executor, _arm, _link, _ = rig(start=False, limits=ExecutionLimits(step_timeout=0.2))
    t0 = time.monotonic()
    out = executor.execute(GOAL, "steps")
    assert not out.success and out.message == "no state from the arm on in-process arm within 0.2 s"
    assert 0.15 < time.monotonic() - t0 < 1.5


def test_one_goal_at_a_time():
    executor, _arm, _link, _ = rig(time_scale=1.0)
    results = {}
    first = threading.Thread(target=lambda: results.setdefault("first", executor.execute(GOAL, "steps")))
    first.start()
    assert wait_until(lambda: executor.busy)
    second = executor.execute(HOME, "steps")
    first.join()
    assert second.message == ANOTHER_GOAL and not second.success
    assert results["first"].success and not executor.busy


def test_bad_plans_end_the_goal_with_the_planners_message():
    executor, _arm, link, _ = rig()
    out = executor.execute(GOAL, "shortest")
    assert not out.success and out.ending == "abort" and "metric" in out.message and not link.sent


def test_closing_the_tracker_ends_a_waiting_goal():
    limits = ExecutionLimits(step_timeout=30.0, max_replans=3, arm_lost_timeout=30.0)
    executor, _arm, link, _ = rig({1: "silent"}, limits=limits)
    out = {}
    t = threading.Thread(target=lambda: out.setdefault("r", executor.execute(GOAL, "steps")))
    t.start()
    assert wait_until(lambda: link.sent)
    t0 = time.monotonic()
    executor.commander.tracker.close()
    t.join(5.0)
    assert not t.is_alive() and time.monotonic() - t0 < 1.0
    assert out["r"].message == "the planner is shutting down after 0 steps"


def test_a_name_spoofed_with_the_largest_number_is_left_for_a_fresh_one_within_the_step():
    """Someone sent a command in the planner's name with sequence 2**64 - 1, and the arm
    carried it out: every later number of that name is stale.  The commander takes a
    fresh identity at the first stale answer and the goal goes on without a replan."""
    executor, arm, link, warnings = rig(book={"planner": 2**64 - 1})
    out = executor.execute(GOAL, "steps")
    assert out.success and out.message == f"reached {GOAL} in 10 steps", out
    assert len(warnings) == 1 and "was stale" in warnings[0] and "continuing as planner~" in warnings[0]
    names = [c.commander for c in link.sent]
    assert names[0] == "planner" and len(set(names[1:])) == 1 and names[1].startswith("planner~")
    assert arm.word == GOAL and executor.commander.renewals == 1


def test_a_commander_renews_at_most_max_renewals_times_a_step():
    class EveryNameIsTaken(dict):
        def get(self, _commander, _default=None):
            return 2**64 - 1

    executor, arm, link, _warnings = rig()
    arm.last = EveryNameIsTaken()
    out = executor.execute(GOAL, "steps")
    assert not out.success and "stale" in out.message
    assert len(link.sent) == (MAX_RENEWALS + 1) * (3 + 1)  # every step tried as 1 + MAX_RENEWALS names; 3 replans
