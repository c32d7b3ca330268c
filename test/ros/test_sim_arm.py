"""The simulated arm on its own: it checks every command and rejects bad ones untouched."""
from __future__ import annotations

import itertools

import pytest
from ros_support import wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.base import Move
from robot_pip_planner.models.kinematics import joint_names, state_positions

ARM = make_arm("strip", links=9)
NS = "/simtest"


def joint_positions(word):
    return state_positions(word, ARM.geometry).tolist()


#: A state with two moves that are legal alone but fold the arm together.
START = "EEEEEENEE"


class ArmClient:
    """Sends commands to the simulated arm and collects what it publishes."""

    def __init__(self, ros, sim):
        from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand
        from sensor_msgs.msg import JointState
        from visualization_msgs.msg import MarkerArray

        from robot_pip_planner.ros.qos import COMMAND_QOS, STATE_QOS

        self.sim = sim
        self.states = ros.collect(ArmState, f"{NS}/arm/state", STATE_QOS)
        self.statuses = ros.collect(CommandStatus, f"{NS}/arm/command_status", COMMAND_QOS)
        self.joints = ros.collect(JointState, f"{NS}/joint_states")
        self.markers = ros.collect(MarkerArray, f"{NS}/arm/markers", STATE_QOS)
        self.pub = ros.node.create_publisher(MoveCommand, f"{NS}/arm/move_command", COMMAND_QOS)
        status_sub = self.statuses.subscription
        wait_until(lambda: self._check() or (self.states and self.pub.get_subscription_count()
                                             and status_sub.get_publisher_count()),
                   20, what="the simulated arm")
        self.sequence = 100

    def _check(self):
        assert self.sim.alive(), self.sim.output()

    @property
    def word(self):
        return self.states[-1].word

    def send(self, moves, expected=None, duration=0.0, sequence=None, commander=""):
        """Send a command and return the arm's first answer to it."""
        from robot_pip_planner_interfaces.msg import MoveCommand

        from robot_pip_planner.ros.conversions import move_to_msg

        return self.send_msg(MoveCommand(
            commander=commander, sequence=self._next(sequence),
            expected_state=self.word if expected is None else expected,
            moves=[move_to_msg(m, ARM) for m in moves], duration=duration))

    def _next(self, sequence=None):
        if sequence is None:
            self.sequence += 1
            sequence = self.sequence
        return sequence

    def answers(self, msg):
        from robot_pip_planner.app.arm_rules import MAX_COMMANDER_CHARS

        # a commander too long to be one is answered as ""
        commander = msg.commander if len(msg.commander) <= MAX_COMMANDER_CHARS else ""
        return [s for s in self.statuses if (s.sequence, s.commander) == (msg.sequence, commander)]

    def send_msg(self, msg):
        seen = len(self.answers(msg))
        self.pub.publish(msg)
        answers = wait_until(lambda: self._check() or self.answers(msg)[seen:], 10,
                             what=f"the status of command {msg.sequence}")
        return answers[0]


@pytest.fixture(scope="module")
def arm(module_processes, ros):
    sim = module_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={NS}",
                           "-p", "arm:=strip", "-p", "links:=9", "-p", f"initial_state:={START}",
                           "-p", "time_scale:=0.0", "-p", "publish_rate:=50.0",
                           "-p", "joint_prefix:=j")
    return ArmClient(ros, sim)


def _commute(word, moves):
    from robot_pip_planner.errors import IllegalMoveError

    try:
        ARM.apply(word, list(moves))
    except IllegalMoveError:
        return False
    return True


def _unchanged(arm, before_states, before_word):
    assert arm.word == before_word
    assert len(arm.states) == before_states, "a rejected command must not publish a new state"


def test_initial_state_and_transient_local_state(arm):
    state = arm.states[-1]
    assert (state.arm, state.links, state.width, state.word) == ("strip", 9, 1, START)
    assert list(state.vertical) == [7] and state.last_command == 0


def test_rejects_a_wrong_expected_state(arm):
    n, word = len(arm.states), arm.word
    status = arm.send([Move((9,), "E", "N")], expected=ARM.home)
    assert not status.accepted and status.code == status.REJECTED_WRONG_STATE
    assert status.message == f"expected state {ARM.home!r} is not the arm's state {word!r}"
    assert status.state == word
    _unchanged(arm, n, word)


