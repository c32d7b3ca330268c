"""Conversions between core values and ROS messages, and the arm's joint trajectories.

The arm's joints are those of its robot model (:mod:`robot_pip_planner.models.kinematics`:
``<joint_prefix><i>_ne``, ``<joint_prefix><i>_nw`` and ``<joint_prefix><n>_roll``,
``_pitch``, ``_yaw``, the movable ones only); :func:`plan_to_trajectory` fills a
``trajectory_msgs/JointTrajectory`` from the arrays of
:func:`robot_pip_planner.planning.trajectory.plan_trajectory`: per step
``points_per_step`` points with positions, velocities and ``time_from_start``.

Reconfigurable systems (a :class:`~robot_pip_planner.systems.SystemArm`, the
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
>>> traj = plan_to_trajectory(plan(make_arm("strip", 3), "home", "{3}"), "joint", points_per_step=2)
>>> list(traj.joint_names), len(traj.points), traj.points[-1].time_from_start.sec
(['joint1_ne', 'joint2_ne', 'joint3_roll', 'joint3_pitch', 'joint3_yaw'], 3, 1)
>>> from robot_pip_planner.models.base import Move
>>> move_from_msg(move_to_msg(Move((3, 4), "NE", "EN")))
Move(links=(3, 4), from_dirs='NE', to_dirs='EN')
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from builtin_interfaces.msg import Duration
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from robot_pip_planner_interfaces.msg import ArmState, Step
from robot_pip_planner_interfaces.msg import Move as MoveMsg

from ..models.base import Model, Move, vertical_positions
from ..models.kinematics import movable_joints
from ..planning.planner import Plan
from ..planning.trajectory import DEFAULT_POINTS_PER_STEP, plan_trajectory, trajectory_points

__all__ = [
    "DEFAULT_MAX_RESPONSE_MB",
    "IN_PROGRESS",
    "NO_WIDTH",
    "arm_state_msg",
    "duration_msg",
    "move_from_msg",
    "move_to_msg",
    "plan_to_trajectory",
    "response_bytes",
    "response_too_large",
    "steps_to_msgs",
]

def duration_msg(seconds: float) -> Duration:
    """A ``builtin_interfaces/Duration`` of ``seconds`` (rounded to nanoseconds)."""
    total = int(round(seconds * 1e9))
    return Duration(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def move_to_msg(move: Any, model: Model[Any] | None = None) -> MoveMsg:
    """A model's move as a ``Move`` message (:meth:`Model.encode_move
    <robot_pip_planner.models.base.Model.encode_move>`; without ``model``, an arm's
    :class:`~robot_pip_planner.models.base.Move`)."""
    m = move if model is None else model.encode_move(move)
    return MoveMsg(links=[int(i) for i in m.links], from_directions=m.from_dirs, to_directions=m.to_dirs)


def move_from_msg(msg: MoveMsg, model: Model[Any] | None = None) -> Any:
    """A ``Move`` message as the model's move (validity is the model's business;
    :class:`IllegalMoveError` if no move of a system matches)."""
    m = Move(tuple(int(i) for i in msg.links), str(msg.from_directions), str(msg.to_directions))
    return m if model is None else model.decode_move(m)


def steps_to_msgs(steps: Iterable[Sequence[Any]], states: Sequence[str],
                  arm: Model[Any] | None = None) -> list[Step]:
    """``Step`` messages of a plan: step ``k`` carries the state after it, ``states[k + 1]``
    (``arm``: needed for a system's moves)."""
    return [Step(moves=[move_to_msg(m, arm) for m in step], state=states[k + 1])
            for k, step in enumerate(steps)]


def plan_to_trajectory(plan: Plan, joint_prefix: str, *, geometry: bool = True,
                       points_per_step: int = DEFAULT_POINTS_PER_STEP) -> JointTrajectory:
    """The plan as a ``JointTrajectory`` of the robot model's movable joints: the points
    of :func:`~robot_pip_planner.planning.trajectory.plan_trajectory` (``points_per_step``
    per step, positions, velocities, ``time_from_start``; for the euclidean metric the
    geodesic at constant speed over the plan's duration).

    ``geometry=False`` (a reconfigurable system): no joints, no points.
    """
    if not geometry:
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
    if plan.geometry is None:
        moves = [arm.encode_move(m) for step in plan.steps for m in step]
        return fixed + steps + sum(4 + 4 * len(m.links) + _cdr_string(len(m.from_dirs)) + _cdr_string(len(m.to_dirs))
                                   for m in moves)
    counted = plan.course.links_moved()
    links = 2 * plan.num_moves if counted is None else counted  # an arm's move: one or two links
    steps += plan.num_moves * 20 + 4 * links  # per move: links, from and to (<= 2 letters each)
    points = trajectory_points(plan, points_per_step)
    joints = movable_joints(plan.geometry)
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
    without geometry has width :data:`NO_WIDTH` and no vertical links."""
    geometry = model.geometry
    if geometry is None:
        width, vertical = NO_WIDTH, []
    else:
        width, vertical = geometry.width, list(vertical_positions(word))
    return ArmState(arm=model.name, links=model.size, width=width, word=word,
                    vertical=vertical, last_command=int(last_command))


#: The end of a CommandStatus message rejecting a duplicate of the command the arm is
#: carrying out: the original goes on (so its sender keeps waiting for it).
IN_PROGRESS = "it is the command being carried out"
