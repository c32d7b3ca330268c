"""Joint trajectories of plans with durations: every move runs at its own start and
duration of the earliest-start schedule, and linear interpolation between the points
stays within 1% of a link of the true motion (the motion written in the test from the
issue's description, ``oracles.flip_motion``; positions through the URDF's forward
kinematics, ``oracles.urdf_kinematics``), sample by sample."""
from __future__ import annotations

import itertools
import random

import numpy as np
import pytest
from oracles.flip_motion import expected_motion
from oracles.plan_moves import SMALL_ARMS, reference, small_arm
from oracles.timing import written
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.models.base import Move
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.kinematics import joint_names
from robot_pip_planner.models.urdf import arm_urdf
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.planning.trajectory import INTERPOLATION_TOLERANCE, plan_trajectory, trajectory_points

#: Duration models of each kind: per link, base to tip, per move kind, and their product.
MODELS = ["links:3,1,2,0.5,1,2", "linear:2..1*kind:corner=1,flip=0.5", "kind:corner=1,flip=0.3", "0.7"]
SHARES = (0.0, 0.25, 0.5, 0.75)


def motion_at(schedule, start, t):
    """The state, the moves running and their fractions at ``t``, from the schedule's
    JSON alone (the test's own letters)."""
    word = start
    for m in sorted((m for m in schedule if m["end"] <= t), key=lambda m: m["end"]):
        word = written(word, (tuple(m["links"]), m["to"]))
    running = [m for m in schedule if m["start"] <= t < m["end"]]
    return (word, [Move(tuple(m["links"]), m["from"], m["to"]) for m in running],
            [(t - m["start"]) / (m["end"] - m["start"]) for m in running])


def tip_points(robot, names, q, links):
    poses = forward_kinematics(robot, dict(zip(names, q.tolist(), strict=True)))
    return np.array([poses[f"link{i}"][:3, 3] for i in range(1, links + 1)] + [poses["tip"][:3, 3]]) / UNIT


def pairs(arm, rng, count=12):
    states = reference(arm).states()
    every = [(a, b) for a, b in itertools.product(states, states) if a != b]
    return rng.sample(every, min(count, len(every)))


@pytest.mark.parametrize("name,links,width", SMALL_ARMS)
def test_the_trajectory_of_a_schedule_follows_each_move_at_its_own_fraction(name, links, width):
    arm = small_arm(name, links, width)
    robot = parse(arm_urdf(arm))
    names = joint_names("joint", arm.geometry)
    rng = random.Random(links * 10 + (width or 0))
    worst_point = worst_between = 0.0
    overlapped = 0
    for (a, b), model in itertools.product(pairs(arm, rng), MODELS):
        durations = parse_durations(",".join(model.split(",")[:links]) if model.startswith("links") else model)
        p = plan(arm, a, b, "time", durations=durations)
        schedule = p.to_json()["schedule"]
        t = plan_trajectory(p)
        assert len(t.times) == trajectory_points(p) and t.times[-1] == pytest.approx(p.duration)
        events = {m["start"] for m in schedule} | {m["end"] for m in schedule}
        assert events <= set(t.times.tolist())  # a point wherever a move starts or ends
        for k in range(len(t.times) - 1):
            for share in SHARES:
                at = float(t.times[k] + share * (t.times[k + 1] - t.times[k]))
                word, moves, fractions = motion_at(schedule, a, at)
                overlapped += len(moves) > 1 and len(set(np.round(fractions, 9))) > 1
                want, _ = expected_motion(word, moves, fractions)
                q = (1 - share) * t.positions[k] + share * t.positions[k + 1]
                error = float(np.linalg.norm(tip_points(robot, names, q, links) - want, axis=1).max())
                if share == 0.0:
                    worst_point = max(worst_point, error)
                else:
                    worst_between = max(worst_between, error)
        final = tip_points(robot, names, t.positions[-1], links)
        assert np.allclose(final, expected_motion(b, [], [])[0], atol=1e-9)
    assert worst_point <= 1e-9, worst_point  # the points are the motion itself
    print(f"{name} {links}: points {worst_point:.2e}, between points {worst_between:.4f} link lengths")
    assert worst_between <= INTERPOLATION_TOLERANCE, worst_between
    assert overlapped > 20  # moves in progress together at different fractions were sampled
