"""Bags of real sessions: ``demo --record`` (mcap) and ``bag record`` (sqlite3) of nodes in
separate processes, read back with rosbags and with mcap's own reader; replays into a
started arm and into a running one, checked, repeated, reordered and commands-only."""
from __future__ import annotations

import dataclasses
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from ros_support import BIN_DIR, Execution, start_pair, wait_until

from robot_pip_planner.rosbag.bagfile import BagWriter, bag_info, read_bag
from robot_pip_planner.rosbag.session import ARM_STATE, COMMAND_STATUS, MOVE_COMMAND, load_session
from robot_pip_planner.rosbag.typestore import PACKAGE_TOPICS, package_typestore, typestore_for

CLI = str(BIN_DIR / "robot-pip-planner")
LINKS = 5
GOAL_LABEL = "{1,4}"
GOAL = "NEESE"
HOME = "EEEEE"
DEMO_NS = "/bagdemo"
#: ``demo --move-duration``; the steps of the plan take one move's time each.
MOVE = 0.1
#: Replays into a running arm wait for it as long as discovery may take (they go on as
#: soon as its state arrives); replays that start an arm give up looking sooner.
RUNNING_ARM = ("--arm-wait", "15")
NO_ARM = ("--arm-wait", "1")


def _run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


@pytest.fixture(scope="module")
def follow_pair(module_processes, ros):
    """A planner and an arm started before the demo is recorded (so the bag's sequence
    numbers, taken from the clock when the demo's planner starts, are larger than this
    planner's own)."""
    return start_pair(module_processes, ros, ns="/bagfollow", links=LINKS, time_scale=0.25)


@pytest.fixture(scope="module")
def demo_bag(tmp_path_factory, follow_pair) -> Path:
    path = tmp_path_factory.mktemp("demo") / "session"
    done = _run("demo", "--record", str(path), "--links", str(LINKS), "--goal", GOAL_LABEL,
                "--move-duration", str(MOVE), "--namespace", DEMO_NS, "--picture", "")
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"to {path}" in done.stdout.splitlines()[-1], done.stdout
    return path


def _topics(ns: str) -> dict[str, str]:
    return {f"{ns}/{t.name}": t.msgtype for t in PACKAGE_TOPICS}


def _check_session(path: Path, ns: str, storage: str) -> None:
    """What every recording of a home -> {1,4} session holds."""
    info = bag_info(path)
    assert info.storage == storage
    assert {t.name: t.msgtype for t in info.topics} == _topics(ns)
    qos = {t.name: t.offered_qos_profiles for t in info.topics}
    assert qos[f"{ns}/arm/state"][0].durability.name == "TRANSIENT_LOCAL"
    assert qos[f"{ns}/arm/state"][0].reliability.name == "RELIABLE"
    assert qos[f"{ns}/arm/move_command"][0].durability.name == "VOLATILE"
    session = load_session(path)
    assert session.namespace == ns
    assert len(session.commands) == 5
    assert session.initial_state.word == HOME and session.final_state.word == GOAL
    assert [s.word for s in session.later_states] == ["EEEEN", "EEENE", "EENEE", "ENEES", GOAL]
    # each command answered and applied, in order, and received before its answer
    for cmd, state in zip(session.commands, session.later_states, strict=True):
        assert session.statuses[cmd.sequence].accepted
        assert state.last_command == cmd.sequence and state.timestamp > cmd.timestamp
    messages = read_bag(path)
    stamps = [m.timestamp for m in messages]
    assert stamps == sorted(stamps) and info.start_ns == stamps[0] and info.end_ns == stamps[-1]
    moves = [m.msg.moves for m in messages if m.msgtype == MOVE_COMMAND]
    assert [list(mv.links) for mv in moves[3]] == [[2, 3], [5]]  # nested custom type decoded
    assert any(m.msgtype == "visualization_msgs/msg/MarkerArray" for m in messages)
    assert any(m.msgtype == "sensor_msgs/msg/JointState" for m in messages)


def test_demo_record_writes_a_complete_mcap_bag(demo_bag):
    _check_session(demo_bag, DEMO_NS, "mcap")
    assert sorted(p.name for p in demo_bag.parent.iterdir()) == [demo_bag.name]


