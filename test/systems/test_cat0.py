"""Both CAT(0) decisions on every shipped system; witnesses; Euler characteristic."""
from __future__ import annotations

import itertools

import pytest

from robot_pip_planner.systems import (
    ExplicitCubeComplex,
    arm_system,
    decide,
    explore,
    extract_pip,
    gromov_decision,
    hexagonal_robot,
    hopping_particles,
    hyperplane_decision,
    link_flag_witness,
    load_system_text,
    repellent_particles,
    snake,
)
from robot_pip_planner.systems.cat0 import NotCAT0Error

CAT0_SYSTEMS = (
    [pytest.param(lambda n=n: hopping_particles(n), id=f"hopping{n}") for n in (1, 3, 6)]
    + [pytest.param(lambda n=n: repellent_particles(n), id=f"repellent{n}") for n in (1, 4, 7)]
    + [pytest.param(lambda n=n: arm_system("quadrant", n), id=f"quadrant{n}") for n in (1, 4, 6)]
    + [pytest.param(lambda n=n: arm_system("strip", n), id=f"strip{n}") for n in (2, 5, 8)]
    + [pytest.param(lambda n=n, w=w: arm_system("tunnel", n, w), id=f"tunnel{n}w{w}")
       for n, w in ((3, 2), (6, 2), (7, 3), (5, 4))]
    + [pytest.param(hexagonal_robot, id="hexagonal")]
)


@pytest.mark.parametrize("build", CAT0_SYSTEMS)
def test_cat0_systems_both_methods_agree_euler_one(build):
    X = explore(build())
    g, h = decide(X)
    assert g.cat0 and h.cat0 and g.witness is None and h.witness is None
    assert X.euler_characteristic == 1
    E = extract_pip(X)
    assert len(E.pip) == E.phi.shape[1]
    # the ideal of every state has as many elements as the state's distance from home
    assert (E.phi.sum(axis=1) == X.depth).all()


SNAKES = [(1, 1, 1), (1, 1, 6), (1, 3, 5), (2, 2, 3), (2, 2, 4), (3, 3, 3), (3, 3, 4)]


@pytest.mark.parametrize("links, m, n", [(2, 1, 3), (3, 2, 3), (4, 3, 4)])
def test_snakes_in_tight_grids_agree_too(links, m, n):
    # the snake is CAT(0) when the grid leaves it little room; both tests must say so
    X = explore(snake(links, m, n))
    g, h = decide(X)
    assert g.cat0 and h.cat0 and X.euler_characteristic == 1


@pytest.mark.parametrize("links, m, n", SNAKES)
def test_snake_rejected_by_both_with_witness(links, m, n):
    X = explore(snake(links, m, n))
    g, h = gromov_decision(X), hyperplane_decision(X)
    assert not g.cat0 and not h.cat0
    for w in (g.witness, h.witness):
        assert w is not None and w.states and str(w)
        cyc = list(w.states)
        assert cyc[0] == cyc[-1] == 0  # a closed edge path through home
        for a, b in itertools.pairwise(cyc):
            assert b in X.neighbors(a)[0].tolist()
    assert g.witness.kind in ("unfilled cycle", "odd cycle")
    with pytest.raises(NotCAT0Error, match="is not CAT\\(0\\), so it has no PIP"):
        extract_pip(X)


def test_single_link_snake_is_empty_squares():
    # Section sec:notCAT(0): S(U^1_{m,n}) is mn empty squares glued corner to corner
    for m, n in ((1, 6), (3, 5)):
        X = explore(snake(1, m, n))
        assert X.f_vector == (m * (n + 1) + n * (m + 1), 4 * m * n)


def _cube_faces(dim_cube: int, *, hollow: bool) -> list[dict]:
    """All faces of the cube [0,1]^d (without the top cell if hollow), as cube dicts."""
    d = dim_cube
    out = []
    for free in itertools.chain.from_iterable(itertools.combinations(range(d), k) for k in range(1, d + 1)):
        if hollow and len(free) == d:
            continue
        fixed = [i for i in range(d) if i not in free]
        for vals in itertools.product((0, 1), repeat=len(fixed)):
            cube = {}
            for c in itertools.product((0, 1), repeat=len(free)):
                v = [0] * d
                for i, b in zip(fixed, vals, strict=True):
                    v[i] = b
                for i, b in zip(free, c, strict=True):
                    v[i] = b
                cube["".join(map(str, v))] = c
            out.append(cube)
    return out


def test_link_test_finds_empty_simplex_in_hollow_cube():
    assert link_flag_witness(ExplicitCubeComplex(_cube_faces(3, hollow=False))) is None
    w = link_flag_witness(ExplicitCubeComplex(_cube_faces(3, hollow=True)))
    assert w is not None and w.kind == "link not flag"
    assert "link of vertex 000 is not flag" in str(w) and "no 3-cube" in str(w)


def test_square_torus_is_not_cat0():
    # a 3 x 3 torus of squares: links flag, not simply connected
    text = "\n".join([
        "name: torus", "labels: [0, 1, 2]", "vertices: [x, y]", "home: [0, 0]", "generators:",
        *[f"  - {{name: x{i}, cells: [x], from: [{i}], to: [{(i + 1) % 3}]}}" for i in range(3)],
        *[f"  - {{name: y{i}, cells: [y], from: [{i}], to: [{(i + 1) % 3}]}}" for i in range(3)],
    ]) + "\n"
    X = explore(load_system_text(text))
    assert X.f_vector == (9, 18, 9) and X.euler_characteristic == 0
    g, h = decide(X)
    assert not g.cat0 and not h.cat0
    assert g.witness.kind in ("odd cycle", "unfilled cycle")
