"""Seeded fuzz of the planner node's services: thousands of PlanPath and GetPip requests
with random and adversarial strings, sizes and numbers.  Every success is replayed with
the test's own move rules (:mod:`oracles.reference`: lattice paths, corner switches and
end flips), every failure is a short message, and both nodes are alive at the end."""
from __future__ import annotations

import random
import threading

import pytest

from fuzz_inputs import metric_text, state_text
from oracles.reference import reference_arm
from robot_pip_planner.text import MESSAGE_CHARS
from ros_support import start_pair, wait_future

SEED = 20261216
PLAN_REQUESTS = 1600
PIP_REQUESTS = 600
IN_FLIGHT = 8  # requests outstanding at once (a client keeps 10 answers)
LINKS = 9
REF = reference_arm("strip", LINKS)


STATES = REF.states()


def _replay(response) -> None:
    """Check a successful plan with the reference's move rules."""
    word = response.start
    assert REF.legal(word) and REF.legal(response.goal), (word, response.goal)
    moves = 0
    for step in response.steps:
        singles = set(REF.single_moves(word))
        cube = []
        for m in step.moves:
            links = list(m.links)
            assert [word[i - 1] for i in links] == list(m.from_directions), (word, m)
            new = list(word)
            for i, d in zip(links, m.to_directions):
                new[i - 1] = d
            move = (frozenset(links), "".join(new))
            assert move in singles, (word, m)
            cube.append(move)
        after = REF.apply_set(word, cube)
        assert after is not None and after == step.state, (word, step.state)
        word = after
        moves += len(cube)
    assert word == response.goal
    assert moves == response.num_moves
    if response.metric != "moves":  # there one step per move; num_steps is d(B)
        assert len(response.steps) == response.num_steps


def _check_failure(response) -> None:
    assert response.message and len(response.message) <= MESSAGE_CHARS
    assert "internal error" not in response.message, response.message


def _run_all(ros, calls) -> list:
    """Send ``calls`` (client, request) with at most IN_FLIGHT outstanding; answers in order."""
    answers = [None] * len(calls)
    slots = threading.Semaphore(IN_FLIGHT)
    futures = []
    for k, (client, request) in enumerate(calls):
        slots.acquire()
        future = client.call_async(request)
        future.add_done_callback(lambda _f: slots.release())
        futures.append(future)
    for k, future in enumerate(futures):
        answers[k] = wait_future(future, 60)
    return answers


@pytest.fixture(scope="module")
def fuzz_pair(module_processes, ros):
    return start_pair(module_processes, ros, ns="/fuzz", links=LINKS, time_scale=0.0)


def test_seeded_fuzz_of_plan_and_get_pip(ros, fuzz_pair):
    from robot_pip_planner_interfaces.srv import GetPip, PlanPath

    rng = random.Random(SEED)
    plan_client = ros._client(PlanPath, fuzz_pair.planner_name("plan"))
    pip_client = ros._client(GetPip, fuzz_pair.planner_name("get_pip"))
    calls = [(plan_client, PlanPath.Request(start=state_text(rng, STATES), goal=state_text(rng, STATES),
                                            metric=metric_text(rng, STATES)))
             for _ in range(PLAN_REQUESTS)]
    calls += [(pip_client, GetPip.Request(root=state_text(rng, STATES))) for _ in range(PIP_REQUESTS)]
    rng.shuffle(calls)
    answers = _run_all(ros, calls)
    planned = pips = 0
    for (client, request), response in zip(calls, answers):
        assert response is not None
        if not response.success:
            _check_failure(response)
        elif client is plan_client:
            _replay(response)
            planned += 1
        else:
            assert REF.legal(response.root) and len(response.elements) == 25
            assert REF.legal(response.current_state)
            pips += 1
    # the generator reaches both sides often
    assert planned > PLAN_REQUESTS // 5 and pips > PIP_REQUESTS // 5
    assert len(answers) - planned - pips > (PLAN_REQUESTS + PIP_REQUESTS) // 3
    fuzz_pair.check_alive()
