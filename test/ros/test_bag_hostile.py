"""Hostile bags, written with the real ``rosbags`` writer and replayed by the command line
into a real arm process over DDS: each ends in one ``error:`` line (exit 2, nothing sent)
or in exactly the counts the arm's answer codes give (exit 0 only if all were accepted).

The bags: the package's ``MoveCommand`` (and ``ArmState``, ``CommandStatus``)
registered under other definitions, strings with NUL, a namespace ROS refuses; durations
of inf, 1e308, nan, -1 and 1e5 (also into an arm that never answers: the wait is
bounded); a sequence number twice (the arm rejects the second; also while motions take
time, and checked against the recording); commanders of 250 and 300+ characters (the
arm cannot name such a commander in its answer: the replay sends a shorter one); a
command of a million moves (output lines bounded); a pause of 10⁶ s at ``--rate 1000``
(cut to ``--max-gap``); control characters in every string; an outsider's copy refused as
a duplicate.  The expected counts come from the command protocol's rules, by hand.
"""
from __future__ import annotations

import dataclasses
import json
import re
import subprocess
import sys
from itertools import count
from pathlib import Path

import numpy as np
import pytest
from ros_support import BIN_DIR, wait_until

from robot_pip_planner.app.arm_rules import MAX_COMMAND_DURATION_LIMIT, MAX_COMMANDER_CHARS
from robot_pip_planner.cli import main
from robot_pip_planner.cli.cmd_bag import MAX_GAP_LIMIT
from robot_pip_planner.ros.bag_replay import (
    ANSWER_MARGIN,
    COMMAND_BYTES_PER_SECOND,
    DEFAULT_MAX_GAP,
    MAX_LINE_CHARS,
    answer_wait,
    one_line,
    replay_commander,
)
from robot_pip_planner.rosbag.bagfile import BagWriter
from robot_pip_planner.rosbag.session import ARM_STATE, COMMAND_STATUS, MOVE_COMMAND, MOVES_TEXT_CHARS, moves_text
from robot_pip_planner.rosbag.typestore import INTERFACES, package_typestore, typestore_for

CLI = str(BIN_DIR / "robot-pip-planner")
SCRIPTED_ARM = Path(__file__).resolve().parent / "scripted_arm_node.py"
#: The arm of every bag: a strip arm of 3 links, EEE -> EEN -> ENE -> NEE.
STEPS = {"EEE": ([3], "E", "N", "EEN"), "EEN": ([2, 3], "EN", "NE", "ENE"),
         "ENE": ([1, 2], "EN", "NE", "NEE"), "NEE": ([1, 2], "NE", "EN", "ENE")}
T0 = 1_700_000_000_000_000_000
#: Replays wait for the running arm as long as discovery may take.
ARM_WAIT = ("--arm-wait", "15")
_NS = count()

ts = package_typestore()
Header = ts.types["std_msgs/msg/Header"]
Time = ts.types["builtin_interfaces/msg/Time"]
Move = ts.types[f"{INTERFACES}/msg/Move"]


def command(seq: int, state: str, *, commander: str = "rec", duration: float = 0.1, moves=None):
    """The recorded command of the step from ``state`` (see :data:`STEPS`)."""
    links, frm, to, _after = STEPS[state]
    if moves is None:
        moves = [Move(links=np.array(links, dtype=np.uint32), from_directions=frm, to_directions=to)]
    return ts.types[MOVE_COMMAND](header=Header(stamp=Time(sec=0, nanosec=0), frame_id=""), commander=commander,
                                  sequence=seq, expected_state=state, moves=moves, duration=duration)


def arm_state(word: str, last: int):
    vertical = [i + 1 for i, d in enumerate(word) if d != "E"]
    return ts.types[ARM_STATE](header=Header(stamp=Time(sec=0, nanosec=0), frame_id="world"), arm="strip",
                               links=3, width=1, word=word, vertical=np.array(vertical, dtype=np.uint32),
                               last_command=last)


