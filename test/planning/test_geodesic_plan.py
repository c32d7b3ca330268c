"""The ``euclidean`` metric of the planner and of ``robot-pip-planner plan``."""
from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest
from test_geodesic import brute_force_length

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.base import Move
from robot_pip_planner.planning.planner import plan, plan_interval


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", "plan", *args],
                          capture_output=True, text=True, timeout=120)


def _random_states(arm, rng: np.random.Generator, count: int) -> list[str]:
    """Random legal states from random walks of single moves."""
    out = []
    for _ in range(count):
        word = arm.home
        for _ in range(int(rng.integers(0, 3 * arm.links))):
            moves = arm.moves_at(word)
            word = arm.apply(word, [moves[int(rng.integers(len(moves)))]])
        out.append(word)
    return out


def _check_schedule(arm, p) -> None:
    """The schedule is a physically valid plan: replayed with the arm's checks it
    reaches the goal, and the moves in progress together at any breakpoint span a cube."""
    e = p.euclidean
    assert e is not None and p.euclidean_length == e.length
    sched = p.to_json()["schedule"]
    assert all(set(s) == {"links", "from", "to", "start", "end"} for s in sched)
    assert all(0.0 <= s["start"] < s["end"] <= 1.0 for s in sched)
    assert [(s["start"], s["end"]) for s in sched] == sorted((s["start"], s["end"]) for s in sched)
    moves = [Move.from_json(s) for s in sched]
    assert Counter(moves) == Counter(m for step in p.steps for m in step)
    word = p.start
    for s in sorted(sched, key=lambda s: (s["end"], s["start"])):
        word = arm.apply(word, [Move.from_json(s)])
    assert word == p.goal
    for k in range(len(e.times)):
        running = [m for m, _f in e.in_progress(k)]
        if running:
            arm.apply(e.base_states[k], running)  # raises if not a cube
        assert e.vertices[k] == (not running)
    if e.moves:
        assert set(e.progress(0)) == {0.0} and set(e.progress(len(e.times) - 1)) == {1.0}
    assert e.base_states[0] == p.start and e.base_states[-1] == p.goal
    assert e.length <= e.normal_cube_length * (1 + 1e-12) <= e.fewest_moves_length * (1 + 1e-12)
    assert e.certified_gap <= 1e-9 * max(e.length, 1.0)


def test_euclidean_plan_keeps_the_normal_cube_path() -> None:
    arm = make_arm("strip", 9)
    p = plan(arm, "home", "{1,4,7,9}", "euclidean")
    q = plan(arm, "home", "{1,4,7,9}", "steps")
    assert p.steps == q.steps and p.states == q.states and p.num_steps == q.num_steps
    assert q.euclidean_length is None and q.euclidean is None
    assert p.euclidean_length == pytest.approx(13.156232045, rel=1e-9)
    assert p.euclidean.normal_cube_length == pytest.approx(3 + 3 * math.sqrt(2) + 3 * math.sqrt(3) + 1)
    assert p.euclidean.fewest_moves_length == 19.0
    _check_schedule(arm, p)


@pytest.mark.parametrize("name,links", [("quadrant", 4), ("strip", 6), ("quadrant", 9), ("strip", 14)])
def test_random_plans(name: str, links: int) -> None:
    arm = make_arm(name, links)
    rng = np.random.default_rng(links)
    states = _random_states(arm, rng, 8)
    for a, b in itertools.pairwise(states):
        _check_schedule(arm, plan(arm, a, b, "euclidean"))


def test_small_plans_match_brute_force() -> None:
    arm = make_arm("quadrant", 3)
    rng = np.random.default_rng(3)
    checked = 0
    for a, b in zip(*(_random_states(arm, rng, 40) for _ in range(2)), strict=True):
        _, _, iv = plan_interval(arm, a, b)
        if not 2 <= len(iv) <= 5:
            continue
        p = plan(arm, a, b, "euclidean")
        assert p.euclidean_length == pytest.approx(brute_force_length(len(iv), iv.positional_covers()), rel=1e-7)
        checked += 1
        if checked == 6:
            break
    assert checked >= 3


def test_start_equals_goal() -> None:
    arm = make_arm("strip", 5)
    p = plan(arm, "home", "home", "euclidean")
    assert p.euclidean_length == 0.0
    assert p.to_json()["schedule"] == []
    assert p.euclidean.base_states == ("EEEEE",)


def test_cli_json_adds_exactly_schedule() -> None:
    args = ["--arm", "quadrant", "--links", "5", "--goal", "{2,3,5}", "--json"]
    e = _cli(*args, "--metric", "euclidean")
    s = _cli(*args, "--metric", "steps")
    assert e.returncode == 0 and s.returncode == 0, e.stderr + s.stderr
    ej, sj = json.loads(e.stdout), json.loads(s.stdout)
    assert set(ej) - set(sj) == {"schedule"} and set(sj) <= set(ej)
    assert ej["steps"] == sj["steps"] and ej["states"] == sj["states"]
    assert sj["euclidean_length"] is None
    assert isinstance(ej["euclidean_length"], float) and ej["euclidean_length"] > 0
    assert len(ej["schedule"]) == ej["num_moves"]
    assert all(list(m) == ["links", "from", "to", "start", "end"] for m in ej["schedule"])


def test_cli_text_reports_the_three_lengths() -> None:
    out = _cli("--goal", "{1,4,7,9}", "--metric", "euclidean")
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "Euclidean length: geodesic 13.156232" in text
    assert "normal cube path 13.4387931" in text
    assert "fewest-moves path 19 " in text
