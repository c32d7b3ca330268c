"""The arms QR_n and SR_n: notation, closed-form PIPs against the robot itself."""
from __future__ import annotations

import networkx as nx
import pytest
from oracles.generating import QUADRANT, STRIP, fib, series
from oracles.reference import PARTICLE_ARMS, reference_arm

from robot_pip_planner.errors import IllegalMoveError, InvalidInputError, InvalidStateError
from robot_pip_planner.models.arms import MAX_LINKS, make_arm
from robot_pip_planner.models.base import Move
from robot_pip_planner.paper.particles import ParticleBoard, board_of, from_particles, particle_move, to_particles
from robot_pip_planner.paper.pyramid import fold, is_f_path, pyramid_apply, pyramid_moves_at, unfold
from robot_pip_planner.paper.stategraph import is_distributive_lattice, join_irreducibles, state_graph, state_poset
from robot_pip_planner.poset.cube_complex import cube_complex
from robot_pip_planner.poset.pip import PIP

Q_GF = series(*QUADRANT, 12)
S_GF = series(*STRIP, 12)


@pytest.mark.parametrize("n", range(1, 13))
def test_generating_functions_give_the_f_vectors(n):
    for name, gf, states in (("quadrant", Q_GF, 2**n), ("strip", S_GF, fib(n + 2))):
        arm = make_arm(name, n)
        X = cube_complex(arm.pip)
        expected = [gf.get((n, d), 0) for d in range(n + 1)]
        while expected and expected[-1] == 0:
            expected.pop()
        assert list(X.f_vector) == expected
        assert len(X.ideals) == states
        assert X.euler_characteristic == 1


@pytest.mark.parametrize("n", range(1, 13))
def test_pip_sizes_and_axioms(n):
    q, s = make_arm("quadrant", n).pip, make_arm("strip", n).pip
    assert len(q) == n * (n + 1) // 2
    assert len(s) == (n + 1) ** 2 // 4
    for P in (q, s):  # the closed forms are built unchecked: check them here
        PIP(len(P), P.covers(), P.minimal_inconsistent_pairs())
        assert not P.has_inconsistent_pairs


def test_quadrant_pip_is_the_papers_triangle():
    arm = make_arm("quadrant", 7)
    pts = {arm.paper_coordinates(i) for i in range(len(arm.pip))}
    assert pts == {(x, y) for x in range(7) for y in range(x + 1)}
    for a, b in arm.pip.covers():  # covers are unit steps of the componentwise order
        (x1, y1), (x2, y2) = arm.paper_coordinates(a), arm.paper_coordinates(b)
        assert (x2 - x1, y2 - y1) in ((1, 0), (0, 1))
    assert len(arm.pip.covers()) == 2 * 7 * 6 // 2


@pytest.mark.parametrize("name", PARTICLE_ARMS)
@pytest.mark.parametrize("n", range(1, 8))
def test_state_ideal_bijection_and_element_moves(name, n):
    """Ideals <-> reference states, and adding element x is the move describe_element(x)."""
    arm, ref = make_arm(name, n), reference_arm(name, n)
    X = cube_complex(arm.pip)
    words = {arm.state(I) for I in X.ideal_sets()}
    assert words == set(ref.states())
    assert X.f_vector == tuple(ref.f_vector())
    for I in X.ideal_sets():
        w = arm.state(I)
        assert arm.ideal(w) == I
        assert len(I) == sum(n + 1 - a for a in arm.vertical(w))
        moves = {m: arm.advance(w, [m]) for m in arm.moves_at(w)}
        assert sorted(moves.values()) == sorted(v for _, v in ref.single_moves(w))
        for x in range(len(arm.pip)):
            J = I | {x}
            if x not in I and J in set(X.ideal_sets()):
                m = arm.describe_element(x)
                assert m in moves and moves[m] == arm.state(J)


