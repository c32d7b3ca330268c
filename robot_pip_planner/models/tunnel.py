"""The robotic arm in a tunnel of width ``w`` and its PIP, the *coral PIP*.

The arm (Ardila, Bastidas, Ceballos, Guo): ``n`` unit links from a base at the lower
left corner of a tunnel of height ``w``; links face ``E``, ``N`` or ``S``, every joint
stays at a height in ``0..w`` and no ``N`` is next to an ``S``.  Moves switch two
consecutive links of different directions or flip the end by 90 degrees.  For
``w = 1`` this is the strip arm ``SR_n``.

The coral PIP, rooted at the horizontal arm
-------------------------------------------
Elements are pairs ``(S, f)``: ``S`` a word over ``N, E, S`` (a chain of boxes, the
first implicit; each letter puts the next box north, east or south of the previous
one) and ``f >= 0``.  Reading ``S``, a walking direction starts *up* and flips at each
``E``; ``N`` is allowed only while up, ``S`` only while down, and the row of every box
(``#N - #S`` so far) stays in ``0..w-1``.  ``(S, f)`` exists iff
``cost(S) + f <= n`` with ``cost(S) = len(S) + 1 + #E(S)``.

* Order: ``(S1, f1) <= (S2, f2)`` iff ``S1`` is a prefix of ``S2`` and ``f1 >= f2``; the
  covers are ``(S, f) < (S, f-1)`` and ``(S, f) < (S X, f)``.
* Inconsistent: words that are not prefix-comparable.  The minimal pairs are
  ``(S V, fmax) , (S E, fmax)`` where ``V`` is the vertical continuation of ``S``.
* A state's ideal: let link ``k`` be the ``k``-th vertical link, ``v_k`` the number of
  ``E`` links before it and ``S_k`` the word whose ``j``-th letter compares vertical
  links ``j`` and ``j+1`` (their direction if equal, ``E`` if they differ).  The ideal
  is the down-closure of the elements ``(S_{k-1 letters}, v_k - #E)``.
* Moves: adding ``(S, f)`` with ``f = fmax(S)`` flips the end from ``E`` to the vertical
  direction after ``S``; otherwise it moves that vertical link one place towards the
  base, switching links ``p, p+1`` with ``p = f + #E(S) + len(S) + 1``.

The PIP grows exponentially with ``n`` for ``w >= 2`` (for ``w = 2``, ``n = 100`` it has
about ``8 * 10^9`` elements) while a state's ideal has at most ``n^2`` elements.  So
:class:`CoralPIP` is *lazy*: elements are numbered by a depth-first order of the word
tree, computed from subtree sizes, and covers and partners are produced on demand.
Up to :data:`MATERIALIZE_LIMIT` elements :attr:`TunnelArm.pip` is an ordinary
:class:`~robot_pip_planner.poset.pip.PIP` with the same numbering.

Examples
--------
>>> arm = TunnelArm(links=5, width=2)
>>> len(arm.pip), arm.pip.minimal_inconsistent_pairs_names()[:1]
(16, [(('N', 3), ('E', 2))])
>>> w = arm.parse_state("NNEES")
>>> arm.ideal_generators(w), len(arm.ideal(w))
([('', 0), ('N', 0), ('NE', 1)], 10)
>>> arm.state(arm.ideal(w)) == w
True
>>> arm.describe_element(arm.pip.index(("", 4)))
Move(links=(5,), from_dirs='E', to_dirs='N')
>>> big = TunnelArm(links=300, width=3)
>>> big.pip.size > 10**30, len(big.ideal("N" * 3 + "E" * 297))
(True, 897)
"""
from __future__ import annotations

import sys
from collections.abc import Callable, Hashable, Iterable
from functools import cache, cached_property
from typing import Any, cast

import numpy as np

from ..errors import InvalidInputError, InvalidStateError, PipPlannerError
from ..poset.intervals import Interval
from ..poset.pip import PIP, PIPView
from .base import Move
from .grid import Arm, alternating_word
from .moves import MoveArrays

__all__ = ["DEFAULT_WIDTH", "MATERIALIZE_LIMIT", "MAX_WIDTH", "CoralPIP", "TunnelArm"]

