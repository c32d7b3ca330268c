"""The executor tests' scripted arm (``test/app/scripted_arm.py``) as a ROS node in a
process of its own: it listens on ``arm/move_command`` and speaks on ``arm/state`` (with
DDS liveliness, like the simulated arm) and ``arm/command_status``.

    python scripted_arm_node.py NAMESPACE ARM LINKS WORD SCRIPT_JSON TIME_SCALE

``SCRIPT_JSON`` maps command numbers (1-based, as received) to actions; ``die`` stops
asserting liveliness and answering, as a wedged arm would.
"""
from __future__ import annotations

import json
import signal
import sys
import threading
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent), str(HERE.parent / "app")]

import rclpy  # noqa: E402
from oracles.reference import reference_arm  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from scripted_arm import ScriptedArm  # noqa: E402

from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.ros.conversions import arm_state_msg, command_from_msg, status_msg  # noqa: E402
from robot_pip_planner.ros.qos import ARM_ASSERT_PERIOD, ARM_STATE_QOS, COMMAND_QOS  # noqa: E402
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand  # noqa: E402


class RosOutlet:
    """Where the scripted arm speaks: the arm's topics."""

    def __init__(self, node, model) -> None:
        self.node, self.model = node, model
        self.alive = True
        self.arm = None
        self.states = node.create_publisher(ArmState, "arm/state", ARM_STATE_QOS)
        self.statuses = node.create_publisher(CommandStatus, "arm/command_status", COMMAND_QOS)
        node.create_timer(ARM_ASSERT_PERIOD, self._assert)
        node.create_subscription(MoveCommand, "arm/move_command", self._on_command, COMMAND_QOS)

    def connect(self, arm) -> None:
        self.arm = arm

    def _assert(self) -> None:
        if self.alive:
            self.states.assert_liveliness()

    def _on_command(self, msg) -> None:
        if self.alive:
            self.arm.handle(command_from_msg(msg))

    def publish_status(self, status) -> None:
        self.statuses.publish(status_msg(status))

    def publish_report(self, report) -> None:
        msg = arm_state_msg(self.model, report.word, report.last_command)
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self.states.publish(msg)

    def set_alive(self, alive: bool) -> None:
        self.alive = alive


def main() -> None:
    ns, name, links, word, script, time_scale = sys.argv[1:7]
    rclpy.init()
    node = rclpy.create_node("scripted_arm", namespace=ns)
    model = make_arm(name, int(links))
    outlet = RosOutlet(node, model)
    arm = ScriptedArm(outlet, reference_arm(name, int(links)), word,
                      script={int(k): v for k, v in json.loads(script).items()}, time_scale=float(time_scale))
    arm.start()
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print("scripted arm ready", flush=True)
    while not stop.is_set():
        executor.spin_once(timeout_sec=0.1)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
