"""Arms of unit links in a grid: direction words, legality, moves.

:class:`Arm` is what the quadrant, strip and tunnel arms share: a state is a
*direction word* (link ``i``, 1-based from the base, faces ``E``, ``N`` or ``S``),
every joint stays at a height in ``0..width``, no ``N`` is next to an ``S``; moves
switch a corner or flip the end (:meth:`Arm.moves_at`, :meth:`Arm.apply`).  Each kind
of arm brings its PIP: the stacks of particle chains of the quadrant and the strip
(:mod:`robot_pip_planner.models.particle_arm`), the tunnel's coral PIP
(:mod:`robot_pip_planner.models.tunnel`); the concrete arms are in
:mod:`robot_pip_planner.models.arms`.

Examples
--------
>>> alternating_word(5, [2, 5])
'ENEES'
"""
from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from typing import Final


from ..errors import IllegalMoveError, InvalidInputError, InvalidStateError
from ..poset.intervals import Interval
from ..poset.pip import PIPView
from .base import Feature, Move, format_vertical, vertical_positions
from .geometry import HEIGHT, ArmGeometry
from .notation import max_state_chars, read_state
from ..text import excerpt
from .moves import MoveArrays, WireMove

__all__ = ["Arm", "ALIASES", "alternating_word"]

#: Letters accepted in direction words, and what they mean.
ALIASES = {"e": "E", "r": "E", "n": "N", "u": "N", "s": "S", "d": "S"}

_FOLD = {"N", "S"}


