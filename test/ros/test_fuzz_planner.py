"""Seeded fuzz of the planner node's services: thousands of PlanPath and GetPip requests
with random and adversarial strings, sizes and numbers.  Every success is replayed with
the test's own move rules (:mod:`oracles.reference`: lattice paths, corner switches and
end flips), every failure is a short message, and both nodes are alive at the end."""
from __future__ import annotations

import random
import threading

import pytest

from oracles.reference import reference_arm
from robot_pip_planner.ros.guard import MESSAGE_LIMIT
from ros_support import start_pair, wait_future

SEED = 20261216
PLAN_REQUESTS = 1600
PIP_REQUESTS = 600
IN_FLIGHT = 8  # requests outstanding at once (a client keeps 10 answers)
LINKS = 9
REF = reference_arm("strip", LINKS)
METRIC_WORDS = ("", "moves", "steps", "time", "euclidean", "STEPS", " moves ")


def _reference_states() -> list[str]:
    return REF.states()


STATES = _reference_states()


def _label(word: str, rng: random.Random) -> str:
    """A label of ``word`` written some accepted or almost accepted way."""
    vertical = [str(i) for i, d in enumerate(word, 1) if d != "E"]
    sep = rng.choice([",", ", ", " , "])
    body = sep.join(vertical)
    return rng.choice([f"{{{body}}}", body, f" {{ {body} }} "]) if vertical else rng.choice(["{}", "home", ""])


def _adversarial(rng: random.Random) -> str:
    kind = rng.randrange(12)
    if kind == 0:
        return "".join(rng.choice("ENSrudenswx{},0123456789 -+.") for _ in range(rng.randrange(0, 40)))
    if kind == 1:
        return "9" * rng.choice([20, 400, 4301, 5000, 20_000])
    if kind == 2:
        return "{" + ",".join(str(rng.randrange(-5, 10**rng.randrange(1, 30))) for _ in range(rng.randrange(1, 12))) + "}"
    if kind == 3:
        return rng.choice(["{,}", "{ , }", ",", "{1,4", "1,4}", "{1,4,}", "{4,1}", "{1,1}", "{0}", "{-1}",
                           "{1.5}", "{1e3}", "nan", "inf", "{١}", "{𝟙}", "HOME", "home home", "{}{}"])
    if kind == 4:
        return rng.choice(STATES) + rng.choice(["E", "", " ", "\x00", "N"])
    if kind == 5:
        return "".join(chr(rng.randrange(1, 0x2FFF)) for _ in range(rng.randrange(1, 30)))
    if kind == 6:
        return "E" * rng.choice([0, 8, 10, 100, 10_000, 100_000])
    if kind == 7:
        return "{" * rng.randrange(1, 3000) + "}" * rng.randrange(0, 3000)
    if kind == 8:
        return " " * rng.randrange(0, 200) + rng.choice(STATES)
    if kind == 9:
        return "".join(rng.choice("ENS") for _ in range(LINKS))  # often folds or leaves
    if kind == 10:
        return ",".join(str(i) for i in sorted(rng.sample(range(1, 12), rng.randrange(1, 5))))
    return rng.choice(["", "home", rng.choice(STATES).lower()])


def _state_text(rng: random.Random) -> str:
    r = rng.random()
    if r < 0.45:
        word = rng.choice(STATES)
        return word if rng.random() < 0.5 else _label(word, rng)
    return _adversarial(rng)


def _metric_text(rng: random.Random) -> str:
    if rng.random() < 0.85:
        return rng.choice(METRIC_WORDS)
    return _adversarial(rng)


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
    assert response.message and len(response.message) <= MESSAGE_LIMIT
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
    calls = [(plan_client, PlanPath.Request(start=_state_text(rng), goal=_state_text(rng),
                                            metric=_metric_text(rng)))
             for _ in range(PLAN_REQUESTS)]
    calls += [(pip_client, GetPip.Request(root=_state_text(rng))) for _ in range(PIP_REQUESTS)]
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
