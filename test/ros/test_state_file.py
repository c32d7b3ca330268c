"""The simulated arm's state file: written after every command, resumed from on start,
and refused (one error line, exit 2) when it is corrupt or belongs to another arm."""
from __future__ import annotations

import json
import re
import subprocess

import pytest
from ros_support import BIN_DIR, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.ros.state_file import FORMAT, MAX_STATE_FILE_BYTES, StateFileError, load_state, save_state

ARM = make_arm("strip", links=9)
NS = "/statefile"


def test_save_then_load_round_trips_and_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "arm.json"
    for k, word in enumerate(["EEEEEEEEE", "NEESEENES", "EEEEEEEEN"]):
        save_state(path, ARM, word, 10 + k)
        assert load_state(path, ARM) == (word, 10 + k)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.json"]
    data = json.loads(path.read_text())
    assert data == {"format": FORMAT, "arm": "strip", "links": 9, "width": 1,
                    "state": "EEEEEEEEN", "last_command": 12}


@pytest.mark.parametrize("content, why", [
    (b"", "not a state file (corrupt JSON"),
    (b'{"format": ', "not a state file (corrupt JSON"),
    (b"\xff\xfe garbage", "not a state file (corrupt JSON"),
    (b"[1, 2]", "not a state file of this arm"),
    (json.dumps({"format": "other"}).encode(), "not a state file of this arm"),
    (b" " * (MAX_STATE_FILE_BYTES + 1), f"larger than {MAX_STATE_FILE_BYTES} bytes"),
])
def test_corrupt_files_are_refused(tmp_path, content, why):
    path = tmp_path / "arm.json"
    path.write_bytes(content)
    with pytest.raises(StateFileError, match=r"state file .*arm\.json.*" + why.replace("(", r"\(")):
        load_state(path, ARM)


def _written_by(tmp_path, arm, word: str, **changes):
    path = tmp_path / "arm.json"
    save_state(path, arm, word, 3)
    if changes:
        data = json.loads(path.read_text())
        data.update(changes)
        path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize("arm, word, changes, why", [
    (make_arm("quadrant", 9), "NNNEEEEEE", {}, "written by a quadrant arm with 9 links (width 9), not this strip arm"),
    (make_arm("strip", 8), "EEEEEEEE", {}, "written by a strip arm with 8 links (width 1), not this strip arm with 9"),
    (make_arm("tunnel", 9, 2), "NNEEEEEEE", {}, "written by a tunnel arm with 9 links (width 2)"),
    (ARM, "EEEEEEEEE", {"state": "NNEEEEEEE"}, "'NNEEEEEEE' is not a state of this arm"),
    (ARM, "EEEEEEEEE", {"state": "N" * 10_000}, r"'NNNN.*\.\.\. \(10000 characters\) is not a state"),
    (ARM, "EEEEEEEEE", {"state": 5}, "5 is not a state of this arm"),
    (ARM, "EEEEEEEEE", {"last_command": -1}, "last_command -1 is not a sequence number"),
    (ARM, "EEEEEEEEE", {"last_command": True}, "last_command True is not a sequence number"),
])
def test_foreign_files_are_refused(tmp_path, arm, word, changes, why):
    path = _written_by(tmp_path, arm, word, **changes)
    with pytest.raises(StateFileError, match=why if "*" in why else re.escape(why)):
        load_state(path, ARM)


# ----------------------------------------------------------------- real node processes
def _start(node_processes, state_file, *extra):
    return node_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={NS}", "-p", "links:=9",
                          "-p", "time_scale:=0.0", "-p", f"state_file:={state_file}", *extra)


def _client(ros):
    from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand

    from robot_pip_planner.ros.qos import COMMAND_QOS, STATE_QOS

    states = ros.collect(ArmState, f"{NS}/arm/state", STATE_QOS)
    statuses = ros.collect(CommandStatus, f"{NS}/arm/command_status", COMMAND_QOS)
    pub = ros.node.create_publisher(MoveCommand, f"{NS}/arm/move_command", COMMAND_QOS)
    return states, statuses, pub


