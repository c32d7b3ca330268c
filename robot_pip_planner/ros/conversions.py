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
>>> from robot_pip_planner.models.base import Move
>>> move_from_msg(move_to_msg(Move((3, 4), "NE", "EN")))
Move(links=(3, 4), from_dirs='NE', to_dirs='EN')
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

from builtin_interfaces.msg import Duration
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from robot_pip_planner_interfaces.msg import ArmState, Move as MoveMsg, Step

from ..errors import InvalidInputError
from ..models.base import Model, Move, vertical_positions
from ..models.geometry import interpolated_points
from ..planning.planner import Plan

__all__ = [
    "DIRECTION_ANGLE",
    "IN_PROGRESS",
    "direction_angles",
    "joint_angles",
    "point_joint_angles",
    "joint_names",
    "duration_msg",
    "move_to_msg",
    "move_from_msg",
    "steps_to_msgs",
    "plan_to_trajectory",
    "arm_state_msg",
    "NO_WIDTH",
    "response_bytes",
    "response_too_large",
    "DEFAULT_MAX_RESPONSE_MB",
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
    return [a - b for a, b in zip(absolute, [0.0] + absolute[:-1])]


def point_joint_angles(points: Sequence[tuple[float, float]]) -> list[float]:
    """Relative joint angles (radians) of an arm drawn through ``points`` (the base,
    every joint and the tip): the ``atan2`` direction of link ``i`` minus that of link
    ``i - 1``.  On the points of a state this is :func:`joint_angles` exactly.

    >>> point_joint_angles([(0, 0), (0, 1), (1, 1), (1, 0)]) == joint_angles("NES")
    True
    """
    absolute = [math.atan2(y1 - y0, x1 - x0) for (x0, y0), (x1, y1) in zip(points, points[1:])]
    return [a - b for a, b in zip(absolute, [0.0] + absolute[:-1])]


def joint_names(prefix: str, links: int) -> list[str]:
    """``<prefix>1 .. <prefix><links>``."""
    return [f"{prefix}{i}" for i in range(1, links + 1)]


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


def plan_to_trajectory(plan: Plan, joint_prefix: str, *, geometry: bool = True) -> JointTrajectory:
    """The plan as a ``JointTrajectory`` of relative joint angles.

    Metrics ``moves``, ``steps``, ``time``: one point per state (the first is the
    start), ``time_from_start`` from the plan's schedule (``k * move_duration``).

    Metric ``euclidean``: one point per breakpoint of the geodesic
    (:attr:`Plan.euclidean`), where the moves in progress are partly done (joint angles
    from :func:`point_joint_angles`), and ``time_from_start`` proportional to arc
    length: breakpoint ``k`` at ``times[k] * plan.duration``, so the geodesic takes the
    plan's duration (``num_steps * move_duration``) at constant speed.

    ``geometry=False`` (a reconfigurable system): no joints, no points.
    """
    if not geometry:
        return JointTrajectory()
    traj = JointTrajectory(joint_names=joint_names(joint_prefix, plan.size))
    e = plan.euclidean
    if e is None:
        traj.points = [
            JointTrajectoryPoint(positions=joint_angles(word), time_from_start=duration_msg(t))
            for word, t in zip(plan.states, plan.times)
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
    if plan.geometry is None:
        moves = [arm.encode_move(m) for step in plan.steps for m in step]
        return fixed + steps + sum(4 + 4 * len(m.links) + _cdr_string(len(m.from_dirs)) + _cdr_string(len(m.to_dirs))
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
