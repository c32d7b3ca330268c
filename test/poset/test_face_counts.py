"""Counting X(P) by reverse search against the enumerated complex, the random PIPs the
tests and benchmarks draw, and Kahn's rounds walked element by element."""
from __future__ import annotations

import random

import networkx as nx
import numpy as np
import pytest
from poset.test_pip import brute_force_ideals
from poset.test_pip import random_pip as networkx_random_pip

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.poset import order
from robot_pip_planner.poset.cube_complex import cube_complex
from robot_pip_planner.poset.face_counts import face_counts
from robot_pip_planner.poset.generate import greedy_ideal, random_pip
from robot_pip_planner.poset.ideals import is_consistent_ideal
from robot_pip_planner.poset.pip import PIP


def _pips(seed: int) -> list[PIP]:
    rng = random.Random(seed)
    out = [networkx_random_pip(rng, rng.randint(2, 11), p_edge=rng.uniform(0.05, 0.5), n_inc=rng.randint(0, 6))
           for _ in range(20)]
    out += [random_pip(rng, rng.randint(1, 16), relations=rng.uniform(0, 2), window=rng.choice([0, 3]),
                       pairs=rng.randint(0, 6)) for _ in range(20)]
    return out + [PIP(0), PIP(1), PIP(12, [(i, i + 1) for i in range(11)])]


@pytest.mark.parametrize("seed", range(5))
def test_face_counts_equal_the_enumerated_complex(seed):
    for pip in _pips(seed):
        x, c = cube_complex(pip), face_counts(pip)
        assert (c.states, c.f_vector, c.euler_characteristic) == (len(x.ideals), x.f_vector, 1)
        assert len(c.by_maximal) == len(x.f_vector) and sum(c.by_maximal) == len(x.ideals)


def test_the_limit_refuses_early():
    pip = random_pip(random.Random(2), 14, relations=0.7, pairs=3)
    states = len(cube_complex(pip).ideals)
    assert face_counts(pip, limit=states).states == states
    with pytest.raises(InvalidInputError, match=f"more than {states - 1} vertices"):
        face_counts(pip, limit=states - 1)
    with pytest.raises(InvalidInputError, match="more than 1000 vertices"):
        face_counts(PIP(4000), limit=1000)  # 2**4000 ideals: refused after a few hundred


def test_a_chain_of_10000_has_10001_vertices():
    c = face_counts(PIP(10_000, [(i, i + 1) for i in range(9_999)]), limit=10_001)
    assert c.f_vector == (10_001, 10_000)


@pytest.mark.parametrize("seed", range(4))
def test_random_pips_and_greedy_ideals(seed):
    rng = random.Random(seed)
    for _ in range(15):
        n = rng.randint(2, 10)
        pip = random_pip(rng, n, relations=rng.uniform(0, 2), window=rng.choice([0, 2]), pairs=rng.randint(0, 4))
        assert len(pip) == n and [pip.name(i) for i in range(n)] == [f"e{i}" for i in range(n)]
        ideal = set(greedy_ideal(pip))
        assert ideal in brute_force_ideals(pip)
        assert not any(is_consistent_ideal(pip, ideal | {x}) for x in set(range(n)) - ideal)  # maximal
    big = random_pip(random.Random(seed), 3000, relations=1.5, window=20, pairs=100)
    assert len(big) == 3000 and big.has_inconsistent_pairs and is_consistent_ideal(big, greedy_ideal(big))


@pytest.mark.parametrize("narrow", [0, order.NARROW_ROUND, 10**9])
def test_kahn_rounds_are_the_longest_chain_layers(monkeypatch, narrow):
    """Rounds walked element by element (all of them, some, none) are the layers by the
    longest chain ending at each element, computed on the networkx graph."""
    monkeypatch.setattr(order, "NARROW_ROUND", narrow)
    rng = random.Random(narrow)
    for _ in range(30):
        pip = random_pip(rng, rng.randint(1, 120), relations=rng.uniform(0, 3), window=rng.choice([0, 2, 10]))
        g = pip.to_networkx()
        depth = dict.fromkeys(g, 0)
        for v in nx.topological_sort(g):
            for w in g.successors(v):
                depth[w] = max(depth[w], depth[v] + 1)
        ptr, low = pip.adjacency("lower")
        rounds = order.kahn_rounds(ptr, low)
        assert [r.tolist() for r in rounds] == [sorted(v for v in g if depth[v] == k)
                                                for k in range(max(depth.values()) + 1)]
        assert all(r.dtype == np.int64 for r in rounds)
