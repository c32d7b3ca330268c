"""The planner replans from the arm's actual state when a step goes wrong."""
from __future__ import annotations

from ros_support import Execution, start_pair, wait_planner_follows, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.ros.qos import COMMAND_QOS

ARM = make_arm("strip", links=9)
GOAL = "{1,4,7,9}"
PROBES = 50  # sequence numbers below this are the tests' probes
MAX_SEQUENCE = 2**64 - 1


def test_a_garbage_command_in_the_planners_name_changes_nothing(ros, node_processes):
    """Someone sends a command the arm rejects (wrong state, no moves, NaN duration) in the
    planner's name with the largest sequence number, while the planner's goal runs: the
    arm records nothing for it, the planner's next command is accepted as it is."""
    from robot_pip_planner_interfaces.msg import CommandStatus, MoveCommand

    pair, statuses, intruder, run, first = _intruded_run(ros, node_processes, "/replan1")
    intruder.publish(MoveCommand(commander=first.commander, sequence=MAX_SEQUENCE, expected_state="?",
                                 duration=float("nan")))
    wait_until(lambda: any(s.sequence == MAX_SEQUENCE for s in statuses), 10, what="the garbage's rejection")
    _status, result = run.result()
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state("{8}")
    assert result.message == "reached EEEEEEENE in 2 steps", result.message
    mine = [s for s in statuses if s.commander.startswith(first.commander) and s.sequence != MAX_SEQUENCE]
    assert {s.commander for s in mine} == {first.commander}, [(s.commander, s.code) for s in mine]
    assert [s.code for s in mine].count(CommandStatus.DONE) == 2
    assert all(s.code in (CommandStatus.ACCEPTED, CommandStatus.DONE) for s in mine), [s.code for s in mine]
    assert "replanning" not in pair.planner.output() and "continuing as" not in pair.planner.output()


def test_a_legal_command_in_the_planners_name_costs_one_round_trip_also_after_a_restart(ros, node_processes):
    """Someone moves the idle arm legally in the planner's name with sequence 2**64-1: the
    arm carries it out and records the number, the planner's next goal meets a stale
    rejection, takes a fresh identity within the step and arrives without a replan; a
    restarted planner (same name, same clock) does the same."""
    from robot_pip_planner_interfaces.msg import CommandStatus, Move, MoveCommand

    pair = start_pair(node_processes, ros, ns="/replan4", move_duration=0.05)
    statuses = ros.collect(CommandStatus, pair.topic("arm/command_status"), COMMAND_QOS)
    intruder = ros.node.create_publisher(MoveCommand, pair.topic("arm/move_command"), COMMAND_QOS)
    _arm_hears(intruder, statuses, subscribers=1)
    name = f"{pair.ns}/robot_pip_planner"
    home = pair.word()
    intruder.publish(MoveCommand(commander=name, sequence=MAX_SEQUENCE, expected_state=home,
                                 moves=[Move(links=[9], from_directions="E", to_directions="N")], duration=0.0))
    wait_until(lambda: any(s.sequence == MAX_SEQUENCE and s.code == CommandStatus.DONE for s in statuses), 10,
               what="the spoofed command carried out")
    for round_ in range(2):
        goal = ("{1,4,7,9}", "home")[round_]
        _status, result = Execution(ros, pair, goal).result()
        assert result.success, pair.logs()
        assert result.final_state == ARM.parse_state(goal)
        output = pair.planner.output()
        assert "continuing as" in output and "replanning" not in output, output[-2000:]
        stale = [s for s in statuses if s.commander == name and s.code == CommandStatus.REJECTED_STALE]
        assert len(stale) == round_ + 1, [(s.commander, s.code) for s in statuses]
        if round_ == 0:  # the same name again, from a new process
            pair.planner.stop()
            pair.planner = node_processes("planner_node", "--ros-args", "-r", "__ns:=/replan4",
                                          "-p", "move_duration:=0.05")
            from robot_pip_planner_interfaces.srv import PlanPath

            wait_planner_follows(ros._client(PlanPath, pair.planner_name("plan")), pair.check_alive)


