"""A standard ROS build: ``colcon build`` of both packages in a scratch workspace.

Users with a ROS 2 install build the repository with colcon; this checks that the
layout works there too.  colcon (colcon-common-extensions from PyPI) runs against
the test venv, which plays the role of the ROS underlay.  The interface package sits
inside the repository's folder, where colcon does not look for nested packages, so
both paths are given.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from ros_support import NodeProcess, Pair, RosClient, plan_request, wait_ready

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)
IGNORE = shutil.ignore_patterns(".git", ".venv", "build", "install", "log", "__pycache__",
                                "*.egg-info", ".pytest_cache", "out")


def _clean_env() -> dict[str, str]:
    env = dict(os.environ)
    # a fresh interpreter must set up its own library path (see tools/bootstrap.sh)
    for key in ("_ROS_WHEELS_BOOTSTRAP_COMPLETE", "LD_LIBRARY_PATH", "PYTHONPATH"):
        env.pop(key, None)
    return env


@pytest.fixture(scope="module")
def workspace(tmp_path_factory) -> Path:
    ws = tmp_path_factory.mktemp("colcon_ws")
    src = ws / "src" / "robot_pip_planner"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    env = _clean_env()
    env["PATH"] = f"{VENV / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["AMENT_PREFIX_PATH"] = str(VENV)
    env["CMAKE_PREFIX_PATH"] = str(VENV)
    done = subprocess.run(
        [str(VENV / "bin" / "colcon"), "--log-base", "log", "build",
         "--base-paths", "src/robot_pip_planner", "src/robot_pip_planner/robot_pip_planner_interfaces",
         "--event-handlers", "console_direct-"],
        cwd=ws, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-5000:] + done.stderr[-5000:]
    assert "2 packages finished" in done.stdout, done.stdout
    return ws


def _sourced_env(ws: Path) -> dict[str, str]:
    out = subprocess.run(["bash", "-c", "source install/setup.bash && env -0"], cwd=ws,
                         env=_clean_env(), capture_output=True, check=True, timeout=60).stdout
    env = dict(item.split("=", 1) for item in out.decode().split("\0") if "=" in item)
    env.pop("_ROS_WHEELS_BOOTSTRAP_COMPLETE", None)
    return env


def test_colcon_installs_the_ros_layout(workspace):
    share = workspace / "install" / "robot_pip_planner" / "share"
    assert (share / "ament_index" / "resource_index" / "packages" / "robot_pip_planner").is_file()
    assert (share / "robot_pip_planner" / "package.xml").is_file()
    assert (share / "robot_pip_planner" / "config" / "robot_pip_planner.yaml").is_file()
    assert (share / "robot_pip_planner" / "launch" / "robot_pip_planner.launch.py").is_file()
    lib = workspace / "install" / "robot_pip_planner" / "lib" / "robot_pip_planner"
    assert {"planner_node", "sim_arm_node"} <= {p.name for p in lib.iterdir()}  # ros2 run's place
    msgs = workspace / "install" / "robot_pip_planner_interfaces" / "share" / "robot_pip_planner_interfaces"
    assert (msgs / "msg" / "MoveCommand.msg").is_file() and (msgs / "action" / "ExecutePlan.action").is_file()


def test_installed_nodes_start_and_answer(workspace, ros: RosClient, tmp_path):
    env = _sourced_env(workspace)
    install = workspace / "install"
    check = subprocess.run(
        [str(VENV / "bin" / "python"), "-c",
         "import robot_pip_planner, robot_pip_planner_interfaces.srv as s; "
         "print(robot_pip_planner.__file__); print(s.__file__)"],
        env=env, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert check.returncode == 0, check.stderr
    assert all(line.startswith(str(install)) for line in check.stdout.split()), check.stdout

    lib = install / "robot_pip_planner" / "lib" / "robot_pip_planner"
    ns = ["--ros-args", "-r", "__ns:=/colcon", "-p", "arm:=quadrant", "-p", "links:=6"]
    sim = NodeProcess([str(lib / "sim_arm_node"), *ns, "-p", "time_scale:=0.0"], tmp_path / "sim.log", env=env)
    planner = NodeProcess([str(lib / "planner_node"), *ns, "-p", "move_duration:=0.1"],
                          tmp_path / "planner.log", env=env)
    try:
        from robot_pip_planner_interfaces.msg import ArmState

        from robot_pip_planner.ros.qos import STATE_QOS

        pair = Pair("/colcon", planner, sim)
        ros.node.create_subscription(ArmState, pair.topic("arm/state"), pair.states.append, STATE_QOS)
        wait_ready(ros, pair)
        response = plan_request(ros, pair, "{1,2,3}")
        assert response.success, response.message
        assert response.goal == "NNNEEE" and len(response.trajectory.joint_names) == 5 + 3  # ne of joints 1..5, the last roll, pitch, yaw
    finally:
        planner.stop()
        sim.stop()
