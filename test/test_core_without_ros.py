"""The core imports and plans with ROS unavailable."""
from __future__ import annotations

import pkgutil
import subprocess
import sys

import robot_pip_planner

ROS_PACKAGES = ("robot_pip_planner.ros", "robot_pip_planner.rosbag")

SCRIPT = """
import importlib, sys
for name in ("rclpy", "rosbags", "robot_pip_planner_interfaces", "trajectory_msgs", "std_msgs"):
    sys.modules[name] = None  # any import of it now fails
for name in sys.argv[1:]:
    importlib.import_module(name)
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan
print(plan(make_arm("strip", 9), "home", "{1,4,7,9}").num_moves)
"""


def test_every_core_module_imports_without_ros():
    modules = [
        m.name
        for m in pkgutil.walk_packages(robot_pip_planner.__path__, "robot_pip_planner.")
        if not m.name.startswith(ROS_PACKAGES) and m.name != "robot_pip_planner.__main__"
    ]
    assert "robot_pip_planner.planning.planner" in modules and "robot_pip_planner.cli.cmd_plan" in modules
    done = subprocess.run([sys.executable, "-c", SCRIPT, *modules], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "19"
