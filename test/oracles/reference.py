"""An independent model of the arms, written from the robot's geometry alone.

A state is the list of joint positions of a lattice path from the base (0, 0).  It
is legal when every link is a unit step in an allowed direction, the path stays in
the grid and never visits a point twice.  A *corner switch* moves the joint between
links i and i+1 to the opposite corner of their unit square; an *end flip* rotates
the last link by 90 degrees about the previous joint.  A set of moves spans a cube
when they change disjoint links and every partial application is legal.

Nothing here uses the package's PIPs, words-to-ideal maps or move tables.
"""
from __future__ import annotations

from collections import deque
from itertools import combinations, pairwise

import networkx as nx

STEP = {"E": (1, 0), "N": (0, 1), "S": (0, -1), "W": (-1, 0)}
DIR = {v: k for k, v in STEP.items()}


class GeometricArm:
    """``n`` links in ``[0, n] x [0, height]`` with links among ``directions``."""

    def __init__(self, n: int, height: int, directions: str) -> None:
        self.n, self.height, self.directions = n, height, directions

    def points(self, word: str) -> list[tuple[int, int]]:
        pts = [(0, 0)]
        for d in word:
            dx, dy = STEP[d]
            pts.append((pts[-1][0] + dx, pts[-1][1] + dy))
        return pts

    def legal(self, word: str) -> bool:
        if len(word) != self.n or any(d not in self.directions for d in word):
            return False
        pts = self.points(word)
        inside = all(0 <= x <= self.n and 0 <= y <= self.height for x, y in pts)
        return inside and len(set(pts)) == len(pts)

    def word_of(self, pts: list[tuple[int, int]]) -> str:
        return "".join(DIR[(b[0] - a[0], b[1] - a[1])] for a, b in pairwise(pts))

    def single_moves(self, word: str) -> list[tuple[frozenset[int], str]]:
        """(changed links, new word) for every legal single move."""
        pts = self.points(word)
        out = []
        for i in range(1, self.n):  # joint i sits between links i and i+1
            a, c = pts[i - 1], pts[i + 1]
            if a[0] != c[0] and a[1] != c[1]:  # the two links form a corner
                opposite = (a[0] + c[0] - pts[i][0], a[1] + c[1] - pts[i][1])
                new = self.word_of(pts[:i] + [opposite] + pts[i + 1 :])
                if self.legal(new):
                    out.append((frozenset({i, i + 1}), new))
        px, py = pts[-2]
        dx, dy = pts[-1][0] - px, pts[-1][1] - py
        for rx, ry in ((-dy, dx), (dy, -dx)):  # rotate the last link by +-90 degrees
            new = self.word_of(pts[:-1] + [(px + rx, py + ry)])
            if self.legal(new):
                out.append((frozenset({self.n}), new))
        return out

    def apply_set(self, word: str, moves) -> str | None:
        """Apply moves with disjoint links together; None unless every partial
        application is legal."""
        for size in range(1, len(moves) + 1):
            for sub in combinations(moves, size):
                w = list(word)
                for links, new in sub:
                    for i in links:
                        w[i - 1] = new[i - 1]
                if not self.legal("".join(w)):
                    return None
        w = list(word)
        for links, new in moves:
            for i in links:
                w[i - 1] = new[i - 1]
        return "".join(w)

    def cubes_at(self, word: str) -> list[tuple[int, str]]:
        """(dimension, opposite vertex) of every cube with ``word`` as a vertex
        (dimension >= 1), found by brute force over sets of single moves."""
        singles = self.single_moves(word)
        out = []
        for size in range(1, len(singles) + 1):
            for sub in combinations(singles, size):
                links = [l for s in sub for l in s[0]]
                if len(links) != len(set(links)):
                    continue
                far = self.apply_set(word, sub)
                if far is not None:
                    out.append((size, far))
        return out

    def states(self) -> list[str]:
        home = "E" * self.n
        seen, queue = {home}, deque([home])
        while queue:
            w = queue.popleft()
            for _, v in self.single_moves(w):
                if v not in seen:
                    seen.add(v)
                    queue.append(v)
        return sorted(seen)

    def move_graph(self) -> nx.Graph:
        g = nx.Graph()
        for w in self.states():
            g.add_node(w)
            for _, v in self.single_moves(w):
                g.add_edge(w, v)
        return g

    def step_graph(self) -> nx.Graph:
        """An edge between the two ends of every cube diagonal."""
        g = nx.Graph()
        for w in self.states():
            g.add_node(w)
            for _, v in self.cubes_at(w):
                g.add_edge(w, v)
        return g

    def f_vector(self) -> list[int]:
        """Face counts: each d-cube is counted once from each of its 2^d vertices."""
        counts: dict[int, int] = {0: 0}
        for w in self.states():
            counts[0] += 1
            for d, _ in self.cubes_at(w):
                counts[d] = counts.get(d, 0) + 1
        return [counts[d] // 2**d for d in sorted(counts)]


#: The arms of the paper, whose PIPs come from the particle views.
PARTICLE_ARMS = ("quadrant", "strip")


def reference_arm(name: str, n: int) -> GeometricArm:
    """The geometric model of the package's ``quadrant`` or ``strip`` arm."""
    if name == "quadrant":
        return GeometricArm(n, n, "EN")
    if name == "strip":
        return GeometricArm(n, 1, "ENS")
    raise ValueError(name)
