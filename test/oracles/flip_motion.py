"""The arm's motion as the issue describes it, from first principles (nothing of
robot_pip_planner): a corner switch of links i, i+1 turns both links rigidly by pi f
about the axis through joints i-1 and i+1, the middle joint rising over the plane (+z);
an end flip turns the last link by 90 f degrees in the plane about joint n-1; every
other link stays."""
from __future__ import annotations

import math

import numpy as np
from oracles.urdf_kinematics import rotation

__all__ = ["UP", "VECTOR", "expected_motion", "reference_points"]

UP = np.array([0.0, 0.0, 1.0])
VECTOR = {"E": (1.0, 0.0, 0.0), "N": (0.0, 1.0, 0.0), "S": (0.0, -1.0, 0.0)}


def reference_points(word):
    """The lattice points of the base, every joint and the tip of ``word``."""
    x = y = 0
    out = [(0, 0)]
    for d in word:
        x, y = x + int(VECTOR[d][0]), y + int(VECTOR[d][1])
        out.append((x, y))
    return out


def expected_motion(word, moves, fractions):
    """The joints (grid units) and, per moving link, the rotation from its rest frame,
    from the issue's description alone."""
    points = np.array([(x, y, 0.0) for x, y in reference_points(word)])
    turns = {}
    for m, f in zip(moves, fractions, strict=True):
        if len(m.links) == 2:
            i = m.links[0]
            a, c = points[i - 1], points[i + 1]
            centre, r = (a + c) / 2, points[i] - (a + c) / 2
            points[i] = centre + math.cos(math.pi * f) * r + math.sin(math.pi * f) * np.linalg.norm(r) * UP
            d = (c - a) / np.linalg.norm(c - a)
            sense = 1.0 if np.cross(d, r)[2] > 0 else -1.0  # the sense that lifts the joint
            turns[i - 1] = turns[i] = rotation((0, 0, 0), sense * d, math.pi * f)
        else:
            (n,) = m.links
            sense = np.cross(VECTOR[m.from_dirs], VECTOR[m.to_dirs])[2]
            turn = rotation((0, 0, 0), UP, sense * math.pi / 2 * f)
            points[n] = points[n - 1] + turn @ (points[n] - points[n - 1])
            turns[n - 1] = turn
    return points, turns