def test_the_papers_worked_states():
    q = make_arm("quadrant", 9)
    w = q.parse_state("{3,5,6,8}")
    assert w == "EENENNENE" and q.vertical(w) == (3, 5, 6, 8)
    assert len(q.ideal(w)) == 7 + 5 + 4 + 2
    assert sorted(to_particles(q, w)) == [3, 5, 6, 8]
    s = make_arm("strip", 9)
    w = s.parse_state("1,4,7,9")
    assert w == "NEESEENES" and s.vertical(w) == (1, 4, 7, 9)
    assert len(s.ideal(w)) == 9 + 6 + 3 + 1
    assert unfold(w) == "NEENEENEN" and is_f_path(unfold(w), 9)


@pytest.mark.parametrize(
    "name, text, word",
    [
        ("strip", "home", "EEEEE"),
        ("strip", "", "EEEEE"),
        ("strip", "{}", "EEEEE"),
        ("strip", "rrurd", "EENES"),
        ("strip", "eeNeS", "EENES"),
        ("strip", "{3,5}", "EENES"),
        ("strip", " 3, 5 ", "EENES"),
        ("strip", " 5, 3 ", None),
        ("strip", "d", None),
        ("quadrant", "{1,2}", "NNEEE"),
        ("quadrant", "uurrr", "NNEEE"),
    ],
)
def test_state_notations(name, text, word):
    arm = make_arm(name, 5)
    if word is None:
        with pytest.raises(InvalidStateError):
            arm.parse_state(text)
    else:
        assert arm.parse_state(text) == word


@pytest.mark.parametrize(
    "name, text, match",
    [
        ("strip", "EEE", r"has 3 links; this strip arm has 5"),
        ("strip", "EEXEE", r"'X' at link 3 is not a direction of the strip arm \(allowed: E, N, S"),
        ("quadrant", "EESEE", r"'S' at link 3 is not a direction of the quadrant arm \(allowed: E, N"),
        ("strip", "ENNEE", r"link 3 leaves the grid \(height 2; the grid is 1 high\)"),
        ("strip", "SEEEE", r"link 1 goes below the floor"),
        ("strip", "EENSE", r"links 3 and 4 point N and S: the arm would fold back onto itself"),
        ("strip", "{3,4}", r"positions 3 and 4 are adjacent"),
        ("strip", "{0}", r"position 0 is outside 1..5"),
        ("strip", "{6}", r"position 6 is outside 1..5"),
        ("strip", "{2,2}", r"repeats a position"),
    ],
)
def test_bad_states_say_what_is_wrong(name, text, match):
    with pytest.raises(InvalidStateError, match=match):
        make_arm(name, 5).parse_state(text)


def test_bad_arms():
    with pytest.raises(InvalidInputError, match=r"unknown arm 'x' \(choose from: quadrant, strip"):
        make_arm("x", 3)
    with pytest.raises(InvalidInputError, match=f"between 1 and {MAX_LINKS}, got 0"):
        make_arm("strip", 0)
    with pytest.raises(InvalidInputError, match=f"between 1 and {MAX_LINKS}, got {MAX_LINKS + 1}"):
        make_arm("strip", MAX_LINKS + 1)
    with pytest.raises(InvalidInputError, match="has width 1, not 2"):
        make_arm("strip", 4, 2)


def test_apply_validates_simultaneous_moves():
    arm = make_arm("strip", 5)
    w = "ENEES"
    assert arm.apply(w, [Move((1, 2), "EN", "NE"), Move((5,), "S", "E")]) == "NEEEE"
    with pytest.raises(IllegalMoveError, match="expects NE at links 1,2 but state 'ENEES' has EN"):
        arm.apply(w, [Move((1, 2), "NE", "EN")])
    with pytest.raises(IllegalMoveError, match="only the end"):
        arm.apply(w, [Move((3,), "E", "N")])
    with pytest.raises(IllegalMoveError, match="both change link 2"):
        arm.apply(w, [Move((1, 2), "EN", "NE"), Move((2, 3), "NE", "EN")])
    with pytest.raises(IllegalMoveError, match="not a legal move in state 'NEEEE'"):
        arm.apply("NEEEE", [Move((5,), "E", "N")])  # the second vertical link must face S
    with pytest.raises(IllegalMoveError, match="not a legal move in state 'EEENE'"):
        arm.apply("EEENE", [Move((5,), "E", "N")])  # would make NN: leaves the strip
    assert arm.apply("EENEE", [Move((2, 3), "EN", "NE"), Move((5,), "E", "S")]) == "ENEES"


