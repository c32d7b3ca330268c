"""``robot-pip-planner urdf`` as a real process: the model on stdout, one error line for
what has no geometry."""
from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from robot_pip_planner.models.arms import MAX_LINKS, make_arm
from robot_pip_planner.models.kinematics import joint_names
from robot_pip_planner.models.urdf import arm_urdf, link_names


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", "urdf", *args],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args,arm,width", [
    (["--arm", "quadrant", "--links", "3"], "quadrant", None),
    (["--arm", "strip", "--links", "4"], "strip", None),
    (["--arm", "tunnel", "--links", "5", "--width", "3"], "tunnel", 3),
])
def test_prints_the_model_of_the_arm(args, arm, width):
    done = cli(*args, "--joint-prefix", "p", "--frame", "map")
    assert done.returncode == 0 and done.stderr == "", done.stderr
    model = make_arm(arm, int(args[3]), width)
    assert done.stdout == arm_urdf(model, joint_prefix="p", frame="map")
    root = ET.fromstring(done.stdout)
    revolute = [j.get("name") for j in root.iter("joint") if j.get("type") == "revolute"]
    assert revolute == joint_names("p", model.geometry) and revolute[0] == "p1_ne" and revolute[-1] == f"p{model.links}_yaw"
    assert {link.get("name") for link in root.iter("link")} == {"map"} | set(link_names(model.geometry))
    assert {f"link{i}" for i in range(1, model.links + 1)} <= set(link_names(model.geometry))


@pytest.mark.parametrize("args,message", [
    (["--arm", "snake", "--links", "3"], "'snake U^3_{1,3}' is a reconfigurable system without arm geometry"),
    (["--system", "hexagonal_robot"], "is a reconfigurable system without arm geometry (no joints, no grid)"),
    (["--links", "4", "--joint-prefix", ""], "the joint prefix must be a non-empty name without spaces, got ''"),
    (["--links", "4", "--frame", "my frame"], "the frame must be a non-empty name without spaces"),
    (["--links", "4", "--frame", "base_link"], "the frame 'base_link' is a link of the robot model"),
    (["--links", "4", "--frame", "link3"], "the frame 'link3' is a link of the robot model"),
    (["--links", str(MAX_LINKS + 1)], f"links must be between 1 and {MAX_LINKS}"),
    (["--arm", "hexapod"], "unknown arm 'hexapod'"),
    (["--arm", "tunnel", "--links", "3", "--width", "0"], "width"),
])
def test_bad_input_is_one_error_line(args, message):
    done = cli(*args)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], done.stderr
