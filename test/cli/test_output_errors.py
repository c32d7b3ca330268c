"""Output that cannot be written: every command, in text and JSON, as a real process whose
stdout is ``/dev/full``, a pipe nobody reads (its reading end closed before the command
starts), closed, or opened read-only.

A full disk, a closed or a read-only stdout end in exactly one ``error:`` line on stderr
and exit status 2 - no traceback, and nothing from Python's own flush of stdout at exit
(``Exception ignored ...``); a closed pipe ends quietly with status 141.  The errors
come at the final flush of a small output and in the middle of a large streamed one.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from bag_support import write_bag

from robot_pip_planner.cli import EXIT_BROKEN_PIPE, EXIT_USAGE, main

FULL = "error: cannot write to standard output: No space left on device\n"
CLOSED = "error: cannot write to standard output: it is closed\n"
READ_ONLY = "error: cannot write to standard output: Bad file descriptor\n"


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    """The files the commands read: a poset, a moves file, a bag."""
    folder = tmp_path_factory.mktemp("inputs")
    (folder / "poset.json").write_text(json.dumps({"elements": ["a", "b", "c"], "covers": [["a", "c"]]}))
    (folder / "moves.json").write_text(json.dumps([[{"links": [5], "from": "E", "to": "N"}],
                                                   [{"links": [4, 5], "from": "EN", "to": "NE"}]]))
    write_bag(folder / "bag", "mcap")
    return folder


#: Every command that answers without ROS, each with its options (``{in}``: the inputs'
#: folder); the ones with a JSON mode are run both ways.
COMMANDS = {
    "plan": (["plan", "--arm", "strip", "--links", "5", "--goal", "{2,5}"], True),
    "pip": (["pip", "--arm", "strip", "--links", "5", "--root", "{2}"], True),
    "complex": (["complex", "--arm", "strip", "--links", "5"], True),
    "complex --count": (["complex", "--count", "--arm", "quadrant", "--links", "12"], True),
    "geodesic": (["geodesic", "--poset", "{in}/poset.json"], True),
    "shorten": (["shorten", "--arm", "strip", "--links", "5", "--moves", "{in}/moves.json"], True),
    "urdf": (["urdf", "--links", "3"], False),
    "bag info": (["bag", "info", "{in}/bag"], True),
    "help": (["plan", "--help"], False),
}
RUNS = [(name, json_mode) for name, (_argv, has_json) in COMMANDS.items()
        for json_mode in ((False, True) if has_json else (False,))]

#: A command whose output is streamed: a fewest-moves plan of QR_300 (45 150 moves, some
#: megabytes of text or JSON), failing long before its end.
STREAMED = ["plan", "--arm", "quadrant", "--links", "300", "--goal", "{" + ",".join(map(str, range(1, 301))) + "}",
            "--metric", "moves"]


def _argv(name: str, json_mode: bool, folder: Path) -> list[str]:
    argv = [a.replace("{in}", str(folder)) for a in COMMANDS[name][0]]
    return argv + ["--json"] if json_mode else argv


def _run(argv: list[str], stdout: object) -> subprocess.CompletedProcess:
    """The command line in a real process with ``stdout`` (a file object or descriptor)."""
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", *argv], stdout=stdout,
                          stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True, timeout=120)


def _into_closed_pipe(argv: list[str]) -> subprocess.CompletedProcess:
    read, write = os.pipe()
    os.close(read)  # nobody will ever read: every write fails with EPIPE
    try:
        return _run(argv, write)
    finally:
        os.close(write)


def _into_dev_full(argv: list[str]) -> subprocess.CompletedProcess:
    with open("/dev/full", "w") as full:
        return _run(argv, full)


def test_the_commands_answer_normally(inputs):
    """(What the runs below spoil: every one of them writes output.)"""
    for name, json_mode in RUNS:
        done = _run(_argv(name, json_mode, inputs), subprocess.PIPE)
        assert done.returncode == 0 and done.stdout and not done.stderr, (name, json_mode, done.stderr)


@pytest.mark.parametrize(("name", "json_mode"), RUNS)
def test_a_full_disk_is_one_error_line(inputs, name, json_mode):
    done = _into_dev_full(_argv(name, json_mode, inputs))
    assert (done.returncode, done.stderr) == (EXIT_USAGE, FULL)


@pytest.mark.parametrize(("name", "json_mode"), RUNS)
def test_a_closed_pipe_ends_quietly(inputs, name, json_mode):
    done = _into_closed_pipe(_argv(name, json_mode, inputs))
    assert (done.returncode, done.stderr) == (EXIT_BROKEN_PIPE, "")


@pytest.mark.parametrize("json_mode", [False, True])
def test_errors_in_the_middle_of_a_streamed_output(json_mode):
    argv = STREAMED + ["--json"] * json_mode
    full = _into_dev_full(argv)
    assert (full.returncode, full.stderr) == (EXIT_USAGE, FULL)
    pipe = _into_closed_pipe(argv)
    assert (pipe.returncode, pipe.stderr) == (EXIT_BROKEN_PIPE, "")


@pytest.mark.parametrize("name", ["plan", "bag info", "urdf", "help"])
def test_a_closed_or_read_only_stdout_is_one_error_line(inputs, name):
    argv = [sys.executable, "-m", "robot_pip_planner", *_argv(name, False, inputs)]
    closed = subprocess.run(["bash", "-c", 'exec "$@" >&-', "bash", *argv], capture_output=True, text=True,
                            stdin=subprocess.DEVNULL, timeout=120)
    assert (closed.returncode, closed.stderr) == (EXIT_USAGE, CLOSED)
    with open(os.devnull, "rb") as read_only:
        done = _run(_argv(name, False, inputs), read_only)
    assert (done.returncode, done.stderr) == (EXIT_USAGE, READ_ONLY)


def test_stderr_full_too_still_fails(inputs):
    """With nowhere to say it, the exit status alone tells (and nothing else is printed
    or raised at exit)."""
    with open("/dev/full", "w") as full:
        done = subprocess.run([sys.executable, "-m", "robot_pip_planner", *_argv("plan", False, inputs)],
                              stdout=full, stderr=full, stdin=subprocess.DEVNULL, timeout=120)
    assert done.returncode == EXIT_USAGE


def test_main_in_process_restores_stdout(capsys):
    """Called as a function, :func:`main` hands ``sys.stdout`` back as it found it."""
    before = sys.stdout
    assert main(["urdf", "--links", "2"]) == 0
    assert sys.stdout is before
    assert capsys.readouterr().out.startswith("<?xml")
