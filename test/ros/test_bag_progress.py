"""``bag record`` and ``bag replay`` keep a progress line on a terminal (stderr on a
pseudo-terminal), and none on a pipe or with ``--quiet``."""
from __future__ import annotations

import re

from bag_support import write_bag
from progress_support import run_off_terminal, run_on_terminal

RECORD = ("--duration", "0.5", "--topics", "/progress/arm/state")


def test_record_counts_messages_on_a_terminal(tmp_path):
    tty = run_on_terminal("bag", "record", str(tmp_path / "a"), *RECORD)
    assert tty.returncode == 0 and "bag: recorded 0 messages" in tty.stdout, tty
    text = tty.terminal.decode()
    assert re.search(r"\rbag: 0 messages recorded in \d+ s", text), text
    assert "\n" not in text and text.endswith("\r")  # one line, blanked at the end


def test_record_is_silent_off_a_terminal_and_with_quiet(tmp_path):
    plain = run_off_terminal("bag", "record", str(tmp_path / "b"), *RECORD)
    assert plain.returncode == 0 and plain.stderr == "", plain.stderr
    quiet = run_on_terminal("bag", "record", str(tmp_path / "c"), *RECORD, "--quiet")
    assert quiet.returncode == 0 and quiet.terminal == b""


def test_replay_counts_commands_on_a_terminal(tmp_path):
    bag = tmp_path / "bag"
    write_bag(bag, "mcap")  # three commands of a strip arm with 3 links
    args = ("bag", "replay", str(bag), "--namespace", "/progress_replay", "--arm-wait", "0.5",
            "--rate", "10")
    tty = run_on_terminal(*args)
    assert tty.returncode == 0 and "3 accepted, 0 rejected" in tty.stdout, tty
    text = tty.terminal.decode()
    sent = re.findall(r"\rreplay: (\d)/3 commands sent", text)
    # each count shown (and shown again under each line of output), in order
    assert sorted(set(sent)) == ["0", "1", "2", "3"] and sent == sorted(sent), text
    assert "\n" not in text and text.endswith("\r")
    # the lines of the replay are on stdout, whole, as without a terminal
    plain = run_off_terminal(*args, "--namespace", "/progress_replay2")
    assert plain.returncode == 0 and plain.stderr == ""
    lines = [re.sub(r"\d+\.\d+ s", "<t> s", x).replace("_replay2", "_replay")
             for x in plain.stdout.splitlines()]
    assert lines == [re.sub(r"\d+\.\d+ s", "<t> s", x) for x in tty.stdout.splitlines()]