def _intruded_run(ros, node_processes, ns: str):
    """A pair whose steps last 1.5 s, an intruding publisher the arm is known to hear,
    and a running goal ``{8}`` (two steps); returns (pair, statuses, intruder, run,
    the planner's first command)."""
    from robot_pip_planner_interfaces.msg import CommandStatus, MoveCommand

    pair = start_pair(node_processes, ros, ns=ns, move_duration=1.5)
    commands = ros.collect(MoveCommand, pair.topic("arm/move_command"), COMMAND_QOS)
    statuses = ros.collect(CommandStatus, pair.topic("arm/command_status"), COMMAND_QOS)
    intruder = ros.node.create_publisher(MoveCommand, pair.topic("arm/move_command"), COMMAND_QOS)
    _arm_hears(intruder, statuses)
    run = Execution(ros, pair, "{8}")
    first = wait_until(lambda: [c for c in commands if c.sequence > PROBES][:1], 10,
                       what="the planner's first command")[0]
    return pair, statuses, intruder, run, first


def _arm_hears(intruder, statuses, subscribers: int = 2) -> None:
    """Wait until the arm answers the intruder (discovery is not symmetric); the arm and
    the test subscribe to the intruder's topic unless ``subscribers`` says otherwise."""
    from robot_pip_planner_interfaces.msg import MoveCommand

    wait_until(lambda: intruder.get_subscription_count() >= subscribers, 10, what="discovery")
    for probe in range(1, PROBES):  # tiny numbers: the planner's are microseconds since 1970
        intruder.publish(MoveCommand(sequence=probe, expected_state="?"))
        try:
            wait_until(lambda probe=probe: any(s.sequence == probe for s in statuses), 0.5, what="probe")
            return
        except AssertionError:
            continue
    raise AssertionError("the arm never answered the intruder")


def test_someone_elses_duplicate_of_the_running_command_is_ignored(ros, node_processes):
    """While the arm carries out the planner's command, another node sends the same
    commander and sequence number: the arm rejects that duplicate, and the planner (which saw its own
    command accepted) is not misled by the rejection: no replan."""
    from robot_pip_planner_interfaces.msg import MoveCommand

    # A short plan of long steps: the copy arrives while the first step is running.
    pair, statuses, intruder, run, first = _intruded_run(ros, node_processes, "/replan3")
    from robot_pip_planner_interfaces.msg import CommandStatus

    intruder.publish(MoveCommand(commander=first.commander, sequence=first.sequence, expected_state="?"))
    _status, result = run.result()
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state("{8}") and "replans" not in result.message, pair.logs()
    dup = [s for s in statuses if s.sequence == first.sequence and not s.accepted]
    assert dup and dup[-1].code == CommandStatus.REJECTED_DUPLICATE
    assert dup and dup[-1].message == (f"duplicate sequence number {first.sequence}: ignored "
                                       "(it is the command being carried out)")


def test_an_arm_restarted_elsewhere_is_followed(ros, node_processes):
    """The arm dies mid-plan and comes back in another state (within the planner's
    arm_lost_timeout): the step times out and the planner replans from the state the new
    arm reports."""
    pair = start_pair(node_processes, ros, ns="/replan2", move_duration=0.15,
                      planner_args=("-p", "step_timeout:=2.0", "-p", "max_replans:=40",
                                    "-p", "arm_lost_timeout:=30.0"))
    run = Execution(ros, pair, GOAL)
    wait_until(lambda: len(run.feedback) >= 2, 10, what="two steps")
    pair.sim.stop()
    elsewhere = "{2,5}"
    pair.sim = node_processes("sim_arm_node", "--ros-args", "-r", "__ns:=/replan2",
                              "-p", f"initial_state:='{elsewhere}'")
    _status, result = run.result(timeout=120)
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state(GOAL)
    assert "no answer from the arm" in pair.planner.output()
    # It replanned from the new arm's state.
    assert ARM.parse_state(elsewhere) in pair.planner.output()
