"""The interval ``B`` of two states of the tunnel arm, straight from their words.

A state's ideal in the coral PIP (:mod:`robot_pip_planner.models.tunnel`) is, for each
prefix ``S_k`` of one word ``T`` (``k`` below the number of vertical links), the run of
elements ``(S_k, f)`` with ``f_k <= f <= fmax(S_k)``: consecutive ids.  So the symmetric
difference of two ideals is at most one run per word of either chain, each all undo or
all do, and every cover of ``B`` joins two runs in one of four patterns (the chain of a
run, a word and its parent, a word and its child, the minimal inconsistent pair of two
sibling words).  :func:`coral_interval` builds ``B`` from these runs with array
operations: a few dictionary look-ups per word, none per element.

Examples
--------
>>> from robot_pip_planner.models.tunnel import TunnelArm
>>> from robot_pip_planner.poset.intervals import interval
>>> arm = TunnelArm(links=6, width=2)
>>> iv = coral_interval(arm, "NNEESE", "ENNEEE")
>>> ref = interval(arm.pip, arm.ideal("NNEESE"), arm.ideal("ENNEEE"))
>>> iv.elements == ref.elements, iv.undo == ref.undo, len(iv)
(True, True, 4)
>>> all(sorted(iv.lower[x]) == sorted(ref.lower[x]) for x in iv.elements)
True
"""
from __future__ import annotations

from typing import Any, NamedTuple, Protocol

import numpy as np

from ..poset.csr import from_pairs
from ..poset.intervals import Interval
from .moves import MoveArrays

__all__ = ["Run", "coral_interval", "coral_move_arrays"]

_INT64_MAX = 2**63 - 1


class _Tunnel(Protocol):
    """What the run-by-run interval reads of a :class:`~robot_pip_planner.models.tunnel.TunnelArm`."""

    @property
    def links(self) -> int: ...

    @property
    def coral(self) -> Any: ...

    def ideal_generators(self, word: str) -> list[tuple[str, int]]: ...


class Run(NamedTuple):
    """The elements ``(word, f)``, ``lo <= f <= hi``, of ``B``: ids ``first .. first+length-1``
    (decreasing ``f``) at positions ``pos .. pos+length-1``."""

    word: str
    undo: bool
    lo: int
    hi: int
    fmax: int
    first: int
    pos: int = 0

    @property
    def length(self) -> int:
        """How many elements the run holds."""
        return self.hi - self.lo + 1

    def at(self, f: Any) -> Any:
        """Positions of the elements ``(word, f)``."""
        return self.pos + self.hi - f


def _runs(arm: _Tunnel, a: str, b: str) -> list[Run]:
    coral = arm.coral
    coral.size  # noqa: B018 - fills the subtree sizes bottom-up
    la, lb = dict(arm.ideal_generators(a)), dict(arm.ideal_generators(b))
    out = []
    for S in list(la) + [S for S in lb if S not in la]:
        fm = coral.fmax(S)
        fa, fb = la.get(S), lb.get(S)
        if fb is None and fa is not None:
            lo, hi, undo = fa, fm, True
        elif fa is None and fb is not None:
            lo, hi, undo = fb, fm, False
        elif fa is not None and fb is not None and fa != fb:
            lo, hi, undo = min(fa, fb), max(fa, fb) - 1, fa < fb
        else:
            continue
        out.append(Run(S, undo, lo, hi, fm, coral.node(S)[3] + fm - hi))
    out.sort(key=lambda r: r.first)
    pos = np.cumsum([0] + [r.length for r in out]).tolist()
    return [r._replace(pos=p) for r, p in zip(out, pos[:-1], strict=True)]


