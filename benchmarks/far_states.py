"""Far goal states for the benchmarks: the end of a long plan from ``home``.

``quadrant``: every link north (the ideal is the whole PIP QP_n).  ``strip``: vertical
links at 1, 3, 5, ... (the whole SP_n).  ``tunnel``: the zigzag ``N^w E S^w E N^w ...``,
climbing to the roof and back down as often as the links allow.
"""
from __future__ import annotations


def far_state(name: str, n: int, width: int | None = None) -> str:
    """A state far from ``home`` of the arm ``name`` with ``n`` links.

    >>> far_state("quadrant", 3), far_state("strip", 5), far_state("tunnel", 7, 2)
    ('NNN', 'NESEN', 'NNESSEN')
    """
    if name == "quadrant":
        return "N" * n
    w = 1 if name == "strip" else width
    out, d = [], "N"
    while len(out) < n:
        out += [d] * w + ["E"]
        d = "S" if d == "N" else "N"
    return "".join(out[:n])
