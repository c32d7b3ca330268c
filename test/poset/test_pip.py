"""The PIP engine: construction and axiom checks, ideals, X(P), rerooting."""
from __future__ import annotations

import random
from itertools import combinations

import networkx as nx
import pytest

from robot_pip_planner.errors import InvalidInputError, PIPAxiomError
from robot_pip_planner.poset.cube_complex import consistent_ideals, cube_complex
from robot_pip_planner.poset.ideals import (
    check_consistent_ideal,
    depth,
    ideal_generated_by,
    is_consistent_ideal,
    is_order_ideal,
    layers,
    maximal_elements,
    minimal_elements,
)
from robot_pip_planner.poset.pip import PIP
from robot_pip_planner.poset.reroot import reroot


def diamond_pip() -> PIP:
    """a < b, a < c, b < d; c and d inconsistent; e alone."""
    return PIP(5, [(0, 1), (0, 2), (1, 3)], [(2, 3)], names="abcde")


# ------------------------------------------------------------------ axioms
@pytest.mark.parametrize(
    "args, match",
    [
        ((3, [(0, 1), (1, 2), (2, 0)], []), r"cycle through elements"),
        ((3, [(0, 1), (1, 2), (0, 2)], []), r"cover \(0, 2\) is redundant"),
        ((3, [(0, 1), (0, 2)], [(0, 1)]), r"inconsistent but have the common upper bound 1"),
        ((4, [(0, 2), (1, 3), (2, 3)], [(0, 1)]), r"0 and 1 are inconsistent but have the common upper bound 3"),
        ((4, [(0, 2), (1, 3)], [(0, 1), (2, 3)]), r"\(2, 3\) is not minimal: it lies above the inconsistent pair \(0, 1\)"),
        ((2, [(0, 5)], []), r"outside 0..1"),
        ((2, [(0, 0)], []), r"cannot cover itself"),
        ((2, [], [(1, 1)]), r"cannot be inconsistent with itself"),
        ((2, [(0, 1), (0, 1)], []), r"listed twice"),
    ],
)
def test_axiom_violations_are_named(args, match):
    with pytest.raises(PIPAxiomError, match=match):
        PIP(*args)


def test_from_relations_reduces_and_checks_inheritance():
    P = PIP.from_relations("abcd", [("a", "b"), ("b", "c"), ("a", "c")], [("b", "d"), ("c", "d")])
    assert P.covers() == [(0, 1), (1, 2)]
    assert P.minimal_inconsistent_pairs_names() == [("b", "d")]
    with pytest.raises(PIPAxiomError, match="not inherited upward: b and d are inconsistent but c > b"):
        PIP.from_relations("abcd", [("a", "b"), ("b", "c")], [("b", "d")])
    with pytest.raises(PIPAxiomError, match="unknown element 'z'"):
        PIP.from_relations("ab", [("a", "z")])
    with pytest.raises(PIPAxiomError, match="cycle"):
        PIP.from_relations("ab", [("a", "b"), ("b", "a")])


def test_order_queries():
    P = diamond_pip()
    assert P.down_set(3) == {0, 1, 3}
    assert P.up_set(0) == {0, 1, 2, 3}
    assert P.leq(0, 3) and not P.leq(2, 3)
    assert P.is_inconsistent(2, 3) and not P.is_inconsistent(1, 2) and not P.is_inconsistent(4, 3)
    assert P.minimal_elements() == [0, 4]
    assert P.name(4) == "e" and P.index("d") == 3
    g = P.to_networkx()
    assert set(g.edges) == {(0, 1), (0, 2), (1, 3)} and g.graph["inconsistent"] == [(2, 3)]


# ------------------------------------------------------------------ ideals
def test_ideal_operations():
    P = diamond_pip()
    assert is_order_ideal(P, {0, 1, 2}) and not is_order_ideal(P, {1})
    assert is_consistent_ideal(P, {0, 1, 2, 4}) and not is_consistent_ideal(P, {0, 1, 2, 3})
    assert ideal_generated_by(P, [3, 4]) == {0, 1, 3, 4}
    assert maximal_elements(P, {0, 1, 2, 4}) == [1, 2, 4]
    assert minimal_elements(P, {1, 2, 3}) == [1, 2]
    assert depth(P, {0, 1, 3}) == 3 and depth(P, set()) == 0
    assert layers(P, {0, 1, 2, 3, 4}) == [[0, 4], [1, 2], [3]]
    with pytest.raises(InvalidInputError, match="contains 'b' but not 'a' below it"):
        check_consistent_ideal(P, {1})
    with pytest.raises(InvalidInputError, match="inconsistent pair"):
        check_consistent_ideal(P, {0, 1, 2, 3})
    with pytest.raises(InvalidInputError, match="not an element"):
        check_consistent_ideal(P, {9})


