"""Abrams--Ghrist shortening reaches the normal cube path from random walks."""
from __future__ import annotations

import json
import random

import pytest

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.errors import IllegalMoveError
from robot_pip_planner.models.base import Move
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.systems.system_model import SystemModel
from robot_pip_planner.systems import hexagonal_robot, repellent_particles, shorten
from robot_pip_planner.systems.shorten import complex_loop_rewrites_to_nothing


def random_walk(arm, start: str, length: int, rng: random.Random) -> list[list]:
    w, steps = start, []
    for _ in range(length):
        m = rng.choice(arm.moves_at(w))
        steps.append([m])
        w = arm.advance(w, [m])
    return steps


ARMS = [
    pytest.param(lambda: make_arm("quadrant", 6), id="quadrant6"),
    pytest.param(lambda: make_arm("strip", 9), id="strip9"),
    pytest.param(lambda: make_arm("tunnel", 8, 2), id="tunnel8w2"),
    pytest.param(lambda: make_arm("tunnel", 9, 3), id="tunnel9w3"),
    pytest.param(lambda: SystemModel(hexagonal_robot()), id="hexagonal"),
    pytest.param(lambda: SystemModel(repellent_particles(7)), id="repellent7"),
]


@pytest.mark.parametrize("build", ARMS)
def test_shorten_reaches_normal_cube_path(build):
    arm = build()
    rng = random.Random(7)
    for trial in range(12):
        start = arm.home if trial % 3 == 0 else random_walk_end(arm, rng)
        walk = random_walk(arm, start, rng.randint(0, 60), rng)
        r = shorten(arm, start, walk)
        best = plan(arm, start, r.goal, "steps")
        assert r.num_steps == best.num_steps and r.num_moves == best.num_moves
        assert r.input_moves == len(walk)
        w = r.start
        for step, nxt in zip(r.steps, r.states[1:]):
            w = arm.apply(w, list(step))  # every step is a real cube
            assert w == nxt


def random_walk_end(arm, rng) -> str:
    w = arm.home
    for step in random_walk(arm, w, 30, rng):
        w = arm.advance(w, step)
    return w


def test_shorten_rejects_illegal_path():
    arm = make_arm("strip", 5)
    with pytest.raises(IllegalMoveError, match="step 3 of the input path: move 'links 4,5 EN->NE' expects EN"):
        shorten(arm, "home", [[Move((5,), "E", "N")], [Move((4, 5), "EN", "NE")], [Move((4, 5), "EN", "NE")]])


def test_loop_test_on_complex():
    from robot_pip_planner.systems import explore, snake

    X = explore(snake(1, 1, 1))
    around = []
    v = 0
    prev = None
    for _ in range(4):  # walk once around the empty square
        nbrs, gens = X.neighbors(v)
        k = next(k for k in range(len(nbrs)) if int(nbrs[k]) != prev)
        around.append(int(gens[k]))
        prev, v = v, int(nbrs[k])
    assert v == 0 and not complex_loop_rewrites_to_nothing(X, around)
    assert complex_loop_rewrites_to_nothing(X, around[:1] + around[:1])


def test_plan_json_round_trip_as_moves_file():
    from robot_pip_planner.cli.cmd_shorten import read_moves

    arm = make_arm("tunnel", 6, 2)
    p = plan(arm, "home", "NENESE", "moves")
    steps, start = read_moves(json.dumps(p.to_json()))
    assert start == "EEEEEE" and len(steps) == p.num_moves
    r = shorten(arm, start, steps)
    assert r.num_steps == plan(arm, "home", "NENESE", "steps").num_steps