def status(seq: int, code: int, state: str, commander: str = "rec"):
    return ts.types[COMMAND_STATUS](sequence=seq, commander=commander, accepted=code == 2, code=code,
                                    message="ok" if code == 2 else "rejected", state=state)


def write(path: Path, messages, store=ts, ns: str = "") -> Path:
    """A bag of ``messages`` (``(seconds after T0, relative topic, msgtype, message)``)."""
    with BagWriter(path, typestore=store) as bag:
        for _t, topic, msgtype, _m in messages:
            if not bag.has_topic(f"{ns}/{topic}"):
                bag.add_topic(f"{ns}/{topic}", msgtype)
        for t, topic, msgtype, m in messages:
            bag.write(f"{ns}/{topic}", T0 + round(t * 1e9), store.serialize_cdr(m, msgtype))
    return path


def commands_bag(path: Path, cmds, gaps=None) -> Path:
    """A bag of the commands ``cmds`` only, 0.1 s apart (or ``gaps`` seconds)."""
    times = np.cumsum([0.0] + list(gaps or [0.1] * (len(cmds) - 1)))
    return write(path, [(float(t), "arm/move_command", MOVE_COMMAND, c) for t, c in zip(times, cmds, strict=True)])


def start_arm(node_processes, *, time_scale: float = 0.0) -> str:
    """A simulated strip arm of 3 links at home, in a namespace of its own; its name."""
    ns = f"/hostile{next(_NS)}"
    node_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={ns}", "-p", "links:=3",
                   "-p", f"time_scale:={time_scale}")
    return ns


