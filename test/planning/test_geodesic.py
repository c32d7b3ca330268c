"""Tests of robot_pip_planner.planning.geodesic: exact CAT(0) geodesics in K(B).

The reference for random posets is an independent brute force: it enumerates the
cubes of K(B), takes every corridor (a sequence of maximal cubes, each meeting the
next, from one containing the empty ideal to one containing B), finds the shortest
path through each fixed corridor as a convex program over the points where the
path passes from one cube to the next, and keeps the minimum.  It assumes nothing
about monotonicity or event times.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import minimize

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.planning.geodesic import (
    Geodesic,
    euclidean_length_of_steps,
    flow_lower_bound,
    geodesic,
    hasse_covers,
)

RTOL = 1e-9


# ----------------------------------------------------------------- brute force


def _closure(n: int, relations: list[tuple[int, int]]) -> list[set[int]]:
    """below[e] = elements strictly below e."""
    below = [set() for _ in range(n)]
    changed = True
    for a, b in relations:
        below[b].add(a)
    while changed:
        changed = False
        for e in range(n):
            extra = set().union(*(below[d] for d in below[e])) - below[e] if below[e] else set()
            if extra:
                below[e] |= extra
                changed = True
    return below


def _maximal_cubes(n: int, relations: list[tuple[int, int]]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Maximal cubes of K(B) as coordinate boxes (lo, hi) with entries in {0, 1}."""
    below = _closure(n, relations)
    cubes = []
    for bits in range(1 << n):
        ideal = {e for e in range(n) if bits >> e & 1}
        if any(not below[e] <= ideal for e in ideal):
            continue
        free = [e for e in range(n) if e not in ideal and below[e] <= ideal]
        for k in range(len(free) + 1):
            for moving in itertools.combinations(free, k):
                lo = np.array([1.0 if e in ideal else 0.0 for e in range(n)])
                hi = lo.copy()
                hi[list(moving)] = 1.0
                cubes.append((lo, hi))
    maximal = []
    for lo, hi in cubes:
        inside = any(
            (lo2 <= lo).all() and (hi2 >= hi).all() and ((lo2 != lo).any() or (hi2 != hi).any())
            for lo2, hi2 in cubes
        )
        if not inside:
            maximal.append((lo, hi))
    return maximal


def _corridor_length(boxes: list[tuple[np.ndarray, np.ndarray]], n: int) -> float:
    """Shortest path 0 -> 1 through the cubes ``boxes`` in this order (convex)."""
    k = len(boxes) - 1  # number of free crossing points
    if k == 0:
        return math.sqrt(n)
    lo = np.concatenate([np.maximum(boxes[i][0], boxes[i + 1][0]) for i in range(k)])
    hi = np.concatenate([np.minimum(boxes[i][1], boxes[i + 1][1]) for i in range(k)])
    eps = 1e-13

    def fun(y: np.ndarray) -> tuple[float, np.ndarray]:
        pts = np.vstack([np.zeros(n), y.reshape(k, n), np.ones(n)])
        d = np.diff(pts, axis=0)
        norms = np.sqrt(np.sum(d * d, axis=1) + eps * eps)
        u = d / norms[:, None]
        grad = (u[:-1] - u[1:]).ravel()
        return float(norms.sum()), grad

    y0 = (lo + hi) / 2
    res = minimize(fun, y0, jac=True, method="L-BFGS-B", bounds=list(zip(lo, hi, strict=True)),
                   options={"ftol": 1e-15, "gtol": 1e-12, "maxiter": 5000})
    pts = np.vstack([np.zeros(n), np.clip(res.x, lo, hi).reshape(k, n), np.ones(n)])
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))


def brute_force_length(n: int, relations: list[tuple[int, int]]) -> float:
    """Minimum over all corridors of maximal cubes of the corridor's shortest path."""
    if n == 0:
        return 0.0
    cubes = _maximal_cubes(n, relations)
    m = len(cubes)
    meets = [[i != j and bool((np.maximum(cubes[i][0], cubes[j][0]) <= np.minimum(cubes[i][1], cubes[j][1])).all())
              for j in range(m)] for i in range(m)]
    starts = [i for i in range(m) if not cubes[i][0].any()]
    ends = {i for i in range(m) if cubes[i][1].all()}
    best = math.inf

    def extend(path: list[int]) -> None:
        nonlocal best
        last = path[-1]
        if last in ends:
            best = min(best, _corridor_length([cubes[i] for i in path], n))
        for j in range(m):
            if meets[last][j] and j not in path:
                extend(path + [j])

    for s in starts:
        extend([s])
    return best


