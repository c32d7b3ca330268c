"""Conversions between core values and ROS messages, and the arm's joint trajectories.

The arm's joints are those of its robot model (:mod:`robot_pip_planner.models.kinematics`:
``<joint_prefix><i>_ne``, ``<joint_prefix><i>_nw`` and ``<joint_prefix><n>_roll``,
``_pitch``, ``_yaw``, the movable ones only); :func:`plan_to_trajectory` fills a
``trajectory_msgs/JointTrajectory`` from the arrays of
:func:`robot_pip_planner.planning.trajectory.plan_trajectory`: per step
``points_per_step`` points with positions, velocities and ``time_from_start``.

Reconfigurable systems (a :class:`~robot_pip_planner.systems.SystemModel`, the
planner's ``system_file``) have states that are words of labels, not directions, and
no arm geometry: their trajectories carry no joints and no points, ``ArmState.width``
is 0 and ``ArmState.vertical`` is empty.  A system's move travels in a ``Move``
message as ``links``: the 1-based indices (in the system's vertex order) of its
generator's cells, ``from_directions`` / ``to_directions``: the local states on those
cells (as :class:`~robot_pip_planner.systems.SystemMove` writes them).

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.planning.planner import plan
>>> arm = make_arm("strip", 3)
>>> traj = plan_to_trajectory(plan(arm, "home", "{3}"), "joint", arm, points_per_step=2)
>>> list(traj.joint_names), len(traj.points), traj.points[-1].time_from_start.sec
(['joint1_ne', 'joint2_ne', 'joint3_roll', 'joint3_pitch', 'joint3_yaw'], 3, 1)
>>> from robot_pip_planner.models.base import Move
>>> arm = make_arm("strip", 4)
>>> move_from_msg(move_to_msg(Move((3, 4), "NE", "EN"), arm), arm)
Move(links=(3, 4), from_dirs='NE', to_dirs='EN')
>>> wire_from_msg(move_to_msg(Move((3, 4), "NE", "EN"), arm))
WireMove(positions=(3, 4), before='NE', after='EN')
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from builtin_interfaces.msg import Duration
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand, ScheduleCommand, Step
from robot_pip_planner_interfaces.msg import Move as MoveMsg
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..app.protocol import ArmReport, Command, Status, schedule_command
from ..models.base import Feature, Model, vertical_positions
from ..models.kinematics import movable_joints
from ..models.moves import WireMove
from ..planning.planner import Plan
from ..planning.trajectory import DEFAULT_POINTS_PER_STEP, plan_trajectory, trajectory_points

__all__ = [
    "IN_PROGRESS",
    "NO_WIDTH",
    "arm_state_msg",
    "command_from_msg",
    "command_msg",
    "duration_msg",
    "move_from_msg",
    "move_to_msg",
    "plan_to_trajectory",
    "report_from_msg",
    "response_bytes",
    "response_too_large",
    "schedule_msg",
    "status_from_msg",
    "status_msg",
    "steps_to_msgs",
    "wire_from_msg",
    "wire_move",
    "wire_to_msg",
]


def duration_msg(seconds: float) -> Duration:
    """A ``builtin_interfaces/Duration`` of ``seconds`` (rounded to nanoseconds)."""
    total = round(seconds * 1e9)
    return Duration(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def wire_move(move: Any, model: Model[Any]) -> WireMove:
    """A model's move in its wire form (:meth:`Model.encode_move
    <robot_pip_planner.models.base.Model.encode_move>`)."""
    return WireMove(*model.encode_move(move))


def wire_to_msg(move: WireMove) -> MoveMsg:
    """A move's wire form as a ``Move`` message (``links`` are its positions)."""
    return MoveMsg(links=[int(i) for i in move.positions], from_directions=move.before, to_directions=move.after)


def wire_from_msg(msg: MoveMsg) -> WireMove:
    """A ``Move`` message as a move's wire form (validity is the model's business)."""
    return WireMove(tuple(int(i) for i in msg.links), str(msg.from_directions), str(msg.to_directions))


def move_to_msg(move: Any, model: Model[Any]) -> MoveMsg:
    """A model's move as a ``Move`` message."""
    return wire_to_msg(wire_move(move, model))


def move_from_msg(msg: MoveMsg, model: Model[Any]) -> Any:
    """A ``Move`` message as the model's move (:class:`IllegalMoveError` if no move of a
    system matches)."""
    return model.decode_move(wire_from_msg(msg))


def command_msg(command: Command) -> MoveCommand:
    """A command as a ``MoveCommand`` (the header is left for the sender to stamp)."""
    return MoveCommand(commander=command.commander, sequence=int(command.sequence),
                       expected_state=command.expected_state, duration=float(command.duration),
                       moves=[wire_to_msg(m) for m in command.moves])


def schedule_msg(command: Command) -> ScheduleCommand:
    """A schedule command as a ``ScheduleCommand`` (the header is left for the sender).

    >>> from robot_pip_planner.app.protocol import schedule_command
    >>> c = schedule_command("p", 2, "EE", (WireMove((2,), "E", "N"),), (0.5,), (1.5,))
    >>> command_from_msg(schedule_msg(c)) == c
    True
    """
    return ScheduleCommand(commander=command.commander, sequence=int(command.sequence),
                           expected_state=command.expected_state, moves=[wire_to_msg(m) for m in command.moves],
                           starts=[float(s) for s in command.starts or ()],
                           durations=[float(d) for d in command.durations or ()])


def command_from_msg(msg: MoveCommand | ScheduleCommand) -> Command:
    """A ``MoveCommand`` or ``ScheduleCommand`` as a command (its strings and arrays as
    they came: bound them before reading further)."""
    moves = tuple(wire_from_msg(m) for m in msg.moves)
    if isinstance(msg, ScheduleCommand):
        return schedule_command(str(msg.commander), int(msg.sequence), str(msg.expected_state), moves,
                                tuple(float(s) for s in msg.starts), tuple(float(d) for d in msg.durations))
    return Command(str(msg.commander), int(msg.sequence), str(msg.expected_state), moves, float(msg.duration))


def status_msg(status: Status) -> CommandStatus:
    """A status as a ``CommandStatus`` (``accepted``: ``ACCEPTED`` or ``DONE``)."""
    return CommandStatus(sequence=int(status.sequence), commander=status.commander, code=int(status.code),
                         message=status.message, accepted=not status.is_rejection, state=status.state)


def status_from_msg(msg: CommandStatus) -> Status:
    """A ``CommandStatus`` as a status."""
    return Status(str(msg.commander), int(msg.sequence), int(msg.code), str(msg.message), str(msg.state))


def report_from_msg(msg: ArmState) -> ArmReport:
    """An ``ArmState`` as the commander's state report."""
    return ArmReport(str(msg.word), int(msg.last_command))


def steps_to_msgs(steps: Iterable[Sequence[Any]], states: Sequence[str], model: Model[Any]) -> list[Step]:
    """``Step`` messages of a plan of ``model``: step ``k`` carries the state after it,
    ``states[k + 1]``."""
    return [Step(moves=[move_to_msg(m, model) for m in step], state=states[k + 1])
            for k, step in enumerate(steps)]


def plan_to_trajectory(plan: Plan, joint_prefix: str, model: Model[Any], *,
                       points_per_step: int = DEFAULT_POINTS_PER_STEP) -> JointTrajectory:
    """The plan as a ``JointTrajectory`` of the robot model's movable joints: the points
    of :func:`~robot_pip_planner.planning.trajectory.plan_trajectory` (``points_per_step``
    per step, positions, velocities, ``time_from_start``; for the euclidean metric the
    geodesic at constant speed over the plan's duration).

    A model without :attr:`~robot_pip_planner.models.base.Feature.JOINTS` (a system, a
    PIP file): no joints, no points.
    """
    if Feature.JOINTS not in model.features:
        return JointTrajectory()
    t = plan_trajectory(plan, points_per_step=points_per_step)
    traj = JointTrajectory(joint_names=[j.name(joint_prefix) for j in t.joints])
    traj.points = [JointTrajectoryPoint(positions=q, velocities=v, time_from_start=duration_msg(float(s)))
                   for s, q, v in zip(t.times, t.positions.tolist(), t.velocities.tolist(), strict=True)]
    return traj


#: ``ArmState.width`` of a model without a grid (a system).
NO_WIDTH = 0


#: Default of the planner's ``max_response_mb`` parameter: the largest PlanPath response
#: (steps and trajectory, serialized) it sends, in MB (10^6 bytes).
DEFAULT_MAX_RESPONSE_MB = 64.0


def _cdr_string(length: int) -> int:
    """Bytes of a serialized string of ``length`` characters, padded to 4."""
    return (4 + length + 1 + 3) // 4 * 4


def response_bytes(plan: Plan, joint_prefix: str, arm: Model[Any],
                   points_per_step: int = DEFAULT_POINTS_PER_STEP) -> int:
    """The size (bytes) of the serialized PlanPath response for ``plan``, from its
    counts alone (no message is built): an upper bound, exceeding the true size by at
    most the alignment padding and the length of the message text.  ``arm``: the
    plan's model (a system's moves are counted by their cells); ``points_per_step``: the
    trajectory's (:func:`plan_to_trajectory`).

    >>> from robot_pip_planner.models.arms import make_arm
    >>> from robot_pip_planner.planning.planner import plan
    >>> arm = make_arm("strip", links=9)
    >>> response_bytes(plan(arm, "home", "{1,4,7,9}"), "joint", arm)
    39564
    """
    word = _cdr_string(len(plan.start))
    fixed = 4 + 3 * word + 256  # success, message, metric, start, goal, counts, lengths
    n_steps = len(plan.steps)
    steps = 4 + n_steps * (4 + word)
    geometry = arm.geometry
    if Feature.JOINTS not in arm.features or geometry is None:  # no trajectory; moves of any size
        moves = [arm.encode_move(m) for step in plan.steps for m in step]
        return fixed + steps + sum(4 + 4 * len(m.positions) + _cdr_string(len(m.before)) + _cdr_string(len(m.after))
                                   for m in moves)
    counted = plan.course.links_moved()
    links = 2 * plan.num_moves if counted is None else counted  # an arm's move: one or two links
    steps += plan.num_moves * 20 + 4 * links  # per move: links, from and to (<= 2 letters each)
    points = trajectory_points(plan, points_per_step)
    joints = movable_joints(geometry)
    names = 4 + sum(_cdr_string(len(j.name(joint_prefix))) for j in joints)
    # per point: positions and velocities (8-aligned), empty accelerations and effort, a time
    return fixed + steps + 16 + names + 4 + points * (16 * len(joints) + 44)


def response_too_large(plan: Plan, joint_prefix: str, max_mb: float, arm: Model[Any],
                       points_per_step: int = DEFAULT_POINTS_PER_STEP) -> str | None:
    """Why the PlanPath response for ``plan`` is not sent (more than ``max_mb`` MB),
    or ``None`` if it fits."""
    size = response_bytes(plan, joint_prefix, arm, points_per_step)
    if size <= max_mb * 1e6:
        return None
    return (f"the plan's response would be {size / 1e6:.1f} MB ({plan.num_moves} moves in "
            f"{len(plan.steps)} steps), more than max_response_mb = {max_mb:g}: ask for the steps "
            "metric, or plan with the command line (robot-pip-planner plan --json --no-states)")


def arm_state_msg(model: Model[Any], word: str, last_command: int = 0) -> ArmState:
    """An ``ArmState`` for ``word`` (the header is left for the caller to stamp); a model
    without a grid (:attr:`~robot_pip_planner.models.base.Feature.GRID`) has width
    :data:`NO_WIDTH` and no vertical links."""
    if Feature.GRID in model.features and model.width is not None:
        width, vertical = model.width, list(vertical_positions(word))
    else:
        width, vertical = NO_WIDTH, []
    return ArmState(arm=model.name, links=model.size, width=width, word=word,
                    vertical=vertical, last_command=int(last_command))


#: The end of a CommandStatus message rejecting a duplicate of the command the arm is
#: carrying out: the original goes on (so its sender keeps waiting for it).
IN_PROGRESS = "it is the command being carried out"
