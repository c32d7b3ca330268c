"""The arm reads a ``MoveCommand`` from its serialized bytes (``ros/command_wire.py``)
exactly as rclpy's own deserialization reads it, refuses what is not one, and drops
copies of a command within its memory of :data:`KEPT_COPIES` commands."""
from __future__ import annotations

import random
import struct

import pytest
from rclpy.serialization import deserialize_message, serialize_message
from robot_pip_planner_interfaces.msg import Move, MoveCommand

from robot_pip_planner.app.arm_rules import MAX_COMMANDER_CHARS
from robot_pip_planner.app.protocol import Code, Command
from robot_pip_planner.ros.command_intake import KEPT_COPIES, Copies
from robot_pip_planner.ros.command_wire import HEADER_BYTES, Unreadable, read_by_rclpy, read_command
from robot_pip_planner.ros.conversions import command_from_msg

LINKS, STATE_CHARS = 9, 9
TEXT = "ENS" + "xyz_/~é€\U0001f600"


def _text(rng: random.Random, longest: int) -> str:
    return "".join(rng.choice(TEXT) for _ in range(rng.randrange(longest + 1)))


def _random_msg(rng: random.Random) -> MoveCommand:
    msg = MoveCommand(commander=_text(rng, 12), sequence=rng.choice([0, 1, 2**32, 2**64 - 1, rng.randrange(2**64)]),
                      expected_state=_text(rng, STATE_CHARS),
                      moves=[Move(links=[rng.randrange(2**32) for _ in range(rng.randrange(4))],
                                  from_directions=_text(rng, 3), to_directions=_text(rng, 3))
                             for _ in range(rng.randrange(LINKS + 1))],
                      duration=rng.choice([0.0, 0.5, -1.0, 1e308, float("inf")]))
    msg.header.frame_id = _text(rng, 7)
    msg.header.stamp.sec, msg.header.stamp.nanosec = rng.randrange(-2**31, 2**31), rng.randrange(10**9)
    return msg


def test_the_bytes_read_as_rclpy_reads_them():
    rng = random.Random(21)
    for _ in range(2000):
        data = serialize_message(_random_msg(rng))
        assert read_command(data, links=LINKS, state_chars=4 * STATE_CHARS) == \
            command_from_msg(deserialize_message(data, MoveCommand))


def test_sizes_are_checked_before_the_moves_are_read():
    msg = MoveCommand(commander="c" * (MAX_COMMANDER_CHARS + 1), sequence=5)
    with pytest.raises(Unreadable) as caught:
        read_command(serialize_message(msg), links=LINKS, state_chars=STATE_CHARS)
    assert caught.value.code == Code.REJECTED_MALFORMED and caught.value.sequence == 5
    # Ten moves for nine links: refused from the count, before a move is read.
    data = serialize_message(MoveCommand(commander="me", sequence=6, moves=[Move()] * (LINKS + 1)))
    with pytest.raises(Unreadable, match="10 moves") as caught:
        read_command(data[:60], links=LINKS, state_chars=STATE_CHARS)
    assert (caught.value.commander, caught.value.sequence) == ("me", 6)


def test_every_cut_and_every_damaged_byte_is_a_rejection_or_a_command():
    rng = random.Random(7)
    for _ in range(200):
        data = serialize_message(_random_msg(rng))
        for end in range(len(data)):
            with pytest.raises(Unreadable) as caught:
                read_command(data[:end], links=LINKS, state_chars=4 * STATE_CHARS)
            assert caught.value.code == Code.REJECTED_MALFORMED
        damaged = bytearray(data)
        damaged[rng.randrange(HEADER_BYTES, len(data))] = rng.randrange(256)
        try:
            assert isinstance(read_command(bytes(damaged), links=LINKS, state_chars=4 * STATE_CHARS), Command)
        except Unreadable as r:
            assert r.code == Code.REJECTED_MALFORMED


def test_a_string_that_is_not_utf8_is_malformed():
    data = bytearray(serialize_message(MoveCommand(commander="abc", sequence=1)))
    data[data.index(b"abc")] = 0xFF
    with pytest.raises(Unreadable, match="not UTF-8"):
        read_command(bytes(data), links=LINKS, state_chars=STATE_CHARS)


def test_another_encapsulation_is_left_to_rclpy():
    msg = MoveCommand(commander="abc", sequence=3, expected_state="EEN")
    data = serialize_message(msg)
    assert read_by_rclpy(data, links=LINKS, state_chars=STATE_CHARS) == command_from_msg(msg)
    with pytest.raises(Unreadable, match="commander of 300"):
        read_by_rclpy(serialize_message(MoveCommand(commander="c" * 300)), links=LINKS, state_chars=STATE_CHARS)
    for header in (b"\x00\x07", b"\x00\x0b", b"\xff\xff"):  # XCDR2 headers on XCDR1 bytes, none
        try:
            assert isinstance(read_command(header + data[2:], links=LINKS, state_chars=STATE_CHARS), Command)
        except Unreadable as r:
            assert r.code == Code.REJECTED_MALFORMED


def test_big_endian_cdr_is_read_too():
    little = serialize_message(MoveCommand(commander="be", sequence=2**40 + 3, expected_state="EEN",
                                           moves=[Move(links=[3], from_directions="N", to_directions="E")],
                                           duration=0.25))
    # The same message laid out big-endian, field by field (offsets as in the little one).
    big = bytearray(little)
    big[1] = 0x00
    # stamp, frame_id's length, commander's, sequence, expected_state's, moves, links, link,
    # from_directions' and to_directions' lengths, duration
    for offset, fmt in ((4, "i"), (8, "I"), (12, "I"), (20, "I"), (28, "Q"), (36, "I"), (44, "I"), (48, "I"),
                        (52, "I"), (56, "I"), (64, "I"), (76, "d")):
        (value,) = struct.unpack_from("<" + fmt, little, offset)
        struct.pack_into(">" + fmt, big, offset, value)
    assert read_command(bytes(big), links=LINKS, state_chars=STATE_CHARS) == \
        read_command(little, links=LINKS, state_chars=STATE_CHARS)


def test_copies_are_recognised_within_the_memory_and_forgotten_beyond_twice_it():
    copies = Copies()
    commands = [Command(f"c{k}", k, "E", (), 0.0) for k in range(3 * KEPT_COPIES)]
    for c in commands[:KEPT_COPIES]:
        assert not copies.seen(c, "a")
    assert all(copies.seen(c, "b") for c in commands[:KEPT_COPIES])
    for c in commands[KEPT_COPIES:]:
        copies.seen(c, "a")
    assert not copies.seen(commands[0], "b")  # forgotten, so handled again
    assert all(copies.seen(c, "b") for c in commands[-KEPT_COPIES + 1:])
