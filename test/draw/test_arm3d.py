"""The 3D picture of the arm: its boxes are the robot model's collision boxes, placed by
the URDF (urdf_parser_py and ``oracles.urdf_kinematics``) at the joint values of the pose,
part-way through moves; the figure is written to a file."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from oracles.boxes import corners, urdf_boxes
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.draw.arm3d import link_boxes, pose_figure, render_pose
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.joint_motion import joint_values
from robot_pip_planner.models.kinematics import movable_joints
from robot_pip_planner.models.urdf import arm_urdf
from robot_pip_planner.planning.planner import plan

ARM = make_arm("tunnel", 6, 2)
PLAN = plan(ARM, "home", "NNEESS")
WORD, STEP = PLAN.states[5], list(PLAN.steps[5])


@pytest.mark.parametrize("fraction", [0.0, 0.3, 0.5, 1.0])
def test_the_boxes_drawn_are_the_robot_models(fraction):
    robot = parse(arm_urdf(ARM))
    q = joint_values(WORD, STEP, fraction)
    poses = forward_kinematics(robot, {j.name("joint"): float(q[j.slot]) for j in movable_joints(ARM.geometry)})
    for i, drawn in enumerate(link_boxes(WORD, STEP, fraction), 1):
        (box,) = urdf_boxes(robot, f"link{i}", poses[f"link{i}"])
        want = sorted(map(tuple, np.round(corners(box) / UNIT, 9) + 0.0))
        assert sorted(map(tuple, np.round(drawn, 9) + 0.0)) == want


def test_the_figure_draws_every_link_and_the_walls(tmp_path):
    fig = pose_figure(WORD, ARM.geometry, STEP, 0.5, title="half-way")
    (ax,) = fig.axes
    boxes = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
    assert len(boxes) == ARM.links + 4  # the links, then the four walls
    out = render_pose(tmp_path / "flip.png", WORD, ARM.geometry, STEP, 0.5)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(InvalidInputError, match=r"must end in \.png, \.svg, \.pdf"):
        render_pose(tmp_path / "flip.gif", WORD, ARM.geometry, STEP, 0.5)
