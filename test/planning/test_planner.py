"""Plans against brute force on the explicit state graph, re-simulated geometrically."""
from __future__ import annotations

import itertools
import random
from functools import cache

import networkx as nx
import pytest
from oracles.reference import PARTICLE_ARMS, reference_arm

from robot_pip_planner.errors import InvalidInputError, InvalidStateError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import METRICS, plan
from robot_pip_planner.poset.intervals import count_linear_extensions, interval


@cache
def brute_force(name: str, n: int):
    ref = reference_arm(name, n)
    moves = ref.move_graph()
    steps = ref.step_graph()
    return ref, dict(nx.all_pairs_shortest_path_length(moves)), dict(nx.all_pairs_shortest_path_length(steps)), moves


def count_shortest_paths(g: nx.Graph, a: str, b: str) -> int:
    dist = nx.single_source_shortest_path_length(g, a)
    ways = {a: 1}
    for v in sorted(dist, key=dist.get)[1:]:
        ways[v] = sum(ways[u] for u in g[v] if dist.get(u) == dist[v] - 1)
    return ways[b]


def resimulate(ref, p) -> None:
    """Every step: legal moves of the reference model that span a cube; ends at the goal."""
    state = p.start
    assert p.states[0] == state
    for step, after in zip(p.steps, p.states[1:], strict=True):
        singles = dict(ref.single_moves(state))
        chosen = []
        for m in step:
            links = frozenset(m.links)
            assert links in singles, f"{m} is not a move of {state}"
            assert "".join(state[i - 1] for i in m.links) == m.from_dirs
            assert "".join(singles[links][i - 1] for i in m.links) == m.to_dirs
            chosen.append((links, singles[links]))
        new = ref.apply_set(state, chosen)
        assert new is not None, f"step {step} does not span a cube at {state}"
        assert new == after
        state = new
    assert state == p.goal


@pytest.mark.parametrize("name", PARTICLE_ARMS)
@pytest.mark.parametrize("n", range(1, 7))
def test_all_pairs_against_bfs(name, n):
    ref, dmove, dstep, _ = brute_force(name, n)
    arm = make_arm(name, n)
    for a in ref.states():
        for b in ref.states():
            p = plan(arm, a, b, "steps")
            assert p.num_moves == dmove[a][b]
            assert p.num_steps == len(p.steps) == dstep[a][b]
            resimulate(ref, p)
            pm = plan(arm, a, b, "moves")
            assert len(pm.steps) == pm.num_moves == dmove[a][b] and all(len(s) == 1 for s in pm.steps)
            assert pm.num_steps == dstep[a][b]
            resimulate(ref, pm)


@pytest.mark.parametrize("name", PARTICLE_ARMS)
def test_number_of_optimal_move_sequences_is_the_number_of_shortest_paths(name):
    n = 5
    ref, _, _, g = brute_force(name, n)
    arm = make_arm(name, n)
    rng = random.Random(7)
    states = ref.states()
    for _ in range(40):
        a, b = rng.choice(states), rng.choice(states)
        assert plan(arm, a, b).optimal_move_sequences == count_shortest_paths(g, a, b)


def test_linear_extension_count_matches_networkx_on_random_intervals():
    arm = make_arm("quadrant", 6)
    rng = random.Random(3)
    states = reference_arm("quadrant", 6).states()
    for _ in range(30):
        a, b = rng.choice(states), rng.choice(states)
        iv = interval(arm.pip, arm.ideal(a), arm.ideal(b))
        g = nx.DiGraph()
        g.add_nodes_from(iv.elements)
        g.add_edges_from(iv.covers())
        assert count_linear_extensions(iv) == sum(1 for _ in nx.all_topological_sorts(g))


def test_count_gives_up_past_its_work_limit():
    arm = make_arm("quadrant", 12)
    iv = interval(arm.pip, arm.ideal(arm.home), arm.ideal("NENENENENENE"))
    assert count_linear_extensions(iv, work_limit=500) is None
    assert count_linear_extensions(iv, work_limit=10**7) == 9490348077234178440  # e(B), 42 elements
    assert plan(arm, arm.home, "NENENENENENE").optimal_move_sequences is None  # the default is quick


def test_time_metric_schedule():
    arm = make_arm("strip", 9)
    p = plan(arm, "home", "{1,4,7,9}", "time", move_duration=0.5)
    steps = plan(arm, "home", "{1,4,7,9}", "steps")
    assert p.steps == steps.steps and p.duration == 0.5 * p.num_steps
    expected = [(m, 0.5 * k, 0.5 * (k + 1)) for k, step in enumerate(p.steps) for m in step]
    assert [tuple(s) for s in p.schedule] == expected
    assert p.times == [0.5 * k for k in range(len(p.states))]
    moves = plan(arm, "home", "{1,4,7,9}", "moves", move_duration=2.0)
    assert moves.duration == 2.0 * moves.num_moves


@pytest.mark.parametrize("name", PARTICLE_ARMS)
def test_large_arms_plan_and_end_at_the_goal(name):
    arm = make_arm(name, 300)
    rng = random.Random(11)
    for _ in range(3):
        words = [arm.random_state(rng), arm.random_state(rng)]
        p = plan(arm, *words)
        assert p.states[-1] == words[1] and p.num_steps <= p.num_moves
        for step, (before, after) in zip(p.steps, itertools.pairwise(p.states), strict=True):
            assert arm.apply(before, step) == after  # the arm's own validation accepts every step


def test_bad_requests():
    arm = make_arm("strip", 5)
    with pytest.raises(InvalidInputError, match=r"unknown metric 'fast' \(choose from: " + ", ".join(METRICS)):
        plan(arm, "home", "home", "fast")
    with pytest.raises(InvalidInputError, match="positive number of seconds"):
        plan(arm, "home", "home", move_duration=0)
    with pytest.raises(InvalidStateError, match="has 3 links"):
        plan(arm, "home", "EEE")
    p = plan(arm, "EENES", "EENES")
    assert p.steps == () and p.states == ("EENES",) and p.optimal_move_sequences == 1
