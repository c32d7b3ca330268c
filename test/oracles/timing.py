"""Independent optima and replays for schedules of moves with durations.

Nothing here uses the package's PIPs, intervals or schedules: the arms are the geometric
model of :mod:`oracles.reference`, the PIPs are given by their generating relations and
closed here by brute force.

* :func:`event_search` -- the least time over every *event order*: a Dijkstra search
  over configurations (the state of the moves done, the moves running with their end
  times) of the geometric arm; moves start at time 0 or when a move ends (any schedule
  can be shifted so without ending later), any set of moves whose partial applications
  are all legal may run together.
* :func:`lp_least_time` -- the least time as a linear program over start times with
  precedences (scipy's HiGHS).
* :func:`replay_arm`, :func:`replay_pip` -- a schedule replayed with partial moves: at
  every event instant and between any two, the moves running together with the moves
  done must span a cube.
"""
from __future__ import annotations

import heapq
import itertools
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from oracles.reference import GeometricArm

#: (links, letters written): a move of the geometric arm, wherever it is applied.
ArmMove = tuple[tuple[int, ...], str]


def written(word: str, move: ArmMove) -> str:
    links, letters = move
    w = list(word)
    for i, c in zip(links, letters, strict=True):
        w[i - 1] = c
    return "".join(w)


def arm_seconds(links: Sequence[int], link_seconds: Sequence[float], corner: float, flip: float) -> float:
    """The test's own rule: the slower of the links turned, times the kind's factor."""
    return max(link_seconds[i - 1] for i in links) * (corner if len(links) == 2 else flip)


def _startable(ref: GeometricArm, word: str, running: Sequence[ArmMove],
               toward: Callable[[str], bool]) -> list[ArmMove]:
    busy = {i for links, _ in running for i in links}
    out = []
    for links, new in ref.single_moves(word):
        key = tuple(sorted(links))
        if busy.isdisjoint(key) and toward(new):
            out.append((key, "".join(new[i - 1] for i in key)))
    return out


def _spans_cube(ref: GeometricArm, word: str, moves: Sequence[ArmMove]) -> bool:
    return ref.apply_set(word, [(frozenset(m[0]), written(word, m)) for m in moves]) is not None


def event_search(ref: GeometricArm, start: str, goal: str, seconds: Callable[[tuple[int, ...]], float], *,
                 monotone: bool, bound: float) -> float | None:
    """The least time from ``start`` to ``goal`` over all event orders whose time is at
    most ``bound`` (``None`` if none); ``monotone``: only moves that bring the arm one
    move closer to ``goal`` (by breadth-first search on the move graph)."""
    import networkx as nx

    dist = nx.single_source_shortest_path_length(ref.move_graph(), goal) if monotone else None
    heap: list[tuple[float, int, str, tuple[tuple[float, ArmMove], ...]]] = [(0.0, 0, start, ())]
    seen: set[tuple[str, tuple[tuple[float, ArmMove], ...]]] = set()
    tick = itertools.count(1)
    while heap:
        t, _, word, running = heapq.heappop(heap)
        key = (word, tuple(sorted((e - t, m) for e, m in running)))
        if key in seen:
            continue
        seen.add(key)
        if word == goal and not running:
            return t
        here = dist[word] if dist is not None else 0

        def toward(new: str, here: int = here) -> bool:
            return dist is None or dist[new] == here - 1

        cands = _startable(ref, word, [m for _, m in running], toward)
        for k in range(len(cands) + 1):
            for chosen in itertools.combinations(cands, k):
                if not chosen and not running:
                    continue
                links = [i for m in chosen for i in m[0]]
                if len(links) != len(set(links)) or not _spans_cube(ref, word, [m for _, m in running] + list(chosen)):
                    continue
                now = list(running) + [(t + seconds(m[0]), m) for m in chosen]
                t2 = min(e for e, _ in now)
                if t2 > bound + 1e-9:
                    continue
                w2 = word
                for e, m in sorted(now):
                    if e == t2:
                        w2 = written(w2, m)
                heapq.heappush(heap, (t2, next(tick), w2, tuple(sorted((e, m) for e, m in now if e != t2))))
    return None


def lp_least_time(durations: Sequence[float], before: Iterable[tuple[int, int]]) -> float:
    """min T over start times s >= 0 with s_x + d_x <= T and s_x + d_x <= s_y for every
    ``(x, y)`` in ``before`` (x must end before y starts)."""
    from scipy.optimize import linprog

    m = len(durations)
    rows, rhs = [], []
    for x, y in before:
        row = np.zeros(m + 1)
        row[x], row[y] = 1.0, -1.0
        rows.append(row)
        rhs.append(-durations[x])
    for x in range(m):
        row = np.zeros(m + 1)
        row[x], row[m] = 1.0, -1.0
        rows.append(row)
        rhs.append(-durations[x])
    cost = np.zeros(m + 1)
    cost[m] = 1.0
    res = linprog(cost, A_ub=np.array(rows), b_ub=np.array(rhs), bounds=[(0, None)] * (m + 1), method="highs")
    assert res.status == 0, res.message
    return float(res.fun)


