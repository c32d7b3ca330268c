"""Bag files without ROS: the typestore, writing and reading back, damaged and missing bags.

The bags here are written with :class:`BagWriter` from messages serialized by ``rosbags``;
the recordings of real sessions are in ``test_bag_session.py``.
"""
from __future__ import annotations

import json
import os
import re
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest
from bag_support import STORAGES
from bag_support import commands as _commands
from bag_support import write_bag as _write

from robot_pip_planner.cli import main
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.rosbag.bagfile import BagWriter, bag_info, read_bag
from robot_pip_planner.rosbag.session import MOVE_COMMAND, load_session
from robot_pip_planner.rosbag.typestore import INTERFACES, PACKAGE_TOPICS, find_msg_file, package_typestore


def _share_hash(msgtype: str) -> str | None:
    """The RIHS01 hash the interface build wrote next to the .msg file."""
    path = find_msg_file(msgtype)
    desc = path.with_suffix(".json") if path else None
    if desc is None or not desc.is_file():
        return None
    hashes = json.loads(desc.read_text())["type_hashes"]
    return next(h["hash_string"] for h in hashes if h["type_name"] == msgtype)


@pytest.mark.parametrize("msgtype", sorted({t.msgtype for t in PACKAGE_TOPICS}))
def test_typestore_hashes_equal_the_real_build(msgtype):
    want = _share_hash(msgtype)
    if want is None:
        pytest.skip(f"no installed type description of {msgtype}")
    assert package_typestore().hash_rihs01(msgtype) == want


@pytest.fixture(params=STORAGES)
def small_bag(request, tmp_path) -> Path:
    path = tmp_path / f"small_{request.param}"
    _write(path, request.param)
    return path


def test_write_and_read_back(small_bag):
    info = bag_info(small_bag)
    assert {t.name: t.count for t in info.topics} == {"/arm/move_command": 3, "/arm/state": 3}
    assert info.message_count == 6
    assert info.duration_ns == 500_000_000
    read = read_bag(small_bag)
    assert [m.topic for m in read] == ["/arm/move_command", "/arm/state"] * 3
    assert [m.msg.word for m in read if m.topic == "/arm/state"] == ["EEN", "ENE", "NEE"]
    session = load_session(small_bag)
    assert session.namespace == ""
    assert [c.sequence for c in session.commands] == [100, 101, 102]
    assert session.initial_state is None and session.final_state.word == "NEE"
    # nothing but the bag is left next to it
    assert sorted(p.name for p in small_bag.parent.iterdir()) == [small_bag.name]


def test_bag_carries_the_custom_definitions(small_bag):
    from rosbags.highlevel import AnyReader

    with AnyReader([small_bag]) as reader:  # no default typestore: only what the bag holds
        defs = {c.msgtype: c.msgdef.data for c in reader.connections}
        assert "MSG: robot_pip_planner_interfaces/Move\n" in defs[MOVE_COMMAND]
        for conn, _t, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)


def test_writer_refuses_an_existing_output(tmp_path):
    (tmp_path / "taken").mkdir()
    with pytest.raises(InvalidInputError, match="exists already, not overwriting"):
        BagWriter(tmp_path / "taken")


def test_an_aborted_bag_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError), BagWriter(tmp_path / "gone", typestore=package_typestore()) as bag:
        bag.add_topic("/arm/state", f"{INTERFACES}/msg/ArmState")
        raise RuntimeError("stop")
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------- damaged bags
def _storage_file(bag: Path) -> Path:
    return next(p for p in bag.iterdir() if p.name != "metadata.yaml")


def _truncate(bag: Path) -> None:
    f = _storage_file(bag)
    os.truncate(f, f.stat().st_size // 2)


def _garble(bag: Path) -> None:
    f = _storage_file(bag)
    data = f.read_bytes()  # keep the file's header and its last bytes (mcap: the end magic)
    f.write_bytes(data[:100] + b"\xff" * (len(data) - 200) + data[-100:])


#: damage -> (how, what the error says, whether ``bag info`` notices: it reads only the
#: metadata and the storage's index, while replay decodes every message)
DAMAGE = {
    "missing storage file": (lambda bag: _storage_file(bag).unlink(), "files are missing", True),
    "missing metadata": (lambda bag: (bag / "metadata.yaml").unlink(), "metadata.yaml is missing", True),
    "garbage metadata": (lambda bag: (bag / "metadata.yaml").write_text("{{{ not yaml"), "cannot be read", True),
    "empty storage file": (lambda bag: os.truncate(_storage_file(bag), 0), "cannot be read", True),
    "truncated storage file": (_truncate, "cannot be read|damaged", False),
    "overwritten storage file": (_garble, "cannot be read|damaged", False),
}


@pytest.mark.parametrize("damage", sorted(DAMAGE))
def test_damaged_bag_is_one_error_line(small_bag, damage, capsys):
    mutate, message, info_notices = DAMAGE[damage]
    mutate(small_bag)
    commands = [["bag", "replay", str(small_bag)]]
    if info_notices:
        commands.append(["bag", "info", str(small_bag)])
    for argv in commands:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith(f"error: bag {small_bag}"), err
        assert re.search(message, err), err


def test_missing_bag_from_a_real_process(tmp_path):
    for sub in ("info", "replay"):
        done = subprocess.run([sys.executable, "-m", "robot_pip_planner", "bag", sub,
                               str(tmp_path / "nope")], capture_output=True, text=True, timeout=60)
        assert done.returncode == 2
        assert done.stderr == f"error: bag {tmp_path / 'nope'}: no such file or directory\n"
        assert "Traceback" not in done.stdout + done.stderr


def test_a_file_is_not_a_bag(tmp_path, capsys):
    f = tmp_path / "x.mcap"
    f.write_bytes(b"hello")
    assert main(["bag", "info", str(f)]) == 2
    assert "not a rosbag2 bag" in capsys.readouterr().err


def test_sqlite_bag_is_a_rosbag2_database(tmp_path):
    path = tmp_path / "db"
    _write(path, "sqlite3")
    with sqlite3.connect(_storage_file(path)) as db:
        topics = dict(db.execute("select name, type from topics"))
        (count,) = db.execute("select count(*) from messages").fetchone()
    assert topics == {"/arm/move_command": MOVE_COMMAND, "/arm/state": f"{INTERFACES}/msg/ArmState"}
    assert count == 6


def test_replay_needs_commands(tmp_path, capsys):
    ts = package_typestore()
    path = tmp_path / "states_only"
    msgs = [m for m in _commands(ts) if m[1] == "/arm/state"]
    with BagWriter(path, typestore=ts) as bag:
        bag.add_topic("/arm/state", f"{INTERFACES}/msg/ArmState")
        for t, topic, msgtype, m in msgs:
            bag.write(topic, t, ts.serialize_cdr(m, msgtype))
    assert main(["bag", "replay", str(path)]) == 2
    assert "no robot_pip_planner_interfaces/msg/MoveCommand messages to replay" in capsys.readouterr().err


def test_check_needs_recorded_states(tmp_path, capsys):
    ts = package_typestore()
    path = tmp_path / "commands_only"
    msgs = [m for m in _commands(ts) if m[1] == "/arm/move_command"]
    with BagWriter(path, typestore=ts) as bag:
        bag.add_topic("/arm/move_command", MOVE_COMMAND)
        for t, topic, msgtype, m in msgs:
            bag.write(topic, t, ts.serialize_cdr(m, msgtype))
    assert main(["bag", "replay", str(path), "--check"]) == 2
    assert "no /arm/state messages to check against" in capsys.readouterr().err
