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
from typing import NamedTuple

from ..models.moves import WireMove

__all__ = ["ArmReport", "Code", "Command", "Status", "is_rejection"]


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
    """Apply ``moves`` at once, from ``expected_state``, over ``duration`` seconds."""

    commander: str
    sequence: int
    expected_state: str
    moves: tuple[WireMove, ...]
    duration: float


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
