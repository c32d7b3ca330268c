"""The positive arm in the pyramid ``Pyr_n`` and the unfolding of Fibonacci paths
into F-paths (Proposition ``prop:model2``).

``Pyr_n`` stacks strips of lengths ``n, n-2, n-4, ...``, each centred on the one
below: row ``r`` is ``[r, n-r] x [r, r+1]``.  An *F-path* takes steps ``N`` and
``E`` from the lower-left corner, never two ``N`` in a row.  Unfolding a state of
``SR_n`` flips the rest of the arm upward at every vertical link from the second
on, so every vertical link becomes ``N``; folding alternates them ``N, S, N, ...``.

Examples
--------
>>> unfold("NEESEENES")
'NEENEENEN'
>>> fold("NEENEENEN")
'NEESEENES'
>>> is_f_path("NEENEENEN", 9), is_f_path("NNE", 3)
(True, False)
"""
from __future__ import annotations

from ..models.base import Move

__all__ = ["fold", "in_pyramid", "is_f_path", "pyramid_apply", "pyramid_moves_at", "unfold"]


def unfold(word: str) -> str:
    """The F-path of a strip state: every vertical link turned north."""
    return word.replace("S", "N")


def fold(fpath: str) -> str:
    """The strip state of an F-path: vertical links alternate ``N``, ``S``."""
    out, k = [], 0
    for d in fpath:
        if d == "N":
            out.append("N" if k % 2 == 0 else "S")
            k += 1
        else:
            out.append(d)
    return "".join(out)


def in_pyramid(fpath: str, n: int) -> bool:
    """Whether every link of the NE-path lies in the closed region ``Pyr_n``."""
    x = y = 0
    rows = [(r, n - r) for r in range((n + 1) // 2)]  # row r spans x in [r, n - r]

    def edge_ok(x0: int, y0: int, x1: int, y1: int) -> bool:
        return any(0 <= r < len(rows) and rows[r][0] <= min(x0, x1) and max(x0, x1) <= rows[r][1] for r in ((y0 - 1, y0) if y0 == y1 else (y0,)))

    for d in fpath:
        nx_, ny = (x + 1, y) if d == "E" else (x, y + 1)
        if d not in "EN" or not edge_ok(x, y, nx_, ny):
            return False
        x, y = nx_, ny
    return True


def is_f_path(fpath: str, n: int) -> bool:
    """An NE-path of length ``n`` in ``Pyr_n`` with no two consecutive ``N``."""
    return len(fpath) == n and "NN" not in fpath and in_pyramid(fpath, n)


def pyramid_moves_at(fpath: str) -> list[Move]:
    """The restricted moves of the positive arm in ``Pyr_n``: an ``NE``/``EN`` switch
    whose neighbouring links (where they exist) face east, and an end flip ``E``/``N``
    whose previous link (if any) faces east."""
    n = len(fpath)
    out = []
    for i in range(n - 1):
        pair = fpath[i : i + 2]
        if pair in ("NE", "EN") and (i == 0 or fpath[i - 1] == "E") and (i + 2 == n or fpath[i + 2] == "E"):
            out.append(Move((i + 1, i + 2), pair, pair[::-1]))
    if n == 1 or fpath[-2] == "E":
        out.append(Move((n,), fpath[-1], "N" if fpath[-1] == "E" else "E"))
    return out


def pyramid_apply(fpath: str, move: Move) -> str:
    """The F-path after one move."""
    w = list(fpath)
    for i, d in zip(move.links, move.to_dirs, strict=True):
        w[i - 1] = d
    return "".join(w)
