"""Extracted PIPs against the closed forms QP_n, SP_n and the coral PIP of the tunnel arm."""
from __future__ import annotations

import networkx as nx
import pytest

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.tunnel import CoralPIP, TunnelArm
from robot_pip_planner.poset.ideals import maximal_elements
from robot_pip_planner.systems import arm_system, explore, extract_pip, hopping_particles, repellent_particles


def _graph(pip) -> nx.DiGraph:
    g = nx.DiGraph()
    g.add_nodes_from(range(len(pip)))
    g.add_edges_from(pip.covers(), kind="cover")
    for a, b in pip.minimal_inconsistent_pairs():
        g.add_edge(a, b, kind="inc")
        g.add_edge(b, a, kind="inc")
    return g


def isomorphic(p, q) -> bool:
    return len(p) == len(q) and nx.is_isomorphic(_graph(p), _graph(q), edge_match=lambda a, b: a["kind"] == b["kind"])


@pytest.mark.parametrize("n", range(1, 9))
def test_extracted_pips_are_the_closed_forms(n):
    QP, SP = make_arm("quadrant", n).pip, make_arm("strip", n).pip
    assert isomorphic(extract_pip(explore(arm_system("quadrant", n))).pip, QP)
    assert isomorphic(extract_pip(explore(hopping_particles(n))).pip, QP)
    assert isomorphic(extract_pip(explore(arm_system("strip", n))).pip, SP)
    assert isomorphic(extract_pip(explore(repellent_particles(n))).pip, SP)


def test_a_different_pip_is_not_isomorphic():
    assert not isomorphic(make_arm("quadrant", 4).pip, make_arm("strip", 5).pip)  # sizes 10 and 9
    assert not isomorphic(make_arm("quadrant", 3).pip, TunnelArm(4, 2).pip)  # 6 vs 10


@pytest.mark.parametrize("w, nmax", [(1, 9), (2, 9), (3, 8)])
def test_coral_pip_is_the_extracted_pip(w, nmax):
    """Element by element: hyperplane x is the top of the coral ideal of its gate state;
    covers, minimal inconsistent pairs, every state's ideal and every element's move agree."""
    for n in range(1, nmax + 1):
        system = arm_system("tunnel", n, w)
        X = explore(system)
        E = extract_pip(X)
        arm = TunnelArm(n, w)
        P = arm.pip
        assert len(P) == len(E.pip) == arm.pip.size
        to_coral = {}
        for x in range(len(E.pip)):
            top = maximal_elements(P, arm.ideal(X.format(int(E.gate[x]))))
            assert len(top) == 1
            to_coral[x] = top[0]
        assert len(set(to_coral.values())) == len(P)
        assert {(to_coral[a], to_coral[b]) for a, b in E.pip.covers()} == set(P.covers())
        assert {tuple(sorted((to_coral[a], to_coral[b]))) for a, b in E.pip.minimal_inconsistent_pairs()} == set(
            P.minimal_inconsistent_pairs())
        for i in range(X.num_states):
            word = X.format(i)
            assert arm.ideal(word) == frozenset(to_coral[x] for x in E.ideal(i))
            assert arm.state(arm.ideal(word)) == word
        for x in range(len(E.pip)):
            g = system.generators[int(E.generator[x])]
            assert system.move_of(g, int(E.side[x])) == arm.describe_element(to_coral[x])


def test_coral_sizes():
    assert [CoralPIP(n, 2).size for n in range(1, 13)] == [1, 3, 6, 10, 16, 24, 34, 47, 64, 85, 111, 144]
    assert [CoralPIP(n, 1).size for n in range(1, 13)] == [(n + 1) ** 2 // 4 for n in range(1, 13)]


def test_tunnel_of_width_one_is_the_strip():
    for n in range(1, 9):
        t, s = TunnelArm(n, 1), make_arm("strip", n)
        assert isomorphic(t.pip, s.pip)
        for word in set(_words(s)):
            assert len(t.ideal(word)) == len(s.ideal(word))
            assert t.parse_state(",".join(map(str, s.vertical(word))) or "home") == word
            assert t.moves_at(word) == s.moves_at(word)


def _words(arm):
    seen, todo = {arm.home}, [arm.home]
    while todo:
        w = todo.pop()
        for m in arm.moves_at(w):
            v = arm.apply(w, [m])
            if v not in seen:
                seen.add(v)
                todo.append(v)
    return seen


def test_lazy_coral_pip_agrees_with_materialized():
    lazy, full = CoralPIP(11, 3), CoralPIP(11, 3).materialize()
    assert lazy.size == len(full)
    for i in range(len(full)):
        assert lazy.name(i) == full.name(i)
        assert sorted(lazy.lower_covers(i)) == sorted(full.lower_covers(i))
        assert sorted(lazy.upper_covers(i)) == sorted(full.upper_covers(i))
        assert sorted(lazy.inconsistent_partners(i)) == sorted(full.inconsistent_partners(i))
        assert lazy.index(lazy.name(i)) == i