@pytest.mark.parametrize("move, message", [
    (Move((3,), "E", "N"), r"flips link 3, but only the end \(link 9\) can flip"),
    (Move((1, 2), "NE", "EN"), r"expects NE at links 1,2 but state 'EEEEEENEE' has EE"),
    (Move((8, 9), "EE", "EE"), r"not a legal move"),
    (Move((12,), "E", "N"), r"outside 1\.\.9"),
])
def test_rejects_an_illegal_move(arm, move, message):
    import re

    n, word = len(arm.states), arm.word
    status = arm.send([move])
    assert not status.accepted and re.search(message, status.message), status.message
    assert status.code == status.REJECTED_ILLEGAL_MOVE
    _unchanged(arm, n, word)


def test_rejects_moves_that_do_not_commute(arm):
    n, word = len(arm.states), arm.word
    legal = ARM.moves_at(word)
    fold = Move((7, 8), "NE", "EN"), Move((9,), "E", "S")
    assert set(fold) <= set(legal)
    status = arm.send(list(fold))
    assert not status.accepted and status.code == status.REJECTED_ILLEGAL_MOVE
    assert "do not commute" in status.message and "fold the arm" in status.message
    _unchanged(arm, n, word)


def test_rejects_an_empty_command(arm):
    n, word = len(arm.states), arm.word
    status = arm.send([])
    assert not status.accepted and status.message == "the command has no moves"
    _unchanged(arm, n, word)


def test_accepts_a_cube_and_publishes_state_joints_and_markers(arm):
    from robot_pip_planner.ros.markers import link_points

    word = arm.word
    moves = next(list(pair) for pair in itertools.combinations(ARM.moves_at(word), 2)
                 if ARM.is_legal(ARM.apply(word, [pair[0]])) and _commute(word, pair))
    target = ARM.apply(word, moves)
    status = arm.send(moves)
    assert status.accepted and status.message == "ok" and status.state == target
    assert status.code == status.DONE  # at time_scale 0: done at once, no ACCEPTED first
    wait_until(lambda: arm.word == target, 5, what="the new state")
    assert arm.states[-1].last_command == status.sequence
    wait_until(lambda: arm.joints and list(arm.joints[-1].position) == pytest.approx(joint_positions(target)),
               5, what="joint_states of the new state")
    assert list(arm.joints[-1].name) == joint_names("j", ARM.geometry)
    wait_until(lambda: arm.markers and len(arm.markers[-1].markers[0].points) == 10, 5, what="markers")
    tip = arm.markers[-1].markers[0].points[-1]
    assert (round(tip.x / 0.1), round(tip.y / 0.1)) == link_points(target)[-1]
    # and back again with the inverse moves
    back = arm.send([m.inverse() for m in moves])
    assert back.accepted and back.state == word


def test_rejects_a_repeated_or_smaller_sequence_number_as_stale(arm):
    word = arm.word
    move = ARM.moves_at(word)[0]
    first = arm.send([move])
    assert first.accepted
    wait_until(lambda: arm.word != word, 5, what="the first command's state")
    n, now = len(arm.states), arm.word
    for seq in (first.sequence, first.sequence - 1, 1):
        again = arm.send([move.inverse()], sequence=seq)
        assert not again.accepted and again.code == again.REJECTED_STALE
        assert again.message == f"stale sequence number {seq}: commander '' already sent {first.sequence}"
        _unchanged(arm, n, now)
    assert arm.send([move.inverse()]).accepted


def test_sequence_numbers_increase_per_commander(arm):
    """Each commander has its own numbers; a smaller one of the same commander is stale."""
    word = arm.word
    move = ARM.moves_at(word)[0]
    a = arm.send([move], commander="alpha", sequence=10**6)
    assert a.code == a.DONE and a.commander == "alpha"
    b = arm.send([move.inverse()], commander="beta", sequence=3)  # smaller, other commander
    assert b.code == b.DONE and b.commander == "beta"
    stale = arm.send([move], commander="alpha", sequence=10**6 - 1)
    assert stale.code == stale.REJECTED_STALE and "commander 'alpha' already sent 1000000" in stale.message
    assert arm.word == word
    assert arm.send([move], commander="alpha", sequence=10**6 + 1).code == a.DONE
    assert arm.send([move.inverse()], commander="beta", sequence=4).code == a.DONE


