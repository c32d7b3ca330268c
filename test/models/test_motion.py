"""The arm in motion, checked through the robot model: for every move of the plans between
all pairs of states of small arms of each kind (steps and euclidean metrics), sampled at
21 fractions, the joint values put through the URDF (read by urdf_parser_py, moved by the
forward kinematics of ``oracles.urdf_kinematics``) draw the motion the issue describes,
computed here from first principles: the middle joint of a corner switch on its
semicircle over the square's diagonal (through +z), the tip of an end flip on its
quarter circle, every other joint on its lattice point, the two links of a corner turning
rigidly about the diagonal, every link of length 1, no joint's shadow leaving the grid,
no link's box entering a wall or a non-adjacent link, every value within its limits,
no jump between samples, and the pose equal to the package's motion model."""
from __future__ import annotations

import math

import numpy as np
import pytest
from oracles.boxes import corners, penetration, urdf_boxes
from oracles.flip_motion import expected_motion, reference_points
from oracles.plan_moves import SMALL_ARMS, plan_segments, small_arm
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.joint_motion import joint_values
from robot_pip_planner.models.kinematics import movable_joints, rest_joint_values
from robot_pip_planner.models.motion import arm_pose
from robot_pip_planner.models.urdf import arm_urdf

#: Samples per segment (the issue asks for at least 20 fractions).
SAMPLES = 21
#: Tolerance of positions, in link lengths, and of angles.
TOL = 1e-9


def urdf_pose(robot, arm, values, joints):
    """Points (grid units) and link frames of the URDF at the chain's values."""
    poses = forward_kinematics(robot, {j.name("joint"): float(values[j.slot]) for j in joints})
    points = [poses[f"link{i}"][:3, 3] for i in range(1, arm.links + 1)] + [poses["tip"][:3, 3]]
    frames = np.array([poses[f"link{i}"][:3, :3] for i in range(1, arm.links + 1)])
    return np.array(points) / UNIT, frames, poses


def boxes_apart(robot, arm, poses):
    """The deepest overlap of a link's box with a wall's or a non-adjacent link's (a
    link's box whose corners all lie beyond a wall's face is apart from it at once)."""
    walls = urdf_boxes(robot, "walls", np.eye(4))
    links = [urdf_boxes(robot, f"link{i}", poses[f"link{i}"]) for i in range(1, arm.links + 1)]
    worst = -np.inf
    for b in (b for box in links for b in box):
        ends = corners(b)
        lo, hi = ends.min(axis=0), ends.max(axis=0)
        for w in walls:
            if np.all(hi > w.centre - w.half) and np.all(lo < w.centre + w.half):
                worst = max(worst, penetration(b, w))
    for i in range(arm.links):
        for j in range(i + 2, arm.links):
            worst = max(worst, max(penetration(a, b) for a in links[i] for b in links[j]))
    return worst


@pytest.mark.parametrize("name,links,width", SMALL_ARMS)
def test_every_move_of_every_plan_moves_the_robot_model_as_the_arm_moves(name, links, width):
    arm = small_arm(name, links, width)
    robot = parse(arm_urdf(arm))
    joints = movable_joints(arm.geometry)
    fixed = sorted(set(range(2 * links + 1)) - {j.slot for j in joints})
    segments = plan_segments(arm)
    assert len(segments) > 20 and any(len(s.moves) > 1 and s.begin != s.end for s in segments)
    rest_frames = {}
    for seg in segments:
        before = None
        for t in np.linspace(0.0, 1.0, SAMPLES):
            fractions = seg.fractions(float(t))
            q = joint_values(seg.word, seg.moves, fractions)
            assert np.abs(q[fixed]).max(initial=0.0) <= TOL, (seg, t)
            points, frames, poses = urdf_pose(robot, arm, q, joints)
            want, turns = expected_motion(seg.word, seg.moves, fractions)
            assert np.abs(points - want).max() <= TOL, (seg, t)
            moving = {m.links[0] for m in seg.moves}  # a corner's middle joint, or the tip of an end flip
            keep = [k for k in range(links + 1) if k not in moving]
            lattice = np.array([(x, y, 0.0) for x, y in reference_points(seg.word)])
            assert np.abs(points[keep] - lattice[keep]).max() <= TOL, (seg, t)
            lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
            assert np.abs(lengths - 1.0).max() <= TOL
            assert np.abs(frames[:, :, 0] - np.diff(points, axis=0)).max() <= TOL  # boxes lie along the links
            if seg.word not in rest_frames:
                rest_frames[seg.word] = urdf_pose(robot, arm, rest_joint_values(seg.word), joints)[1]
            for i in range(links):
                turn = turns.get(i, np.eye(3))
                assert np.abs(frames[i] - turn @ rest_frames[seg.word][i]).max() <= TOL, (seg, t, i)
            model = arm_pose(seg.word, seg.moves, fractions)
            assert np.abs(model.points - points).max() <= TOL and np.abs(model.frames - frames).max() <= TOL
            assert points[:, 0].min() >= -TOL and points[:, 0].max() <= links + TOL
            assert points[:, 1].min() >= -TOL and points[:, 1].max() <= arm.width + TOL
            for j in joints:
                assert j.lower - TOL <= q[j.slot] <= j.upper + TOL, (seg, t, j)
            assert boxes_apart(robot, arm, poses) <= TOL, (seg, t)
            if before is not None:  # no angle wraps: a small step of the fractions, a small step of the values
                assert np.abs(q - before).max() < 1.0, (seg, t)
            before = q
        if seg.end == (1.0,) * len(seg.moves):
            assert np.abs(before - rest_joint_values(arm.apply(seg.word, list(seg.moves)))).max() <= TOL


def test_a_corner_switch_rises_on_the_plus_z_side_and_turns_the_links_over():
    from robot_pip_planner.models.base import Move

    m = Move((1, 2), "NE", "EN")
    half = arm_pose("NEE", [m], 0.5)
    assert half.points[1] == pytest.approx([0.5, 0.5, math.sqrt(0.5)])
    done = arm_pose("NEE", [m], 1.0)
    assert done.frames[0][:, 2] == pytest.approx([0, 0, 1]) and done.frames[1][:, 2] == pytest.approx([0, 0, -1])
    assert arm_pose("NEE").frames[0][:, 2] == pytest.approx([0, 0, -1])
