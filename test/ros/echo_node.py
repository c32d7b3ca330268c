"""A minimal node for the interface round-trip test: republishes MoveCommand messages.

Run as ``python echo_node.py``: subscribes to ``echo/in`` and publishes every message
unchanged on ``echo/out``.
"""
from __future__ import annotations

import rclpy
from rclpy.executors import ExternalShutdownException
from robot_pip_planner_interfaces.msg import MoveCommand


def main() -> None:
    rclpy.init()
    node = rclpy.create_node("echo")
    pub = node.create_publisher(MoveCommand, "echo/out", 10)
    node.create_subscription(MoveCommand, "echo/in", pub.publish, 10)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
