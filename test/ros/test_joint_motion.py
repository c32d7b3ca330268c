"""The simulated arm moves in ROS as it moves in the model: a real planner and a real
simulated arm (separate processes, real DDS) execute a plan of a tunnel arm while the
test records ``joint_states`` by subscribing; every message, run through the published
``robot_description`` (urdf_parser_py and the forward kinematics of
``oracles.urdf_kinematics``), is the motion the issue describes (``oracles.flip_motion``)
at some fraction of some step of the plan: joints that keep their lattice point stay put,
links keep their length, shadows stay in the grid, no link's box enters a wall or a
non-adjacent link, values stay within the URDF's limits, and the values are the
planner's trajectory's at the same time.  ``arm/markers`` show the arm in space while it
moves."""
from __future__ import annotations

import numpy as np
import pytest
from oracles.boxes import penetration, urdf_boxes
from oracles.flip_motion import expected_motion, reference_points
from oracles.urdf_kinematics import forward_kinematics, parse
from ros_support import Execution, plan_request, start_pair, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.joint_motion import MovingChain
from robot_pip_planner.models.kinematics import movable_joints
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.planning.trajectory import INTERPOLATION_TOLERANCE

NS = "/jointmotion"
ARM = make_arm("tunnel", 6, 2)
GOAL = "NNEESS"
MOVE_DURATION = 0.4
TOL = 1e-9


@pytest.fixture
def pair(node_processes, ros):
    width = ("-p", "width:=2")
    return start_pair(node_processes, ros, ns=NS, arm="tunnel", links=6, time_scale=1.0,
                      move_duration=MOVE_DURATION, planner_args=width,
                      sim_args=(*width, "-p", "publish_rate:=100.0"))


def where(chains, q, slots):
    """The step and fraction whose joint values are closest to ``q``: the best of a grid
    over every step, refined by golden section."""
    grid = np.linspace(0.0, 1.0, 201)
    gaps = [np.abs(c.values_at(np.repeat(grid[:, None], len(c.moves), axis=1))[:, slots] - q).max(axis=1)
            for c in chains]
    k = int(np.argmin([g.min() for g in gaps]))
    chain, i = chains[k], int(np.argmin(gaps[k]))
    lo, hi = grid[max(0, i - 1)], grid[min(len(grid) - 1, i + 1)]
    for _ in range(40):
        a, b = lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618
        fa, fb = np.abs(chain.values_at(np.array([[a], [b]]).repeat(len(chain.moves), axis=1))[:, slots] - q).max(axis=1)
        lo, hi = (lo, b) if fa < fb else (a, hi)
    f = (lo + hi) / 2
    return float(np.abs(chain.values([f] * len(chain.moves))[slots] - q).max()), k, f


def urdf_points(robot, names, q):
    poses = forward_kinematics(robot, dict(zip(names, q.tolist(), strict=True)))
    points = np.array([poses[f"link{i}"][:3, 3] for i in range(1, ARM.links + 1)] + [poses["tip"][:3, 3]]) / UNIT
    return points, poses


def check_pose(robot, poses, points, word, moves, f):
    """The checks of the issue on one pose recorded from the arm."""
    want, _ = expected_motion(word, moves, [f] * len(moves))
    assert np.abs(points - want).max() <= 1e-6, (word, moves, f)
    moving = {m.links[0] for m in moves}
    lattice = np.array([(x, y, 0.0) for x, y in reference_points(word)])
    keep = [k for k in range(ARM.links + 1) if k not in moving]
    assert np.abs(points[keep] - lattice[keep]).max() <= TOL
    assert np.abs(np.linalg.norm(np.diff(points, axis=0), axis=1) - 1.0).max() <= TOL
    assert points[:, 0].min() >= -TOL and points[:, 0].max() <= ARM.links + TOL
    assert points[:, 1].min() >= -TOL and points[:, 1].max() <= ARM.width + TOL
    walls = urdf_boxes(robot, "walls", np.eye(4))
    links = [urdf_boxes(robot, f"link{i}", poses[f"link{i}"])[0] for i in range(1, ARM.links + 1)]
    assert max(penetration(b, w) for b in links for w in walls) <= TOL
    assert max(penetration(links[i], links[j]) for i in range(ARM.links) for j in range(i + 2, ARM.links)) <= TOL


