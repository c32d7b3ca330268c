"""The command protocol between a commander (the planner, a bag replay) and an arm,
without any transport: commands, the arm's answers and its state reports.

A :class:`Command` asks the arm to carry out simultaneous moves (a cube of the state
complex) from ``expected_state`` over ``duration`` seconds.  It names its ``commander``;
per commander, sequence numbers strictly increase.  The arm answers every command with a
:class:`Status` whose :class:`Code` decides (the ``message`` is for people): a command
that starts a motion gets ``ACCEPTED`` and, when the arm is in the new state, ``DONE``;
an instantaneous one only ``DONE``; every other code is a rejection, and a rejected
command changes nothing on the arm.  The arm reports its state (:class:`ArmReport`) after
every change, with the sequence number of the last command it carried out.

The ROS messages ``MoveCommand``, ``CommandStatus`` and ``ArmState`` carry these values
(:mod:`robot_pip_planner.ros.conversions`); the codes are the ``CommandStatus``
constants (a test checks they agree).

Examples
--------
>>> Code.REJECTED_STALE.is_rejection, Code.DONE.is_rejection
(True, False)
>>> from robot_pip_planner.models.moves import WireMove
>>> Command("planner", 7, "EE", (WireMove((2,), "E", "N"),), 0.5).moves[0]
WireMove(positions=(2,), before='E', after='N')
"""
from __future__ import annotations

import enum
import math
from typing import NamedTuple

from ..models.moves import WireMove

__all__ = ["ArmReport", "Code", "Command", "Status", "is_rejection", "schedule_command"]


class Code(enum.IntEnum):
    """What the arm answered (``CommandStatus`` constants)."""

    #: The motion starts; ``DONE`` follows.
    ACCEPTED = 1
    #: The arm is in the new state.
    DONE = 2
    #: The arm is carrying out another command.
    REJECTED_BUSY = 10
    #: The sequence number is not larger than the commander's last one.
    REJECTED_STALE = 11
    #: Same commander and number as the command being carried out (which goes on).
    REJECTED_DUPLICATE = 12
    #: ``expected_state`` is not the arm's state.
    REJECTED_WRONG_STATE = 13
    #: No moves, an illegal move, or moves that do not commute.
    REJECTED_ILLEGAL_MOVE = 14
    #: The duration is not finite, negative, or above the arm's limit.
    REJECTED_BAD_DURATION = 15
    #: A string or array of the command is longer than the arm allows.
    REJECTED_MALFORMED = 16
    #: The arm failed unexpectedly (it keeps running).
    REJECTED_INTERNAL = 17
    #: The arm cannot save its state (its ``state_file``): it takes no command until it can.
    REJECTED_CANNOT_PERSIST = 18
    #: A schedule's times are not one finite start and duration per move in range, or a
    #: move starts where it is not legal or does not commute with the moves in progress.
    REJECTED_BAD_SCHEDULE = 19

    @property
    def is_rejection(self) -> bool:
        """Whether the code rejects the command (every code from ``REJECTED_BUSY`` on)."""
        return is_rejection(self)


def is_rejection(code: int) -> bool:
    """Whether a status code rejects its command: decided on the code, never the text
    (an unknown code at or above ``REJECTED_BUSY`` is a rejection too).

    >>> is_rejection(2), is_rejection(11), is_rejection(99)
    (False, True, True)
    """
    return int(code) >= Code.REJECTED_BUSY


class Command(NamedTuple):
    """Apply ``moves`` at once, from ``expected_state``, over ``duration`` seconds.

    A *schedule* (``starts`` and ``durations`` given, one per move): move ``k`` runs from
    ``starts[k]`` for ``durations[k]`` seconds after the command starts, and ``duration``
    is the schedule's length (:func:`schedule_command`); the arm checks the overlaps
    (:mod:`~robot_pip_planner.app.schedule_rules`)."""

    commander: str
    sequence: int
    expected_state: str
    moves: tuple[WireMove, ...]
    duration: float
    starts: tuple[float, ...] | None = None
    durations: tuple[float, ...] | None = None

    @property
    def is_schedule(self) -> bool:
        """Whether the moves have their own times (``ScheduleCommand``)."""
        return self.starts is not None or self.durations is not None


def schedule_command(commander: str, sequence: int, expected_state: str, moves: tuple[WireMove, ...],
                     starts: tuple[float, ...], durations: tuple[float, ...]) -> Command:
    """A schedule command; its ``duration`` is the latest end (0 without moves, NaN
    when a time is not a number: the arm rejects such a schedule anyway).

    >>> c = schedule_command("p", 3, "EE", (WireMove((2,), "E", "N"), WireMove((1,), "E", "N")), (0.0, 0.5), (1.0, 2.0))
    >>> c.is_schedule, c.duration
    (True, 2.5)
    """
    ends = [s + d for s, d in zip(starts, durations, strict=False)]
    length = math.nan if any(math.isnan(e) for e in ends) else max(ends, default=0.0)
    return Command(commander, sequence, expected_state, moves, float(length), tuple(starts), tuple(durations))


class Status(NamedTuple):
    """The arm's answer to the command ``(commander, sequence)``; ``state`` is the arm's
    state after handling it."""

    commander: str
    sequence: int
    code: int
    message: str
    state: str

    @property
    def is_rejection(self) -> bool:
        """Whether the arm rejected the command (:func:`is_rejection` of the code)."""
        return is_rejection(self.code)


class ArmReport(NamedTuple):
    """The arm's state and the sequence number of the last command it carried out
    (0: none yet)."""

    word: str
    last_command: int
