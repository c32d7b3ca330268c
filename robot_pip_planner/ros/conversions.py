"""Conversions between core values and ROS messages, and the arm's joint angles.

Link directions map to absolute angles ``E = 0``, ``N = +pi/2``, ``S = -pi/2``; joint
``i`` turns link ``i`` relative to link ``i - 1`` (the base faces east), so its angle is
``direction(link i) - direction(link i - 1)``.  Between states (a move partly done)
the direction of a link is ``atan2`` of its vector in the plane, computed from
:func:`robot_pip_planner.models.geometry.interpolated_points` (:func:`point_joint_angles`).

Reconfigurable systems (a :class:`~robot_pip_planner.systems.SystemModel`, the
planner's ``system_file``) have states that are words of labels, not directions, and
no arm geometry: their trajectories carry no joints and no points, ``ArmState.width``
is 0 and ``ArmState.vertical`` is empty.  A system's move travels in a ``Move``
message as ``links``: the 1-based indices (in the system's vertex order) of its
generator's cells, ``from_directions`` / ``to_directions``: the local states on those
cells (as :class:`~robot_pip_planner.systems.SystemMove` writes them).

Examples
--------
>>> joint_angles("NES")
[1.5707963267948966, -1.5707963267948966, -1.5707963267948966]
>>> joint_names("joint", 3)
['joint1', 'joint2', 'joint3']
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.models.base import Move
>>> arm = make_arm("strip", 4)
>>> move_from_msg(move_to_msg(Move((3, 4), "NE", "EN"), arm), arm)
Move(links=(3, 4), from_dirs='NE', to_dirs='EN')
>>> wire_from_msg(move_to_msg(Move((3, 4), "NE", "EN"), arm))
WireMove(positions=(3, 4), before='NE', after='EN')
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from typing import Any

from builtin_interfaces.msg import Duration
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand, Step
from robot_pip_planner_interfaces.msg import Move as MoveMsg
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..app.protocol import ArmReport, Command, Status
from ..errors import InvalidInputError
from ..models.base import Feature, Model, vertical_positions
from ..models.geometry import interpolated_points
from ..models.moves import WireMove
from ..planning.planner import Plan

__all__ = [
    "DEFAULT_MAX_RESPONSE_MB",
    "DIRECTION_ANGLE",
    "IN_PROGRESS",
    "NO_WIDTH",
    "arm_state_msg",
    "command_from_msg",
    "command_msg",
    "direction_angles",
    "duration_msg",
    "joint_angles",
    "joint_names",
    "move_from_msg",
    "move_to_msg",
    "plan_to_trajectory",
    "point_joint_angles",
    "report_from_msg",
    "response_bytes",
    "response_too_large",
    "status_from_msg",
    "status_msg",
    "steps_to_msgs",
    "wire_from_msg",
    "wire_move",
    "wire_to_msg",
]

#: Absolute angle (radians) of a link facing each direction.
DIRECTION_ANGLE = {"E": 0.0, "N": math.pi / 2, "S": -math.pi / 2}


def direction_angles(word: str) -> list[float]:
    """Absolute angle of every link of ``word``."""
    try:
        return [DIRECTION_ANGLE[d] for d in word]
    except KeyError as exc:
        raise InvalidInputError(f"{exc.args[0]!r} in {word!r} is not a direction (E, N or S)") from None


def joint_angles(word: str) -> list[float]:
    """Relative joint angles (radians) of ``word``: link ``i`` minus link ``i - 1``."""
    absolute = direction_angles(word)
    return [a - b for a, b in zip(absolute, [0.0] + absolute[:-1], strict=True)]


def point_joint_angles(points: Sequence[tuple[float, float]]) -> list[float]:
    """Relative joint angles (radians) of an arm drawn through ``points`` (the base,
    every joint and the tip): the ``atan2`` direction of link ``i`` minus that of link
    ``i - 1``.  On the points of a state this is :func:`joint_angles` exactly.

    >>> point_joint_angles([(0, 0), (0, 1), (1, 1), (1, 0)]) == joint_angles("NES")
    True
    """
    absolute = [math.atan2(y1 - y0, x1 - x0) for (x0, y0), (x1, y1) in itertools.pairwise(points)]
    return [a - b for a, b in zip(absolute, [0.0] + absolute[:-1], strict=True)]


def joint_names(prefix: str, links: int) -> list[str]:
    """``<prefix>1 .. <prefix><links>``."""
    return [f"{prefix}{i}" for i in range(1, links + 1)]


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


def command_from_msg(msg: MoveCommand) -> Command:
    """A ``MoveCommand`` as a command (its strings and arrays as they came: bound them
    before reading further)."""
    return Command(str(msg.commander), int(msg.sequence), str(msg.expected_state),
                   tuple(wire_from_msg(m) for m in msg.moves), float(msg.duration))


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


def plan_to_trajectory(plan: Plan, joint_prefix: str, model: Model[Any]) -> JointTrajectory:
    """The plan as a ``JointTrajectory`` of relative joint angles.

    Metrics ``moves``, ``steps``, ``time``: one point per state (the first is the
    start), ``time_from_start`` from the plan's schedule (``k * move_duration``).

    Metric ``euclidean``: one point per breakpoint of the geodesic
    (:attr:`Plan.euclidean`), where the moves in progress are partly done (joint angles
    from :func:`point_joint_angles`), and ``time_from_start`` proportional to arc
    length: breakpoint ``k`` at ``times[k] * plan.duration``, so the geodesic takes the
    plan's duration (``num_steps * move_duration``) at constant speed.

    A model without :attr:`~robot_pip_planner.models.base.Feature.JOINTS` (a system, a
    PIP file): no joints, no points.
    """
    if Feature.JOINTS not in model.features:
        return JointTrajectory()
    traj = JointTrajectory(joint_names=joint_names(joint_prefix, plan.size))
    e = plan.euclidean
    if e is None:
        traj.points = [
            JointTrajectoryPoint(positions=joint_angles(word), time_from_start=duration_msg(t))
            for word, t in zip(plan.states, plan.times, strict=True)
        ]
        return traj
    points = []
    for k, t in enumerate(e.times):
        moving = e.in_progress(k)
        pts = interpolated_points(e.base_states[k], [m for m, _ in moving], [f for _, f in moving])
        points.append(JointTrajectoryPoint(positions=point_joint_angles(pts),
                                           time_from_start=duration_msg(t * plan.duration)))
    traj.points = points
    return traj


#: ``ArmState.width`` of a model without a grid (a system).
NO_WIDTH = 0


#: Default of the planner's ``max_response_mb`` parameter: the largest PlanPath response
#: (steps and trajectory, serialized) it sends, in MB (10^6 bytes).
DEFAULT_MAX_RESPONSE_MB = 64.0


def _cdr_string(length: int) -> int:
    """Bytes of a serialized string of ``length`` characters, padded to 4."""
    return (4 + length + 1 + 3) // 4 * 4


def response_bytes(plan: Plan, joint_prefix: str, arm: Model[Any]) -> int:
    """The size (bytes) of the serialized PlanPath response for ``plan``, from its
    counts alone (no message is built): an upper bound, exceeding the true size by at
    most the alignment padding and the length of the message text.  ``arm``: the
    plan's model (a system's moves are counted by their cells).

    >>> from robot_pip_planner.models.arms import make_arm
    >>> from robot_pip_planner.planning.planner import plan
    >>> arm = make_arm("strip", links=9)
    >>> response_bytes(plan(arm, "home", "{1,4,7,9}"), "joint", arm)
    2436
    """
    word = _cdr_string(len(plan.start))
    fixed = 4 + 3 * word + 256  # success, message, metric, start, goal, counts, lengths
    n_steps = len(plan.steps)
    steps = 4 + n_steps * (4 + word)
    if Feature.JOINTS not in arm.features:  # no trajectory; moves of any size
        moves = [arm.encode_move(m) for step in plan.steps for m in step]
        return fixed + steps + sum(4 + 4 * len(m.positions) + _cdr_string(len(m.before)) + _cdr_string(len(m.after))
                                   for m in moves)
    counted = plan.course.links_moved()
    links = 2 * plan.num_moves if counted is None else counted  # an arm's move: one or two links
    steps += plan.num_moves * 20 + 4 * links  # per move: links, from and to (<= 2 letters each)
    points = len(plan.euclidean.times) if plan.euclidean is not None else n_steps + 1
    names = 4 + sum(_cdr_string(len(joint_prefix) + len(str(i))) for i in range(1, plan.size + 1))
    return fixed + steps + 16 + names + 4 + points * (8 * plan.size + 44)


def response_too_large(plan: Plan, joint_prefix: str, max_mb: float, arm: Model[Any]) -> str | None:
    """Why the PlanPath response for ``plan`` is not sent (more than ``max_mb`` MB),
    or ``None`` if it fits."""
    size = response_bytes(plan, joint_prefix, arm)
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
