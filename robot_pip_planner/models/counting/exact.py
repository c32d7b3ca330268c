"""The tunnel arm's f-vector with Python integers only: the reference transfer.

A cube of the tunnel arm's state complex is a state and a set of moves on pairwise
disjoint links whose every partial application is legal; written like the paper's
*partial paths*, it is a word of letters ``E``, ``N``, ``S`` (one link each), squares
``[NE]``, ``[SE]`` (a corner switch on two links, weight ``y``) and, on the last link
only, half-squares ``[EN]``, ``[ES]`` (the end flip, weight ``y``), such that every
resolution of the squares is a legal state: heights stay in ``0..w`` and no link that
may face ``N`` touches one that may face ``S``.  The transfer reads one link at a time
and remembers the height and whether the last link may face ``N``, ``S`` or only ``E``.

Here the polynomials of every height are packed into one Python integer
(:class:`~.packing.Packing`, with ``b`` bits per coefficient bounded beforehand by a
pass at ``y = 1``), so a step is a dozen operations on big integers.  No floating point
is involved.  :func:`~.tunnel.meet_in_the_middle` computes the same numbers faster but
for small complexes; this is the reference the tests hold it to.

>>> exact_tunnel_f_vector(6, 2)
(53, 81, 30, 1)
"""
from __future__ import annotations

from .packing import Packing, phase_ends

__all__ = ["CHUNK_BYTES", "exact_tunnel_f_vector"]

#: Size, in bytes, of the big integers of one chunk of degrees of the transfer.
CHUNK_BYTES = 1 << 15

#: The transfer's packed counts ``(E, V_N, V_S, P', Q')`` (see :func:`_transfer`).
_State = tuple[int, int, int, int, int]

#: Per step, the top degree of ``P'``, ``Q'`` that a chunk hands to the next.
_Handed = list[tuple[int, int]]


def exact_tunnel_f_vector(links: int, width: int, *, chunk_bytes: int = CHUNK_BYTES) -> tuple[int, ...]:
    """The f-vector of the tunnel arm's state complex, by the transfer over the links
    (see the module docstring).  Heights above ``links`` are never reached, so the
    time grows with ``min(width, links)``.  The degrees in ``y`` are computed a chunk
    of about ``chunk_bytes`` bytes at a time (the chunk below hands over its top degree,
    step by step), so the big integers stay small enough for the processor's cache.

    >>> exact_tunnel_f_vector(9, 1)          # the strip arm SR_9
    (89, 164, 89, 13)
    """
    n = links
    heights = min(width, n) + 1
    ends, bounds = _tunnel_bounds(n, heights)
    widest = Packing(heights, 2 * bounds[-1], 1)
    span = max(1, chunk_bytes // (heights * widest.nbytes))  # degrees per chunk
    # two of a step's counts may add up before masking, hence 2 * bound
    packings = [Packing(heights, 2 * bound, span) for bound in bounds]
    f: list[int] = []
    handed = [(0, 0)] * (n + 2)
    for _ in range(0, n // 2 + 2, span):
        part, handed = _tunnel_chunk(n, ends, packings, handed, first=not f)
        f.extend(part)
    while len(f) > 1 and f[-1] == 0:
        f.pop()
    return tuple(f)


def _tunnel_bounds(n: int, heights: int) -> tuple[list[int], list[int]]:
    """The phases' last steps, and for each a bound on every coefficient met in it: the
    number of partial words at its last step (all cubes, for the last phase), from the
    transfer at ``y = 1``."""
    one = Packing(heights, 3 ** n << (n // 2 + 2), 1, at_one=True)  # > 2 * (#words) * 2^(#moves)
    ends = phase_ends(n)
    bounds, state, done = [], _start(), 0
    for end in ends:
        state, done = _transfer(state, one, [(0, 0)] * (end - done), []), end
        bounds.append(sum(one.coefficients(state[0] + state[1] + state[2])))
    bounds[-1] = sum(one.coefficients(_finish(state, one, (0, 0))))
    return ends, bounds


def _tunnel_chunk(n: int, ends: list[int], packings: list[Packing], handed: _Handed, *,
                  first: bool) -> tuple[tuple[int, ...], _Handed]:
    """The next ``span`` coefficients of the f-vector, and what this chunk hands over."""
    state = _start() if first else (0, 0, 0, 0, 0)
    record: _Handed = [(0, 0)]
    done, pk = 0, packings[0]
    for end, new in zip(ends, packings, strict=True):
        e, vn, vs, pp, qp = (new.repack(x, pk) for x in state)
        state, done, pk = _transfer((e, vn, vs, pp, qp), new, handed[done + 1:end + 1], record), end, new
    top = (pk.blocks - 1) * pk.y_shift
    record.append((state[3] >> top, state[4] >> top))
    return pk.coefficients(_finish(state, pk, handed[n + 1]), pk.blocks), record


def _start() -> _State:
    """No link yet: the empty word ends at height 0 with no vertical link."""
    return 1, 0, 0, 0, 0


def _transfer(state: _State, pk: Packing, handed: _Handed, record: _Handed) -> _State:
    """Append one link per entry of ``handed``.  ``state`` is ``(E, V_N, V_S, P', Q')``:
    the packed counts of partial words whose last link faces only ``E``, may face ``N``
    (an ``N`` or a square ``[NE]``), may face ``S``; and ``P = E + V_N``,
    ``Q = E + V_S`` one link earlier (a square takes two links).  ``handed`` holds the
    top degree of ``P'``, ``Q'`` of the chunk below; ``record`` gets this chunk's."""
    e, vn, vs, pp, qp = state
    b, dy = pk.bits, pk.y_shift
    top = (pk.blocks - 1) * dy
    up, down = pk.mask(range(1, pk.heights)), pk.mask(range(pk.heights - 1))
    p, q = e + vn, e + vs
    for below_p, below_q in handed:
        record.append((pp >> top, qp >> top))
        vn, vs, e, pp, qp = (((p + (pp << dy) + below_p) << b) & up, ((q + (qp << dy) + below_q) >> b) & down,
                             p + vs, p, q)
        p, q = e + vn, e + vs
    return e, vn, vs, pp, qp


def _finish(state: _State, pk: Packing, below: tuple[int, int]) -> int:
    """All cubes: the words of ``n`` links, and the half-squares on link ``n`` (the end
    flip ``E <-> N`` below the ceiling, ``E <-> S`` above the floor)."""
    e, vn, vs, pp, qp = state
    below_ceiling, above_floor = pk.mask(range(pk.heights - 1)), pk.mask(range(1, pk.heights))
    flips = (pp & below_ceiling) + (qp & above_floor)
    total: int = e + vn + vs + (flips << pk.y_shift) + (below[0] & below_ceiling) + (below[1] & above_floor)
    return total