def replay(bag: Path, ns: str | None, *args: str, timeout: float = 240) -> subprocess.CompletedProcess:
    where = ("--namespace", ns) if ns is not None else ()
    return subprocess.run([CLI, "bag", "replay", str(bag), *where, *ARM_WAIT, *args], capture_output=True,
                          text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def counts(done: subprocess.CompletedProcess) -> str:
    """The counts of the summary line: ``1 accepted, 2 rejected`` (and ``, n unanswered``)."""
    summary = [ln for ln in done.stdout.splitlines() if ln.startswith("replayed ")]
    assert len(summary) == 1, done.stdout + done.stderr
    return re.search(r": (\d+ accepted, \d+ rejected(, \d+ unanswered)?)(;|$)", summary[0]).group(1)


def answers(done: subprocess.CompletedProcess) -> list[str]:
    """What each command got: ``accepted -> WORD``, ``rejected: why``, ``no answer ...``."""
    return [ln.split("): ", 1)[1] for ln in done.stdout.splitlines() if re.match(r"command +\d+/\d+ \(", ln)]


def one_error_line(done: subprocess.CompletedProcess, pattern: str) -> None:
    assert done.returncode == 2 and done.stdout == "", done.stdout + done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and re.match(pattern, lines[0]), done.stderr


def lines_are_bounded(done: subprocess.CompletedProcess) -> None:
    for line in done.stdout.splitlines():
        assert len(line) <= MAX_LINE_CHARS and line.isprintable(), line[:200]


# ----------------------------------------------------------------- definitions
def _other_store(definition: str, msgtype: str = MOVE_COMMAND):
    """A typestore in which ``msgtype`` has ``definition`` (the others are the package's)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg(definition, msgtype))
    return typestore_for([f"{INTERFACES}/msg/Move", ARM_STATE, COMMAND_STATUS, MOVE_COMMAND], store)


#: name -> (definition of MoveCommand, its fields' values, what the error says)
OTHER_COMMANDS = {
    "a string": ("string data\n", {"data": "x"}, "no field 'sequence'"),
    "float sequence": ("float64 sequence\nstring expected_state\nMove[] moves\nfloat64 duration\n",
                       {"sequence": 1.5, "expected_state": "EEE", "moves": [], "duration": 0.1},
                       "field 'sequence' is a float, not a uint64"),
    "negative sequence": ("int64 sequence\nstring expected_state\nMove[] moves\nfloat64 duration\n",
                          {"sequence": -5, "expected_state": "EEE", "moves": [], "duration": 0.1},
                          "field 'sequence' is -5, not a uint64"),
    "string duration": ("uint64 sequence\nstring expected_state\nMove[] moves\nstring duration\n",
                        {"sequence": 1, "expected_state": "EEE", "moves": [], "duration": "0.1"},
                        "field 'duration' is a str, not a float64"),
    "integer commander": ("uint64 sequence\nint32 commander\nstring expected_state\nMove[] moves\nfloat64 duration\n",
                          {"sequence": 1, "commander": 7, "expected_state": "EEE", "moves": [], "duration": 0.1},
                          "field 'commander' is an int, not a string"),
    "moves as bytes": ("uint64 sequence\nstring expected_state\nuint8[] moves\nfloat64 duration\n",
                       {"sequence": 1, "expected_state": "EEE", "moves": np.array([1, 2], dtype=np.uint8),
                        "duration": 0.1}, "field 'moves' is not an array of Move"),
}


@pytest.mark.parametrize("name", sorted(OTHER_COMMANDS))
def test_a_move_command_of_another_definition_is_one_error_line(tmp_path, name):
    definition, values, says = OTHER_COMMANDS[name]
    store = _other_store(definition)
    bag = write(tmp_path / "bag", [(0.0, "arm/move_command", MOVE_COMMAND, store.types[MOVE_COMMAND](**values))], store)
    one_error_line(replay(bag, "/never_sent"),
                   rf"error: bag {re.escape(str(bag))}: message 1 on /arm/move_command is not a {MOVE_COMMAND} "
                   rf"as this package defines it: {re.escape(says)}")


def test_links_of_another_type_are_one_error_line(tmp_path):
    store = _other_store("int64[] links\nstring from_directions\nstring to_directions\n", f"{INTERFACES}/msg/Move")
    bad = store.types[f"{INTERFACES}/msg/Move"](links=np.array([-1], dtype=np.int64), from_directions="E",
                                               to_directions="N")
    msg = store.types[MOVE_COMMAND](header=Header(stamp=Time(sec=0, nanosec=0), frame_id=""), commander="rec",
                                    sequence=1, expected_state="EEE", moves=[bad], duration=0.1)
    bag = write(tmp_path / "bag", [(0.0, "arm/move_command", MOVE_COMMAND, msg)], store)
    one_error_line(replay(bag, "/never_sent"), r"error: .*: move 1: field 'links' is -1, not a uint32$")


def test_states_and_statuses_of_another_definition_are_one_error_line(tmp_path):
    states = _other_store("string arm\nstring links\nstring word\n", ARM_STATE)
    bag = write(tmp_path / "states", [(0.0, "arm/state", ARM_STATE, states.types[ARM_STATE](arm="strip", links="3", word="EEE")),
                                      (0.1, "arm/move_command", MOVE_COMMAND, command(1, "EEE"))], states)
    one_error_line(replay(bag, "/never_sent"), r"error: .*: message 1 on /arm/state is not a .*: field 'links' is a str")
    statuses = _other_store("uint64 sequence\nstring accepted\nstring message\nstring state\n", COMMAND_STATUS)
    odd = statuses.types[COMMAND_STATUS](sequence=1, accepted="yes", message="ok", state="EEN")
    bag = write(tmp_path / "statuses", [(0.0, "arm/move_command", MOVE_COMMAND, command(1, "EEE")),
                                        (0.1, "arm/command_status", COMMAND_STATUS, odd)], statuses)
    one_error_line(replay(bag, "/never_sent"), r"error: .*: message 1 on /arm/command_status is not a .*: "
                                               r"field 'accepted' is a str, not a bool$")


def test_strings_ros_cannot_send_are_one_error_line(tmp_path):
    bag = commands_bag(tmp_path / "nul", [command(1, "EEE", commander="a\0b")])
    one_error_line(replay(bag, "/never_sent"), r"error: .*: field 'commander' holds a NUL character, which ROS "
                                               r"cannot send: 'a\\x00b'$")
    bad_ns = write(tmp_path / "topic", [(0.0, "arm/move_command", MOVE_COMMAND, command(1, "EEE"))], ns="/a b")
    one_error_line(replay(bad_ns, None), r"error: the bag's namespace makes the topic '/a b/arm/move_command', which is "
                                         r"not a ROS topic name \(topic name must not contain characters other")
    good = commands_bag(tmp_path / "good", [command(1, "EEE")])
    one_error_line(replay(good, "robot 1"), r"error: --namespace makes the topic '/robot 1/arm/move_command'")


def test_max_gap_is_bounded(tmp_path, capsys):
    bag = commands_bag(tmp_path / "bag", [command(1, "EEE")])
    for gap in ("-1", str(MAX_GAP_LIMIT * 2), "nan"):
        assert main(["bag", "replay", str(bag), "--max-gap", gap]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: --max-gap must be between 0 and MAX_GAP_LIMIT = 3600 s") and err.count("\n") == 1


def test_the_limits():
    """The named limits, on their own: the wait for an answer, the commanders, the lines."""
    assert answer_wait(1.0, 0) == 2.0 + ANSWER_MARGIN
    assert answer_wait(1.0, 0, time_scale=4.0) == 8.0 + ANSWER_MARGIN  # a started arm at rate 1/4
    assert answer_wait(1.0, 5 * COMMAND_BYTES_PER_SECOND) == 2.0 + ANSWER_MARGIN + 5
    for refused in (float("inf"), float("nan"), -1.0, 1e308, MAX_COMMAND_DURATION_LIMIT * 1.01):
        assert answer_wait(refused, 0) == ANSWER_MARGIN
    assert answer_wait(MAX_COMMAND_DURATION_LIMIT, 0) == 2 * MAX_COMMAND_DURATION_LIMIT + ANSWER_MARGIN
    names = {replay_commander(c) for c in ("x" * 245, "x" * 246, "x" * 300, "x" * 300 + "1", "x" * 10**6)}
    assert len(names) == 5 and max(map(len, names)) == MAX_COMMANDER_CHARS
    assert replay_commander("x" * 245) == "bag_replay:" + "x" * 245  # 256: fits as it is
    assert len(one_line("x" * (MAX_LINE_CHARS + 1))) == MAX_LINE_CHARS
    assert one_line("x" * MAX_LINE_CHARS) == "x" * MAX_LINE_CHARS
    assert len(one_line("\x1b" * MAX_LINE_CHARS)) == MAX_LINE_CHARS  # (escaped, then cut)
    text = moves_text([((3,), "E", "N")] * 10**6)
    assert len(text) <= MOVES_TEXT_CHARS + 30 and text.endswith("... (1000000 moves)")
    assert len(moves_text([((1, 2), "N" * 10**6, "E")])) <= MOVES_TEXT_CHARS


# -------------------------------------------------------------------- answers
def test_bad_durations_are_counted_as_the_arm_rejects_them(node_processes, tmp_path):
    ns = start_arm(node_processes)
    bad = [float("inf"), 1e308, float("nan"), -1.0, 1e5]
    cmds = [command(100 + k, "EEE", duration=d) for k, d in enumerate(bad)] + [command(200, "EEE")]
    done = replay(commands_bag(tmp_path / "bag", cmds), ns)
    assert done.returncode == 1, done.stdout + done.stderr
    assert counts(done) == "1 accepted, 5 rejected"
    shown = ["inf", "1e+308", "nan", "-1", "100000"]
    assert answers(done) == [f"rejected: duration must be a finite number of seconds in [0, 60], got {d}"
                             for d in shown] + ["accepted -> EEN"]


def test_the_wait_for_an_answer_is_bounded(node_processes, tmp_path):
    """An arm that never answers a command of infinite duration: the replay waits the
    margin alone, counts it unanswered and goes on (the next command is answered)."""
    ns = f"/hostile{next(_NS)}"
    arm = node_processes([sys.executable, str(SCRIPTED_ARM)], ns, "strip", "3", "EEE", json.dumps({"1": "silent"}), "0")
    wait_until(lambda: "scripted arm ready" in arm.output(), 30, what=arm.output())
    done = replay(commands_bag(tmp_path / "bag", [command(1, "EEE", duration=float("inf")), command(2, "EEE")]), ns)
    assert done.returncode == 1, done.stdout + done.stderr
    assert counts(done) == "1 accepted, 0 rejected, 1 unanswered"
    assert answers(done) == ["no answer from the arm within 10.0 s", "accepted -> EEN"]


def test_an_outsiders_copy_refused_as_a_duplicate_is_not_the_answer(node_processes, tmp_path):
    ns = f"/hostile{next(_NS)}"
    arm = node_processes([sys.executable, str(SCRIPTED_ARM)], ns, "strip", "3", "EEE",
                         json.dumps({"1": "duplicate"}), "0")
    wait_until(lambda: "scripted arm ready" in arm.output(), 30, what=arm.output())
    done = replay(commands_bag(tmp_path / "bag", [command(1, "EEE")]), ns)
    assert done.returncode == 0, done.stdout + done.stderr
    assert counts(done) == "1 accepted, 0 rejected" and answers(done) == ["accepted -> EEN"]


def _duplicate_session(path: Path) -> Path:
    """Sequence 100 twice (the recorded arm rejected the second), then 101; recorded with
    its states and answers."""
    return write(path, [
        (0.0, "arm/state", ARM_STATE, arm_state("EEE", 0)),
        (0.1, "arm/move_command", MOVE_COMMAND, command(100, "EEE")),
        (0.2, "arm/state", ARM_STATE, arm_state("EEN", 100)),
        (0.2, "arm/command_status", COMMAND_STATUS, status(100, 2, "EEN")),
        (0.3, "arm/move_command", MOVE_COMMAND, command(100, "EEN")),
        (0.3, "arm/command_status", COMMAND_STATUS, status(100, 11, "EEN")),
        (0.4, "arm/move_command", MOVE_COMMAND, command(101, "EEN")),
        (0.5, "arm/state", ARM_STATE, arm_state("ENE", 101)),
        (0.5, "arm/command_status", COMMAND_STATUS, status(101, 2, "ENE")),
    ])


@pytest.mark.parametrize("time_scale", [0.0, 1.0])
def test_a_sequence_number_twice_is_counted_as_the_arm_answers(node_processes, tmp_path, time_scale):
    ns = start_arm(node_processes, time_scale=time_scale)
    done = replay(_duplicate_session(tmp_path / "bag"), ns, "--check", "--rate", "4")
    assert done.returncode == 1, done.stdout + done.stderr
    assert counts(done) == "2 accepted, 1 rejected"
    assert answers(done) == ["accepted -> EEN", "rejected: stale sequence number 100: commander 'bag_replay:rec' "
                             "already sent 100 (as recorded)", "accepted -> ENE"]
    assert "check: 3 states match the recording; final state ENE {2} as recorded" in done.stdout


def test_long_commanders_are_sent_as_commanders_the_arm_can_name(node_processes, tmp_path):
    """250 characters fit the arm's limit, not with the replay's prefix; 300 do not fit
    at all.  Two commanders that differ only beyond the cut stay two commanders (with
    one name the second command, of the same number, would be stale)."""
    ns = start_arm(node_processes)
    long = "c" * 300
    cmds = [command(100, "EEE", commander=long), command(5, "EEN", commander=long + "1"),
            command(5, "ENE", commander=long + "2"), command(1, "NEE", commander="d" * 250)]
    done = replay(commands_bag(tmp_path / "bag", cmds), ns)
    assert done.returncode == 0, done.stdout + done.stderr
    assert counts(done) == "4 accepted, 0 rejected"
    assert answers(done) == ["accepted -> EEN", "accepted -> ENE", "accepted -> NEE", "accepted -> ENE"]


def test_a_million_moves_make_one_short_line(node_processes, tmp_path):
    ns = start_arm(node_processes)
    many = [Move(links=np.array([3], dtype=np.uint32), from_directions="E", to_directions="N")] * 10**6
    done = replay(commands_bag(tmp_path / "bag", [command(1, "EEE", moves=many), command(2, "EEE")]), ns)
    assert done.returncode == 1, done.stdout[:2000] + done.stderr
    assert counts(done) == "1 accepted, 1 rejected"
    assert answers(done) == ["rejected: 1000000 moves: a command of this arm has at most 3", "accepted -> EEN"]
    assert "... (1000000 moves)" in done.stdout
    lines_are_bounded(done)
    assert len(done.stdout) < 2000


def test_control_characters_are_escaped(node_processes, tmp_path):
    ns = start_arm(node_processes)
    weird = command(1, "EEE", commander="evil\n\x1b[2J",
                    moves=[Move(links=np.array([3], dtype=np.uint32), from_directions="E\r\n", to_directions="\x07")])
    done = replay(commands_bag(tmp_path / "bag", [weird, dataclasses.replace(command(2, "EEE"), expected_state="E\nE")]), ns)
    assert done.returncode == 1, done.stdout + done.stderr
    assert counts(done) == "0 accepted, 2 rejected"
    lines_are_bounded(done)
    assert len(done.stdout.splitlines()) == 4  # the first line, two commands, the summary
    assert "links 3 E\\r\\n->\\x07" in done.stdout


def test_a_huge_pause_is_cut(node_processes, tmp_path):
    """10⁶ s between two commands at rate 1000 would sleep 1000 s: it is cut to
    DEFAULT_MAX_GAP (the replay would time out otherwise)."""
    ns = start_arm(node_processes)
    bag = commands_bag(tmp_path / "bag", [command(1, "EEE"), command(2, "EEN"), command(3, "ENE")], gaps=[1e6, 0.1])
    done = replay(bag, ns, "--rate", "1000", timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert counts(done) == "3 accepted, 0 rejected"
    assert (f"command 2: the recorded pause of 1000000.00 s before it (1000.00 s at rate 1000) is cut to "
            f"{DEFAULT_MAX_GAP:g} s, as is every longer pause after it") in done.stdout
    took, planned = map(float, re.search(r"over ([\d.]+) s .*1 pause cut to 10 s: ([\d.]+) s\)", done.stdout).groups())
    assert planned == pytest.approx(DEFAULT_MAX_GAP, abs=0.01) and planned * 0.95 <= took < planned + 30
    quick = replay(bag, ns, "--rate", "1000", "--max-gap", "0", timeout=120)  # again: stale, at once
    assert counts(quick) == "0 accepted, 3 rejected" and "cut to 0 s" in quick.stdout


# --------------------------------------------------------------- output errors
def test_replay_and_record_output_to_a_full_disk(node_processes, tmp_path):
    ns = start_arm(node_processes)
    bag = commands_bag(tmp_path / "bag", [command(1, "EEE")])
    with open("/dev/full", "w") as full:
        done = subprocess.run([CLI, "bag", "replay", str(bag), "--namespace", ns, *ARM_WAIT], stdout=full,
                              stderr=subprocess.PIPE, text=True, timeout=120)
        assert (done.returncode, done.stderr) == (2, "error: cannot write to standard output: No space left on device\n")
        out = tmp_path / "out"
        out.mkdir()
        rec = subprocess.run([CLI, "bag", "record", str(out / "rec"), "--duration", "0.5"], stdout=full,
                             stderr=subprocess.PIPE, text=True, timeout=120)
        assert (rec.returncode, rec.stderr) == (2, "error: cannot write to standard output: No space left on device\n")
    assert list(out.iterdir()) == []  # no recording left behind
    after = replay(bag, ns)  # the first replay stopped before it sent anything
    assert counts(after) == "1 accepted, 0 rejected"


def test_bag_info_still_summarises_a_hostile_bag(tmp_path):
    """(``bag info`` reads no message's fields: it lists what the bag holds.)"""
    store = _other_store("string data\n")
    bag = write(tmp_path / "bag", [(0.0, "arm/move_command", MOVE_COMMAND, store.types[MOVE_COMMAND](data="x"))], store)
    done = subprocess.run([CLI, "bag", "info", str(bag)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and re.search(r"Count: 1 ", done.stdout), done.stdout + done.stderr
