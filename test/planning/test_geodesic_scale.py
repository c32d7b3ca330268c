"""The geodesic at 10 000 elements and more, and the solver's work limits.

References at scale: the series-parallel rules (an ordinal sum adds lengths, a
disjoint union adds squares, both exact), the normal cube path of a graded plan (the
geodesic is never longer), the dual certificate of every answer, and the brute-force
checked small cases scaled up by those rules.
"""
from __future__ import annotations

import itertools
import math
import subprocess
import sys

import networkx as nx
import numpy as np
import pytest
from test_geodesic import brute_force_length

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.geodesic import (
    GeodesicLimitError,
    flow_lower_bound,
    geodesic,
)
from robot_pip_planner.planning.planner import plan, plan_interval


def _series_parallel(rng: np.random.Generator, size: int, offset: int = 0) -> tuple[int, list[tuple[int, int]], float, list[int], list[int]]:
    """A random series-parallel poset on ``offset .. offset + size - 1``: its relations,
    its exact length, its minimal and its maximal elements (a chain of 1-4 elements
    at the leaves keeps the ordinal sums' complete bipartite covers small)."""
    if size <= 4:
        chain = list(range(offset, offset + size))
        return size, list(itertools.pairwise(chain)), float(size), chain[:1], chain[-1:]
    left = int(rng.integers(1, size))
    _n1, r1, l1, lo1, hi1 = _series_parallel(rng, left, offset)
    _n2, r2, l2, lo2, hi2 = _series_parallel(rng, size - left, offset + left)
    if rng.random() < 0.5 and len(hi1) * len(lo2) <= 16:  # ordinal sum
        return size, r1 + r2 + [(a, b) for a in hi1 for b in lo2], l1 + l2, lo1, hi2
    return size, r1 + r2, math.hypot(l1, l2), lo1 + lo2, hi1 + hi2


@pytest.mark.parametrize("seed", [0, 1])
def test_series_parallel_at_scale_is_exact(seed: int) -> None:
    sys.setrecursionlimit(10_000)
    n, rel, expected, _, _ = _series_parallel(np.random.default_rng(seed), 12_000)
    g = geodesic(n, rel)
    assert g.length == pytest.approx(expected, rel=1e-12)
    assert g.certified_gap <= 1e-12 * g.length
    assert np.all(g.ends - g.starts > 0) and g.starts.min() == 0.0 and g.ends.max() == 1.0


def test_a_big_plan_is_certified_and_beats_its_cube_paths() -> None:
    arm = make_arm("quadrant", 141)  # home -> every link N: |B| = 10 011
    p = plan(arm, "home", "N" * 141, "euclidean")
    e = p.euclidean
    assert e is not None and len(e.moves) == 10_011
    assert e.certified_gap <= 1e-12 * e.length
    assert e.length <= e.normal_cube_length * (1 + 1e-12) < e.fewest_moves_length
    # the breakpoint states are computed when read, and agree with the moves
    k = len(e.times) // 2
    word = e.base_states[k]
    done = sorted((i for i in range(len(e.moves)) if e.ends[i] <= e.times[k]), key=lambda i: e.ends[i])
    assert word == arm.advance(p.start, [e.moves[i] for i in done])
    assert e.base_states[-1] == p.goal


def test_a_big_plan_against_an_independent_certificate() -> None:
    """A unit flow found by networkx (a maximum flow through the covers the returned
    path leaves tight, each element carrying at most 1/w_e^2) gives, through the
    package's walk bound, a lower bound equal to the length."""
    arm = make_arm("strip", 120)
    _, _, iv = plan_interval(arm, "home", "{" + ",".join(map(str, range(1, 121, 3))) + "}")
    covers = iv.positional_covers()
    n = len(iv)
    g = geodesic(n, covers)
    assert n >= 2000 and g.certified_gap <= 1e-12 * g.length
    w = g.ends - g.starts
    net = nx.DiGraph()
    for e in range(n):
        net.add_edge(("s", e), ("t", e), capacity=1.0 / w[e] ** 2)
        if g.starts[e] == 0.0:
            net.add_edge("source", ("s", e))
        if g.ends[e] == 1.0:
            net.add_edge(("t", e), "sink")
    for a, b in covers:
        if g.ends[a] == g.starts[b]:
            net.add_edge(("t", a), ("s", b))
    value, flow = nx.maximum_flow(net, "source", "sink")
    assert value == pytest.approx(g.length**2, rel=1e-9)
    weights = {(-1, e): flow["source"].get(("s", e), 0.0) for e in range(n)}
    weights |= {(a, b): flow[("t", a)].get(("s", b), 0.0) for a, b in covers}
    assert flow_lower_bound(n, covers, weights) == pytest.approx(g.length, rel=1e-9)