@pytest.mark.parametrize("duration", [float("inf"), float("-inf"), float("nan"), 1e300, 1e10, -1.0, -1e-9, 60.001])
def test_rejects_a_bad_duration_and_stays_responsive(arm, duration):
    n, word = len(arm.states), arm.word
    status = arm.send([ARM.moves_at(word)[0]], duration=duration)
    assert not status.accepted and status.code == status.REJECTED_BAD_DURATION
    assert status.message.startswith("duration must be a finite number of seconds in [0, 60], got ")
    _unchanged(arm, n, word)
    assert arm.sim.alive()
    move = ARM.moves_at(word)[0]
    assert arm.send([move], duration=60.0).code == status.DONE  # the limit itself is fine
    assert arm.send([move.inverse()]).code == status.DONE


def test_bounds_every_string_and_array_before_use(arm):
    from robot_pip_planner_interfaces.msg import Move as MoveMsg
    from robot_pip_planner_interfaces.msg import MoveCommand

    from robot_pip_planner.app.arm_rules import MAX_COMMANDER_CHARS
    from robot_pip_planner.ros.conversions import move_to_msg

    n, word = len(arm.states), arm.word
    legal = [move_to_msg(ARM.moves_at(word)[0], ARM)]
    huge = "N" * 100_000
    cases = [
        (MoveCommand(commander="c" * (MAX_COMMANDER_CHARS + 1), expected_state=word, moves=legal),
         f"commander of {MAX_COMMANDER_CHARS + 1} characters"),
        (MoveCommand(expected_state=huge, moves=legal), "expected state of 100000 characters"),
        (MoveCommand(expected_state=word, moves=legal * 10), "10 moves: a command of this arm has at most 9"),
        (MoveCommand(expected_state=word, moves=[MoveMsg(links=list(range(50_000)), from_directions="E",
                                                         to_directions="N")]), "move 1 names 50000 links"),
        (MoveCommand(expected_state=word, moves=[MoveMsg(links=[9], from_directions=huge, to_directions="E")]),
         "move 1 names 1 links with 100000 and 1 direction characters (at most 2 links and 2 characters)"),
    ]
    for msg, why in cases:
        msg.sequence = arm._next()
        status = arm.send_msg(msg)
        assert status.code == status.REJECTED_MALFORMED and why in status.message, status.message
        assert len(status.message) < 200 and len(status.commander) <= MAX_COMMANDER_CHARS
    _unchanged(arm, n, word)
    # a wrong expected state just under the bound is quoted short
    status = arm.send([ARM.moves_at(word)[0]], expected="E" * 100)
    assert status.code == status.REJECTED_WRONG_STATE and len(status.message) < 200
    assert "... (100 characters)" in status.message


def test_rejects_commands_while_moving(arm, ros):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    def time_scale(value):
        pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
        answer = ros.call(SetParameters, f"{NS}/sim_arm/set_parameters",
                          SetParameters.Request(parameters=[Parameter(name="time_scale", value=pv)]))
        assert answer.results[0].successful

    word = arm.word
    time_scale(1.0)
    try:
        from robot_pip_planner_interfaces.msg import MoveCommand

        from robot_pip_planner.ros.conversions import move_to_msg

        move = ARM.moves_at(word)[0]
        arm.sequence += 1
        slow = arm.sequence
        arm.pub.publish(MoveCommand(sequence=slow, expected_state=word, duration=0.5,
                                    moves=[move_to_msg(move, ARM)]))
        busy = arm.send([move])
        assert not busy.accepted and busy.message == f"busy: still carrying out command {slow}"
        assert busy.code == busy.REJECTED_BUSY
        # a turning joint passes through intermediate angles
        before, after = joint_positions(word), joint_positions(ARM.apply(word, [move]))
        j = next(i for i, (a, b) in enumerate(zip(before, after, strict=True)) if a != b)
        low, high = sorted((before[j], after[j]))
        wait_until(lambda: low + 0.05 < arm.joints[-1].position[j] < high - 0.05, 5,
                   interval=0.005, what="an intermediate joint angle")
        wait_until(lambda: len([s for s in arm.statuses if s.sequence == slow]) >= 2, 5,
                   what="the slow command's end")
        answers = [s for s in arm.statuses if s.sequence == slow]
        assert [(s.code, s.accepted) for s in answers[-2:]] == [(busy.ACCEPTED, True), (busy.DONE, True)]
        assert answers[0].message == "accepted: moving for 0.5 s"
    finally:
        time_scale(0.0)
    assert arm.send([move.inverse()]).accepted