# ------------------------------------------------------- random PIPs, X(P)
def random_pip(rng: random.Random, n: int, p_edge: float = 0.3, n_inc: int = 3) -> PIP:
    """A random PIP: a random DAG's order plus inconsistent pairs grown upward."""
    g = nx.DiGraph()
    g.add_nodes_from(range(n))
    g.add_edges_from((i, j) for i, j in combinations(range(n), 2) if rng.random() < p_edge)
    closure = nx.transitive_closure_dag(g)
    up = {v: set(closure.successors(v)) | {v} for v in g}
    pairs: set[frozenset[int]] = set()
    for _ in range(n_inc):
        p, q = rng.sample(range(n), 2)
        if up[p] & up[q]:
            continue
        # inconsistency is inherited upward: add every pair above {p, q}
        cand = {frozenset((a, b)) for a in up[p] for b in up[q]} | pairs
        ok = all(not (up[a] & up[b]) for a, b in map(tuple, cand))
        if ok:
            pairs = cand
    return PIP.from_relations(list(range(n)), g.edges, [tuple(pr) for pr in pairs])


def brute_force_ideals(P: PIP) -> set[frozenset[int]]:
    n = len(P)
    out = set()
    for mask in range(1 << n):
        s = frozenset(i for i in range(n) if mask >> i & 1)
        if is_consistent_ideal(P, s):
            out.add(s)
    return out


@pytest.mark.parametrize("seed", range(12))
def test_consistent_ideals_match_brute_force(seed):
    P = random_pip(random.Random(seed), 8)
    X = cube_complex(P)
    assert set(X.ideal_sets()) == brute_force_ideals(P)
    assert X.euler_characteristic == 1  # X(P) is CAT(0), hence contractible


@pytest.mark.parametrize("seed", range(6))
def test_cubes_are_listed_with_consistent_vertices(seed):
    P = random_pip(random.Random(50 + seed), 7)
    X = cube_complex(P)
    vertices = set(X.ideal_sets())
    for d, f in enumerate(X.f_vector):
        cubes = list(X.cubes(d))
        assert len(cubes) == f
        for ideal, m in cubes:
            for size in range(len(m) + 1):
                for s in combinations(sorted(m), size):
                    assert ideal - set(s) in vertices
    assert len(X.edges()) == (X.f_vector[1] if len(X.f_vector) > 1 else 0)


def test_cube_count_limit():
    with pytest.raises(InvalidInputError, match="more than 10 vertices"):
        consistent_ideals(PIP(5, []), limit=10)


# ---------------------------------------------------------------- reroot
def reroot_by_proposition(P: PIP, ideal: frozenset[int]) -> PIP:
    """P_a from the five rules of Proposition prop:reroot, on full relations."""
    n = len(P)
    less = {(a, b) for a in range(n) for b in P.up_set(a) if a != b}
    incons = {(a, b) for a in range(n) for b in range(n) if a != b and P.is_inconsistent(a, b)}
    rel, inc = set(), set()
    for a, b in less:
        if a in ideal and b in ideal:
            rel.add((b, a))
        elif a not in ideal and b not in ideal:
            rel.add((a, b))
        elif a in ideal:
            inc.add((a, b))
    for a, b in incons:
        if a not in ideal and b not in ideal:
            inc.add((a, b))
        elif a in ideal and b not in ideal:
            rel.add((a, b))
    return PIP.from_relations(list(range(n)), rel, inc)


@pytest.mark.parametrize("seed", range(15))
def test_reroot_matches_proposition_and_preserves_complex(seed):
    rng = random.Random(100 + seed)
    P = random_pip(rng, 7)
    ideals = brute_force_ideals(P)
    a = rng.choice(sorted(ideals, key=sorted))
    Pa = reroot(P, a)
    # valid PIP, and identical to the five rules of the proposition
    Pa_checked = PIP(len(Pa), Pa.covers(), Pa.minimal_inconsistent_pairs())
    ref = reroot_by_proposition(P, a)
    assert sorted(Pa_checked.covers()) == sorted(ref.covers())
    assert sorted(Pa_checked.minimal_inconsistent_pairs()) == sorted(ref.minimal_inconsistent_pairs())
    # X(P_a) = X(P_u): same f-vector, and B -> (I - B_I) u B_J maps vertices onto vertices
    assert cube_complex(Pa).f_vector == cube_complex(P).f_vector
    new_ideals = brute_force_ideals(Pa)
    assert {(a - b) | (b - a) for b in ideals} == new_ideals
    # rerooting back at the image of the empty ideal gives P again
    back = reroot(Pa, a)
    assert sorted(back.covers()) == sorted(P.covers())
    assert sorted(back.minimal_inconsistent_pairs()) == sorted(P.minimal_inconsistent_pairs())


def test_reroot_rejects_a_non_ideal():
    with pytest.raises(InvalidInputError, match="not an order ideal"):
        reroot(PIP(2, [(0, 1)]), {1})