@pytest.mark.parametrize("copies", [1, 3])
def test_small_brute_forces_scaled_up(copies: int) -> None:
    """Disjoint unions of ordinal sums of a brute-forced 4-element poset: the length
    follows from the brute force by the series-parallel rules."""
    base_n, base = 4, [(0, 2), (1, 2), (1, 3)]  # an N
    ref = brute_force_length(base_n, base)
    blocks, rel, n = 600, [], 0
    for _ in range(copies):
        start = n
        for b in range(blocks):
            rel += [(n + a, n + c) for a, c in base]
            if b:
                rel += [(n - 2, n), (n - 2, n + 1), (n - 1, n), (n - 1, n + 1)]  # tops below bottoms
            n += base_n
        assert n - start == blocks * base_n
    g = geodesic(n, rel)
    assert n >= 2400
    assert g.length == pytest.approx(math.sqrt(copies) * blocks * ref, rel=1e-8)
    assert g.certified_gap <= 1e-12 * g.length


# ----------------------------------------------------------------- work limits


def test_a_tiny_time_limit_refuses() -> None:
    rel = [(i, i + 1) for i in range(50)] + [(0, 60), (60, 51)]
    with pytest.raises(GeodesicLimitError, match=r"MAX_SOLVE_SECONDS = 0 s"):
        geodesic(61, rel, max_seconds=0.0)


def test_a_tiny_memory_limit_refuses() -> None:
    rel = [(i, i + 1) for i in range(50)] + [(0, 60), (60, 51)]
    with pytest.raises(GeodesicLimitError, match=r"MAX_FACTOR_NONZEROS = 10 \(memory\)"):
        geodesic(61, rel, max_fill=10)
    assert geodesic(61, rel).certified_gap <= 1e-12 * 52  # nothing was changed


@pytest.mark.parametrize("limit,says", [("MAX_SOLVE_SECONDS", "0.0"), ("MAX_FACTOR_NONZEROS", "10")])
def test_the_cli_refuses_with_one_error_line(tmp_path, limit: str, says: str) -> None:
    poset = tmp_path / "p.json"
    names = [f"e{i}" for i in range(61)]
    covers = [[f"e{i}", f"e{i + 1}"] for i in range(50)] + [["e0", "e60"], ["e60", "e51"]]
    poset.write_text('{{"elements": {}, "covers": {}}}'.format(str(names).replace("'", '"'), str(covers).replace("'", '"')))
    code = (f"import sys; import robot_pip_planner.planning.geodesic.limits as L; L.{limit} = {says}; "
            f"from robot_pip_planner.cli import main; sys.exit(main(['geodesic', '--poset', {str(poset)!r}]))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("error: ") and limit in done.stderr


def test_breakpoints_beyond_their_limit_are_left_out(monkeypatch) -> None:
    from robot_pip_planner.cli import cmd_geodesic

    g = geodesic(3, [(0, 2)])
    assert cmd_geodesic.geodesic_to_json(g, ["a", "b", "c"])["breakpoints"] is not None
    monkeypatch.setattr(cmd_geodesic, "MAX_BREAKPOINT_CELLS", 8)  # 3 breakpoints x 3 elements = 9
    assert cmd_geodesic.geodesic_to_json(g, ["a", "b", "c"])["breakpoints"] is None
    text = cmd_geodesic.format_geodesic(g, ["a", "b", "c"])
    assert "3 x 3 progress values, more than MAX_BREAKPOINT_CELLS = 8: left out" in text
    assert "  b  [0, 1]" in text  # the intervals are still there


def test_implied_relations_beyond_the_reduction_limit_change_nothing(monkeypatch) -> None:
    from robot_pip_planner.planning.geodesic import problem

    rng = np.random.default_rng(5)
    n = 60
    rel = [(i, j) for i in range(n) for j in range(i + 1, n) if rng.random() < 0.15]  # many implied
    reduced = geodesic(n, rel)
    monkeypatch.setattr(problem, "MAX_REDUCED_ELEMENTS", 10)
    assert len(problem.program_relations(n, rel)[1]) == len(set(rel))  # kept
    kept = geodesic(n, rel)
    assert kept.length == pytest.approx(reduced.length, rel=1e-12)
    assert kept.certified_gap <= 1e-12 * kept.length
