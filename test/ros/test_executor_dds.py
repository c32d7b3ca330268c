"""The transport-free executor over real DDS: the planner's ROS link
(``ros/arm_link.RosArmLink``) in the test process against the scripted arm of
``test/app/scripted_arm.py`` running as a node in its own process (the same scripts as
the in-process tests of ``test/app/test_executor.py``)."""
from __future__ import annotations

import itertools
import json
import os
import sys
import time
from pathlib import Path

import pytest
from ros_support import wait_until

from robot_pip_planner.app.commander import Commander
from robot_pip_planner.app.executor import ExecutionLimits, GoalExecutor
from robot_pip_planner.app.tracker import ArmTracker
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.ros.conversions import wire_move

ARM = make_arm("strip", 9)
HOME = ARM.home
GOAL = ARM.parse_state("{1,4,7,9}")
SCRIPTED_ARM = Path(__file__).resolve().parent / "scripted_arm_node.py"
_COUNT = itertools.count()


class DdsRig:
    """A scripted arm process and, in this process, an executor on a ROS link to it."""

    def __init__(self, processes, script: dict[int, str], *, time_scale: float = 0.0,
                 limits: ExecutionLimits | None = None) -> None:
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup

        from robot_pip_planner.ros.arm_link import RosArmLink
        from robot_pip_planner.ros.runtime import BackgroundNode

        self.ns = f"/exec{os.getpid()}_{next(_COUNT)}"
        self.arm = processes([sys.executable, str(SCRIPTED_ARM)], self.ns, "strip", "9", HOME,
                             json.dumps({str(k): v for k, v in script.items()}), str(time_scale))
        self.ros = BackgroundNode("executor_test", namespace=self.ns, threads=2)
        name = self.ros.node.get_fully_qualified_name()
        self.tracker = ArmTracker(HOME, accepts=lambda who: who == name)
        self.link = RosArmLink(self.ros.node, [self.tracker], callback_group=MutuallyExclusiveCallbackGroup())
        self.warnings: list[str] = []
        self.executor = GoalExecutor(
            Commander(name, self.link, self.tracker),
            plan=lambda a, b, metric: plan(ARM, a, b, metric, move_duration=0.05),
            encode=lambda step: [wire_move(m, ARM) for m in step],
            limits=lambda: limits or ExecutionLimits(step_timeout=1.0, max_replans=3, arm_lost_timeout=0.5),
            warn=self.warnings.append)
        wait_until(lambda: self.tracker.reported and self.link.alive() and self.link.listening(), 20,
                   what=f"the scripted arm in {self.ns}")

    def close(self) -> None:
        self.ros.close()


@pytest.fixture
def rig(node_processes):
    made: list[DdsRig] = []

    def make(script=None, **kw) -> DdsRig:
        made.append(DdsRig(node_processes, script or {}, **kw))
        return made[-1]

    yield make
    for r in made:
        r.close()


def test_a_goal_is_executed_over_dds(rig):
    r = rig()
    feedback = []
    out = r.executor.execute(GOAL, "steps", feedback=lambda k, n, s: feedback.append(s))
    assert out.success and out.message == f"reached {GOAL} in 10 steps", out
    assert feedback == list(plan(ARM, HOME, GOAL, "steps").states[1:]) and r.tracker.word == GOAL


def test_a_rejection_over_dds_is_replanned(rig):
    r = rig({3: "reject:REJECTED_ILLEGAL_MOVE"})
    out = r.executor.execute(GOAL, "steps")
    assert out.success and out.message.endswith("(1 replans)"), out
    assert "rejected by the arm: scripted rejection" in r.warnings[0]


def test_unanswered_commands_over_dds_time_out_and_give_up(rig):
    r = rig({1: "silent", 2: "silent"}, limits=ExecutionLimits(step_timeout=0.3, max_replans=1, arm_lost_timeout=5.0))
    out = r.executor.execute(GOAL, "steps")
    assert not out.success and out.message.endswith("giving up after 1 replans"), out
    assert "no answer from the arm within" in out.message


def test_a_busy_arm_and_a_rejected_copy_over_dds(rig):
    r = rig({2: "busy", 4: "duplicate"}, time_scale=1.0)
    out = r.executor.execute(GOAL, "steps")
    assert out.success and out.message.endswith("(1 replans)"), out
    assert len(r.warnings) == 1 and "busy" in r.warnings[0]


def test_cancel_over_dds(rig):
    r = rig(time_scale=1.0)
    done = []
    out = r.executor.execute(GOAL, "steps", cancelled=lambda: len(done) >= 2, feedback=lambda *a: done.append(a))
    assert out.ending == "canceled" and out.message == "canceled after 2 steps", out


def test_an_arm_that_stops_asserting_liveliness_ends_the_goal(rig):
    r = rig({4: "die"}, limits=ExecutionLimits(step_timeout=10.0, max_replans=3, arm_lost_timeout=0.5))
    t0 = time.monotonic()
    out = r.executor.execute(GOAL, "steps")
    took = time.monotonic() - t0
    assert not out.success and out.ending == "abort" and took < 6.0, (took, out)
    assert f"the arm on {r.ns}/arm/state is not alive" in out.message and "after 3 steps" in out.message