class Arm:
    """An arm of ``links`` unit links from a base at the lower-left corner of a grid
    of height ``width``; subclasses fix the alphabet and the PIP.

    Use :func:`make_arm` to build one.
    """

    name = "arm"
    alphabet = "ENS"

    def __init__(self, links: int, width: int) -> None:
        self.links = links
        self.width = width
        #: The longest state text :meth:`parse_state` reads (:func:`.notation.max_state_chars`).
        self.max_state_chars: Final = max_state_chars(links)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(links={self.links}, width={self.width})"

    @property
    def size(self) -> int:
        """Letters of a state word: the links."""
        return self.links

    #: What :attr:`size` counts.
    size_unit = "links"

    @property
    def geometry(self) -> ArmGeometry:
        """The arm's joints and grid."""
        return ArmGeometry(self.links, self.width, self.alphabet)

    @classmethod
    def own_width(cls, links: int) -> int:
        """The height of the grid of this kind of arm with ``links`` links."""
        raise NotImplementedError

    @classmethod
    def from_options(cls, links: int, width: int | None) -> Arm:
        """What :func:`~robot_pip_planner.models.arms.make_arm` calls: ``width`` must be
        omitted or equal :meth:`own_width`."""
        own = cls.own_width(links)
        if width is not None and width != own:
            raise InvalidInputError(f"the {cls.name} arm with {links} links has width {own}, not {width}")
        return cls(links, own)

    # ------------------------------------------------------------ states
    @property
    def home(self) -> str:
        """The horizontal arm, root of the built-in PIP."""
        return "E" * self.links

    def parse_state(self, text: str) -> str:
        """Read a state in any accepted notation and return its direction word.

        Accepted: a direction word of length ``links`` over ``E N S`` (any case;
        ``r u d`` are aliases); the vertical set, the positions of the vertical links
        (1-based, increasing) written ``{1,4,7,9}`` or ``1,4,7,9``; ``home`` or the empty
        string for the horizontal arm — the grammar of :mod:`.notation`.  Raises
        :class:`InvalidStateError` saying what is wrong.
        """
        got = read_state(text, self.links)
        if isinstance(got, tuple):
            return self.from_vertical(got) if got else self.home
        word = []
        for i, ch in enumerate(got, 1):
            d = ALIASES.get(ch.lower())
            if d is None or d not in self.alphabet:
                allowed = ", ".join(self.alphabet)
                raise InvalidStateError(
                    f"state {excerpt(text)}: {ch!r} at link {i} is not a direction of the {self.name} arm "
                    f"(allowed: {allowed}, or their aliases {self._alias_hint()}; or a vertical set like {{1,4}}, or 'home')"
                )
            word.append(d)
        w = "".join(word)
        self.check_word(w)
        return w

    def _alias_hint(self) -> str:
        return "/".join(k for k, v in ALIASES.items() if v in self.alphabet and k != v.lower())

    def check_word(self, word: str) -> None:
        """Raise :class:`InvalidStateError` unless ``word`` is a legal state."""
        why = self.illegality(word)
        if why:
            raise InvalidStateError(f"state {excerpt(word)}: {why}")

    def is_legal(self, word: str) -> bool:
        """Whether ``word`` is a state of this arm."""
        return self.illegality(word) is None

    def illegality(self, word: str) -> str | None:
        """Why ``word`` is not a state (``None`` if it is one)."""
        if len(word) != self.links:
            return f"has {len(word)} links; this {self.name} arm has {self.links}"
        h = 0
        for i, d in enumerate(word, 1):
            if d not in self.alphabet:
                return f"{d!r} at link {i} is not one of {', '.join(self.alphabet)}"
            h += HEIGHT[d]
            if h < 0:
                return f"link {i} goes below the floor of the grid"
            if h > self.width:
                return f"link {i} leaves the grid (height {h}; the grid is {self.width} high)"
            if i > 1 and {d, word[i - 2]} == {"N", "S"}:
                return f"links {i - 1} and {i} point {word[i - 2]} and {d}: the arm would fold back onto itself"
        return None

    def vertical(self, word: str) -> tuple[int, ...]:
        """The vertical set: positions of the vertical links, 1-based."""
        return vertical_positions(word)

    def describe_state(self, word: str) -> str:
        """The vertical set of ``word``, e.g. ``{1,4,7,9}``."""
        return format_vertical(vertical_positions(word))

    def state_json(self, word: str) -> str:
        """A state in JSON output: its direction word."""
        return word

    @property
    def title(self) -> str:
        """What the model is, for people: ``strip arm, 9 links``."""
        return f"{self.name} arm, {self.links} links"

    #: An arm lies in a plane grid and has joints.
    features = Feature.GRID | Feature.JOINTS

    #: The paper's symbol of the arm (``QR`` for QR_n), if it has one.
    paper_symbol: str | None = None

    @property
    def system_title(self) -> str:
        """The name of the arm as a reconfigurable system: ``strip arm SR_9`` (the
        paper's symbol), else ``tunnel arm, 9 links, width 2``."""
        if self.paper_symbol:
            return f"{self.name} arm {self.paper_symbol}_{self.links}"
        return f"{self.name} arm, {self.links} links, width {self.width}"

    def from_vertical(self, positions: Iterable[int]) -> str:
        """The state whose vertical links are at ``positions`` (its vertical set)."""
        pos = list(positions)
        for p in pos:
            if not 1 <= p <= self.links:
                raise InvalidStateError(
                    f"vertical position {p} is outside 1..{self.links} (a vertical set lists the vertical links, 1-based)"
                )
        if len(set(pos)) != len(pos):
            raise InvalidStateError(f"vertical set {pos} repeats a position")
        pos.sort()
        word = self._word_from_vertical(pos)
        self.check_word(word)
        return word

    def _word_from_vertical(self, pos: list[int]) -> str:
        raise NotImplementedError

    def random_state(self, rng: random.Random) -> str:
        """A random state, link by link: each link picks uniformly among the
        directions that keep the arm legal (subclasses may draw otherwise)."""
        word: list[str] = []
        h = 0
        for _ in range(self.links):
            prev = word[-1] if word else "E"
            options = [
                d
                for d in self.alphabet
                if 0 <= h + HEIGHT[d] <= self.width and {prev, d} != _FOLD
            ]
            d = rng.choice(options)
            word.append(d)
            h += HEIGHT[d]
        return "".join(word)

    # ------------------------------------------------------------- moves
    def moves_at(self, word: str) -> list[Move]:
        """Every single legal move in the (legal) state ``word``.

        Each candidate changes one height (the joint between the two switched links,
        or the end) and two adjacencies, so it is checked locally: O(links) in all.
        """
        n, top = self.links, self.width
        h = [0]
        for d in word:
            h.append(h[-1] + HEIGHT[d])

        def fits(i: int, d: str) -> bool:
            """Whether link ``i`` (0-based) may face ``d`` next to its unchanged neighbours."""
            return (i == 0 or {word[i - 1], d} != _FOLD) and (i + 1 >= n or {word[i + 1], d} != _FOLD)

        out = []
        for i in range(n - 1):
            a, b = word[i], word[i + 1]
            if a != b and "E" in (a, b) and 0 <= h[i] + HEIGHT[b] <= top:
                if (i == 0 or {word[i - 1], b} != _FOLD) and (i + 2 >= n or {word[i + 2], a} != _FOLD):
                    out.append(Move((i + 1, i + 2), a + b, b + a))
        last = word[-1]
        for d in (("N", "S") if last == "E" else ("E",)):
            if d in self.alphabet and 0 <= h[n - 1] + HEIGHT[d] <= top and fits(n - 1, d):
                out.append(Move((n,), last, d))
        return out

    def apply(self, word: str, moves: Sequence[Move]) -> str:
        """Apply simultaneous moves to ``word`` and return the new state.

        The moves must each be legal in ``word``, change pairwise disjoint links, and
        span a cube: every partial application must be legal too.  Otherwise
        :class:`IllegalMoveError` says which move or pair is at fault and nothing
        is applied.
        """
        legal = set(self.moves_at(word))
        for m in moves:
            if m not in legal:
                raise IllegalMoveError(self._why_illegal(word, m))
        ordered = sorted(moves, key=lambda m: m.links[0])
        for m1, m2 in zip(ordered, ordered[1:]):
            if m1.links[-1] >= m2.links[0]:
                raise IllegalMoveError(f"moves '{m1}' and '{m2}' both change link {m2.links[0]}")
            if m1.links[-1] + 1 == m2.links[0] and not self.is_legal(_apply_all(word, (m1, m2))):
                raise IllegalMoveError(
                    f"moves '{m1}' and '{m2}' do not commute in state {word!r}: "
                    "done together they would fold the arm"
                )
        return _apply_all(word, moves)

    def advance(self, word: str, moves: Iterable[Move]) -> str:
        """Apply moves known to be legal together (no checks): what a plan does."""
        return _apply_all(word, moves)

    def _why_illegal(self, word: str, m: Move) -> str:
        n = self.links
        if not isinstance(m, Move) or not m.links:
            return f"{m!r} is not a move"
        if len(m.links) == 2 and m.links[1] != m.links[0] + 1 or len(m.links) > 2:
            return f"move '{m}' must name one link or two consecutive links"
        if any(not 1 <= i <= n for i in m.links):
            return f"move '{m}' names a link outside 1..{n}"
        if len(m.links) == 1 and m.links[0] != n:
            return f"move '{m}' flips link {m.links[0]}, but only the end (link {n}) can flip"
        have = "".join(word[i - 1] for i in m.links)
        if have != m.from_dirs:
            return f"move '{m}' expects {m.from_dirs} at links {','.join(map(str, m.links))} but state {word!r} has {have}"
        return f"move '{m}' is not a legal move in state {word!r}"

    # --------------------------------------------------------------- PIP
    # Each kind of arm has its own PIP (the particle arms' chain stacks, the tunnel's
    # coral PIP): what the Model protocol asks of it.
    @property
    def pip(self) -> PIPView:
        """The PIP of the state complex rooted at :attr:`home`."""
        raise NotImplementedError

    def rank_if_cheap(self, word: str) -> int | None:
        """The rank of ``word`` when cheap (see the Model protocol)."""
        raise NotImplementedError

    def ideal(self, word: str) -> frozenset[int]:
        """The consistent order ideal of ``word``."""
        raise NotImplementedError

    def state(self, ideal: Iterable[int]) -> str:
        """The state of a consistent order ideal."""
        raise NotImplementedError

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` of the moves from ``a`` to ``b``."""
        raise NotImplementedError

    def move_arrays(self, iv: Interval) -> MoveArrays:
        """The moves of the elements of ``iv`` as arrays."""
        raise NotImplementedError

    def describe_element(self, i: int) -> Move:
        """The move that adds element ``i``."""
        raise NotImplementedError

    def element_slot(self, i: int) -> int | None:
        """The slot of element ``i``'s particle, if its moves are particle moves."""
        raise NotImplementedError

    def element_name(self, i: int) -> str:
        """A short name of element ``i``."""
        raise NotImplementedError

    def encode_move(self, move: Move) -> WireMove:
        """An arm's move travels as its links and their directions."""
        return WireMove(tuple(move.links), move.from_dirs, move.to_dirs)

    def decode_move(self, move: WireMove) -> Move:
        """The arm's move of a wire move (:meth:`apply` checks it)."""
        return Move(tuple(move.positions), move.before, move.after)

def alternating_word(links: int, pos: list[int]) -> str:
    """The word of a 1-high grid with vertical links at ``pos``: they alternate N, S, N, ...

    >>> alternating_word(9, [1, 4, 7, 9])
    'NEESEENES'
    """
    for p, q in zip(pos, pos[1:]):
        if q == p + 1:
            raise InvalidStateError(
                f"vertical positions {p} and {q} are adjacent: in the strip two vertical links never touch"
            )
    w = ["E"] * links
    for k, p in enumerate(pos):
        w[p - 1] = "S" if k % 2 else "N"
    return "".join(w)


def _apply_all(word: str, moves: Iterable[Move]) -> str:
    w = list(word)
    for m in moves:
        for i, d in zip(m.links, m.to_dirs):
            w[i - 1] = d
    return "".join(w)


