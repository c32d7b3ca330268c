"""The CLI for systems: complex, plan/pip with --system and the tunnel, shorten."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest


def cli(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", *args], capture_output=True, text=True,
                          input=stdin, timeout=120)


KEYS = {"f_vector", "euler_characteristic", "cat0", "witness", "pip_size", "states"}


def test_complex_tunnel_json():
    out = json.loads(cli("complex", "--arm", "tunnel", "--links", "6", "--width", "2", "--json").stdout)
    assert set(out) >= KEYS
    assert out["cat0"] is True and out["witness"] is None and out["euler_characteristic"] == 1
    assert out["pip_size"] == 24 and out["states"] == 53 and out["width"] == 2


def test_complex_quadrant_is_the_real_state_complex():
    out = json.loads(cli("complex", "--arm", "quadrant", "--links", "5", "--json").stdout)
    assert out["f_vector"] == [32, 48, 18, 1] and out["pip_size"] == 15 and out["cat0"] is True


def test_complex_snake_not_cat0():
    r = cli("complex", "--arm", "snake", "--links", "1", "--width", "3", "--columns", "5", "--json")
    out = json.loads(r.stdout)
    assert out["cat0"] is False and "not filled by squares" in out["witness"] and out["pip_size"] is None
    assert out["f_vector"] == [38, 60]
    r = cli("complex", "--arm", "snake", "--links", "1", "--width", "1")
    assert "CAT(0): no --" in r.stdout


def test_complex_system_file(tmp_path):
    out = json.loads(cli("complex", "--system", "hexagonal_robot", "--json").stdout)
    assert out["cat0"] is True and out["system"].startswith("hexagonal") and out["states"] == 13
    f = tmp_path / "bad.yaml"
    f.write_text("name: [x\n")
    r = cli("complex", "--system", str(f))
    assert r.returncode == 2 and r.stderr.startswith("error: ") and "not valid YAML" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_plan_and_pip_on_tunnel_and_system():
    out = json.loads(cli("plan", "--arm", "tunnel", "--links", "6", "--width", "2", "--goal", "NENESE",
                         "--json").stdout)
    assert out["num_steps"] == 7 and out["width"] == 2 and out["states"][-1] == "NENESE"
    out = json.loads(cli("pip", "--arm", "tunnel", "--links", "5", "--width", "3", "--json").stdout)
    assert len(out["elements"]) == 20 and out["inconsistent_pairs"]
    goal = "000000110000011100000000"
    out = json.loads(cli("plan", "--system", "hexagonal_robot", "--goal", goal, "--json").stdout)
    assert out["states"][-1] == goal and all("generator" in m for s in out["steps"] for m in s)
    r = cli("plan", "--arm", "snake", "--links", "1", "--width", "1", "--goal", "home")
    assert r.returncode == 2 and "is not CAT(0), so it has no PIP" in r.stderr


def test_shorten_cli(tmp_path):
    p = cli("plan", "--arm", "tunnel", "--links", "6", "--width", "2", "--goal", "NENESE", "--metric", "moves",
            "--json")
    f = tmp_path / "plan.json"
    f.write_text(p.stdout)
    out = json.loads(cli("shorten", "--arm", "tunnel", "--links", "6", "--width", "2", "--moves", str(f),
                         "--json").stdout)
    assert out["input_steps"] == 12 and out["num_steps"] == 7 and out["goal"] == "NENESE"
    steps = json.loads(p.stdout)["steps"]
    flat = [m for s in steps for m in s]
    r = cli("shorten", "--arm", "tunnel", "--links", "6", "--width", "2", "--moves", "-", stdin=json.dumps(flat))
    assert "12 moves in 12 steps -> 12 moves in 7 steps" in r.stdout


@pytest.mark.parametrize("args, message", [
    (["shorten", "--arm", "strip", "--links", "5", "--moves", "-"], "not valid JSON"),
    (["shorten", "--arm", "strip", "--links", "5", "--moves", "/nonexistent.json"], "moves file '/nonexistent.json' does not exist"),
    (["complex", "--arm", "tunnel", "--links", "5", "--width", "0"], "width must be an integer in 1..64"),
    (["complex", "--arm", "tunnel", "--links", "14", "--width", "3", "--max-states", "500"],
     "more than 500 vertices"),
])
def test_cli_errors_one_line(args, message):
    r = cli(*args, stdin="[oops")
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], r.stderr
