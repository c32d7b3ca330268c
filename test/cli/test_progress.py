"""Long commands show a progress line on a terminal and nothing elsewhere: the command
line run with its stderr on a pseudo-terminal, on a pipe, and with ``--quiet``."""
from __future__ import annotations

import io
import re

from progress_support import run_off_terminal, run_on_terminal

from robot_pip_planner.cli.progress import PROGRESS_INTERVAL, Progress

COMPLEX = ("complex", "--arm", "strip", "--links", "9")
#: A plan of 4 steps, drawn as an animation of 41 frames.
PLAN = ("plan", "--arm", "strip", "--links", "5", "--goal", "{2,5}")


def test_complex_shows_progress_on_a_terminal():
    tty = run_on_terminal(*COMPLEX)
    plain = run_off_terminal(*COMPLEX)
    assert tty.returncode == plain.returncode == 0
    assert tty.stdout == plain.stdout  # the output itself does not change
    text = tty.terminal.decode()
    assert re.search(r"\rcomplex: \d+ states", text), text
    assert "\rcomplex: 89 states; CAT(0) tests" in text
    assert "\n" not in text  # carriage returns only: one line, overwritten
    assert re.fullmatch(r"(\r[^\r]*)*\r +\r", text), text  # and blanked at the end


def test_complex_is_silent_off_a_terminal_and_with_quiet():
    plain = run_off_terminal(*COMPLEX)
    assert plain.returncode == 0 and plain.stderr == ""
    quiet = run_on_terminal(*COMPLEX, "--quiet")
    assert quiet.returncode == 0 and quiet.terminal == b""
    assert quiet.stdout == plain.stdout


def test_render_counts_the_frames_on_a_terminal(tmp_path):
    tty = run_on_terminal(*PLAN, "--render", "a.gif", cwd=tmp_path)
    assert tty.returncode == 0 and (tmp_path / "a.gif").stat().st_size > 0
    text = tty.terminal.decode()
    assert "\rrender: drawing a.gif" in text
    frames = [(int(a), int(b)) for a, b in re.findall(r"\rrender: (\d+)/(\d+) frames", text)]
    assert frames and all(0 < a <= b for a, b in frames), text
    assert len({b for _, b in frames}) == 1 and frames == sorted(frames)
    assert text.endswith("wrote a.gif\r\n")  # the terminal's newline is \r\n


def test_render_is_silent_off_a_terminal_and_with_quiet(tmp_path):
    plain = run_off_terminal(*PLAN, "--render", str(tmp_path / "b.gif"))
    assert plain.returncode == 0 and plain.stderr == f"wrote {tmp_path / 'b.gif'}\n"
    quiet = run_on_terminal(*PLAN, "--render", str(tmp_path / "c.png"), "-q")
    assert quiet.returncode == 0 and quiet.terminal == f"wrote {tmp_path / 'c.png'}\r\n".encode()


def test_updates_are_throttled_and_forced():
    p = Progress("x", stream=io.StringIO(), force=True, interval=3600.0)
    p.show("one")
    p.show("two")  # within the interval: not shown
    p.show("three", now=True)
    assert p.stream.getvalue() == "\rx: one\rx: three"
    assert PROGRESS_INTERVAL > 0


def test_a_line_of_output_does_not_mix_with_the_status_line(capsys):
    stream = io.StringIO()
    p = Progress("replay", stream=stream, force=True, interval=0.0)
    p.count(1, 4, "commands sent")
    p.line("command 1/4: accepted")
    assert capsys.readouterr().out == "command 1/4: accepted\n"
    shown = "replay: 1/4 commands sent (25%)"
    assert stream.getvalue() == f"\r{shown}\r{' ' * len(shown)}\r\r{shown}"


def test_long_text_is_cut_to_the_terminal(monkeypatch):
    monkeypatch.setenv("COLUMNS", "20")
    p = Progress("x", stream=io.StringIO(), force=True)
    p.show("y" * 100)
    assert p.stream.getvalue() == "\rx: " + "y" * 16
