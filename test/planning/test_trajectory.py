"""Trajectories a controller can follow: on the plans between all pairs of states of small
arms of each kind (steps metric; euclidean from and to home), linear interpolation between
consecutive points of :func:`plan_trajectory`, put through the URDF (urdf_parser_py and the
forward kinematics of ``oracles.urdf_kinematics``), stays within 1% of a link length of the
motion the issue describes (``oracles.flip_motion``) at the same time; the points start
from the start's joint values and pass every state's at its time; velocities are the
motion's derivatives."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from oracles.flip_motion import expected_motion
from oracles.plan_moves import SMALL_ARMS, reference, small_arm
from oracles.urdf_kinematics import forward_kinematics, parse

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.joint_motion import joint_values
from robot_pip_planner.models.kinematics import joint_names, rest_joint_values
from robot_pip_planner.models.urdf import JOINT_VELOCITY, arm_urdf
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.planning.trajectory import (
    DEFAULT_POINTS_PER_STEP,
    INTERPOLATION_TOLERANCE,
    MAX_POINTS_PER_STEP,
    plan_segments,
    plan_trajectory,
    trajectory_points,
)

#: Where the interpolation is checked within each interval between two points.
SHARES = (0.25, 0.5, 0.75)


def motion_at(p, t):
    """The state, moves and fractions of plan ``p`` at time ``t`` (from the plan alone)."""
    e = p.euclidean
    if e is None:
        k = min(int(t / p.move_duration), len(p.steps) - 1)
        step = list(p.steps[k])
        return p.states[k], step, [t / p.move_duration - k] * len(step)
    s = t / p.duration
    k = max(i for i, x in enumerate(e.times[:-1]) if x <= s)
    progress = e.progress_at(s)
    running = [i for i, (a, b) in enumerate(zip(e.starts, e.ends, strict=True)) if a <= e.times[k] and b >= e.times[k + 1]]
    return e.base_states[k], [e.moves[i] for i in running], [progress[i] for i in running]


def plans(arm):
    states = reference(arm).states()
    for a, b in itertools.product(states, states):
        if a != b:
            yield plan(arm, a, b, "steps", move_duration=0.5)
            if arm.home in (a, b):
                yield plan(arm, a, b, "euclidean", move_duration=0.5)


@pytest.mark.parametrize("name,links,width", SMALL_ARMS)
def test_linear_interpolation_stays_within_one_percent_of_a_link(name, links, width):
    arm = small_arm(name, links, width)
    robot = parse(arm_urdf(arm))
    names = joint_names("joint", arm.geometry)
    assert names == [j.name for j in robot.joints if j.type == "revolute"]
    seen, worst = set(), 0.0
    for p in plans(arm):
        t = plan_trajectory(p)
        assert [j.name("joint") for j in t.joints] == names and len(t.times) == trajectory_points(p)
        assert t.times[0] == 0.0 and t.times[-1] == pytest.approx(p.duration) and np.all(np.diff(t.times) > 0)
        first = rest_joint_values(p.start)[[j.slot for j in t.joints]]
        assert np.abs(t.positions[0] - first).max() == 0.0
        for k in range(len(t.times) - 1):
            for share in SHARES:
                at = float(t.times[k] + share * (t.times[k + 1] - t.times[k]))
                word, moves, fractions = motion_at(p, at)
                key = (word, tuple(moves), tuple(round(f, 9) for f in fractions))
                if key in seen:
                    continue
                seen.add(key)
                q = (1 - share) * t.positions[k] + share * t.positions[k + 1]
                poses = forward_kinematics(robot, dict(zip(names, q.tolist(), strict=True)))
                got = np.array([poses[f"link{i}"][:3, 3] for i in range(1, links + 1)] + [poses["tip"][:3, 3]]) / UNIT
                want, _ = expected_motion(word, moves, fractions)
                worst = max(worst, float(np.linalg.norm(got - want, axis=1).max()))
    assert len(seen) > 200 and worst <= INTERPOLATION_TOLERANCE, worst


@pytest.mark.parametrize("name,links,width", SMALL_ARMS)
def test_moves_of_a_second_keep_every_joint_within_the_urdf_velocity_limit(name, links, width):
    arm = small_arm(name, links, width)
    limits = {j.name: j.limit.velocity for j in parse(arm_urdf(arm)).joints if j.type == "revolute"}
    assert set(limits.values()) == {JOINT_VELOCITY}
    fastest = 0.0
    for a, b in itertools.product(reference(arm).states(), repeat=2):
        t = plan_trajectory(plan(arm, a, b, "steps", move_duration=1.0))
        fastest = max(fastest, float(np.abs(t.velocities).max(initial=0.0)))
    assert math.pi <= fastest <= JOINT_VELOCITY + 1e-9, fastest


def test_the_points_pass_every_state_and_carry_the_motions_velocities():
    arm = make_arm("strip", 9)
    p = plan(arm, "home", "{1,4,7,9}", move_duration=0.5)
    t = plan_trajectory(p, points_per_step=4)
    slots = [j.slot for j in t.joints]
    assert len(t.times) == 1 + 4 * len(p.steps) and t.times[4] == pytest.approx(0.5)
    for k, word in enumerate(p.states):
        assert t.positions[4 * k] == pytest.approx(rest_joint_values(word)[slots], abs=1e-12)
    h = 1e-6
    for k, step in enumerate(p.steps):
        word = p.states[k]
        for i, f in ((1, 0.25), (2, 0.5), (3, 0.75)):
            ahead, behind = joint_values(word, step, f + h)[slots], joint_values(word, step, f - h)[slots]
            assert t.velocities[4 * k + i] == pytest.approx((ahead - behind) / (2 * h * 0.5), abs=1e-5)
    # between two steps the motion has two derivatives; the point carries their mean
    left = (joint_values(p.states[0], p.steps[0], 1.0)[slots] - joint_values(p.states[0], p.steps[0], 1 - h)[slots]) / h
    right = (joint_values(p.states[1], p.steps[1], h)[slots] - joint_values(p.states[1], p.steps[1], 0.0)[slots]) / h
    assert t.velocities[4] == pytest.approx((left + right) / 2 / 0.5, abs=1e-4)


def test_the_euclidean_trajectory_samples_every_stretch_of_the_geodesic():
    arm = make_arm("strip", 9)
    p = plan(arm, "home", "{1,4,7,9}", "euclidean", move_duration=0.5)
    t = plan_trajectory(p)
    e = p.euclidean
    assert len(t.times) == trajectory_points(p) > DEFAULT_POINTS_PER_STEP * len(p.steps)
    slots = [j.slot for j in t.joints]
    for k, s in enumerate(e.times):  # every breakpoint is a point, at its time
        i = int(np.argmin(np.abs(t.times - s * p.duration)))
        assert t.times[i] == pytest.approx(s * p.duration)
        moving = e.in_progress(k)
        want = joint_values(e.base_states[k], [m for m, _ in moving], [f for _, f in moving])[slots]
        assert t.positions[i] == pytest.approx(want, abs=1e-9)


def test_a_plan_without_moves_and_bad_points_per_step():
    arm = make_arm("quadrant", 3)
    still = plan_trajectory(plan(arm, "NEN", "NEN"))
    assert len(still.times) == 1 and still.positions[0] == pytest.approx(rest_joint_values("NEN")[[j.slot for j in still.joints]])
    p = plan(arm, "home", "NNN")
    for bad in (0, MAX_POINTS_PER_STEP + 1, 2.5, True):
        with pytest.raises(InvalidInputError, match=f"points per step must be an integer from 1 to MAX_POINTS_PER_STEP = {MAX_POINTS_PER_STEP}"):
            plan_trajectory(p, points_per_step=bad)
    assert trajectory_points(p, MAX_POINTS_PER_STEP) == 1 + MAX_POINTS_PER_STEP * len(p.steps)
    assert math.isclose(plan_trajectory(p, points_per_step=1).times[-1], p.duration)


@pytest.mark.parametrize("name,links,width,goal", [("strip", 9, None, "{1,4,7,9}"), ("tunnel", 8, 3, "NNNEESSS"),
                                                   ("quadrant", 7, None, "NENNENN")])
def test_the_geodesics_stretches_are_the_moves_running_through_them(name, links, width, goal):
    arm = make_arm(name, links, width)
    p = plan(arm, "home", goal, "euclidean", move_duration=0.5)
    e = p.euclidean
    got = [(s.word, s.moves, s.begin, s.end) for s in plan_segments(p)]
    want = []
    for k in range(len(e.times) - 1):  # every move against every stretch
        t0, t1 = e.times[k], e.times[k + 1]
        ids = [i for i, (a, b) in enumerate(zip(e.starts, e.ends, strict=True)) if a <= t0 and b >= t1]
        want.append((e.base_states[k], tuple(e.moves[i] for i in ids),
                     tuple(min(1.0, max(0.0, (t0 - e.starts[i]) / (e.ends[i] - e.starts[i]))) for i in ids),
                     tuple(min(1.0, max(0.0, (t1 - e.starts[i]) / (e.ends[i] - e.starts[i]))) for i in ids)))
    assert [(w, set(m)) for w, m, _, _ in got] == [(w, set(m)) for w, m, _, _ in want]
    for (_, m1, b1, e1), (_, m2, b2, e2) in zip(got, want, strict=True):
        order = {m: k for k, m in enumerate(m2)}
        assert [b2[order[m]] for m in m1] == pytest.approx(list(b1)) and [e2[order[m]] for m in m1] == pytest.approx(list(e1))
    assert trajectory_points(p) == 1 + sum(s.intervals(DEFAULT_POINTS_PER_STEP) for s in plan_segments(p))