#: Coral PIPs up to this many elements are built as ordinary PIP objects.
MATERIALIZE_LIMIT = 200_000

#: Width of the tunnel when none is given.
DEFAULT_WIDTH = 2

#: Largest tunnel width accepted.
MAX_WIDTH = 64


class CoralPIP:
    """The coral PIP of the arm with ``links`` links in a tunnel of width ``width``, lazily.

    It is a :class:`~robot_pip_planner.poset.pip.PIPView` (covers and partners element by
    element); :meth:`materialize` builds the whole PIP when it is small enough.
    """

    def __init__(self, links: int, width: int) -> None:
        self.n = int(links)
        self.w = int(width)
        self._node: dict[str, tuple[bool, int, int, int]] = {"": (True, 0, 1, 0)}
        self._name_cache: dict[int, tuple[str, int]] = {}

    def __repr__(self) -> str:
        return f"CoralPIP(links={self.n}, width={self.w}: {self.size} elements)"

    # ------------------------------------------------------------ the tree
    def children(self, up: bool, row: int, cost: int) -> list[tuple[str, bool, int, int]]:
        out: list[tuple[str, bool, int, int]] = []
        if up and row + 1 <= self.w - 1:
            out.append(("N", up, row + 1, cost + 1))
        elif not up and row - 1 >= 0:
            out.append(("S", up, row - 1, cost + 1))
        out.append(("E", not up, row, cost + 2))
        return [c for c in out if c[3] <= self.n]

    @cached_property
    def _subtree(self) -> Callable[[bool, int, int], int]:
        n = self.n

        @cache
        def size(up: bool, row: int, cost: int) -> int:
            if cost > n:
                return 0
            return n - cost + 1 + sum(size(u, r, c) for _, u, r, c in self.children(up, row, cost))

        return size

    @cached_property
    def size(self) -> int:
        """The exact number of elements (may exceed any machine integer)."""
        self._warm()
        return self._subtree(True, 0, 1)

    def _warm(self) -> None:
        # fill the size cache bottom-up so deep recursion never happens
        for cost in range(self.n, 0, -1):
            for up in (True, False):
                for row in range(self.w):
                    self._subtree(up, row, cost)

    def __len__(self) -> int:
        if self.size > sys.maxsize:
            raise PipPlannerError(
                f"the coral PIP of {self.n} links in width {self.w} has {self.size} elements, more than len() "
                "can report; use .size"
            )
        return self.size

    def node(self, word: str) -> tuple[bool, int, int, int]:
        """``(up, row, cost, offset)`` of a word (its elements are ``offset + fmax - f``)."""
        got = self._node.get(word)
        if got is not None:
            return got
        up, row, cost, off = self.node(word[:-1])
        off += self.n - cost + 1
        for letter, u, r, c in self.children(up, row, cost):
            if letter == word[-1]:
                res = (u, r, c, off)
                self._node[word] = res
                return res
            off += self._subtree(u, r, c)
        raise InvalidInputError(f"{word!r} is not a word of the coral PIP (links {self.n}, width {self.w})")

    def fmax(self, word: str) -> int:
        """Largest ``f`` with ``(word, f)`` an element."""
        return self.n - self.node(word)[2]

    def rank(self, word: str, f: int) -> int:
        """The id of element ``(word, f)``."""
        fm = self.fmax(word)
        if not 0 <= f <= fm:
            raise InvalidInputError(f"({word!r}, {f}) is not an element of the coral PIP (f must be in 0..{fm})")
        r = self.node(word)[3] + fm - f
        self._name_cache[r] = (word, f)
        return r

    def name(self, i: int) -> tuple[str, int]:
        """Element ``i`` as ``(word, f)``."""
        got = self._name_cache.get(i)
        if got is not None:
            return got
        i0 = i
        if not 0 <= i < self.size:
            raise InvalidInputError(f"element {i} is outside 0..{self.size - 1}")
        self._warm()
        word, up, row, cost = "", True, 0, 1
        while True:
            own = self.n - cost + 1
            if i < own:
                res = (word, self.n - cost - i)
                break
            i -= own
            for letter, u, r, c in self.children(up, row, cost):
                s = self._subtree(u, r, c)
                if i < s:
                    word, up, row, cost = word + letter, u, r, c
                    break
                i -= s
        if len(self._name_cache) > 4_000_000:
            self._name_cache.clear()
        self._name_cache[i0] = res
        return res

    def index(self, name: Hashable) -> int:
        """The id of the element with this name ``(word, f)``."""
        word, f = cast(tuple[str, int], name)
        return self.rank(word, int(f))

    @property
    def names(self) -> _LazyNames:
        """All names, lazily."""
        return _LazyNames(self)

    # --------------------------------------------------------- relations
    def lower_covers(self, i: int) -> list[int]:
        word, f = self.name(i)
        out: list[int] = []
        if f < self.fmax(word):
            out.append(self.rank(word, f + 1))
        if word:
            out.append(self.rank(word[:-1], f))
        return out

    def upper_covers(self, i: int) -> list[int]:
        word, f = self.name(i)
        out: list[int] = []
        if f > 0:
            out.append(self.rank(word, f - 1))
        up, row, cost, _ = self.node(word)
        for letter, _u, _r, c in self.children(up, row, cost):
            if f <= self.n - c:
                out.append(self.rank(word + letter, f))
        return out

    def inconsistent_partners(self, i: int) -> list[int]:
        word, f = self.name(i)
        out: list[int] = []
        if not word or f != self.fmax(word):
            return out
        parent = word[:-1]
        up, row, cost, _ = self.node(parent)
        for letter, _u, _r, c in self.children(up, row, cost):
            if letter != word[-1]:
                out.append(self.rank(parent + letter, self.n - c))
        return out

    @property
    def has_inconsistent_pairs(self) -> bool:
        return self.w >= 2 and self.n >= 3

    # ------------------------------------------------------- materialize
    def materialize(self, *, limit: int = MATERIALIZE_LIMIT) -> PIP:
        """The whole PIP as a :class:`~robot_pip_planner.poset.pip.PIP` (same element ids)."""
        if self.size > limit:
            raise InvalidInputError(
                f"the coral PIP of {self.n} links in width {self.w} has {self.size} elements, more than {limit}"
            )
        names: list[tuple[str, int]] = [("", 0)] * self.size
        covers: list[np.ndarray] = []
        inc: list[tuple[int, int]] = []
        stack = [""]
        while stack:
            word = stack.pop()
            up, row, cost, off = self.node(word)
            fm = self.n - cost
            for j in range(fm + 1):
                names[off + j] = (word, fm - j)
            if fm > 0:
                steps = np.arange(fm, dtype=np.int64)
                covers.append(np.stack([off + steps, off + steps + 1], axis=1))
            kids = self.children(up, row, cost)
            tops = []
            for letter, _u, _r, c in kids:
                child = word + letter
                _, _, _, coff = self.node(child)
                fmc = self.n - c
                f = np.arange(fmc + 1, dtype=np.int64)
                covers.append(np.stack([off + fm - f, coff + fmc - f], axis=1))
                tops.append(coff)
                stack.append(child)
            if len(tops) == 2:
                inc.append((min(tops), max(tops)))
        cov = np.concatenate(covers) if covers else np.zeros((0, 2), dtype=np.int64)
        return PIP(self.size, cov, inc, names=names, validate=self.size <= 5000)


