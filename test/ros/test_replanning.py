"""The planner replans from the arm's actual state when a step goes wrong."""
from __future__ import annotations

from ros_support import Execution, start_pair, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.ros.qos import COMMAND_QOS

ARM = make_arm("strip", links=9)
GOAL = "{1,4,7,9}"
PROBES = 50  # sequence numbers below this are the tests' probes


def test_a_spoofed_sequence_number_costs_the_planner_one_round_trip(ros, node_processes):
    """Someone else takes the planner's next sequence number under the planner's name:
    the arm rejects the planner's second command as stale, and the planner takes a fresh
    identity and sends the step again at once: no replan, the goal arrives."""
    from robot_pip_planner_interfaces.msg import CommandStatus, MoveCommand

    # The intruder's command must reach the arm before the planner's second one: a
    # short plan whose first step lasts 1.5 s, plenty for one message on a loaded machine.
    pair, statuses, intruder, run, first = _intruded_run(ros, node_processes, "/replan1")
    intruder.publish(MoveCommand(commander=first.commander, sequence=first.sequence + 1, expected_state="?"))
    _status, result = run.result()
    assert result.success, pair.logs()
    assert result.final_state == ARM.parse_state("{8}")
    assert result.message == "reached EEEEEEENE in 2 steps", result.message
    mine = [s for s in statuses if s.commander.startswith(first.commander)]
    stale = [s for s in mine if s.code == CommandStatus.REJECTED_STALE]
    assert stale and stale[0].commander == first.commander, [(s.commander, s.code) for s in mine]
    renewed = {s.commander for s in mine if s.code == CommandStatus.DONE} - {first.commander}
    assert len(renewed) == 1 and next(iter(renewed)).startswith(first.commander + "~")
    assert "continuing as" in pair.planner.output() and "replanning" not in pair.planner.output()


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


def _arm_hears(intruder, statuses) -> None:
    """Wait until the arm answers the intruder (discovery is not symmetric)."""
    from robot_pip_planner_interfaces.msg import MoveCommand

    wait_until(lambda: intruder.get_subscription_count() >= 2, 10, what="discovery")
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
