"""``plan`` streams its output: the README's examples byte for byte, ``--no-states``,
and a start-up that loads only what the command needs."""
from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def _readme_plan_examples() -> list[tuple[str, str]]:
    """``(command, output)`` of every complete ``robot-pip-planner plan`` example in
    the README's console blocks (those without an elided ``...`` line, a redirection or
    a pipe: ``test_readme`` runs those in their blocks)."""
    out = []
    for block in re.findall(r"```console\n(.*?)```", README.read_text(), flags=re.S):
        for chunk in re.split(r"^(?=\$ )", block, flags=re.M):
            command, _, output = chunk.partition("\n")
            if command.startswith("$ robot-pip-planner plan ") and "..." not in output.splitlines() and not {">", "|"} & set(command) \
                    and not output.startswith("error:"):
                out.append((command[2:], output))
    return out


def _run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", *args], capture_output=True, timeout=300)


EXAMPLES = _readme_plan_examples()


def test_the_readme_has_plan_examples():
    assert len(EXAMPLES) >= 2 and any("--json" in c for c, _ in EXAMPLES)


@pytest.mark.parametrize("command,output", EXAMPLES, ids=[c for c, _ in EXAMPLES])
def test_readme_plan_examples_byte_for_byte(command, output):
    r = _run(shlex.split(command)[1:])
    assert r.returncode == 0, r.stderr
    assert r.stdout == output.encode()


def test_no_states_leaves_out_the_states():
    args = ["plan", "--arm", "tunnel", "--width", "3", "--links", "14", "--start", "EENNESENNEESSS",
            "--goal", "EEENESEEENENNE", "--metric", "moves"]
    full = json.loads(_run(args + ["--json"]).stdout)
    short = json.loads(_run(args + ["--json", "--no-states"]).stdout)
    assert "states" in full and short == {k: v for k, v in full.items() if k != "states"}
    text = _run(args).stdout.decode().splitlines()
    brief = _run(args + ["--no-states"]).stdout.decode().splitlines()
    assert len(text) == len(brief) == 4 + full["num_moves"] and text[:3] == brief[:3]
    for k, (line, short_line) in enumerate(zip(text[3:], brief[3:], strict=True)):
        assert line.split() == [str(k), full["states"][k], *short_line.split()[1:]]


def test_plan_with_the_steps_metric_loads_no_scipy_matplotlib_or_rclpy():
    probe = (
        "import sys, io, contextlib\n"
        "from robot_pip_planner.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
        "    code = main(['plan', '--arm', 'quadrant', '--links', '9', '--goal', 'NNNENNNEN', '--metric', 'steps'])\n"
        "assert code == 0 and '9 links' in out.getvalue()\n"
        "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))\n"
    )
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    loaded = set(r.stdout.split())
    assert "robot_pip_planner" in loaded and "numpy" in loaded
    assert not loaded & {"scipy", "matplotlib", "rclpy", "networkx", "yaml"}, loaded & {"scipy", "matplotlib"}
