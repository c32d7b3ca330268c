"""No silent state loss, with real nodes over DDS and real file systems: a small tmpfs
filled while goals run, a read-only mount, a FIFO.  Mounting needs root: run as another
user, the disk tests are skipped with that reason (the FIFO test runs everywhere)."""
from __future__ import annotations

import contextlib
import errno
import os
import subprocess
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from ros_support import BIN_DIR, Execution, start_pair, wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.ros.diagnostics import DIAGNOSTICS_TOPIC, values
from robot_pip_planner.ros.state_file import load_state, save_state

ARM = make_arm("strip", links=9)
DISK_BYTES = 256 * 1024


def _mount(args: list[str]) -> None:
    if os.geteuid() != 0:
        pytest.skip("mounting a small or read-only file system needs root")
    done = subprocess.run(["mount", *args], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount here: {done.stderr.strip()[:200]}")


@pytest.fixture
def small_disk(tmp_path):
    """A tmpfs of :data:`DISK_BYTES` bytes."""
    where = tmp_path / "disk"
    where.mkdir()
    _mount(["-t", "tmpfs", "-o", f"size={DISK_BYTES}", "tmpfs", str(where)])
    yield where
    subprocess.run(["umount", "-l", str(where)], check=False)


@pytest.fixture
def read_only(tmp_path):
    """A folder, and the same folder mounted read-only (``(writable, read_only)``)."""
    source, where = tmp_path / "source", tmp_path / "ro"
    source.mkdir()
    where.mkdir()
    _mount(["--bind", str(source), str(where)])
    done = subprocess.run(["mount", "-o", "remount,bind,ro", str(where)], capture_output=True, text=True)
    if done.returncode != 0:
        subprocess.run(["umount", "-l", str(where)], check=False)
        pytest.skip(f"cannot remount read-only here: {done.stderr.strip()[:200]}")
    yield source, where
    subprocess.run(["umount", "-l", str(where)], check=False)


def _fill(folder: Path) -> Path:
    """Fill the file system of ``folder`` to the last byte; the filler's path."""
    filler = folder / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    try:
        for chunk in (1 << 16, 4096, 1):
            with contextlib.suppress(OSError):
                while os.write(fd, b"\0" * chunk):
                    pass
    finally:
        os.close(fd)
    with pytest.raises(OSError) as full:
        (folder / "probe").write_bytes(b"x" * 4096)
    assert full.value.errno == errno.ENOSPC
    return filler


def _arm_status(received, ns: str) -> list[DiagnosticStatus]:
    return [s for msg in list(received) for s in msg.status if s.name == f"{ns}/sim_arm"]


def test_a_disk_that_fills_up_refuses_commands_until_space_is_back(ros, node_processes, small_disk):
    ns = "/persist_full"
    state_file = small_disk / "arm.json"
    diagnostics = ros.collect(DiagnosticArray, DIAGNOSTICS_TOPIC)
    pair = start_pair(node_processes, ros, ns=ns, sim_args=("-p", f"state_file:={state_file}"))
    _status, result = Execution(ros, pair, "{1,4,7,9}").result()
    assert result.success, pair.logs()
    assert load_state(state_file, ARM)[0] == ARM.parse_state("{1,4,7,9}")
    saved = load_state(state_file, ARM)
    filler = _fill(small_disk)
    # the arm finds out before it moves: the goal is refused with the reason, nothing moved
    _status, refused = Execution(ros, pair, "home").result()
    assert not refused.success and "the arm cannot save its state: No space left on device" in refused.message, \
        (refused.message, pair.logs())
    assert pair.word() == saved[0] and load_state(state_file, ARM) == saved
    error = wait_until(lambda: [s for s in _arm_status(diagnostics, ns) if s.level == DiagnosticStatus.ERROR],
                       15, what="the arm's ERROR on /diagnostics")[-1]
    assert error.message == "cannot save the state (No space left on device): commands are refused"
    assert values(error)["state saved"] == "no: No space left on device"
    wait_until(lambda: "commands are refused with REJECTED_CANNOT_PERSIST" in pair.sim.output(), 15,
               what="the log line")
    # space comes back: the arm saves again by itself and accepts commands
    filler.unlink()
    wait_until(lambda: "commands are accepted" in pair.sim.output(), 15, what="the arm saving again")
    wait_until(lambda: any(values(s)["state saved"] == "yes" and s.level != DiagnosticStatus.ERROR
                           for s in _arm_status(diagnostics, ns)[-3:]), 15, what="the arm's ERROR gone")
    _status, result = Execution(ros, pair, "home").result()
    assert result.success, pair.logs()
    assert load_state(state_file, ARM)[0] == ARM.home
    # the disk fills again and the arm restarts: it resumes from the file it cannot write
    last = load_state(state_file, ARM)
    _fill(small_disk)
    pair.sim.stop()
    pair.states.clear()
    pair.sim = node_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={ns}", "-p", "links:=9",
                              "-p", f"state_file:={state_file}")
    wait_until(lambda: not pair.sim.alive() or f"(resumed from {state_file})" in pair.sim.output(), 20,
               what="the restarted arm")
    assert pair.sim.alive(), pair.sim.output()
    wait_until(lambda: pair.states and (pair.states[-1].word, pair.states[-1].last_command) == last, 10,
               what="the resumed state")


def test_an_arm_starts_from_a_read_only_disk_and_refuses_to_move(ros, node_processes, read_only):
    ns = "/persist_ro"
    source, where = read_only
    save_state(source / "arm.json", ARM, ARM.parse_state("{3}"), 41)
    state_file = where / "arm.json"
    with pytest.raises(OSError):
        (where / "probe").write_text("x")
    pair = start_pair(node_processes, ros, ns=ns, sim_args=("-p", f"state_file:={state_file}"))
    assert (pair.states[-1].word, pair.states[-1].last_command) == (ARM.parse_state("{3}"), 41)
    assert f"(resumed from {state_file})" in pair.sim.output()
    _status, refused = Execution(ros, pair, "home").result()
    assert not refused.success and "the arm cannot save its state: Read-only file system" in refused.message, \
        (refused.message, pair.logs())
    assert pair.word() == ARM.parse_state("{3}") and load_state(state_file, ARM) == (ARM.parse_state("{3}"), 41)


@pytest.mark.parametrize("kind", ["fifo", "directory"])
def test_a_state_file_that_is_not_a_regular_file_stops_the_arm_with_one_error_line(tmp_path, kind):
    path = tmp_path / "arm.json"
    if kind == "fifo":
        os.mkfifo(path)
    else:
        path.mkdir()
    done = subprocess.run([str(BIN_DIR / "sim_arm_node"), "--ros-args", "-p", "links:=9",
                           "-p", f"state_file:={path}"], capture_output=True, text=True, timeout=30)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1] == \
        f"error: parameter 'state_file': state file {path}: not a regular file"
    assert [line for line in done.stderr.splitlines() if "error" in line.lower()] == \
        [done.stderr.strip().splitlines()[-1]]
