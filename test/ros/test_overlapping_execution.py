"""Execution with overlapping moves over real DDS: a planner with a ``durations``
parameter and a simulated arm (separate processes) execute a goal whose earliest-start
schedule overlaps moves of different durations.  The test records the ScheduleCommand,
``arm/command_status``, ``arm/state`` and ``joint_states`` by subscribing, and checks

* one ScheduleCommand carries the whole schedule (the test's own plan's starts and
  durations);
* the arm's states appear in the order of the schedule and at its times: a state
  reported at ``t`` after the command's acceptance holds during ``[start, end)`` of the
  schedule, within :data:`EARLY` seconds before and :data:`LATE` after (a loaded
  machine fires timers late: 2 cores shared with other test runs);
* every ``joint_states`` message, run through the published ``robot_description`` (the
  forward kinematics of ``oracles.urdf_kinematics``), is the motion the issue describes
  (``oracles.flip_motion``) at some instant of the schedule near its stamp (at most
  :data:`EARLY` before, :data:`LATE` after), each move in progress at its own fraction;
* ``~/plan``'s JointTrajectory with durations, sample by sample: every point is the
  motion at its time, the moves' starts and ends are points, and linear interpolation
  stays within 1% of a link.
"""
from __future__ import annotations

import time

import numpy as np
import pytest
from oracles.flip_motion import expected_motion
from oracles.urdf_kinematics import forward_kinematics, parse
from ros_support import Execution, plan_request, start_pair, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.planning.trajectory import INTERPOLATION_TOLERANCE

NS = "/overlap"
ARM = make_arm("strip", 9)
GOAL = "{1,4,7,9}"
DURATIONS = "0.4*linear:2..1*kind:corner=1,flip=0.5"  # 5.2 s, moves of 0.2 .. 0.8 s
#: How much earlier (s) than the schedule a state may be reported after the acceptance
#: was heard (the acceptance reaches the test a little after the arm's start).
EARLY = 0.05
#: How much later (s) a state or a joint sample may come than the schedule says.
LATE = 0.5
TOL = 1e-6
#: Seconds between the instants first tried when fitting a sample to the schedule.
GRID = 0.002


@pytest.fixture
def pair(node_processes, ros):
    return start_pair(node_processes, ros, ns=NS, links=9, time_scale=1.0,
                      planner_args=("-p", f"durations:={DURATIONS}"), sim_args=("-p", "publish_rate:=50.0"))


def urdf_points(robot, names, q):
    poses = forward_kinematics(robot, dict(zip(names, np.asarray(q).tolist(), strict=True)))
    return np.array([poses[f"link{i}"][:3, 3] for i in range(1, ARM.links + 1)] + [poses["tip"][:3, 3]]) / UNIT


def motion_at(items, start, t):
    """The state, moves running and their fractions at ``t`` of ``(move, start, end)`` items."""
    word = start
    for m, _s, _e in sorted((it for it in items if it[2] <= t), key=lambda it: it[2]):
        w = list(word)
        for i, c in zip(m.links, m.to_dirs, strict=True):
            w[i - 1] = c
        word = "".join(w)
    running = [(m, s, e) for m, s, e in items if s <= t < e]
    return word, [m for m, _, _ in running], [(t - s) / (e - s) for _, s, e in running]


def fit(robot, names, items, q, lo, hi):
    """The instant in ``[lo, hi]`` whose pose is closest to the joint values ``q`` (by
    the points of the forward kinematics): a grid, refined by golden section."""
    points = urdf_points(robot, names, q)

    def gap(t):
        word, moves, fractions = motion_at(items, ARM.home, t)
        return float(np.abs(expected_motion(word, moves, fractions)[0] - points).max())

    grid = np.arange(lo, hi + GRID, GRID)
    i = int(np.argmin([gap(t) for t in grid]))
    a, b = grid[max(0, i - 1)], grid[min(len(grid) - 1, i + 1)]
    for _ in range(40):
        x, y = a + (b - a) * 0.382, a + (b - a) * 0.618
        a, b = (a, y) if gap(x) < gap(y) else (x, b)
    t = (a + b) / 2
    return gap(t), t


