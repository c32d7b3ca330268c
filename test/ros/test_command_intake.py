"""The arm's command intake in this process over real DDS: its queues have the named
depths, a callback takes at most :data:`DRAIN_BATCH` messages, and a command sent on
both topics is carried out once."""
from __future__ import annotations

import time

import pytest
from ros_support import wait_until

from robot_pip_planner.app.protocol import Code
from robot_pip_planner.app.simulated_arm import SimulatedArm
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.base import Move
from robot_pip_planner.ros.command_intake import (
    COMMAND_TOPICS,
    DRAIN_BATCH,
    PLANNER_COMMAND_TOPIC,
    PLANNER_SCHEDULE_TOPIC,
    CommandIntake,
)
from robot_pip_planner.ros.qos import COMMAND_QOS, PLANNER_COMMAND_DEPTH, SHARED_COMMAND_DEPTH

ARM = make_arm("strip", links=9)
SHARED = "arm/move_command"


@pytest.fixture
def intake(ros_domain):
    """An arm and its intake on a node of its own context, spun by the test."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node("intake_test", namespace="/intake_test", context=context)
    answers: list = []
    arm = SimulatedArm(ARM, ARM.home, status=answers.append, report=lambda _w, _l: None)
    arm.time_scale = 0.0
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    yield node, arm, CommandIntake(node, arm), executor, answers
    executor.shutdown()
    node.destroy_node()
    context.try_shutdown()


def _publishers(node):
    from robot_pip_planner_interfaces.msg import MoveCommand

    pubs = {t: node.create_publisher(MoveCommand, t, COMMAND_QOS) for t in COMMAND_TOPICS}
    wait_until(lambda: all(p.get_subscription_count() for p in pubs.values()), 10, what="the intake")
    return pubs


def test_each_topic_has_its_raw_queue_of_the_named_depth(intake):
    _node, _arm, taken, _executor, _answers = intake
    depths = {s.topic_name: (s.qos_profile.depth, s.raw) for s in taken.subscriptions}
    # move commands are read from their bytes; schedule commands by rclpy, with the same depths
    assert depths == {f"/intake_test/{SHARED}": (SHARED_COMMAND_DEPTH, True),
                      f"/intake_test/{PLANNER_COMMAND_TOPIC}": (PLANNER_COMMAND_DEPTH, True),
                      "/intake_test/arm/schedule_command": (SHARED_COMMAND_DEPTH, False),
                      f"/intake_test/{PLANNER_SCHEDULE_TOPIC}": (PLANNER_COMMAND_DEPTH, False)}
    assert DRAIN_BATCH < SHARED_COMMAND_DEPTH


def test_a_callback_takes_at_most_a_batch(intake):
    from robot_pip_planner_interfaces.msg import MoveCommand

    node, arm, _taken, executor, _answers = intake
    pub = _publishers(node)[SHARED]
    sent = DRAIN_BATCH + 44
    for k in range(sent):
        pub.publish(MoveCommand(commander="flood", sequence=k + 1, expected_state="?"))
    time.sleep(1.0)  # all of them in the arm's queue (deeper than what was sent)
    executor.spin_once(timeout_sec=5.0)
    assert arm.rejected == DRAIN_BATCH
    wait_until(lambda: executor.spin_once(timeout_sec=0.1) or arm.rejected == sent, 10, what="the rest")
    assert arm.rejections.counts == {"REJECTED_WRONG_STATE": sent}


def test_a_command_on_both_topics_is_carried_out_once(intake):
    from robot_pip_planner_interfaces.msg import MoveCommand

    from robot_pip_planner.ros.conversions import move_to_msg

    node, arm, _taken, executor, answers = intake
    pubs = _publishers(node)
    msg = MoveCommand(commander="planner", sequence=1, expected_state=ARM.home,
                      moves=[move_to_msg(Move((9,), "E", "N"), ARM)], duration=0.0)
    for pub in pubs.values():
        pub.publish(msg)
    wait_until(lambda: executor.spin_once(timeout_sec=0.1) or answers, 10, what="the answer")
    time.sleep(0.5)
    for _ in range(5):
        executor.spin_once(timeout_sec=0.1)
    assert [a.code for a in answers] == [Code.DONE] and arm.word == "EEEEEEEEN"
