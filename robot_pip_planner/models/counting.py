"""Exact numbers of states and cubes of the arms' state complexes, without listing states.

The f-vector ``(f_0, f_1, ...)`` of a state complex (``f_d`` = number of ``d``-cubes,
``f_0`` = number of states) is the polynomial ``f(y) = sum_d f_d y^d``; this module
computes it exactly, as Python integers, for arms of up to
:data:`~robot_pip_planner.models.arms.MAX_LINKS` links.

``quadrant``  ``QR_n``: the coefficient of ``x^n`` in the paper's generating function
    ``sum q_{n,d} x^n y^d = (1 + xy) / (1 - 2x - x^2 y)`` (the proposition after
    Theorem ``th:QR``; :data:`QUADRANT_GF`).
``strip``  ``SR_n``: likewise from ``(1 + x + xy + x^2 y) / (1 - x - x^2 - x^3 y)``
    (the proposition after Theorem ``th:SR``; :data:`STRIP_GF`).
``tunnel``  the arm in a tunnel of width ``w`` (Ardila, Bastidas, Ceballos, Guo): a
    transfer matrix over the links.  A cube is a state and a set of moves on pairwise
    disjoint links whose every partial application is legal; written like the paper's
    *partial paths*, it is a word of letters ``E``, ``N``, ``S`` (one link each),
    squares ``[NE]``, ``[SE]`` (a corner switch on two links, weight ``y``) and, on the
    last link only, half-squares ``[EN]``, ``[ES]`` (the end flip, weight ``y``), such
    that every resolution of the squares is a legal state: heights stay in ``0..w`` and
    no link that may face ``N`` touches one that may face ``S``.  The transfer reads one
    link at a time and remembers the height and whether the last link may face ``N``,
    ``S`` or only ``E``.

Polynomials in ``y`` are *packed* into one Python integer (Kronecker substitution
``y = 2^b``, with ``b`` bits per coefficient, bounded beforehand by a pass at ``y = 1``),
and the transfer's heights are packed the same way, so a step is a dozen operations on
big integers.  No floating point is involved.

Examples
--------
>>> c = count_complex("strip", 9)
>>> c.states, c.f_vector, c.euler_characteristic
(89, (89, 164, 89, 13), 1)
>>> count_complex("tunnel", 6, width=2).f_vector
(53, 81, 30, 1)
>>> len(str(count_complex("strip", 2000).states))    # the Fibonacci number F_2002
419
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError
from .arms import MAX_LINKS
from .tunnel import DEFAULT_WIDTH, MAX_WIDTH

__all__ = [
    "ComplexCounts",
    "RationalGF",
    "count_complex",
    "gf_coefficient",
    "tunnel_f_vector",
    "COUNTABLE_ARMS",
    "MAX_COUNT_WIDTH",
    "QUADRANT_GF",
    "STRIP_GF",
]

#: Arms whose counts are computed here (the others need enumeration).
COUNTABLE_ARMS: tuple[str, ...] = ("quadrant", "strip", "tunnel")

#: Largest tunnel width counted (the tunnel arm's own bound); the time grows with
#: ``min(width, links)`` (83 s at width 64 and 2000 links, see benchmarks/bench_counts.py).
MAX_COUNT_WIDTH = MAX_WIDTH

#: Number of phases of a computation; each packs coefficients as tightly as the counts
#: of its last step allow (fewer bits early on).
_PHASES = 8

#: Size, in bytes, of the big integers of one chunk of degrees of the tunnel transfer.
_CHUNK_BYTES = 1 << 15

#: The transfer's packed counts ``(E, V_N, V_S, P', Q')`` (see :func:`_transfer`).
_State = tuple[int, int, int, int, int]

#: Per step, the top degree of ``P'``, ``Q'`` that a chunk hands to the next.
_Handed = list[tuple[int, int]]


class RationalGF(NamedTuple):
    """``sum_n p_n(y) x^n = N(x, y) / (1 - sum_j x^j c_j(y))`` with nonnegative integer
    coefficients: ``numerator[i]`` and ``steps[j - 1]`` are the coefficients, in ``y``,
    of ``x^i`` in ``N`` and of ``c_j``."""

    numerator: tuple[tuple[int, ...], ...]
    steps: tuple[tuple[int, ...], ...]


#: ``(1 + xy) / (1 - 2x - x^2 y)``: the cubes of ``QR_n`` (partial NE-paths).
QUADRANT_GF = RationalGF(numerator=((1,), (0, 1)), steps=((2,), (0, 1)))

#: ``(1 + x + xy + x^2 y) / (1 - x - x^2 - x^3 y)``: the cubes of ``SR_n`` (partial F-paths).
STRIP_GF = RationalGF(numerator=((1,), (1, 1), (0, 1)), steps=((1,), (1,), (0, 1)))


class ComplexCounts(NamedTuple):
    """The counted state complex of an arm: its f-vector, states and Euler characteristic."""

    arm: str
    links: int
    width: int
    f_vector: tuple[int, ...]

    @property
    def states(self) -> int:
        """Number of states (vertices), ``f_0``."""
        return self.f_vector[0]

    @property
    def euler_characteristic(self) -> int:
        """Alternating sum of the f-vector (1 for a finite CAT(0) cube complex)."""
        return sum(f if d % 2 == 0 else -f for d, f in enumerate(self.f_vector))

    def to_json(self) -> dict[str, object]:
        """The JSON object of ``complex --count`` (integers stay exact)."""
        return {"arm": self.arm, "links": self.links, "width": self.width, "states": self.states,
                "f_vector": list(self.f_vector), "euler_characteristic": self.euler_characteristic}


def count_complex(arm: str, links: int, width: int | None = None) -> ComplexCounts:
    """Count the states and the cubes of every dimension of an arm's state complex.

    ``arm`` is one of :data:`COUNTABLE_ARMS`; ``links`` is in ``1..MAX_LINKS``; ``width``
    is the tunnel's (default :data:`~robot_pip_planner.models.tunnel.DEFAULT_WIDTH`, at most
    :data:`MAX_COUNT_WIDTH`) and, if given for the quadrant or the strip, must be their
    own (``links``, 1).  Bad input raises :class:`InvalidInputError`.

    >>> count_complex("quadrant", 3)
    ComplexCounts(arm='quadrant', links=3, width=3, f_vector=(8, 8, 1))
    >>> count_complex("tunnel", 5, width=65)
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidInputError: the tunnel's width must be an integer in 1..64, got 65
    """
    if arm not in COUNTABLE_ARMS:
        raise InvalidInputError(
            f"counts exist only for the arms {', '.join(COUNTABLE_ARMS)}, not {str(arm)[:60]!r}"
        )
    if not _is_int(links) or not 1 <= links <= MAX_LINKS:
        raise InvalidInputError(f"links must be an integer between 1 and {MAX_LINKS}, got {links!r}")
    n = int(links)
    if arm == "tunnel":
        w = DEFAULT_WIDTH if width is None else width
        if not _is_int(w) or not 1 <= w <= MAX_COUNT_WIDTH:
            raise InvalidInputError(f"the tunnel's width must be an integer in 1..{MAX_COUNT_WIDTH}, got {w!r}")
        return ComplexCounts(arm, n, int(w), tunnel_f_vector(n, int(w)))
    own = n if arm == "quadrant" else 1
    if width is not None and (not _is_int(width) or width != own):
        raise InvalidInputError(f"the {arm} arm with {n} links has width {own}, not {width!r}")
    gf = QUADRANT_GF if arm == "quadrant" else STRIP_GF
    return ComplexCounts(arm, n, own, gf_coefficient(gf, n))


def _is_int(x: object) -> bool:
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


# ------------------------------------------------------------------ packing
class _Packing:
    """Polynomials in ``y``, one per height ``0..heights-1``, packed into one integer:
    the coefficient of ``y^d`` at height ``h`` takes ``bits`` bits (a multiple of 8) at
    ``(d * heights + h) * bits``.  With ``at_one`` there is a single degree block and
    multiplying by ``y`` is the identity: the polynomials are evaluated at ``y = 1``."""

    def __init__(self, heights: int, bound: int, degrees: int, *, at_one: bool = False) -> None:
        self.heights = heights
        self.nbytes = max(1, -(-bound.bit_length() // 8))
        self.bits = 8 * self.nbytes
        self.blocks = 1 if at_one else degrees
        self.y_shift = 0 if at_one else self.bits * heights

    def mask(self, keep: range) -> int:
        """Ones in the slots of the heights in ``keep``, in every degree block."""
        block = b"".join((b"\xff" if h in keep else b"\x00") * self.nbytes for h in range(self.heights))
        return int.from_bytes(block * self.blocks, "little")

    def times(self, poly: tuple[int, ...], x: int) -> int:
        """``poly(y) * x`` for a polynomial with small nonnegative coefficients."""
        out = 0
        for i, a in enumerate(poly):
            if a:
                t = x << (i * self.y_shift) if i else x
                out = out + (t if a == 1 else a * t) if out else (t if a == 1 else a * t)
        return out

    def slots(self, x: int) -> np.ndarray:
        """The coefficients of ``x`` as a ``(slots, nbytes)`` array of bytes."""
        count = -(-x.bit_length() // self.bits) or 1
        raw = x.to_bytes(count * self.nbytes, "little")
        return np.frombuffer(raw, dtype=np.uint8).reshape(count, self.nbytes)

    def repack(self, x: int, old: "_Packing") -> int:
        """``x`` packed by ``old`` (with no wider slots, the same heights), packed by ``self``."""
        if old.nbytes == self.nbytes:
            return x
        src = old.slots(x)
        out = np.zeros((len(src), self.nbytes), dtype=np.uint8)
        out[:, :old.nbytes] = src
        return int.from_bytes(out.tobytes(), "little")

    def coefficients(self, x: int, count: int | None = None) -> tuple[int, ...]:
        """The coefficients ``c_d`` of ``x``, summed over the heights: the first ``count``
        (zeros padded), or all without trailing zeros."""
        raw = self.slots(x).tobytes()
        per_block = self.heights * self.nbytes
        out = [
            sum(int.from_bytes(raw[k:k + self.nbytes], "little") for k in range(b, b + per_block, self.nbytes))
            for b in range(0, len(raw), per_block)
        ]
        if count is not None:
            return tuple(out[:count] + [0] * (count - len(out)))
        while len(out) > 1 and out[-1] == 0:
            out.pop()
        return tuple(out)


# ---------------------------------------------------- generating functions
def gf_coefficient(gf: RationalGF, n: int) -> tuple[int, ...]:
    """The coefficients, in ``y``, of ``x^n`` in a :class:`RationalGF`.

    >>> gf_coefficient(QUADRANT_GF, 2), gf_coefficient(STRIP_GF, 3)
    ((4, 3), (5, 4))
    """
    one = _Packing(1, 0, 1, at_one=True)
    at_one: list[int] = []
    past: list[int] = []
    for m in range(n + 1):  # p_m(1): plain integers, bounds on every coefficient of p_m
        past = _series_step(gf, m, past, one)
        at_one.append(past[0])
    pk, past, start = one, [], 0
    for end in _phase_ends(n + 1):
        new = _Packing(1, max(at_one[start:end]), n + 2)
        past, pk = [new.repack(q, pk) for q in past], new
        for m in range(start, end):
            past = _series_step(gf, m, past, pk)
        start = end
    return pk.coefficients(past[0])


def _series_step(gf: RationalGF, m: int, past: list[int], pk: _Packing) -> list[int]:
    """``[p_m, p_{m-1}, ...]`` from ``past = [p_{m-1}, p_{m-2}, ...]``:
    ``p_m = N_m + sum_j c_j p_{m-j}``."""
    p = pk.times(gf.numerator[m], 1) if m < len(gf.numerator) else 0
    for c, q in zip(gf.steps, past):
        p += pk.times(c, q)
    return [p] + past[:len(gf.steps) - 1]


def _phase_ends(steps: int) -> list[int]:
    """Where the phases of ``steps`` steps end; each packs as tightly as its last step allows."""
    phases = min(_PHASES, steps)
    return [steps * (j + 1) // phases for j in range(phases)]


# ------------------------------------------------------------------ tunnel
def tunnel_f_vector(links: int, width: int) -> tuple[int, ...]:
    """The f-vector of the tunnel arm's state complex, by the transfer over the links
    (see the module docstring).  Heights above ``links`` are never reached, so the
    time grows with ``min(width, links)``.  The degrees in ``y`` are computed a chunk
    at a time (the chunk below hands over its top degree, step by step), so the big
    integers stay small enough for the processor's cache.

    >>> tunnel_f_vector(9, 1) == count_complex("strip", 9).f_vector
    True
    """
    n = links
    heights = min(width, n) + 1
    ends, bounds = _tunnel_bounds(n, heights)
    widest = _Packing(heights, 2 * bounds[-1], 1)
    span = max(1, _CHUNK_BYTES // (heights * widest.nbytes))  # degrees per chunk
    # two of a step's counts may add up before masking, hence 2 * bound
    packings = [_Packing(heights, 2 * bound, span) for bound in bounds]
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
    one = _Packing(heights, 3 ** n << (n // 2 + 2), 1, at_one=True)  # > 2 * (#words) * 2^(#moves)
    ends = _phase_ends(n)
    bounds, state, done = [], _start(), 0
    for end in ends:
        state, done = _transfer(state, one, [(0, 0)] * (end - done), []), end
        bounds.append(sum(one.coefficients(state[0] + state[1] + state[2])))
    bounds[-1] = sum(one.coefficients(_finish(state, one, (0, 0))))
    return ends, bounds


def _tunnel_chunk(n: int, ends: list[int], packings: list[_Packing], handed: _Handed, *,
                  first: bool) -> tuple[tuple[int, ...], _Handed]:
    """The next ``span`` coefficients of the f-vector, and what this chunk hands over."""
    state = _start() if first else (0, 0, 0, 0, 0)
    record: _Handed = [(0, 0)]
    done, pk = 0, packings[0]
    for end, new in zip(ends, packings):
        e, vn, vs, pp, qp = (new.repack(x, pk) for x in state)
        state, done, pk = _transfer((e, vn, vs, pp, qp), new, handed[done + 1:end + 1], record), end, new
    top = (pk.blocks - 1) * pk.y_shift
    record.append((state[3] >> top, state[4] >> top))
    return pk.coefficients(_finish(state, pk, handed[n + 1]), pk.blocks), record


def _start() -> _State:
    """No link yet: the empty word ends at height 0 with no vertical link."""
    return 1, 0, 0, 0, 0


def _transfer(state: _State, pk: _Packing, handed: _Handed, record: _Handed) -> _State:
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


def _finish(state: _State, pk: _Packing, below: tuple[int, int]) -> int:
    """All cubes: the words of ``n`` links, and the half-squares on link ``n`` (the end
    flip ``E <-> N`` below the ceiling, ``E <-> S`` above the floor)."""
    e, vn, vs, pp, qp = state
    below_ceiling, above_floor = pk.mask(range(pk.heights - 1)), pk.mask(range(1, pk.heights))
    flips = (pp & below_ceiling) + (qp & above_floor)
    total: int = e + vn + vs + (flips << pk.y_shift) + (below[0] & below_ceiling) + (below[1] & above_floor)
    return total