def _instants(items: Sequence[tuple[object, float, float]]) -> list[float]:
    """Every event time and the midpoint between any two consecutive ones."""
    events = sorted({0.0} | {s for _, s, _ in items} | {e for _, _, e in items})
    mids = [(a + b) / 2 for a, b in itertools.pairwise(events)]
    return sorted(events + mids)


def replay_arm(ref: GeometricArm, start: str, goal: str, items: Sequence[tuple[object, float, float]], *,
               full_cubes: bool = True) -> int:
    """Replay ``(move, start, end)`` items (the package's moves: ``links``, ``from_dirs``,
    ``to_dirs``) on the geometric arm; returns the largest number of moves in progress at
    once.  ``full_cubes=False`` checks the running moves pairwise (enough: the state
    complex is locally CAT(0), its links are flag, Theorem th:NPC) instead of all subsets."""
    by_end = sorted(range(len(items)), key=lambda j: (items[j][2], items[j][1]))
    word, done, most = start, 0, 0
    for t in _instants(items):
        while done < len(by_end) and items[by_end[done]][2] <= t:
            m = items[by_end[done]][0]
            assert "".join(word[i - 1] for i in m.links) == m.from_dirs, (t, m, word)
            new = written(word, (m.links, m.to_dirs))
            assert (frozenset(m.links), new) in ref.single_moves(word), (t, m, word)
            word, done = new, done + 1
        running = [(tuple(m.links), m.to_dirs) for m, s, e in items if s < t < e]
        for m, s, e in items:
            if s < t < e:
                assert "".join(word[i - 1] for i in m.links) == m.from_dirs, (t, m, word)
        links = [i for ls, _ in running for i in ls]
        assert len(links) == len(set(links)), (t, running)
        groups = [running] if full_cubes else itertools.combinations(running, 2)
        for group in groups:
            assert _spans_cube(ref, word, list(group)), (t, word, group)
        most = max(most, len(running))
    assert word == goal and done == len(items)
    return most


# ------------------------------------------------------------------- PIPs
class BrutePIP:
    """A PIP on ``0 .. n-1`` from generating relations ``less`` and pairs ``inconsistent``,
    closed here: ``leq[x][y]`` and the inconsistent pairs inherited upward."""

    def __init__(self, n: int, less: Iterable[tuple[int, int]], inconsistent: Iterable[tuple[int, int]]) -> None:
        self.n = n
        leq = [[x == y for y in range(n)] for x in range(n)]
        for x, y in less:
            leq[x][y] = True
        for k, x, y in itertools.product(range(n), repeat=3):  # Floyd-Warshall order: k outermost
            if leq[x][k] and leq[k][y]:
                leq[x][y] = True
        self.leq = leq
        pairs = list(inconsistent)
        self.bad = {(p, q) for p in range(n) for q in range(n)
                    if any((leq[a][p] and leq[b][q]) or (leq[b][p] and leq[a][q]) for a, b in pairs)}

    def is_vertex(self, ideal: frozenset[int]) -> bool:
        """A consistent order ideal."""
        down = all(x in ideal for y in ideal for x in range(self.n) if self.leq[x][y])
        return down and not any((p, q) in self.bad for p in ideal for q in ideal)

    def vertices(self) -> list[frozenset[int]]:
        return [s for k in range(self.n + 1) for c in itertools.combinations(range(self.n), k)
                if self.is_vertex(s := frozenset(c))]


def precedences(pip: BrutePIP, a: frozenset[int], b: frozenset[int]) -> tuple[list[int], list[tuple[int, int]]]:
    """The moves ``a ^ b`` (sorted) and the pairs ``(i, j)`` of indices into them such that
    every vertex between ``a`` and ``b`` that has toggled move ``j`` has toggled move ``i``."""
    moves = sorted(a ^ b)
    subsets = [frozenset(c) for k in range(len(moves) + 1) for c in itertools.combinations(range(len(moves)), k)]
    family = [s for s in subsets if pip.is_vertex(a ^ frozenset(moves[i] for i in s))]
    return moves, [(i, j) for i in range(len(moves)) for j in range(len(moves))
                   if i != j and all(i in s for s in family if j in s)]


def replay_pip(pip: BrutePIP, a: frozenset[int], b: frozenset[int], items: Sequence[tuple[int, float, float]]) -> None:
    """Replay ``(element, start, end)`` items on ``X(P)``: at every instant the vertex of
    the toggles done, with any subset of the running ones toggled too, is a vertex."""
    for t in _instants(items):
        done = frozenset(x for x, _, e in items if e <= t)
        running = [x for x, s, e in items if s < t < e]
        for k in range(len(running) + 1):
            for sub in itertools.combinations(running, k):
                assert pip.is_vertex(a ^ done ^ frozenset(sub)), (t, sorted(done), sub)
    assert a ^ frozenset(x for x, _, _ in items) == b and len({x for x, _, _ in items}) == len(items)