# -------------------------------------------------------------------- helpers


def _random_relations(n: int, p: float, rng: np.random.Generator) -> list[tuple[int, int]]:
    perm = rng.permutation(n)
    return [(int(perm[i]), int(perm[j])) for i in range(n) for j in range(i + 1, n) if rng.random() < p]


def _check_path(g: Geodesic, n: int, relations: list[tuple[int, int]]) -> None:
    """The breakpoints are a path in K(B) from 0 to 1 of length g.length."""
    below = _closure(n, relations)
    bp = g.breakpoints
    assert bp.shape == (len(g.times), n)
    assert g.times[0] == 0.0 and g.times[-1] == 1.0 and np.all(np.diff(g.times) > 0)
    assert np.all(bp[0] == 0.0) and np.all(bp[-1] == 1.0)
    assert np.all(np.diff(bp, axis=0) >= 0)  # monotone
    for k in range(len(bp) - 1):
        # the segment lies in one cube: the elements moving form an antichain of
        # minimal elements of what is not yet done
        moving = [e for e in range(n) if bp[k + 1, e] > bp[k, e]]
        done = {e for e in range(n) if bp[k, e] == 1.0}
        for e in moving:
            assert 0.0 <= bp[k, e] < 1.0
            assert below[e] <= done, (e, below[e], done)
        for e in range(n):
            if e not in moving:
                assert bp[k, e] in (0.0, 1.0)
    seg = np.linalg.norm(np.diff(bp, axis=0), axis=1)
    assert seg.sum() == pytest.approx(g.length, rel=1e-12)
    # constant speed: arc length proportional to the parameter
    assert np.allclose(np.cumsum(seg) / g.length, g.times[1:], atol=1e-9)
    # each element moves linearly on its interval
    for e in range(n):
        assert g.point_at(g.starts[e])[e] == 0.0 and g.point_at(g.ends[e])[e] == 1.0
    assert 0 <= g.certified_gap <= RTOL * max(g.length, 1.0)
    assert g.lower_bound <= g.length


# ---------------------------------------------------------------------- exact cases


@pytest.mark.parametrize("k", [1, 2, 3, 7, 40])
def test_chain_has_length_k(k: int) -> None:
    rel = [(i, i + 1) for i in range(k - 1)]
    g = geodesic(k, rel)
    assert g.length == pytest.approx(k, rel=1e-14)
    assert np.allclose(g.starts, np.arange(k) / k) and np.allclose(g.ends, np.arange(1, k + 1) / k)
    _check_path(g, k, rel)


@pytest.mark.parametrize("k", [1, 2, 5, 30])
def test_antichain_has_length_sqrt_k(k: int) -> None:
    g = geodesic(k, [])
    assert g.length == pytest.approx(math.sqrt(k), rel=1e-14)
    assert g.times.tolist() == [0.0, 1.0]
    _check_path(g, k, [])


def test_a_below_c_and_b_has_length_sqrt5() -> None:
    g = geodesic(3, [(0, 2)])
    assert g.length == pytest.approx(math.sqrt(5), rel=1e-14)
    assert g.certified_gap <= 1e-15
    assert g.starts.tolist() == pytest.approx([0, 0, 0.5]) and g.ends.tolist() == pytest.approx([0.5, 1, 1])
    _check_path(g, 3, [(0, 2)])


def test_empty_poset() -> None:
    g = geodesic(0, [])
    assert (g.length, g.lower_bound, g.certified_gap) == (0.0, 0.0, 0.0)
    assert g.breakpoints.shape == (1, 0) and g.times.tolist() == [0.0]
    assert g.relative_gap == 0.0