class _LazyNames:
    def __init__(self, pip: CoralPIP) -> None:
        self._pip = pip

    def __getitem__(self, i: int) -> tuple[str, int]:
        return self._pip.name(i)


class TunnelArm(Arm):
    """The arm with ``links`` links in a tunnel of width ``width`` (its PIP: the coral PIP)."""

    name = "tunnel"
    alphabet = "ENS"

    def __init__(self, links: int, width: int) -> None:
        if isinstance(width, bool) or not isinstance(width, (int, np.integer)) or not 1 <= width <= MAX_WIDTH:
            raise InvalidInputError(f"the tunnel's width must be an integer in 1..{MAX_WIDTH}, got {width!r}")
        super().__init__(int(links), int(width))

    @classmethod
    def from_options(cls, links: int, width: int | None) -> TunnelArm:
        """What :func:`~robot_pip_planner.models.arms.make_arm` calls (width :data:`DEFAULT_WIDTH` if omitted)."""
        return cls(links, DEFAULT_WIDTH if width is None else width)

    @cached_property
    def coral(self) -> CoralPIP:
        """The lazy coral PIP."""
        return CoralPIP(self.links, self.width)

    @cached_property
    def pip(self) -> PIPView:
        """The coral PIP: an ordinary PIP up to :data:`MATERIALIZE_LIMIT` elements, else lazy."""
        if self.coral.size <= MATERIALIZE_LIMIT:
            return self.coral.materialize()
        return self.coral

    def _word_from_vertical(self, pos: list[int]) -> str:
        if self.width == 1:  # the strip: vertical links alternate N, S, N, ...
            return alternating_word(self.links, pos)
        raise InvalidStateError(
            f"in a tunnel of width {self.width} the positions of the vertical links do not determine the state; "
            "give a direction word (E/N/S per link)"
        )

    # ------------------------------------------------------ state <-> ideal
    def ideal_generators(self, word: str) -> list[tuple[str, int]]:
        """The elements ``(S_k, f_k)`` of the vertical links whose down-closure is the ideal."""
        out = []
        letters = ""
        prev = None
        e_links = 0
        e_in_word = 0
        for d in word:
            if d == "E":
                e_links += 1
                continue
            if prev is not None:
                c = d if d == prev else "E"
                letters += c
                e_in_word += c == "E"
            out.append((letters, e_links - e_in_word))
            prev = d
        return out

    def rank_if_cheap(self, word: str) -> int | None:
        """Not cheap: the coral PIP's ideals are counted element by element."""
        return None

    def ideal(self, word: str) -> frozenset[int]:
        self.check_word(word)
        coral = self.coral
        out: list[int] = []
        for S, f in self.ideal_generators(word):
            fm = coral.fmax(S)
            out.extend(coral.rank(S, g) for g in range(fm, f - 1, -1))
        return frozenset(out)

    def state(self, ideal: Iterable[int]) -> str:
        coral = self.coral
        s = frozenset(int(x) for x in ideal)
        low: dict[str, int] = {}
        for x in s:
            S, f = coral.name(x)
            if S not in low or f < low[S]:
                low[S] = f
        if not low:
            return self.home
        T = max(low, key=len)
        words = [T[:k] for k in range(len(T) + 1)]
        if any(w not in low for w in words) or len(low) != len(words):
            raise InvalidInputError("the set is not a consistent order ideal of the coral PIP")
        dirs = ["N"]
        for c in T:
            dirs.append(dirs[-1] if c in "NS" else ("S" if dirs[-1] == "N" else "N"))
        w = ["E"] * self.links
        for k, S in enumerate(words):
            v = low[S] + S.count("E")
            pos = v + k  # 0-based position of the (k+1)-th vertical link
            if pos >= self.links:
                raise InvalidInputError("the set is not a consistent order ideal of the coral PIP")
            w[pos] = dirs[k]
        word = "".join(w)
        if not self.is_legal(word) or self.ideal(word) != s:
            raise InvalidInputError("the set is not a consistent order ideal of the coral PIP")
        return word

    def interval_between(self, a: str, b: str) -> Interval:
        """The interval ``B`` from ``a`` to ``b`` (legal words), built run by run
        (:func:`~robot_pip_planner.models.coral_interval.coral_interval`)."""
        from .coral_interval import coral_interval

        return coral_interval(self, a, b)

    def move_arrays(self, iv: Interval) -> MoveArrays:
        """The moves of the elements of ``iv`` as arrays (from its runs when it has them)."""
        if iv.data is None:
            return MoveArrays.of([self.describe_element(x) for x in iv.elements])
        from .coral_interval import coral_move_arrays

        return coral_move_arrays(self, cast("list[Any]", iv.data))

    def describe_element(self, i: int) -> Move:
        S, f = self.coral.name(i)
        up = S.count("E") % 2 == 0
        d = "N" if up else "S"
        if f == self.coral.fmax(S):
            return Move((self.links,), "E", d)
        p = f + S.count("E") + len(S) + 1
        return Move((p, p + 1), "E" + d, d + "E")

    def element_slot(self, i: int) -> int | None:
        """The coral PIP's elements are not particle moves."""
        return None

    def element_name(self, i: int) -> str:
        S, f = self.coral.name(i)
        return f"({S or '-'},{f})"