def test_the_arms_joint_states_are_the_motion_of_the_model(ros, pair):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String
    from visualization_msgs.msg import MarkerArray

    from robot_pip_planner.ros.qos import STATE_QOS

    description = ros.collect(String, f"{NS}/robot_description", STATE_QOS)
    wait_until(lambda: description, 10, what="robot_description")
    robot = parse(description[-1].data)
    limits = {j.name: (j.limit.lower, j.limit.upper) for j in robot.joints if j.type == "revolute"}
    expected = plan(ARM, "home", GOAL, move_duration=MOVE_DURATION)
    answer = plan_request(ros, pair, GOAL, start="home")
    assert answer.success and answer.num_steps == len(expected.steps), answer.message
    trajectory = answer.trajectory
    joints = ros.collect(JointState, f"{NS}/joint_states")
    markers = ros.collect(MarkerArray, f"{NS}/arm/markers", STATE_QOS)
    _status, result = Execution(ros, pair, GOAL).result(timeout=60)
    assert result.success and pair.word() == GOAL, result.message
    names = list(trajectory.joint_names)
    assert set(names) == set(limits)
    slots = [j.slot for j in movable_joints(ARM.geometry)]
    chains = [MovingChain(w, list(s)) for w, s in zip(expected.states, expected.steps, strict=False)]
    times = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in trajectory.points])
    points_of = np.array([list(p.positions) for p in trajectory.points])
    inside, steps_seen = 0, set()
    for msg in list(joints):
        assert list(msg.name) == names
        q = np.array(msg.position)
        for name, value in zip(names, q, strict=True):
            assert limits[name][0] - TOL <= value <= limits[name][1] + TOL, (name, value)
        gap, k, f = where(chains, q, slots)
        assert gap <= 1e-7, (gap, k, f, q)  # the values of the model's pose at that fraction
        points, poses = urdf_points(robot, names, q)
        check_pose(robot, poses, points, expected.states[k], list(expected.steps[k]), f)
        # the planner's trajectory, interpolated at the same time, draws the same arm
        t = (k + f) * MOVE_DURATION
        lerp = np.array([np.interp(t, times, points_of[:, c]) for c in range(len(names))])
        assert np.abs(urdf_points(robot, names, lerp)[0] - points).max() <= INTERPOLATION_TOLERANCE
        if 0.05 < f < 0.95:
            inside += 1
            steps_seen.add(k)
    assert inside >= 50 and len(steps_seen) == len(expected.steps), (inside, steps_seen)
    # the markers drew the arm in space while it moved
    assert any(p.z > 0.5 * UNIT for m in list(markers) for p in m.markers[0].points)


@pytest.mark.parametrize("value", ["0", "1001", "2.5"])
def test_points_per_step_is_bounded(value):
    import subprocess

    from ros_support import BIN_DIR

    done = subprocess.run([str(BIN_DIR / "planner_node"), "--ros-args", "-p", f"points_per_step:={value}"],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2 and "error: parameter 'points_per_step'" in done.stderr.strip().splitlines()[-1]


def test_the_planner_samples_its_trajectories_at_points_per_step(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/jointpoints", arm="strip", links=5,
                      planner_args=("-p", "points_per_step:=3"))
    answer = plan_request(ros, pair, "{2,5}", start="home")
    assert answer.success, answer.message
    assert len(answer.trajectory.points) == 1 + 3 * answer.num_steps
    assert all(len(p.velocities) == len(answer.trajectory.joint_names) for p in answer.trajectory.points)
