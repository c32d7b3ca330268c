"""The command-line interface, run as a real process."""
from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from robot_pip_planner.models.arms import MAX_LINKS, make_arm
from robot_pip_planner.planning.planner import plan

PLAN_KEYS = {
    "arm", "links", "width", "metric", "start", "goal", "num_moves", "num_steps", "duration",
    "euclidean_length", "optimal_move_sequences", "steps", "states",
}


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("metric", ["moves", "steps", "time"])
def test_plan_json_keys_types_and_values(metric):
    r = cli("plan", "--arm", "strip", "--links", "9", "--start", "home", "--goal", "{1,4,7,9}",
            "--metric", metric, "--move-duration", "0.25", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == PLAN_KEYS
    assert out["arm"] == "strip" and out["links"] == 9 and out["width"] == 1 and out["metric"] == metric
    assert out["start"] == "EEEEEEEEE" and out["goal"] == "NEESEENES"
    assert isinstance(out["num_moves"], int) and isinstance(out["num_steps"], int)
    assert isinstance(out["duration"], float) and out["euclidean_length"] is None
    assert isinstance(out["optimal_move_sequences"], int)
    assert len(out["states"]) == len(out["steps"]) + 1 and out["states"][-1] == out["goal"]
    for step in out["steps"]:
        for m in step:
            assert set(m) == {"links", "from", "to"} and all(isinstance(i, int) for i in m["links"])
    core = plan(make_arm("strip", 9), "home", "{1,4,7,9}", metric, move_duration=0.25)
    assert out == core.to_json()
    if metric == "moves":
        assert all(len(s) == 1 for s in out["steps"]) and out["duration"] == 0.25 * out["num_moves"]
    else:
        assert len(out["steps"]) == out["num_steps"] and out["duration"] == 0.25 * out["num_steps"]


def test_plan_text_output():
    r = cli("plan", "--arm", "quadrant", "--links", "9", "--start", "{3,5,6,8}", "--goal", "home")
    assert r.returncode == 0, r.stderr
    assert "quadrant arm, 9 links" in r.stdout and "start EENENNENE  ->  goal EEEEEEEEE" in r.stdout
    assert "18 moves" in r.stdout


def test_pip_json_dot_and_reroot():
    r = cli("pip", "--arm", "strip", "--links", "5", "--json")
    out = json.loads(r.stdout)
    assert len(out["elements"]) == 9 and out["inconsistent_pairs"] == [] and out["root"] == "EEEEE"
    assert out["elements"][0]["move"] == {"links": [5], "from": "E", "to": "N"}
    r = cli("pip", "--arm", "strip", "--links", "5", "--root", "{3}", "--json")
    out = json.loads(r.stdout)
    assert out["root"] == "EENEE" and out["inconsistent_pairs"]
    assert all(e["undo"] == (e["id"] in {0, 1, 2}) for e in out["elements"])
    assert out["elements"][0]["move"] == {"links": [5], "from": "N", "to": "E"}
    r = cli("pip", "--arm", "quadrant", "--links", "3", "--dot")
    assert r.stdout.startswith("digraph PIP {")
    assert len(re.findall(r"^  \d+ -> \d+;$", r.stdout, re.M)) == 6  # QP_3: 6 covers, solid
    r = cli("pip", "--arm", "strip", "--links", "4", "--root", "{2}", "--dot")
    assert len(re.findall(r"style=dotted", r.stdout)) == 2
    r = cli("pip", "--arm", "quadrant", "--links", "3")
    assert "6 elements, 6 covers, 0 minimal inconsistent pairs" in r.stdout


def test_complex_json():
    r = cli("complex", "--arm", "quadrant", "--links", "5", "--json")
    out = json.loads(r.stdout)
    assert out["f_vector"] == [32, 48, 18, 1] and out["euler_characteristic"] == 1
    assert out["pip_size"] == 15 and out["states"] == 32


@pytest.mark.parametrize(
    "args, message",
    [
        (["plan", "--arm", "hexapod", "--goal", "home"],
         "unknown arm 'hexapod' (choose from: quadrant, strip, tunnel, snake)"),
        (["complex", "--arm", "hexapod"], "unknown arm 'hexapod' (choose from: quadrant, strip, tunnel, snake)"),
        (["plan", "--goal", "home", "--metric", "fast"], "unknown metric 'fast' (choose from: moves, steps, time"),
        (["plan", "--links", "5", "--goal", "EEE"], "has 3 links; this strip arm has 5"),
        (["plan", "--links", "5", "--goal", "EEXEE"], "'X' at link 3 is not a direction of the strip arm"),
        (["plan", "--arm", "quadrant", "--links", "5", "--goal", "EESEE"], "'S' at link 3 is not a direction of the quadrant arm"),
        (["plan", "--links", "5", "--goal", "ENNEE"], "link 3 leaves the grid"),
        (["plan", "--links", "5", "--goal", "EENSE"], "would fold back onto itself"),
        (["plan", "--links", "0", "--goal", "home"], f"links must be between 1 and {MAX_LINKS}, got 0"),
        (["plan", "--links", str(MAX_LINKS + 1), "--goal", "home"], f"between 1 and {MAX_LINKS}"),
        (["plan", "--links", "5", "--goal", "{7}"], "position 7 is outside 1..5"),
        (["plan", "--links", "5", "--goal", "home", "--move-duration", "-1"], "positive number of seconds"),
        (["plan", "--links", "five", "--goal", "home"], "invalid int value: 'five'"),
        (["plan", "--links", "5"], "the following arguments are required: --goal"),
        (["pip", "--links", "5", "--root", "NSEEE"], "fold back"),
        (["complex", "--arm", "quadrant", "--links", "12", "--max-states", "100"], "more than 100 vertices"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, message):
    r = cli(*args)
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], r.stderr
    assert "Traceback" not in r.stderr


def test_every_arm_the_error_lists_is_accepted():
    """The unknown-arm message names exactly the arms the CLI takes (the snake too)."""
    r = cli("complex", "--arm", "hexapod")
    listed = re.search(r"choose from: ([^)]*)\)", r.stderr).group(1).split(", ")
    for arm in listed:
        ok = cli("complex", "--arm", arm, "--links", "3")
        assert ok.returncode == 0 and "states" in ok.stdout, (arm, ok.stderr)


def test_help_gives_the_tunnel_width_default():
    from robot_pip_planner.models.tunnel import TunnelArm

    r = cli("plan", "--help")
    assert "required;" not in r.stdout
    assert f"tunnel: default {TunnelArm.from_options(3, None).width}" in " ".join(r.stdout.split())
