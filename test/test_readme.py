"""The README's ``console`` examples are what the program prints.

Every ``console`` block of README.md is a sequence of ``$ command`` lines, each followed
by the output it shows.  A block whose commands are all deterministic (prefixes in
:data:`RUN`) is run command by command with ``bash`` in a fresh temporary directory (the
package's folder linked into it, so the README's relative paths resolve), stderr merged
into stdout, and compared with the README: lines right-stripped, a line ``...`` in the
README standing for any number of omitted lines, and only process ids, wall-clock times
and message counts normalized (:func:`normalize`).  Blocks with a command in
:data:`SKIPPED` are skipped with its reason; a command of neither kind fails the test, so
a new example is either checked or explicitly skipped.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

#: Commands whose output depends only on their arguments and the files of the block.
RUN = ("robot-pip-planner ", "echo ", "grep ")

#: Commands that are not run, and why.
SKIPPED = {
    "bash tools/demo.sh": "starts node processes; pids, timings",
    "robot-pip-planner demo": "starts node processes; pids, timings",
    "robot-pip-planner bag info session_bag": "needs the bag a demo recorded",
    "robot-pip-planner bag replay": "needs a recorded bag and a live arm",
    "robot-pip-planner bag record": "records running nodes until Ctrl-C",
    "sim_arm_node": "a node running in the background",
}

#: Seconds one command may take.
COMMAND_TIMEOUT = 120

_NORMALIZE = [
    (re.compile(r"\b(pip_demo|pid)_\d+"), r"\1_<pid>"),
    (re.compile(r"\b\d+(\.\d+)? s (taken|ago)\b"), r"<t> s \2"),
    (re.compile(r"\b(over|in) \d+\.\d+ s\b"), r"\1 <t> s"),
    (re.compile(r"\b\d+ messages\b"), "<n> messages"),
]


def normalize(text: str) -> str:
    """``text`` with pids, wall-clock times and message counts replaced, lines right-stripped.

    >>> normalize("nodes /pip_demo_32297/sim_arm; recorded 93 messages in 6.7 s  ")
    'nodes /pip_demo_<pid>/sim_arm; recorded <n> messages in <t> s'
    """
    for pattern, repl in _NORMALIZE:
        text = pattern.sub(repl, text)
    return "\n".join(line.rstrip() for line in text.splitlines())


def matches(expected: str, actual: str) -> bool:
    """Whether ``actual`` is ``expected`` with each ``...`` line standing for any lines.

    >>> matches("a\\n...\\nd", "a\\nb\\nc\\nd"), matches("a\\n...", "a"), matches("a", "b")
    (True, True, False)
    """
    parts = [r"(?:[^\n]*\n)*?" if line == "..." else re.escape(line) + r"\n"
             for line in expected.splitlines()]
    return re.fullmatch("".join(parts), actual + "\n" if actual else "") is not None


def console_blocks(text: str) -> list[tuple[int, list[tuple[str, str]]]]:
    """(line number, [(command, expected output), ...]) of each ``console`` block.

    >>> console_blocks("x\\n```console\\n$ echo hi\\nhi\\n```\\n")
    [(2, [('echo hi', 'hi')])]
    """
    blocks = []
    for m in re.finditer(r"^```console\n(.*?)^```$", text, re.S | re.M):
        start = text.count("\n", 0, m.start()) + 1
        steps: list[tuple[str, list[str]]] = []
        for line in m.group(1).splitlines():
            if line.startswith("$ "):
                steps.append((line[2:], []))
            elif steps:
                steps[-1][1].append(line)
            elif line.strip():
                raise AssertionError(f"README.md:{start}: output before the first command: {line!r}")
        blocks.append((start, [(cmd, "\n".join(out)) for cmd, out in steps]))
    return blocks


def _command(cmd: str) -> str:
    """The command without a trailing ``# comment`` or ``&``."""
    return re.sub(r"\s+#\s.*$", "", cmd).rstrip(" &")


def skip_reason(commands: list[str]) -> str | None:
    """Why a block is not run (its first skipped command), or ``None``."""
    for cmd in commands:
        for prefix, reason in SKIPPED.items():
            if cmd.startswith(prefix):
                return f"{prefix}: {reason}"
        assert cmd.startswith(RUN), f"a README command neither run nor skipped: {cmd!r}"
    return None


BLOCKS = console_blocks(README.read_text())


def test_the_readme_has_console_examples():
    assert len(BLOCKS) >= 10
    assert sum(skip_reason([c for c, _ in steps]) is None for _, steps in BLOCKS) >= 8


@pytest.mark.parametrize("steps", [steps for _, steps in BLOCKS],
                         ids=[f"README.md:{line}" for line, _ in BLOCKS])
def test_console_block(steps, tmp_path):
    why = skip_reason([c for c, _ in steps])
    if why:
        pytest.skip(why)
    (tmp_path / "robot_pip_planner").symlink_to(ROOT / "robot_pip_planner")
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
               COLUMNS="80", LC_ALL="C.UTF-8")
    for cmd, expected in steps:
        r = subprocess.run(["bash", "-c", _command(cmd)], cwd=tmp_path, env=env, text=True,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           stdin=subprocess.DEVNULL, timeout=COMMAND_TIMEOUT)
        actual = normalize(r.stdout)
        assert matches(normalize(expected), actual), (
            f"$ {cmd}\n--- README ---\n{expected}\n--- program ---\n{r.stdout}")
