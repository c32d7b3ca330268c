"""The tunnel arm's transfer over the links, forwards and transposed, on limb arrays.

The transfer (see :mod:`.exact` for the words it counts) maps the counts of partial words
of ``m`` links, ``(E, V_N, V_S, P', Q')`` per height, to those of ``m + 1`` links::

    P = E + V_N,  Q = E + V_S                 (one link earlier: P', Q')
    E+ = P + V_S
    V_N+[h + 1] = P[h] + y P'[h]              (an N, or a square [NE] on two links)
    V_S+[h - 1] = Q[h] + y Q'[h]              (an S, or a square [SE])
    P'+ = P,  Q'+ = Q

Its transpose pulls a *covector* back one link: the counts of the ways to complete a
word from each entry to all ``n`` links and the end (the half-squares of the last
link).  With ``(E*, V_N*, V_S*)`` and the previous ``V_N*``, ``V_S*`` as ``(A, B)``::

    T[h] = V_S*[h - 1] + y B[h - 1],   U[h] = E*[h] + y A[h + 1]
    V_N*-[h] = U[h] + V_N*[h + 1],   V_S*- = E* + T,   E*- = V_N*- + T
    (A, B)- = (V_N*, V_S*)

so that ``sum f_d y^d`` is the covector after ``n - k`` pulls applied to the counts
after ``k`` links, for any ``k`` (:mod:`.tunnel`).  A forward number is a sum of at most
:data:`FORWARD_TERMS` numbers of the step before, a pulled one of at most
:data:`BACKWARD_TERMS` (which bounds how often the limbs must carry).

The steps work on the flat arrays of :mod:`.tiles`, a tile at a time: one height is
``limbs`` elements, one degree (a factor ``y``) a row.  A move to the height above the
top one or below 0 lands in a guard slot, which the step clears.

>>> from .tiles import Tiles
>>> tiles = Tiles(heights=3, degrees=2, widest=1)   # w = 2: heights 0, 1, 2
>>> lowest = tiles.tiles[0]
>>> at = lowest.slots(tiles.limbs, tiles.row)
>>> FORWARD.start(lowest.arrays, at, 3)
>>> tiles.window(1, FORWARD.step, top_degree=0)      # one link: E or N, and P' = Q' = the empty word
>>> tiles.take(1)[:, :, 0, 0].tolist()               # (E, V_N, V_S, P', Q') by height
[[1, 0, 0], [0, 1, 0], [0, 0, 0], [1, 0, 0], [1, 0, 0]]
"""
from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .limbs import Limbs
from .tiles import Slots, Step

__all__ = ["BACKWARD", "BACKWARD_TERMS", "FORWARD", "FORWARD_TERMS", "Direction", "backward_start", "backward_step",
           "backward_top_degree", "forward_start", "forward_step", "forward_top_degree"]

#: Most numbers of the step before that a number of a forward step adds.
FORWARD_TERMS = 3

#: Most numbers of the covector before that a number of a pulled covector adds.
BACKWARD_TERMS = 5


def forward_step(s: list[Limbs], at: Slots) -> list[Limbs]:
    """One link more: arrays ``(E, V_N, V_S, P', Q', scratch, scratch)``."""
    e, vn, vs, pp, qp, p, q = s
    a, b, h, y = at.start, at.stop, at.limbs, at.row  # h: one height, y: one degree
    np.add(e[a:b], vn[a:b], out=p[a:b])
    np.add(e[a:b], vs[a:b], out=q[a:b])
    np.add(p[a:b], vs[a:b], out=e[a:b])
    np.add(p[a:b - h], pp[a - y:b - h - y], out=vn[a + h:b])   # the top height spills into the guard
    np.add(q[a + h:b], qp[a + h - y:b - y], out=vs[a:b - h])   # height 0 spills into the guard below
    at.clear_guards(vn)
    at.clear_guards(vs)
    return [e, vn, vs, p, q, pp, qp]


def backward_step(s: list[Limbs], at: Slots) -> list[Limbs]:
    """One link less: arrays ``(E*, V_N*, V_S*, A, B, scratch, scratch)``."""
    ee, vn, vs, va, vb, t, u = s
    a, b, h, y = at.start, at.stop, at.limbs, at.row  # h: one height, y: one degree
    np.add(vs[a - h:b - h], vb[a - h - y:b - h - y], out=t[a:b])
    at.clear_guards(t)
    np.add(ee[a:b], va[a + h - y:b + h - y], out=u[a:b])
    np.add(u[a:b], vn[a + h:b + h], out=va[a:b])               # the new V_N*, into A's array
    at.clear_guards(va)
    np.add(ee[a:b], t[a:b], out=vb[a:b])                        # the new V_S*, into B's array
    np.add(va[a:b], t[a:b], out=ee[a:b])
    return [ee, va, vb, vn, vs, t, u]


def forward_start(arrays: list[Limbs], at: Slots, heights: int) -> None:
    """No link yet: the empty word, at height 0 (``arrays`` are the lowest tile's)."""
    arrays[0][at.start] = 1


def backward_start(arrays: list[Limbs], at: Slots, heights: int) -> None:
    """The end: every word is complete; a half-square flips the last link to ``N``
    below the ceiling (``A`` at heights ``1..``, read one height down) or to ``S``
    above the floor (``B`` at heights ``..top - 1``)."""
    degree0 = [x[at.start:at.start + at.row].reshape(-1, at.limbs) for x in arrays]
    for i in range(3):
        degree0[i][:heights, 0] = 1
    degree0[3][1:heights, 0] = 1
    degree0[4][:heights - 1, 0] = 1


def forward_top_degree(links: int) -> int:
    """Top degree in ``y`` after ``links`` links: a square takes two."""
    return links // 2


def backward_top_degree(pulls: int) -> int:
    """Top degree in ``y`` of the covector after ``pulls`` pulls: squares on the links
    pulled, and a half-square on the last link."""
    return pulls // 2 + 1


class Direction(NamedTuple):
    """A transfer one way: its step, how many numbers of the step before a number adds,
    how its arrays start (in the lowest tile, given the heights), and its top degree
    after a number of steps."""

    step: Step
    terms: int
    start: Callable[[list[Limbs], Slots, int], None]
    top_degree: Callable[[int], int]


#: The transfer from the empty word.
FORWARD = Direction(forward_step, FORWARD_TERMS, forward_start, forward_top_degree)

#: The transposed transfer, from the end.
BACKWARD = Direction(backward_step, BACKWARD_TERMS, backward_start, backward_top_degree)
