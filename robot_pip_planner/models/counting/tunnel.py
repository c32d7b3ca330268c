"""The tunnel arm's f-vector: the transfer run from both ends, met in the middle.

``sum_d f_d y^d`` is ``c T^n s``: the transfer ``T`` (:mod:`.transfer`) applied ``n``
times to the empty word ``s`` and read by the end covector ``c``.  Splitting it as
``(c T^(n-k)) (T^k s)``, :func:`meet_in_the_middle` runs ``k = n // 2`` links forwards
and pulls the covector back over the other ``n - k``: each half has half the steps,
half the degrees and half the digits of the whole, so together they cost about a
quarter of one transfer over all ``n`` links.  Both run on numpy arrays of limbs
(:mod:`.limbs`, :mod:`.tiles`), a few hundred counts times a few hundred degrees, all
exact.  What is left, ``sum_s a_s(y) b_s(y)`` over the ``5 (w + 1)`` entries ``s`` of
both halves, is computed modulo primes with matrix products and put together by the
Chinese remainder theorem (:mod:`.crt`), with enough primes for ``f(1)``, the number of
all cubes, which bounds every ``f_d`` and which the two halves give exactly.

Small complexes are counted faster with Python integers (:mod:`.exact`), which need no
arrays: :func:`tunnel_f_vector` takes that way below :data:`ARRAYS_FROM`.

>>> tunnel_f_vector(6, 2)
(53, 81, 30, 1)
>>> from .exact import exact_tunnel_f_vector
>>> meet_in_the_middle(300, 5) == exact_tunnel_f_vector(300, 5)
True
"""
from __future__ import annotations

import numpy as np

from .crt import Pieces, crt_primes, pieces, product_sum, reconstruct
from .exact import exact_tunnel_f_vector
from .limbs import Limbs, limbs_for, steps_between_carries, to_ints
from .tiles import TILE_ELEMENTS, Tiles
from .transfer import BACKWARD, FORWARD, Direction

__all__ = ["ARRAYS_FROM", "meet_in_the_middle", "tunnel_f_vector"]

#: From this many ``links * heights`` on, the arrays are faster than Python integers:
#: a step of the arrays costs some 20 microseconds whatever its size, one of the
#: integers grows with ``links * heights`` (``benchmarks/bench_counts.py --ways``).
ARRAYS_FROM = 1200


def tunnel_f_vector(links: int, width: int) -> tuple[int, ...]:
    """The f-vector of the state complex of the arm of ``links`` links in a tunnel of
    width ``width``: by :func:`meet_in_the_middle`, or for small complexes (below
    :data:`ARRAYS_FROM`) by :func:`~.exact.exact_tunnel_f_vector`.  Heights above
    ``links`` are never reached, so the time grows with ``min(width, links)``."""
    if links * (min(width, links) + 1) < ARRAYS_FROM:
        return exact_tunnel_f_vector(links, width)
    return meet_in_the_middle(links, width)


def meet_in_the_middle(links: int, width: int, *, tile_elements: int = TILE_ELEMENTS) -> tuple[int, ...]:
    """The tunnel arm's f-vector by the transfer from both ends (see the module
    docstring), on tiles of about ``tile_elements`` numbers per array."""
    a, b, cubes = _halves(links, min(width, links) + 1, tile_elements)
    primes = crt_primes(cubes)
    f = reconstruct(product_sum(a, b, primes), primes)
    while len(f) > 1 and f[-1] == 0:
        f.pop()
    return tuple(f)


def _halves(n: int, heights: int, tile_elements: int) -> tuple[Pieces, Pieces, int]:
    """The counts after ``n // 2`` links and the covector after the other pulls, as
    :func:`~.crt.pieces` in the same rows, and ``f(1)``."""
    k = n // 2
    left = _gather(_run(k, heights, FORWARD, tile_elements), FORWARD.top_degree(k))
    right = _pulled(_run(n - k, heights, BACKWARD, tile_elements), BACKWARD.top_degree(n - k))
    cubes = _at_one(left, right)
    a = pieces(left)
    del left  # let the limbs go before the next pieces
    return a, pieces(right), cubes


def _run(steps: int, heights: int, way: Direction, tile_elements: int) -> Tiles:
    """The arrays after ``steps`` steps of ``way`` from its start, carried every
    :func:`~.limbs.steps_between_carries` steps."""
    # the counts grow about 2.9 times per step both ways (at most 3 times forwards): the
    # tiles are cut for that many limbs at the end
    tiles = Tiles(heights, way.top_degree(steps) + 1, widest=limbs_for(3 ** steps) + 1, tile_elements=tile_elements)
    lowest = tiles.tiles[0]
    way.start(lowest.arrays, lowest.slots(tiles.limbs, tiles.row), heights)
    every, done = steps_between_carries(way.terms), 0
    while done < steps:
        end = min(steps, done + every)
        tiles.window(end - done, way.step, way.top_degree(end))
        done = end
    return tiles


def _gather(tiles: Tiles, top_degree: int) -> Limbs:
    """The forward counts ``(E, V_N, V_S, P', Q')``, one ``(degrees, limbs)`` row of
    coefficients per entry (five times ``heights`` rows)."""
    out = tiles.take(top_degree + 1)
    return out.reshape(-1, *out.shape[2:])


def _pulled(tiles: Tiles, top_degree: int) -> Limbs:
    """The covector's counts ``(E*, V_N*, V_S*, A, B)`` as the coefficients of the forward
    entries ``(E, V_N, V_S, P', Q')``, in :func:`_gather`'s rows: a ``P'`` at height ``h``
    ends in a square ``[NE]`` counted by ``y A[h + 1]``, a ``Q'`` in one ``[SE]`` by
    ``y B[h - 1]``."""
    out = tiles.take(top_degree + 1, pad=1)
    out[3, :-1, 1:] = out[3, 1:, :-1]  # numpy copies overlapping ranges first
    out[4, 1:, 1:] = out[4, :-1, :-1]
    out[3, -1] = 0  # no square [NE] from the top height,
    out[4, 0] = 0  # none [SE] from height 0,
    out[3:, :, 0] = 0  # and every square counts y
    return out.reshape(-1, *out.shape[2:])


def _at_one(a: Limbs, b: Limbs) -> int:
    """``sum_s a_s(1) b_s(1)``, exactly: ``f(1)``, the number of all cubes, at least every
    ``f_d``.  (A sum of up to ``2^15`` limbs below ``2^49`` stays below ``2^64``, and one
    limb more holds it.)"""
    def at_one(x: Limbs) -> list[int]:
        sums = np.zeros((x.shape[0], x.shape[2] + 1), dtype=np.uint64)
        sums[:, :-1] = x.sum(axis=1)
        return to_ints(sums)

    return sum(x * y for x, y in zip(at_one(a), at_one(b), strict=True))
