"""Plans held as arrays: the lazy views, single states, streamed JSON, the array
interval against the element-by-element construction."""
from __future__ import annotations

import json
import random

import numpy as np
import pytest

from oracles.reference import reference_arm
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.systems.system_model import SystemModel
from robot_pip_planner.planning import course as course_module
from robot_pip_planner.planning.planner import METRICS, plan
from robot_pip_planner.poset import intervals
from robot_pip_planner.systems.library import repellent_particles

ARMS = [("quadrant", 12, None), ("strip", 15, None), ("tunnel", 12, 2), ("tunnel", 11, 3), ("tunnel", 9, 1)]


def _pairs(arm, count, seed):
    rng = random.Random(seed)
    return [(arm.random_state(rng), arm.random_state(rng)) for _ in range(count)]


def _checked_states(arm, p) -> list[str]:
    """The states of a plan by the arm's own checked ``apply``, step after step."""
    states = [p.start]
    for step in p.steps:
        states.append(arm.apply(states[-1], step))
    return states


@pytest.mark.parametrize("name,n,w", ARMS)
def test_views_index_slice_and_iterate_like_lists(name, n, w):
    arm = make_arm(name, n, w)
    rng = random.Random(4)
    for a, b in _pairs(arm, 6, 1):
        for metric in ("moves", "steps"):
            p = plan(arm, a, b, metric)
            states = _checked_states(arm, p)
            assert list(p.states) == states and states[-1] == p.goal
            assert len(p.states) == len(p.steps) + 1 == len(states)
            order = list(range(-len(states), len(states)))
            rng.shuffle(order)
            for k in order:  # any order: some by the write index, some by moving on
                assert p.state(k) == p.states[k] == states[k]
            assert p.states[1:4] == tuple(states[1:4]) and p.steps[::2] == tuple(p.steps)[::2]
            assert tuple(p.steps) == p.steps and p.states == tuple(states)
            with pytest.raises(IndexError):
                p.states[len(states)]


def test_far_states_by_the_index_of_last_writes(monkeypatch):
    arm = make_arm("quadrant", 40)
    p = plan(arm, "home", "N" * 40, "moves")
    states = list(p.states)
    monkeypatch.setattr(course_module, "SEQUENTIAL_MOVES", 0)
    fresh = plan(arm, "home", "N" * 40, "moves")
    assert [fresh.state(k) for k in range(len(states) - 1, -1, -7)] == states[::-7]


@pytest.mark.parametrize("metric", METRICS)
def test_streamed_json_is_the_json_of_the_plan(metric):
    for name, n, w in ARMS:
        arm = make_arm(name, n, w)
        for a, b in _pairs(arm, 3 if metric == "euclidean" else 6, 2):
            p = plan(arm, a, b, metric)
            text = "".join(p.iter_json())
            expected = {
                "arm": name, "links": n, "width": arm.width, "metric": metric, "start": a, "goal": b,
                "num_moves": p.num_moves, "num_steps": p.num_steps, "duration": float(len(p.steps)),
                "euclidean_length": p.euclidean_length, "optimal_move_sequences": p.optimal_move_sequences,
                "steps": [[m.to_json() for m in step] for step in _checked_steps(arm, p)],
                "states": _checked_states(arm, p),
            } | ({} if p.euclidean is None else {"schedule": p.euclidean.schedule_json()})
            assert text == json.dumps(expected)
            assert p.to_json() == expected
            short = json.loads("".join(p.iter_json(states=False)))
            assert short == {k: v for k, v in expected.items() if k != "states"}


def _checked_steps(arm, p):
    steps = list(p.steps)
    assert len(steps) == (p.num_moves if p.metric == "moves" else p.num_steps)
    return steps


def test_streamed_json_in_chunks(monkeypatch):
    monkeypatch.setattr("robot_pip_planner.planning.planner._CHUNK", 3)
    p = plan(make_arm("strip", 9), "home", "{1,4,7,9}", "moves")
    pieces = list(p.iter_json())
    assert len(pieces) > 10 and "".join(pieces) == json.dumps(p.to_json())


def test_a_system_plans_with_objects():
    arm = SystemModel(repellent_particles(6))
    for a, b in [("home", "101010"), ("010101", "100100")]:
        p = plan(arm, a, b, "moves")
        assert list(p.states) == _checked_states(arm, p) and p.states[-1] == p.goal
        assert "".join(p.iter_json()) == json.dumps(p.to_json())


@pytest.mark.parametrize("name", ["quadrant", "strip"])
def test_array_interval_equals_the_element_by_element_one(name):
    ref = reference_arm(name, 7)
    arm = make_arm(name, 7)
    rng = random.Random(9)
    states = ref.states()
    for _ in range(60):
        a, b = rng.choice(states), rng.choice(states)
        fast = intervals.interval(arm.pip, arm.ideal_array(a), arm.ideal_array(b))
        slow = intervals._interval_generic(arm.pip, arm.ideal(a), arm.ideal(b))
        assert np.array_equal(arm.ideal_array(a), sorted(arm.ideal(a)))
        assert fast.elements == slow.elements and fast.undo == slow.undo
        assert all(sorted(fast.lower[x]) == sorted(slow.lower[x]) for x in fast.elements)
        assert intervals.normal_cube_path(fast) == intervals.normal_cube_path(slow)