def test_geodesic_through_a_vertex() -> None:
    # {a, b} < {c, d}: the geodesic crosses the square of a, b, reaches the vertex
    # {a, b} exactly, then crosses the square of c, d.
    rel = [(0, 2), (0, 3), (1, 2), (1, 3)]
    g = geodesic(4, rel)
    assert g.length == pytest.approx(2 * math.sqrt(2), rel=1e-14)
    assert g.times.tolist() == [0.0, 0.5, 1.0]
    assert g.breakpoints[1].tolist() == [1.0, 1.0, 0.0, 0.0]
    _check_path(g, 4, rel)


def test_grid_poset_is_degenerate_but_exact() -> None:
    # product of two chains: many event times coincide
    p, q = 4, 5
    rel = [(i * q + j, (i + 1) * q + j) for i in range(p - 1) for j in range(q)]
    rel += [(i * q + j, i * q + j + 1) for i in range(p) for j in range(q - 1)]
    g = geodesic(p * q, rel)
    assert g.relative_gap <= 1e-13
    _check_path(g, p * q, rel)


def test_transitive_and_duplicate_relations_are_ignored() -> None:
    a = geodesic(4, [(0, 1), (1, 2), (2, 3)])
    b = geodesic(4, [(0, 1), (1, 2), (2, 3), (0, 3), (0, 2), (0, 1)])
    assert a.length == b.length


def test_disconnected_poset() -> None:
    # a chain of 3, a lone element, and {a < c, b}
    rel = [(0, 1), (1, 2), (4, 6)]
    g = geodesic(7, rel)
    assert g.length == pytest.approx(math.sqrt(9 + 1 + 5), rel=1e-13)
    _check_path(g, 7, rel)


# ------------------------------------------------------------ series-parallel rules


def _series_parallel(rng: np.random.Generator, size: int) -> tuple[int, list[tuple[int, int]], float]:
    """A random series-parallel poset, its covers, and its length by the rules
    L(B1 + B2) = L1 + L2 (ordinal sum), L(B1 | B2) = sqrt(L1^2 + L2^2) (disjoint union)."""
    if size == 1:
        return 1, [], 1.0
    left = int(rng.integers(1, size))
    n1, r1, l1 = _series_parallel(rng, left)
    n2, r2, l2 = _series_parallel(rng, size - left)
    r2 = [(a + n1, b + n1) for a, b in r2]
    if rng.random() < 0.5:  # ordinal sum: every maximal of B1 below every minimal of B2
        tops = [e for e in range(n1) if all(a != e for a, _ in r1)]
        bottoms = [e + n1 for e in range(n2) if all(b != e + n1 for _, b in r2)]
        return n1 + n2, r1 + r2 + [(a, b) for a in tops for b in bottoms], l1 + l2
    return n1 + n2, r1 + r2, math.hypot(l1, l2)