def test_an_overlapping_schedule_is_executed_at_its_times(ros, pair):
    from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, ScheduleCommand
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    from robot_pip_planner.ros.qos import COMMAND_QOS, STATE_QOS

    expected = plan(ARM, "home", ARM.parse_state(GOAL), "time", durations=parse_durations(DURATIONS))
    items = [(m.move, m.start, m.end) for m in expected.timed.scheduled_moves()]
    description = ros.collect(String, f"{NS}/robot_description", STATE_QOS)
    wait_until(lambda: description, 10, what="robot_description")
    robot = parse(description[-1].data)
    commands = ros.collect(ScheduleCommand, f"{NS}/arm/schedule_command", COMMAND_QOS)
    accepted: list[float] = []
    ros.node.create_subscription(CommandStatus, f"{NS}/arm/command_status",
                                 lambda m: accepted.append(time.time()) if m.code == CommandStatus.ACCEPTED else None,
                                 COMMAND_QOS)
    states = ros.collect(ArmState, f"{NS}/arm/state", STATE_QOS)
    joints = ros.collect(JointState, f"{NS}/joint_states")
    time.sleep(0.5)  # the subscriptions match
    _status, result = Execution(ros, pair, GOAL, metric="time").result(timeout=60)
    assert result.success and pair.word() == ARM.parse_state(GOAL), (result.message, pair.logs())
    (command,) = list(commands)
    assert [(round(s, 9), round(d, 9)) for s, d in zip(command.starts, command.durations, strict=True)] == \
        [(round(s, 9), round(e - s, 9)) for _, s, e in items]
    (t0,) = accepted

    # the states, in the order and at the times of the schedule
    changes = sorted({e for _, _, e in items})
    words = [ARM.home] + [motion_at(items, ARM.home, t)[0] for t in changes]
    during = [(0.0, changes[0])] + list(zip(changes, [*changes[1:], np.inf], strict=True))
    seen = [(m.word, m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 - t0) for m in list(states)
            if m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 >= t0 - EARLY]
    indices = [words.index(w) for w, _ in seen]
    assert indices == sorted(indices) and len(set(indices)) == len(indices), indices  # in order, each once
    assert len(indices) >= len(words) - 4 and indices[-1] == len(words) - 1, indices  # (timers firing together)
    for (word, t), k in zip(seen, indices, strict=True):
        lo, hi = during[k]
        assert lo - EARLY <= t <= hi + LATE, (word, t, lo, hi)

    # joint_states: the motion of the model at an instant near the stamp
    names = list(joints[0].name)
    overlapping, fitted = 0, 0
    for msg in list(joints):
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 - t0
        if not 0.0 < t < expected.duration:
            continue
        gap, at = fit(robot, names, items, msg.position, t - EARLY, t + LATE)
        assert gap <= TOL, (t, at, gap)
        fitted += 1
        _word, moves, fractions = motion_at(items, ARM.home, at)
        overlapping += len(moves) > 1 and max(fractions) - min(fractions) > 0.05
    assert fitted >= 100 and overlapping >= 20, (fitted, overlapping)


def test_the_planners_trajectory_with_durations_follows_the_schedule(ros, pair):
    expected = plan(ARM, "home", ARM.parse_state(GOAL), "time", durations=parse_durations(DURATIONS))
    items = [(m.move, m.start, m.end) for m in expected.timed.scheduled_moves()]
    answer = plan_request(ros, pair, GOAL, start="home", metric="time")
    assert answer.success and answer.duration == pytest.approx(expected.duration), answer.message
    traj = answer.trajectory
    names = list(traj.joint_names)
    from std_msgs.msg import String

    from robot_pip_planner.ros.qos import STATE_QOS

    description = ros.collect(String, f"{NS}/robot_description", STATE_QOS)
    wait_until(lambda: description, 10, what="robot_description")
    robot = parse(description[-1].data)
    times = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in traj.points])
    positions = np.array([list(p.positions) for p in traj.points])
    assert times[-1] == pytest.approx(expected.duration)
    assert all(np.abs(times - s).min() < 1e-9 and np.abs(times - e).min() < 1e-9 for _, s, e in items)
    worst = 0.0
    for k in range(len(times) - 1):
        for share in (0.0, 0.5):
            at = times[k] + share * (times[k + 1] - times[k])
            want = expected_motion(*motion_at(items, ARM.home, at))[0]
            got = urdf_points(robot, names, (1 - share) * positions[k] + share * positions[k + 1])
            error = float(np.abs(got - want).max())
            if share == 0.0:
                assert error <= TOL, (at, error)
            worst = max(worst, error)
    assert worst <= INTERPOLATION_TOLERANCE, worst


def test_the_arm_rejects_bad_schedules_over_dds_and_stays_put(ros, pair):
    from robot_pip_planner_interfaces.msg import CommandStatus, Move, ScheduleCommand

    from robot_pip_planner.app.schedule_rules import MAX_SCHEDULE_MOVES
    from robot_pip_planner.ros.qos import COMMAND_QOS

    answers = ros.collect(CommandStatus, f"{NS}/arm/command_status", COMMAND_QOS)
    publisher = ros.node.create_publisher(ScheduleCommand, f"{NS}/arm/schedule_command", COMMAND_QOS)
    wait_until(lambda: publisher.get_subscription_count() > 0, 10, what="the arm's schedule subscription")
    flip = Move(links=[9], from_directions="E", to_directions="N")
    corner = Move(links=[8, 9], from_directions="EN", to_directions="NE")
    cases = [
        (ScheduleCommand(commander="tester", sequence=1, expected_state=ARM.home, moves=[flip, corner],
                         starts=[0.0, 0.5], durations=[1.0, 1.0]), CommandStatus.REJECTED_BAD_SCHEDULE),
        (ScheduleCommand(commander="tester", sequence=2, expected_state=ARM.home, moves=[flip],
                         starts=[0.0] * (MAX_SCHEDULE_MOVES + 1), durations=[1.0]), CommandStatus.REJECTED_MALFORMED),
        (ScheduleCommand(commander="tester", sequence=3, expected_state=ARM.home, moves=[flip],
                         starts=[0.0], durations=[float("nan")]), CommandStatus.REJECTED_BAD_SCHEDULE),
    ]
    for msg, code in cases:
        publisher.publish(msg)
        got = wait_until(lambda m=msg: [a for a in list(answers) if a.sequence == m.sequence], 10,
                         what=f"the answer to {msg.sequence}")
        assert got[-1].code == code and got[-1].state == ARM.home, got[-1]
    publisher.publish(ScheduleCommand(commander="tester", sequence=1, expected_state=ARM.home, moves=[flip, corner],
                                      starts=[0.0, 0.25], durations=[0.25, 0.25]))  # legal: 1 was not recorded
    wait_until(lambda: any(a.sequence == 1 and a.code == CommandStatus.DONE for a in list(answers)), 10, what="DONE")
    wait_until(lambda: pair.word() == "EEEEEEENE", 10, what="the new state")
