"""Conversions between core values and ROS messages, and the arm's joint angles.

Link directions map to absolute angles ``E = 0``, ``N = +pi/2``, ``S = -pi/2``; joint
``i`` turns link ``i`` relative to link ``i - 1`` (the base faces east), so its angle is
``direction(link i) - direction(link i - 1)``.  Between states (a move partly done)
the direction of a link is ``atan2`` of its vector in the plane, computed from
:func:`robot_pip_planner.models.geometry.interpolated_points` (:func:`point_joint_angles`).

Reconfigurable systems (a :class:`~robot_pip_planner.systems.SystemArm`, the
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
import weakref
from collections.abc import Iterable, Sequence

from builtin_interfaces.msg import Duration
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from robot_pip_planner_interfaces.msg import ArmState, Move as MoveMsg, Step

from ..models.arms import Arm
from ..errors import IllegalMoveError, InvalidInputError
from ..models.geometry import interpolated_points
from ..models.base import Move
from ..planning.planner import Plan

__all__ = [
    "DIRECTION_ANGLE",
    "IN_PROGRESS",
    "direction_angles",
    "joint_angles",
    "point_joint_angles",
    "has_geometry",
    "joint_names",
    "duration_msg",
    "move_to_msg",
    "move_from_msg",
    "steps_to_msgs",
    "plan_to_trajectory",
    "arm_state_msg",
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


def has_geometry(arm: object) -> bool:
    """Whether ``arm`` is an arm of direction words (joints, a grid), not a general
    reconfigurable system."""
    return isinstance(arm, Arm)


def joint_names(prefix: str, links: int) -> list[str]:
    """``<prefix>1 .. <prefix><links>``."""
    return [f"{prefix}{i}" for i in range(1, links + 1)]


def duration_msg(seconds: float) -> Duration:
    """A ``builtin_interfaces/Duration`` of ``seconds`` (rounded to nanoseconds)."""
    total = int(round(seconds * 1e9))
    return Duration(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def _system_codec(arm) -> tuple[dict, dict]:
    """``generator name -> cell indices`` and ``(cell indices, from, to) -> move`` of a
    system arm (built once per arm)."""
    codec = _CODECS.get(arm)
    if codec is None:
        from ..models.system import SystemMove

        system = arm.system
        cells: dict[str, tuple[int, ...]] = {}
        moves: dict[tuple, object] = {}
        for g in system.generators:
            idx = tuple(system.vertex_index(v) + 1 for v in g.cells)
            cells[g.name] = idx
            for side in (0, 1):
                m = SystemMove(g.name, arm._local(g, side), arm._local(g, 1 - side))
                moves.setdefault((idx, m.from_state, m.to_state), m)
        codec = _CODECS[arm] = (cells, moves)
    return codec


_CODECS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def move_to_msg(move, arm: object = None) -> MoveMsg:
    """A core :class:`~robot_pip_planner.models.base.Move` as a ``Move`` message; a system's
    move (``arm`` is then its :class:`~robot_pip_planner.systems.SystemArm`) as its
    generator's cells and local states (see the module docstring)."""
    if isinstance(move, Move):
        return MoveMsg(links=[int(i) for i in move.links], from_directions=move.from_dirs,
                       to_directions=move.to_dirs)
    if arm is None or has_geometry(arm):
        raise InvalidInputError(f"{move!r} is not a move of an arm; a system's move needs its system")
    cells, _ = _system_codec(arm)
    return MoveMsg(links=list(cells[move.generator]), from_directions=move.from_state,
                   to_directions=move.to_state)


def move_from_msg(msg: MoveMsg, arm: object = None):
    """A ``Move`` message as a core move (validity is the arm's business); for a
    system arm, the system's move it stands for (:class:`IllegalMoveError` if none)."""
    links = tuple(int(i) for i in msg.links)
    if arm is None or has_geometry(arm):
        return Move(links, str(msg.from_directions), str(msg.to_directions))
    _, moves = _system_codec(arm)
    move = moves.get((links, str(msg.from_directions), str(msg.to_directions)))
    if move is None:
        raise IllegalMoveError(
            f"no generator of system {arm.name!r} has cells {list(links)} with local states "
            f"{msg.from_directions!r} and {msg.to_directions!r}")
    return move


def steps_to_msgs(steps: Iterable[Sequence[Move]], states: Sequence[str],
                  arm: object = None) -> list[Step]:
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
    traj = JointTrajectory(joint_names=joint_names(joint_prefix, plan.links))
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


def arm_state_msg(arm: object, word: str, last_command: int = 0) -> ArmState:
    """An ``ArmState`` for ``word`` (the header is left for the caller to stamp)."""
    vertical = list(arm.vertical(word)) if has_geometry(arm) else []
    return ArmState(arm=arm.name, links=arm.links, width=arm.width or 0, word=word,
                    vertical=vertical, last_command=int(last_command))


#: The end of a CommandStatus message rejecting a duplicate of the command the arm is
#: carrying out: the original goes on (so its sender keeps waiting for it).
IN_PROGRESS = "it is the command being carried out"