@pytest.mark.parametrize("seed", range(12))
def test_series_parallel_rules(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, rel, expected = _series_parallel(rng, int(rng.integers(2, 40)))
    g = geodesic(n, rel)
    assert g.length == pytest.approx(expected, rel=1e-12)
    assert g.certified_gap <= RTOL * g.length
    _check_path(g, n, rel)


# ---------------------------------------------------------------- vs brute force


def _all_posets(n: int) -> list[list[tuple[int, int]]]:
    """All posets on n elements up to isomorphism (with repeats), as cover lists."""
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    seen, out = set(), []
    for bits in range(1 << len(pairs)):
        rel = [pairs[k] for k in range(len(pairs)) if bits >> k & 1]
        covers = tuple(hasse_covers(n, rel)[0])
        if covers not in seen:
            seen.add(covers)
            out.append(list(covers))
    return out


def test_brute_force_reference_itself() -> None:
    assert brute_force_length(3, [(0, 2)]) == pytest.approx(math.sqrt(5), rel=1e-8)
    assert brute_force_length(3, [(0, 1), (1, 2)]) == pytest.approx(3.0, rel=1e-8)
    assert brute_force_length(4, [(0, 2), (0, 3), (1, 2), (1, 3)]) == pytest.approx(2 * math.sqrt(2), rel=1e-8)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_all_small_posets_match_brute_force(n: int) -> None:
    for rel in _all_posets(n):
        g = geodesic(n, rel)
        ref = brute_force_length(n, rel)
        assert g.length == pytest.approx(ref, rel=1e-7), rel
        assert g.lower_bound <= ref * (1 + 1e-12)
        _check_path(g, n, rel)


@pytest.mark.parametrize("seed", range(8))
def test_random_five_element_posets_match_brute_force(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    rel = _random_relations(5, float(rng.uniform(0.2, 0.7)), rng)
    g = geodesic(5, rel)
    ref = brute_force_length(5, rel)
    assert g.length == pytest.approx(ref, rel=1e-7), rel
    _check_path(g, 5, rel)


# ------------------------------------------------------------------ certification


@pytest.mark.parametrize("n,p", [(10, 0.3), (25, 0.15), (60, 0.05), (60, 0.3), (120, 0.03)])
def test_random_posets_are_certified(n: int, p: float) -> None:
    rng = np.random.default_rng(n)
    for _ in range(3):
        rel = _random_relations(n, p, rng)
        g = geodesic(n, rel)
        assert g.certified_gap <= RTOL * g.length
        _check_path(g, n, rel)


def test_any_flow_gives_a_lower_bound() -> None:
    rng = np.random.default_rng(7)
    n = 12
    rel = _random_relations(n, 0.3, rng)
    covers, _ = hasse_covers(n, rel)
    g = geodesic(n, rel)
    edges = covers + [(-1, e) for e in range(n)] + [(e, n) for e in range(n)]
    for _ in range(20):
        flow = {e: float(rng.random()) for e in edges}
        assert flow_lower_bound(n, covers, flow) <= g.length * (1 + 1e-12)
    assert flow_lower_bound(n, covers) <= g.length


# ------------------------------------------------------------------- Euclidean steps


def test_euclidean_length_of_steps() -> None:
    assert euclidean_length_of_steps([]) == 0.0
    assert euclidean_length_of_steps([1, 1, 1]) == 3.0
    assert euclidean_length_of_steps([[0, 1, 2, 3], ["x"]]) == 3.0
    assert euclidean_length_of_steps([4, 0]) == 2.0
    # normal cube path of {a < c, b}: {a, b} then {c}; the geodesic is shorter
    assert geodesic(3, [(0, 2)]).length < euclidean_length_of_steps([2, 1]) < 3


@pytest.mark.parametrize("bad,match", [
    ([-1], "negative"),
    ([True], "step #0"),
    ([1.5], "step #0"),
    (5, "sequence of layers"),
])
def test_euclidean_length_of_steps_rejects(bad: object, match: str) -> None:
    with pytest.raises(InvalidInputError, match=match):
        euclidean_length_of_steps(bad)  # type: ignore[arg-type]


# ---------------------------------------------------------------------- bad inputs


@pytest.mark.parametrize("n,covers,match", [
    (3, [(0, 1), (1, 2), (2, 0)], r"cycle: 0 < 1 < 2 < 0"),
    (2, [(0, 1), (1, 0)], r"cycle: 0 < 1 < 0"),
    (2, [(1, 1)], r"element 1 cannot be below itself"),
    (2, [(0, 2)], r"element 2 is out of range"),
    (2, [(-1, 0)], r"element -1 is out of range"),
    (2, [(0, 1.0)], r"element 1.0 is not an integer"),
    (2, [(0,)], r"cover #0 must be a pair"),
    (2, [(0, 1, 1)], r"cover #0 must be a pair"),
    (2, ["01"], r"cover #0 must be a pair"),
    (-1, [], r">= 0"),
    (2.0, [], r"must be an integer"),
    (True, [], r"must be an integer"),
    (2, 7, r"list of \(lower, upper\) pairs"),
])
def test_bad_input(n: object, covers: object, match: str) -> None:
    with pytest.raises(InvalidInputError, match=match):
        geodesic(n, covers)  # type: ignore[arg-type]


def test_cycle_message_uses_names() -> None:
    with pytest.raises(InvalidInputError, match=r"cycle: 'b' < 'c' < 'b'"):
        geodesic(3, [(0, 1), (1, 2), (2, 1)], names=["a", "b", "c"])
    with pytest.raises(InvalidInputError, match="2 names given for 3 elements"):
        geodesic(3, [], names=["a", "b"])


def test_bad_input_is_a_value_error() -> None:
    with pytest.raises(ValueError):
        geodesic(2, [(0, 5)])