def _drive(ros, sim, states, statuses, pub, word, goal, first_seq):
    """Send the steps of a plan from ``word`` to ``goal``; return the final state."""
    from robot_pip_planner_interfaces.msg import MoveCommand

    from robot_pip_planner.planning.planner import plan
    from robot_pip_planner.ros.conversions import move_to_msg

    wait_until(lambda: not sim.alive() or (states and pub.get_subscription_count()
                                           and statuses.subscription.get_publisher_count()),
               20, what="the arm")
    assert sim.alive(), sim.output()
    p = plan(ARM, word, goal, "steps")
    for k, step in enumerate(p.steps):
        seq = first_seq + k
        pub.publish(MoveCommand(commander="test", sequence=seq, expected_state=word,
                                moves=[move_to_msg(m, ARM) for m in step]))
        done = wait_until(lambda seq=seq: [s for s in statuses if s.sequence == seq], 10, what=f"command {seq}")
        assert done[0].code == done[0].DONE, done[0].message
        word = ARM.apply(word, list(step))
    assert word == p.goal
    return word


def test_a_restarted_arm_resumes_from_its_state_file(ros, node_processes, tmp_path):
    state_file = tmp_path / "arm_state.json"
    sim = _start(node_processes, state_file)
    states, statuses, pub = _client(ros)
    word = _drive(ros, sim, states, statuses, pub, ARM.home, "{1,4,7,9}", first_seq=100)
    wait_until(lambda: states[-1].word == word, 5, what="the last state")
    assert load_state(state_file, ARM) == (word, 109)  # 10 steps
    sim.stop()
    # same file, another initial_state: the file wins
    states.clear()
    sim = _start(node_processes, state_file, "-p", "initial_state:='{2}'")
    wait_until(lambda: not sim.alive() or states, 20, what="the restarted arm's state")
    assert sim.alive(), sim.output()
    assert (states[-1].word, states[-1].last_command) == (word, 109)
    wait_until(lambda: f"(resumed from {state_file})" in sim.output(), 10, what="the log line")
    # and it goes on from there
    assert _drive(ros, sim, states, statuses, pub, word, "{3}", first_seq=200) == load_state(state_file, ARM)[0]


def test_a_missing_state_file_is_created_at_the_initial_state(node_processes, ros, tmp_path):
    state_file = tmp_path / "new.json"
    sim = _start(node_processes, state_file, "-p", "initial_state:='{1,4,7,9}'")
    wait_until(lambda: not sim.alive() or state_file.exists(), 20, what="the state file")
    assert load_state(state_file, ARM) == ("NEESEENES", 0)


def _run_arm(state_file) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN_DIR / "sim_arm_node"), "--ros-args", "-p", "links:=9",
                           "-p", f"state_file:={state_file}"],
                          capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("kind", ["corrupt", "foreign", "unwritable"])
def test_a_bad_state_file_stops_the_node_with_one_error_line(tmp_path, kind):
    path = tmp_path / "arm.json"
    if kind == "corrupt":
        path.write_bytes(b'{"format": "robot_pip_pl')
        why = f"error: parameter 'state_file': state file {path}: not a state file (corrupt JSON"
    elif kind == "foreign":
        save_state(path, make_arm("quadrant", 9), "EEEEEEEEE", 1)
        why = (f"error: parameter 'state_file': state file {path} was written by a quadrant arm "
               "with 9 links (width 9), not this strip arm with 9 links (width 1)")
    else:
        path = tmp_path / "no_such_dir" / "arm.json"
        why = f"error: parameter 'state_file': state file {path}: cannot create it"
    done = _run_arm(path)
    assert done.returncode == 2, done.stderr
    errors = [line for line in done.stderr.splitlines() if "error" in line.lower()]
    assert len(errors) == 1 and errors[0].startswith(why), done.stderr
    assert done.stderr.strip().splitlines()[-1] == errors[0]