def _join(owner: Run, lower: Run, lo: int, hi: int, shift: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Edges from ``(owner.word, f)`` down to ``(lower.word, f + shift)``, ``lo <= f <= hi``."""
    f = np.arange(max(lo, owner.lo, lower.lo - shift), min(hi, owner.hi, lower.hi - shift) + 1)
    return owner.at(f), lower.at(f + shift)


def _edges(arm: _Tunnel, runs: list[Run]) -> tuple[np.ndarray, np.ndarray]:
    by_word = {r.word: r for r in runs}
    pairs = []
    for r in runs:
        # the run's own chain: (S, f) > (S, f + 1) to do, (S, f) > (S, f - 1) to undo
        pairs.append(_join(r, r, r.lo, r.hi, -1 if r.undo else 1))
        if r.undo:  # an upper cover (S X, f) inside I_a becomes a lower cover
            for child in _child_words(arm, r.word):
                c = by_word.get(child)
                if c is not None and c.undo:
                    pairs.append(_join(r, c, r.lo, r.hi))
            continue
        if not r.word:
            continue
        parent = by_word.get(r.word[:-1])
        if parent is not None and not parent.undo:
            pairs.append(_join(r, parent, r.lo, r.hi))
        if r.hi == r.fmax:  # the top of a word to do is above its sibling's top, undone
            for sib in _child_words(arm, r.word[:-1]):
                s = by_word.get(sib)
                if sib != r.word and s is not None and s.undo and s.hi == s.fmax:
                    pairs.append((np.array([r.at(r.fmax)]), np.array([s.at(s.fmax)])))
    owners = np.concatenate([p[0] for p in pairs]) if pairs else np.zeros(0, dtype=np.int64)
    lower = np.concatenate([p[1] for p in pairs]) if pairs else np.zeros(0, dtype=np.int64)
    return owners.astype(np.int64), lower.astype(np.int64)


def _child_words(arm: _Tunnel, word: str) -> list[str]:
    up, row, cost, _ = arm.coral.node(word)
    return [word + letter for letter, *_ in arm.coral.children(up, row, cost)]


def coral_interval(arm: _Tunnel, a: str, b: str) -> Interval:
    """The interval ``B`` from state ``a`` to state ``b`` (legal words) of a
    :class:`~robot_pip_planner.models.tunnel.TunnelArm`, equal to
    :func:`~robot_pip_planner.poset.intervals.interval` on its ideals; ``data`` holds
    the runs (for :func:`coral_move_arrays`)."""
    runs = _runs(arm, a, b)
    m = sum(r.length for r in runs)
    owners, lower = _edges(arm, runs)
    low_ptr, low = from_pairs(m, owners, lower)
    undo = np.repeat([r.undo for r in runs], [r.length for r in runs]).astype(bool)
    if runs and runs[-1].first + runs[-1].length - 1 > _INT64_MAX:
        return Interval(undo, low_ptr, low, segments=[(r.first, r.length) for r in runs], data=runs)
    ids = np.arange(m, dtype=np.int64)
    if runs:
        ids += np.repeat(np.array([r.first - r.pos for r in runs], dtype=np.int64), [r.length for r in runs])
    return Interval(undo, low_ptr, low, ids=ids, data=runs)


def coral_move_arrays(arm: _Tunnel, runs: list[Run]) -> MoveArrays:
    """The moves (adding each element, as :meth:`TunnelArm.describe_element`) of the
    positions of ``B`` given by its runs."""
    counts = [r.length for r in runs]
    f = np.repeat([r.hi for r in runs], counts) - (np.arange(sum(counts)) - np.repeat([r.pos for r in runs], counts))
    n_e = np.repeat([r.word.count("E") for r in runs], counts)
    length = np.repeat([len(r.word) for r in runs], counts)
    flip = f == np.repeat([r.fmax for r in runs], counts)
    v = np.where(n_e % 2 == 0, ord("N"), ord("S")).astype(np.uint8)
    e = np.full(len(f), ord("E"), dtype=np.uint8)
    zero = np.zeros(len(f), dtype=np.uint8)
    link = np.where(flip, arm.links, f + n_e + length + 1).astype(np.int64)
    return MoveArrays(link, np.where(flip, 1, 2).astype(np.int8),
                      np.stack([e, np.where(flip, zero, v)], axis=1), np.stack([v, np.where(flip, zero, e)], axis=1))