def test_mcap_reader_decodes_every_message(demo_bag):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    session = load_session(demo_bag)
    counts: dict[str, int] = {}
    sequences, words = [], []
    with open(next(demo_bag.glob("*.mcap")), "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        schemas = {s.name: s for s in summary.schemas.values()}
        assert schemas[MOVE_COMMAND].encoding == "ros2msg"
        assert b"MSG: robot_pip_planner_interfaces/Move" in schemas[MOVE_COMMAND].data
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            assert "offered_qos_profiles" in channel.metadata
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if schema.name == MOVE_COMMAND:
                sequences.append(decoded.sequence)
                assert decoded.moves and decoded.moves[0].from_directions
            elif channel.topic == f"{DEMO_NS}/arm/state":
                assert schema.name == ARM_STATE
                words.append(decoded.word)
            elif schema.name == COMMAND_STATUS:
                assert decoded.accepted
            assert message.log_time > 0
    assert counts == {t.name: t.count for t in bag_info(demo_bag).topics if t.count}
    assert sequences == [c.sequence for c in session.commands]
    assert words == [s.word for s in session.states]


def test_bag_info_lists_topics_types_counts(demo_bag):
    done = _run("bag", "info", str(demo_bag))
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "Storage id:        mcap" in out and "Messages:" in out and "Duration:" in out
    line = next(ln for ln in out.splitlines() if f"{DEMO_NS}/arm/move_command " in ln)
    assert f"Type: {MOVE_COMMAND}" in line and re.search(r"Count: +5 ", line) and "reliable, volatile" in line
    as_json = _run("bag", "info", str(demo_bag), "--json")
    import json

    data = json.loads(as_json.stdout)
    # each command answered twice: ACCEPTED when the motion starts, DONE at its end
    assert {t["name"]: t["count"] for t in data["topics"]}[f"{DEMO_NS}/arm/command_status"] == 10


def test_bag_record_sqlite3_stops_cleanly_on_ctrl_c(node_processes, ros, tmp_path):
    ns = "/bagsql"
    from robot_pip_planner_interfaces.msg import CommandStatus

    from robot_pip_planner.ros.qos import COMMAND_QOS

    pair = start_pair(node_processes, ros, ns=ns, links=LINKS, time_scale=0.2)
    answers = ros.collect(CommandStatus, f"{ns}/arm/command_status", COMMAND_QOS)
    out = tmp_path / "sql"
    rec = node_processes([CLI, "bag", "record", str(out), "--storage", "sqlite3", "--namespace", ns])
    wait_until(lambda: "every topic has a publisher" in rec.output() or not rec.alive(), 20,
               what=f"the recorder\n{rec.output()}")
    assert rec.alive(), rec.output()
    _status, result = Execution(ros, pair, GOAL_LABEL).result()
    assert result.success, result.message + pair.logs()
    assert not out.exists()  # the bag appears only once it is complete
    wait_until(lambda: pair.word() == GOAL, 15, what=f"the goal state\n{pair.logs()}")
    # the arm reports its state before it answers DONE: let the last answer reach us (and
    # the recorder, subscribed as long) before the recording stops
    wait_until(lambda: sum(a.code == a.DONE for a in answers) == 5, 15, what="the last command's answer")
    time.sleep(0.5)
    rec.proc.send_signal(signal.SIGINT)
    assert rec.proc.wait(20) == 0, rec.output()
    assert "bag: recorded" in rec.output()
    _check_session(out, ns, "sqlite3")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_killed_recording_leaves_no_bag(node_processes, tmp_path):
    out = tmp_path / "killed"
    rec = node_processes([CLI, "bag", "record", str(out)])
    wait_until(lambda: "bag: recording" in rec.output() or not rec.alive(), 20, what=rec.output())
    rec.proc.kill()
    rec.proc.wait(10)
    assert not out.exists()


def test_bag_record_stops_after_the_duration(tmp_path):
    out = tmp_path / "timed"
    done = _run("bag", "record", str(out), "--duration", "0.5", "--topics", "arm/state", "/rosout")
    assert done.returncode == 0, done.stderr
    assert "bag: recorded" in done.stdout
    info = bag_info(out)
    assert {t.name: t.msgtype for t in info.topics}["/arm/state"] == ARM_STATE


def test_bag_record_refuses_an_existing_output(tmp_path):
    done = _run("bag", "record", str(tmp_path))
    assert done.returncode == 2
    assert done.stderr == f"error: {tmp_path} exists already, not overwriting\n"


# ------------------------------------------------------------------------- replay
def test_replay_check_into_a_started_arm(demo_bag):
    done = _run("bag", "replay", str(demo_bag), "--check", "--rate", "4", *NO_ARM)
    assert done.returncode == 0, done.stdout + done.stderr
    out = done.stdout
    assert f"started a simulated strip arm with {LINKS} links in state {HOME}" in out
    assert out.count(": accepted -> ") == 5
    assert f"check: 6 states match the recording; final state {GOAL} {GOAL_LABEL} as recorded" in out
    # the recorded relative timing, four times as fast (never faster)
    took, recorded = map(float, re.search(r"over ([\d.]+) s \(recorded over ([\d.]+) s", out).groups())
    assert recorded > 4 * MOVE and recorded / 4 * 0.95 <= took < recorded / 4 + 1.0, out


@pytest.fixture(scope="module")
def followed(follow_pair, demo_bag, ros):
    """The demo bag replayed, checked, into the running follow pair."""
    from robot_pip_planner_interfaces.msg import ArmState

    from robot_pip_planner.ros.qos import STATE_QOS

    planner_states = ros.collect(ArmState, follow_pair.planner_name("state"), STATE_QOS)
    done = _run("bag", "replay", str(demo_bag), "--namespace", follow_pair.ns, "--check",
                "--rate", "4", *RUNNING_ARM)
    assert done.returncode == 0, done.stdout + done.stderr + follow_pair.logs()
    assert "started a simulated" not in done.stdout
    assert "check: 6 states match the recording" in done.stdout
    return follow_pair, planner_states


def test_planner_follows_the_states_of_a_replay(followed):
    pair, planner_states = followed
    wait_until(lambda: planner_states and planner_states[-1].word == GOAL, 5,
               what=f"the planner's state\n{pair.logs()}")
    assert pair.word() == GOAL


def _renumbered(source: Path, dest: Path, *, reverse: bool, first: int) -> None:
    """A bag with only the commands of ``source``, renumbered (and maybe reversed)."""
    ts = package_typestore()
    commands = load_session(source).commands
    order = list(reversed(commands)) if reverse else list(commands)
    with BagWriter(dest, typestore=ts) as bag:
        bag.add_topic("/arm/move_command", MOVE_COMMAND)
        for k, (slot, cmd) in enumerate(zip(commands, order, strict=True)):
            msg = dataclasses.replace(ts.deserialize_cdr(cmd.rawdata, MOVE_COMMAND), sequence=first + k,
                                      commander="")
            bag.write("/arm/move_command", slot.timestamp, ts.serialize_cdr(msg, MOVE_COMMAND))


def test_replay_is_safe(followed, demo_bag, tmp_path):
    pair, _ = followed
    # The same bag again: every command is stale for the replay's commander, nothing moves.
    again = _run("bag", "replay", str(demo_bag), "--namespace", pair.ns, "--rate", "4", *RUNNING_ARM)
    assert again.returncode == 1, again.stdout + again.stderr
    assert again.stdout.count("rejected: stale sequence number") == 5, again.stdout
    assert again.stdout.count(f"commander 'bag_replay:{DEMO_NS}/robot_pip_planner' already sent") == 5
    assert "0 accepted, 5 rejected" in again.stdout
    # New sequence numbers, reversed, into an arm in another state: wrong expected states.
    reordered = tmp_path / "reversed"
    _renumbered(demo_bag, reordered, reverse=True, first=7)
    done = _run("bag", "replay", str(reordered), "--namespace", pair.ns, "--rate", "4", *RUNNING_ARM)
    assert done.returncode == 1, done.stdout + done.stderr
    assert done.stdout.count(f"is not the arm's state '{GOAL}'") == 5, done.stdout
    # With --check the first difference stops the replay before anything is sent.
    checked = _run("bag", "replay", str(demo_bag), "--namespace", pair.ns, "--check", *RUNNING_ARM)
    assert checked.returncode == 1
    assert f"divergence: before the first command the live arm is a strip arm with {LINKS} " \
           f"links in {GOAL} {GOAL_LABEL}, the recorded one a strip arm with {LINKS} links in " \
           f"{HOME} {{}}" in checked.stdout
    assert "replayed 0 of 5 commands" in checked.stdout
    assert pair.word() == GOAL and pair.states[-1].last_command == load_session(demo_bag).commands[-1].sequence
    pair.check_alive()


def test_planner_executes_after_following_a_replay(followed, ros):
    """The replay used other sequence numbers than this planner's; it still recognises
    its own commands when the arm applies them."""
    pair, _ = followed
    try:
        _status, result = Execution(ros, pair, "home", timeout=5).result()
        assert result.success, result.message
    except TimeoutError:
        pass  # the goal response dropped by rclpy (see the sqlite3 recording test)
    wait_until(lambda: pair.word() == HOME, 15, what=f"home\n{pair.logs()}")


def test_commands_only_bag_replays_into_a_started_arm(demo_bag, tmp_path):
    only = tmp_path / "commands_only"
    _renumbered(demo_bag, only, reverse=False, first=1)
    done = _run("bag", "replay", str(only), "--namespace", "/bagonly", "--rate", "4", *NO_ARM)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"started a simulated strip arm with {LINKS} links in state {HOME}" in done.stdout
    assert f"5 accepted, 0 rejected; the arm is in {GOAL} {GOAL_LABEL}" in done.stdout


#: MoveCommand as bags recorded it before commands named a commander.
OLD_MOVE_COMMAND = """std_msgs/Header header
uint64 sequence
string expected_state
robot_pip_planner_interfaces/Move[] moves
float64 duration
"""

#: CommandStatus before it had codes.
OLD_COMMAND_STATUS = """uint64 sequence
bool accepted
string message
string state
"""


def _old_format_bag(source: Path, dest: Path) -> None:
    """``source``'s commands and statuses written with the old definitions (no commander,
    no code), as a bag recorded before they existed holds them."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    ts.register(get_types_from_msg(OLD_MOVE_COMMAND, MOVE_COMMAND))
    ts.register(get_types_from_msg(OLD_COMMAND_STATUS, COMMAND_STATUS))
    typestore_for(["robot_pip_planner_interfaces/msg/Move"], ts)
    old_cmd, old_status = ts.types[MOVE_COMMAND], ts.types[COMMAND_STATUS]
    with BagWriter(dest, typestore=ts) as bag:
        bag.add_topic("/old/arm/move_command", MOVE_COMMAND)
        bag.add_topic("/old/arm/command_status", COMMAND_STATUS)
        for m in read_bag(source):
            if m.msgtype == MOVE_COMMAND:
                c = m.msg
                msg = old_cmd(header=c.header, sequence=c.sequence, expected_state=c.expected_state,
                              moves=c.moves, duration=c.duration)
                bag.write("/old/arm/move_command", m.timestamp, ts.serialize_cdr(msg, MOVE_COMMAND))
            elif m.msgtype == COMMAND_STATUS and m.msg.code == m.msg.DONE:
                st = m.msg
                msg = old_status(sequence=st.sequence, accepted=st.accepted, message=st.message, state=st.state)
                bag.write("/old/arm/command_status", m.timestamp, ts.serialize_cdr(msg, COMMAND_STATUS))


def test_a_bag_recorded_before_commanders_and_codes_still_replays(demo_bag, tmp_path):
    old = tmp_path / "old_format"
    _old_format_bag(demo_bag, old)
    session = load_session(old)
    assert [c.commander for c in session.commands] == [""] * 5
    assert [(s.accepted, s.code) for s in session.statuses.values()] == [(True, 0)] * 5
    assert [c.move_list for c in session.commands] == [c.move_list for c in load_session(demo_bag).commands]
    done = _run("bag", "replay", str(old), "--rate", "4", *NO_ARM)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"5 accepted, 0 rejected; the arm is in {GOAL} {GOAL_LABEL}" in done.stdout
    assert done.stdout.count(": accepted -> ") == 5
