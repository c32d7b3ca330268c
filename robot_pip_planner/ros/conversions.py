"""Conversions between core values and ROS messages, and the arm's joint angles.

Link directions map to absolute angles ``E = 0``, ``N = +pi/2``, ``S = -pi/2``; joint
``i`` turns link ``i`` relative to link ``i - 1`` (the base faces east), so its angle is
``direction(link i) - direction(link i - 1)``.

Examples
--------
>>> joint_angles("NES")
[1.5707963267948966, -1.5707963267948966, -1.5707963267948966]
>>> joint_names("joint", 3)
['joint1', 'joint2', 'joint3']
>>> from robot_pip_planner.moves import Move
>>> move_from_msg(move_to_msg(Move((3, 4), "NE", "EN")))
Move(links=(3, 4), from_dirs='NE', to_dirs='EN')
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

from builtin_interfaces.msg import Duration
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from robot_pip_planner_interfaces.msg import ArmState, Move as MoveMsg, Step

from ..arms import Arm
from ..errors import InvalidInputError
from ..moves import Move
from ..planner import Plan

__all__ = [
    "DIRECTION_ANGLE",
    "direction_angles",
    "joint_angles",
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


def joint_names(prefix: str, links: int) -> list[str]:
    """``<prefix>1 .. <prefix><links>``."""
    return [f"{prefix}{i}" for i in range(1, links + 1)]


def duration_msg(seconds: float) -> Duration:
    """A ``builtin_interfaces/Duration`` of ``seconds`` (rounded to nanoseconds)."""
    total = int(round(seconds * 1e9))
    return Duration(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def move_to_msg(move: Move) -> MoveMsg:
    """A core :class:`~robot_pip_planner.moves.Move` as a ``Move`` message."""
    return MoveMsg(links=[int(i) for i in move.links], from_directions=move.from_dirs,
                   to_directions=move.to_dirs)


def move_from_msg(msg: MoveMsg) -> Move:
    """A ``Move`` message as a core move (validity is the arm's business)."""
    return Move(tuple(int(i) for i in msg.links), str(msg.from_directions), str(msg.to_directions))


def steps_to_msgs(steps: Iterable[Sequence[Move]], states: Sequence[str]) -> list[Step]:
    """``Step`` messages of a plan: step ``k`` carries the state after it, ``states[k + 1]``."""
    return [Step(moves=[move_to_msg(m) for m in step], state=states[k + 1])
            for k, step in enumerate(steps)]


def plan_to_trajectory(plan: Plan, joint_prefix: str) -> JointTrajectory:
    """The plan as a ``JointTrajectory``: one point per state (the first is the start),
    relative joint angles, ``time_from_start`` from the plan's schedule."""
    traj = JointTrajectory(joint_names=joint_names(joint_prefix, plan.links))
    traj.points = [
        JointTrajectoryPoint(positions=joint_angles(word), time_from_start=duration_msg(t))
        for word, t in zip(plan.states, plan.times)
    ]
    return traj


def arm_state_msg(arm: Arm, word: str, last_command: int = 0) -> ArmState:
    """An ``ArmState`` for ``word`` (the header is left for the caller to stamp)."""
    return ArmState(arm=arm.name, links=arm.links, width=arm.width, word=word,
                    vertical=list(arm.vertical(word)), last_command=int(last_command))