def test_moves_that_do_not_commute_are_rejected():
    # find two legal, link-disjoint, adjacent moves whose joint application folds the arm
    found = None
    for word in sorted(set(reference_arm("strip", 6).states())):
        a6 = make_arm("strip", 6)
        ms = a6.moves_at(word)
        for m1 in ms:
            for m2 in ms:
                if m1.links[-1] + 1 == m2.links[0] and not a6.is_legal(a6.advance(word, [m1, m2])):
                    found = (a6, word, m1, m2)
    assert found is not None
    a6, word, m1, m2 = found
    with pytest.raises(IllegalMoveError, match="do not commute"):
        a6.apply(word, [m1, m2])


@pytest.mark.parametrize("name", PARTICLE_ARMS)
@pytest.mark.parametrize("n", range(1, 9))
def test_particle_views_commute_with_moves(name, n):
    arm = make_arm(name, n)
    board = board_of(arm)
    for w in reference_arm(name, n).states():
        p = to_particles(arm, w)
        assert from_particles(arm, p) == w
        by_arm = {}
        for m in arm.moves_at(w):
            pm = particle_move(arm, w, m)
            by_arm[pm] = to_particles(arm, arm.advance(w, [m]))
        by_board = {pm: board.apply(p, pm) for pm in board.moves_at(p)}
        assert by_arm == by_board


@pytest.mark.parametrize("n", range(1, 10))
def test_pyramid_unfolding_commutes_with_moves(n):
    arm = make_arm("strip", n)
    for w in reference_arm("strip", n).states():
        f = unfold(w)
        assert is_f_path(f, n) and fold(f) == w
        arm_side = sorted(unfold(arm.advance(w, [m])) for m in arm.moves_at(w))
        pyr_side = sorted(pyramid_apply(f, m) for m in pyramid_moves_at(f))
        assert arm_side == pyr_side
        assert {m.links for m in arm.moves_at(w)} == {m.links for m in pyramid_moves_at(f)}


def test_repellent_board_rules():
    b = ParticleBoard(5, repellent=True)
    assert set(b.moves_at(frozenset({3}))) >= {(3, 2), (3, 4), (None, 5)}
    assert (None, 5) not in b.moves_at(frozenset({4}))
    with pytest.raises(IllegalMoveError):
        b.apply(frozenset({2, 4}), (4, 3))


@pytest.mark.parametrize("name", PARTICLE_ARMS)
@pytest.mark.parametrize("n", range(1, 7))
def test_poset_of_states_is_distributive_with_pip_as_join_irreducibles(name, n):
    """Birkhoff (remarks after prop:Qorder and for the strip), from the state graph only."""
    arm = make_arm(name, n)
    hasse = state_poset(state_graph(arm), arm.home)
    assert is_distributive_lattice(hasse)
    ji = join_irreducibles(hasse)
    closure = nx.transitive_closure_dag(hasse)
    sub = nx.transitive_reduction(closure.subgraph(ji))
    assert nx.is_isomorphic(sub, arm.pip.to_networkx())
    if name == "quadrant":  # join-irreducibles are particles at consecutive slots {i..j}
        assert all(set(range(min(arm.vertical(w)), max(arm.vertical(w)) + 1)) == set(arm.vertical(w)) for w in ji)
    else:  # ... and at slots {i, i+2, ..., j} in the strip
        assert all(set(range(min(arm.vertical(w)), max(arm.vertical(w)) + 1, 2)) == set(arm.vertical(w)) for w in ji)


@pytest.mark.parametrize("name, width", [("quadrant", None), ("strip", None), ("tunnel", 2), ("tunnel", 3)])
def test_random_states_are_legal_and_varied(name, width):
    import random

    arm = make_arm(name, 40, width)
    rng = random.Random(9)
    words = {arm.random_state(rng) for _ in range(50)}
    assert len(words) > 40 and all(arm.is_legal(w) for w in words)
