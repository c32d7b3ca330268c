"""Tunnel-arm plans: re-simulated on an independent geometric model, and optimal
against breadth-first search on the explicit state graph for all pairs."""
from __future__ import annotations

import contextlib
import itertools
import random
from functools import cache

import pytest
from oracles.search import bfs

from robot_pip_planner.models.tunnel import TunnelArm
from robot_pip_planner.planning.planner import plan

STEP = {"E": (1, 0), "N": (0, 1), "S": (0, -1)}


# ------------------------------------------------------------ geometric model
def joints(word: str) -> list[tuple[int, int]]:
    pts = [(0, 0)]
    for d in word:
        dx, dy = STEP[d]
        pts.append((pts[-1][0] + dx, pts[-1][1] + dy))
    return pts


def legal(pts: list[tuple[int, int]], w: int) -> bool:
    """Unit links, never west, inside the tunnel, no point visited twice."""
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        if (x1 - x0, y1 - y0) not in STEP.values():
            return False
    return all(0 <= y <= w for _, y in pts) and len(set(pts)) == len(pts)


def geometric_move(pts: list, move) -> list:
    """Rotate the end link by 90 degrees about the last joint but one, or reflect the joint
    between two links across the diagonal of their unit square."""
    pts = list(pts)
    if len(move.links) == 1:
        n = move.links[0]
        assert n == len(pts) - 1, "only the end flips"
        (x0, y0), (x1, y1) = pts[n - 1], pts[n]
        vx, vy = x1 - x0, y1 - y0
        choices = {(x0 - vy, y0 + vx), (x0 + vy, y0 - vx)}  # the two 90-degree rotations
        new = (x0 + STEP[move.to_dirs][0], y0 + STEP[move.to_dirs][1])
        assert (vx, vy) == STEP[move.from_dirs] and new in choices
        pts[n] = new
    else:
        i, j = move.links
        assert j == i + 1
        a, b, c = pts[i - 1], pts[i], pts[i + 1]
        assert (b[0] - a[0], b[1] - a[1]) == STEP[move.from_dirs[0]]
        assert a[0] != c[0] and a[1] != c[1], "a corner switch needs two perpendicular links"
        pts[i] = (a[0] + c[0] - b[0], a[1] + c[1] - b[1])
        assert (pts[i][0] - a[0], pts[i][1] - a[1]) == STEP[move.to_dirs[0]]
    return pts


def simulate(arm: TunnelArm, p) -> list:
    pts = joints(p.start)
    for step in p.steps:
        changed = [set(m.links) if len(m.links) == 1 else {m.links[0]} for m in step]
        assert all(not (a & b) for a, b in itertools.combinations(changed, 2))
        for r in range(1, len(step) + 1):  # every partial application is a legal arm
            for sub in itertools.combinations(step, r):
                q = pts
                for m in sub:
                    q = geometric_move(q, m)
                assert legal(q, arm.width)
        for m in step:
            pts = geometric_move(pts, m)
    return pts


# --------------------------------------------------------------- brute force
@cache
def graphs(n: int, w: int):
    arm = TunnelArm(n, w)
    words, todo = {arm.home}, [arm.home]
    single, cube = {}, {}
    while todo:
        u = todo.pop()
        ms = arm.moves_at(u)
        single[u] = [arm.apply(u, [m]) for m in ms]
        far = set()
        for r in range(1, len(ms) + 1):
            for sub in itertools.combinations(ms, r):
                with contextlib.suppress(Exception):
                    far.add(arm.apply(u, list(sub)))
        cube[u] = sorted(far)
        for v in single[u]:
            if v not in words:
                words.add(v)
                todo.append(v)
    return sorted(words), single, cube


@pytest.mark.parametrize("n, w", [(4, 2), (6, 2), (4, 3), (6, 3)])
def test_all_pairs_fewest_moves_and_steps_equal_bfs(n, w):
    arm = TunnelArm(n, w)
    words, single, cube = graphs(n, w)
    for a in words:
        dm, ds = bfs(single, a), bfs(cube, a)
        for b in words:
            pm = plan(arm, a, b, "moves")
            ps = plan(arm, a, b, "steps")
            assert pm.num_moves == dm[b] and len(pm.steps) == dm[b]
            assert ps.num_steps == ds[b] and ps.num_moves == dm[b]
            assert pm.states[-1] == ps.states[-1] == b


@pytest.mark.parametrize("n, w", [(7, 2), (8, 3), (12, 4), (40, 2), (60, 3)])
def test_plans_resimulate_geometrically(n, w):
    arm = TunnelArm(n, w)
    rng = random.Random(n * 10 + w)
    for _ in range(6):
        a, b = _random_word(arm, rng), _random_word(arm, rng)
        for metric in ("moves", "steps", "time"):
            p = plan(arm, a, b, metric)
            assert simulate(arm, p) == joints(b)


def _random_word(arm, rng, steps: int | None = None) -> str:
    w = arm.home
    for _ in range(steps or 6 * arm.links):
        w = arm.apply(w, [rng.choice(arm.moves_at(w))])
    return w


def test_hundreds_of_links_plan():
    """Arms of hundreds of links (the lazy coral PIP); speed is in benchmarks/bench_plan.py."""
    rng = random.Random(3)
    for n, w in ((300, 2), (300, 3)):
        arm = TunnelArm(n, w)
        a, b = _random_word(arm, rng, 3000), _random_word(arm, rng, 3000)
        p = plan(arm, a, b, "steps")
        assert p.states[-1] == b
        assert simulate(arm, p) == joints(b)
