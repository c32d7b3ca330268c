"""A ``MoveCommand`` read straight from its serialized bytes (CDR), without rclpy's
message objects: the arm's intake under a flood.

Turning a serialized ``MoveCommand`` into rclpy's Python message costs about 17 to 22 µs
on this 2-core machine (the generated class's constructor and setters); reading the same
fields from the bytes with :mod:`struct` costs about 4 µs, and the arm's whole path for a
rejected command is then about 10 µs of Python on a quiet machine, 20 µs under load
(``benchmarks/stress_ros.py``, the flood phase).  :func:`read_command` reads the
message's fields in their order (in one function: on this machine a Python call costs
about 0.3 µs, so the reader makes few), as plain CDR (XCDR1, either byte order) lays them out
after its 4-byte encapsulation header, each aligned to its size from the end of that
header:

``header`` (``int32`` sec, ``uint32`` nanosec, ``string`` frame_id), ``string``
commander, ``uint64`` sequence, ``string`` expected_state, ``Move[]`` moves (a
``uint32`` count, then per move ``uint32[]`` links, ``string`` from_directions,
``string`` to_directions), ``float64`` duration.

A string is a ``uint32`` length counting its closing NUL, then its UTF-8 bytes.
:func:`read_command` bounds the commander, the expected state and the number of moves
(:func:`~robot_pip_planner.app.arm_rules.check_sizes`) before it reads any move, as the
arm does; bytes that are not such a message (cut short, a length beyond the end, a
string that is not UTF-8) are ``REJECTED_MALFORMED``.  Another encapsulation (XCDR2,
which Jazzy's DDS does not use for this type, but a peer may) is read by rclpy, at its
price (:func:`read_by_rclpy`); what rclpy cannot read either is ``REJECTED_MALFORMED``.

>>> from rclpy.serialization import serialize_message
>>> from robot_pip_planner_interfaces.msg import Move, MoveCommand
>>> data = serialize_message(MoveCommand(commander="me", sequence=7, expected_state="EEN",
...     moves=[Move(links=[3], from_directions="N", to_directions="E")], duration=0.5))
>>> c = read_command(data, links=3, state_chars=3)
>>> c.commander, c.sequence, c.expected_state, c.moves, c.duration, c.is_schedule
('me', 7, 'EEN', (WireMove(positions=(3,), before='N', after='E'),), 0.5, False)
>>> read_command(data[:30], links=3, state_chars=3)
Traceback (most recent call last):
...
robot_pip_planner.ros.command_wire.Unreadable: the message is not a MoveCommand in CDR (cut short)
"""
from __future__ import annotations

import struct

from rclpy.serialization import deserialize_message
from robot_pip_planner_interfaces.msg import MoveCommand

from ..app.arm_rules import Rejection, check_sizes
from ..app.protocol import Code, Command
from ..models.moves import WireMove
from .conversions import command_from_msg

__all__ = ["ENCAPSULATIONS", "HEADER_BYTES", "Unreadable", "read_by_rclpy", "read_command"]

#: The encapsulation headers read here and their byte orders (``struct``'s letters):
#: plain CDR, big and little endian.
ENCAPSULATIONS: dict[bytes, str] = {b"\x00\x00": ">", b"\x00\x01": "<"}

#: Per byte order: the readers of ``uint32``, ``uint64`` and ``float64``.
_STRUCTS = {order: tuple(struct.Struct(order + c) for c in "IQd") for order in ENCAPSULATIONS.values()}

#: Bytes before the message's first field (the encapsulation header and its options).
HEADER_BYTES = 4

_CUT_SHORT = "the message is not a MoveCommand in CDR (cut short)"


class Unreadable(Rejection):
    """A message refused before it was read in full: the ``commander`` and ``sequence``
    read so far (``""`` and 0 if none), to answer it."""

    def __init__(self, rejection: Rejection, commander: str, sequence: int) -> None:
        super().__init__(rejection.code, rejection.why)
        self.commander, self.sequence = commander, sequence


def read_command(data: bytes, *, links: int, state_chars: int) -> Command:
    """The command serialized in ``data``, bounded by
    :func:`~robot_pip_planner.app.arm_rules.check_sizes` (an arm of ``links`` links whose
    states have at most ``state_chars`` characters) before its moves are read;
    :class:`Unreadable` if it is refused before that or cannot be read."""
    commander, sequence = "", 0
    try:
        order = ENCAPSULATIONS.get(bytes(data[:2]))
        if order is None:
            return read_by_rclpy(data, links=links, state_chars=state_chars)
        u32, u64, f64 = _STRUCTS[order]
        at = HEADER_BYTES + 8 + 4 + u32.unpack_from(data, HEADER_BYTES + 8)[0]  # stamp, frame_id
        commander, at = _string(data, at + (-at % 4), u32)
        at += -(at - HEADER_BYTES) % 8
        sequence = u64.unpack_from(data, at)[0]
        expected, at = _string(data, at + 8, u32)
        at += -at % 4
        count = u32.unpack_from(data, at)[0]
        check_sizes(commander, expected, count, links=links, state_chars=state_chars)
        at += 4
        moves = []
        for _ in range(count):
            n = u32.unpack_from(data, at)[0]
            positions = struct.unpack_from(f"{order}{n}I", data, at + 4) if n else ()
            before, at = _string(data, at + 4 + 4 * n, u32)
            after, at = _string(data, at + (-at % 4), u32)
            moves.append(WireMove(positions, before, after))
            at += -at % 4
        at += -(at - HEADER_BYTES) % 8
        return Command(commander, sequence, expected, tuple(moves), f64.unpack_from(data, at)[0])
    except struct.error:
        raise Unreadable(Rejection(Code.REJECTED_MALFORMED, _CUT_SHORT), commander, sequence) from None
    except Rejection as r:
        raise Unreadable(r, commander, sequence) from None


def read_by_rclpy(data: bytes, *, links: int, state_chars: int) -> Command:
    """What :func:`read_command` reads, read by rclpy (any encapsulation it knows)."""
    try:
        msg = deserialize_message(data, MoveCommand)
    except Exception:  # rclpy's errors for bytes it cannot read are of several kinds
        raise Rejection(Code.REJECTED_MALFORMED, "the message is not a MoveCommand in CDR") from None
    try:
        check_sizes(msg.commander, msg.expected_state, len(msg.moves), links=links, state_chars=state_chars)
    except Rejection as r:
        raise Unreadable(r, str(msg.commander), int(msg.sequence)) from None
    return command_from_msg(msg)


def _string(data: bytes, at: int, u32: struct.Struct) -> tuple[str, int]:
    """The string at ``at`` (aligned; its length counts the closing NUL) and where the
    next field starts."""
    length = u32.unpack_from(data, at)[0]
    end = at + 4 + length
    if end > len(data):
        raise Rejection(Code.REJECTED_MALFORMED, _CUT_SHORT)
    try:
        return data[at + 4:end - 1].decode(), end
    except UnicodeDecodeError:
        raise Rejection(Code.REJECTED_MALFORMED, "a string of the command is not UTF-8") from None
