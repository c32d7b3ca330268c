"""The tunnel arm's f-vector: the transfer run from both ends, met in the middle.

``sum_d f_d y^d`` is ``c T^n s``: the transfer ``T`` (:mod:`.transfer`) applied ``n``
times to the empty word ``s`` and read by the end covector ``c``.  Splitting it as
``(c T^(n-k)) (T^k s)``, this module runs ``k = n // 2`` links forwards and pulls the
covector back over the other ``n - k``: each half has half the steps, half the degrees
and half the digits of the whole, so together they cost about a quarter of one
transfer over all ``n`` links.  Both run on numpy arrays of limbs (:mod:`.limbs`,
:mod:`.tiles`), a few hundred counts times a few hundred degrees, all exact.  What is
left, ``sum_s a_s(y) b_s(y)`` over the ``5 (w + 1)`` entries ``s`` of both halves, is
computed modulo primes with matrix products and put together by the Chinese remainder
theorem (:mod:`.crt`), with enough primes for the number of all cubes ``f(1)``, which
bounds every ``f_d`` and which the transfer at ``y = 1`` gives exactly.

>>> tunnel_f_vector(6, 2)
(53, 81, 30, 1)
>>> from .exact import exact_tunnel_f_vector
>>> tunnel_f_vector(300, 5) == exact_tunnel_f_vector(300, 5)
True
"""
from __future__ import annotations

import numpy as np

from .crt import crt_primes, product_sum, reconstruct
from .limbs import Limbs, limbs_for, steps_between_carries
from .tiles import STATE_ARRAYS, Tiles
from .transfer import BACKWARD, FORWARD, AtOne, Direction, backward_at_one, forward_at_one

__all__ = ["tunnel_f_vector"]


def tunnel_f_vector(links: int, width: int) -> tuple[int, ...]:
    """The f-vector of the state complex of the arm of ``links`` links in a tunnel of
    width ``width`` (see the module docstring).  Heights above ``links`` are never
    reached, so the time grows with ``min(width, links)``."""
    n, heights = links, min(width, links) + 1
    k = n // 2
    forward_sums, left_at_one = forward_at_one(k, heights)
    backward_sums, right_at_one = backward_at_one(n - k, heights)
    cubes = int(sum((a * b).sum() for a, b in zip(left_at_one, _pulled_at_one(right_at_one), strict=True)))
    a = _gather(_run(k, heights, forward_sums, FORWARD), FORWARD.top_degree(k))
    b = _pulled(_gather(_run(n - k, heights, backward_sums, BACKWARD), BACKWARD.top_degree(n - k)))
    primes = crt_primes(cubes)
    f = reconstruct(product_sum(a.reshape(-1, *a.shape[2:]), b.reshape(-1, *b.shape[2:]), primes), primes)
    while len(f) > 1 and f[-1] == 0:
        f.pop()
    return tuple(f)


def _run(steps: int, heights: int, sums: list[int], way: Direction) -> Tiles:
    """The arrays after ``steps`` steps of ``way`` from its start, carried every
    :func:`~.limbs.steps_between_carries` steps, with as many limbs as the counts at
    ``y = 1`` (``sums``, after each step) need: every count is at most their sum."""
    tiles = Tiles(heights, way.top_degree(steps) + 1, 1, widest=limbs_for(max(sums)))
    lowest = tiles.tiles[0]
    way.start(lowest.arrays, lowest.slots(tiles.limbs, tiles.row), heights)
    every, done = steps_between_carries(way.terms), 0
    while done < steps:
        end = min(steps, done + every)
        tiles.widen(limbs_for(sums[end]))
        tiles.window(end - done, way.step, way.top_degree(end))
        done = end
    return tiles


def _gather(tiles: Tiles, top_degree: int) -> Limbs:
    """The five arrays of state as one ``(5, heights, degrees, limbs)`` array."""
    return np.stack([tiles.gather(i, top_degree + 1) for i in range(STATE_ARRAYS)])


def _pulled(right: Limbs) -> Limbs:
    """The covector's counts ``(E*, V_N*, V_S*, A, B)``, shape ``(5, heights, degrees,
    limbs)``, as the coefficients of the forward entries ``(E, V_N, V_S, P', Q')``: a
    ``P'`` at height ``h`` ends in a square ``[NE]`` counted by ``y A[h + 1]``, a ``Q'`` in
    one ``[SE]`` by ``y B[h - 1]``."""
    out = np.zeros((STATE_ARRAYS, right.shape[1], right.shape[2] + 1, right.shape[3]), dtype=np.uint64)
    out[:3, :, :-1] = right[:3]
    out[3, :-1, 1:] = right[3, 1:]
    out[4, 1:, 1:] = right[4, :-1]
    return out


def _pulled_at_one(right: list[AtOne]) -> list[AtOne]:
    """:func:`_pulled` at ``y = 1``, one count per height."""
    a, b = np.zeros_like(right[3]), np.zeros_like(right[4])
    a[:-1], b[1:] = right[3][1:], right[4][:-1]
    return [*right[:3], a, b]
