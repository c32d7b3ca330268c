"""The reconfigurable systems shipped with the package.

``hopping_particles(n)``    particles on ``n`` slots hop to an empty neighbour and enter or
                            leave at slot ``n`` (section ``sec:Qparticles``; equivalent to ``QR_n``).
``repellent_particles(n)``  the same, but particles keep distance 2 (section ``sec:Sparticles``;
                            equivalent to ``SR_n``).
``arm_system(name, n, w)``  the arms ``quadrant`` (``QR_n``), ``strip`` (``SR_n``) and ``tunnel``
                            (width ``w``) as reconfigurable systems on the path of ``n`` links.
``snake(l, m, n)``          the unpinned robotic snake ``U^l_{m,n}`` of section ``sec:notCAT(0)``.
``hexagonal_robot()``       the paper's metamorphic robot of five hexagonal cells in a tunnel of
                            width 3, read from the shipped YAML file (nothing about it is in Python).

Arm systems
-----------
The arm's legality is global (the height of a joint is a prefix sum), so a link is
labelled by its direction *and the height of its end*, e.g. ``N2``; then every move is
local.  A corner switch ``NE <-> EN`` of links ``i, i+1`` changes those two labels and
has a guard on links ``i-1`` and ``i+2``, which must not point ``S`` (the arm would fold
back) but may be ``E`` or ``N``; an end flip is guarded by link ``n-1`` likewise.  Without
``S`` in the alphabet (the quadrant) heights never bind and labels are plain directions.
States print as direction words.

Examples
--------
>>> from robot_pip_planner.systems.complex import explore
>>> explore(arm_system("strip", 5)).num_states     # Fibonacci F_7
13
>>> X = explore(snake(1, 1, 1)); X.num_states, X.f_vector   # one empty square
(4, (4, 4))
"""
from __future__ import annotations

from collections.abc import Callable, Hashable
from functools import cached_property
from typing import TypeAlias

from ..errors import InvalidInputError, InvalidStateError
from ..models.arms import ARMS, make_arm
from ..models.base import Move
from ..models.geometry import HEIGHT
from ..text import excerpt
from .model import Generator, ReconfigurableSystem, State
from .yaml_io import example_path, load_system

__all__ = [
    "ArmSystem",
    "arm_system",
    "hopping_particles",
    "repellent_particles",
    "snake",
    "hexagonal_robot",
    "SYSTEMS",
    "make_system",
]


#: Most unit squares (rows times columns) of the snake's grid.
MAX_SNAKE_SQUARES = 1000


def hopping_particles(n: int) -> ReconfigurableSystem:
    """Particles on slots ``1..n``; home: the empty board."""
    _check_size("slots", n)
    gens = [Generator(f"hop {i}-{i + 1}", (i, i + 1), (1, 0), (0, 1)) for i in range(1, n)]
    gens.append(Generator(f"enter {n}", (n,), (0,), (1,)))
    return ReconfigurableSystem(f"hopping particles on {n} slots", list(range(1, n + 1)), [0, 1], gens, [0] * n,
                                description="particles hop to an empty neighbouring slot; they enter and leave at the last slot")


def repellent_particles(n: int) -> ReconfigurableSystem:
    """Repellent particles (distance at least 2) on slots ``1..n``; home: the empty board."""
    _check_size("slots", n)
    gens = []
    for i in range(1, n):
        cells = [c for c in (i - 1, i, i + 1, i + 2) if 1 <= c <= n]
        a = {c: 0 for c in cells}
        b = dict(a)
        a[i], b[i + 1] = 1, 1
        gens.append(Generator(f"hop {i}-{i + 1}", tuple(cells), tuple(a[c] for c in cells), tuple(b[c] for c in cells)))
    last = tuple(c for c in (n - 1, n) if c >= 1)
    gens.append(Generator(f"enter {n}", last, (0,) * len(last), (0,) * (len(last) - 1) + (1,)))
    return ReconfigurableSystem(f"repellent particles on {n} slots", list(range(1, n + 1)), [0, 1], gens, [0] * n,
                                description="particles at distance at least 2 hop to a free slot; they enter and leave at the last slot")


def _check_size(what: str, n: int, lo: int = 1) -> None:
    if isinstance(n, bool) or not isinstance(n, int) or n < lo:
        raise InvalidInputError(f"the number of {what} must be an integer of at least {lo}, got {n!r}")


# --------------------------------------------------------------------- arms
class ArmSystem(ReconfigurableSystem):
    """An arm as a reconfigurable system whose states print as direction words."""

    arm_name: str = "arm"
    width: int = 0
    moves: dict[str, tuple[tuple[int, ...], str, str]] = {}

    def format_state(self, state: State) -> str:
        return "".join(str(a)[0] for a in state)

    def parse_state(self, text: str) -> State:
        self.check_state_text(text)
        s = text.strip().upper()
        if s in ("", "HOME"):
            return self.home
        return self.state_of_word(s)

    def state_of_word(self, word: str) -> State:
        """The labels of a direction word (with end heights where they are part of the label)."""
        if len(word) != len(self.vertices):
            raise InvalidStateError(f"state {excerpt(word)} has {len(word)} links; this arm has {len(self.vertices)}")
        if not self.with_heights:
            return self.state_from(list(word), what=f"state {excerpt(word)}")
        h, out = 0, []
        for d in word:
            if d not in HEIGHT:
                raise InvalidStateError(f"state {excerpt(word)}: {d!r} is not a direction")
            h += HEIGHT[d]
            out.append(f"{d}{h}")
        return self.state_from(out, what=f"state {excerpt(word)}")

    @cached_property
    def with_heights(self) -> bool:
        return any(len(str(a)) > 1 for a in self.labels)

    def move_of(self, g: Generator, side: int) -> Move:
        """The physical move of generator ``g`` applied where it shows local state ``side``."""
        links, d0, d1 = self.moves[g.name]
        return Move(links, d0, d1) if side == 0 else Move(links, d1, d0)


def arm_system(name: str, links: int, width: int | None = None) -> ArmSystem:
    """The registered arm ``name`` (:data:`~robot_pip_planner.models.arms.ARMS`: quadrant,
    strip, tunnel) with ``links`` links and ``width`` (default: the arm's own) as a
    reconfigurable system; the arm's own checks and messages."""
    arm = make_arm(name, links, width)
    b = _ArmSystemBuilder(arm.links, arm.width, arm.alphabet)
    b.corner_generators()
    b.end_generators()
    n = arm.links
    sys_ = ArmSystem(arm.system_title, list(range(1, n + 1)), b.labels(), b.gens, [b.lab("E", 0)] * n,
                     description=f"the {name} arm as a reconfigurable system on its links")
    sys_.arm_name = name
    sys_.width = arm.width
    sys_.moves = b.moves
    return sys_


#: An arm system's label of a link (``None``: no such link fits in the grid).
_Label: TypeAlias = str | None


class _ArmSystemBuilder:
    """The labels and generators of an arm of ``n`` links in a grid ``w`` high: a link's
    label is its direction and, when heights matter, the height where it ends."""

    def __init__(self, n: int, w: int, alphabet: str) -> None:
        self.n, self.w, self.alphabet = n, w, alphabet
        self.heights = "S" in alphabet or w < n
        self.gens: list[Generator] = []
        self.moves: dict[str, tuple[tuple[int, ...], str, str]] = {}

    def lab(self, d: str, h: int) -> str | None:
        """Label of a link pointing ``d`` and ending at height ``h`` (None if impossible)."""
        if not self.heights:
            return d
        start = h - HEIGHT[d]
        if not (0 <= h <= self.w and 0 <= start <= self.w):
            return None
        return f"{d}{h}"

    def labels(self) -> list[str]:
        if not self.heights:
            return list(self.alphabet)
        return [f"{d}{h}" for h in range(self.w + 1) for d in self.alphabet if self.lab(d, h) is not None]

    def add(self, gname: str, links_: tuple[int, ...], d0: str, d1: str,
            cells: dict[int, tuple[_Label, _Label]], guard: dict[int, list[_Label]]) -> None:
        fixed: dict[int, str] = {}
        real_guard: dict[int, frozenset[str]] = {}
        for v, labels in guard.items():
            allowed = [a for a in labels if a is not None]
            if not allowed:
                return
            if len(allowed) == 1:
                fixed[v] = allowed[0]
            else:
                real_guard[v] = frozenset(allowed)
        order = sorted(set(cells) | set(fixed))
        l0 = tuple(cells[c][0] if c in cells else fixed[c] for c in order)
        l1 = tuple(cells[c][1] if c in cells else fixed[c] for c in order)
        self.gens.append(Generator(gname, tuple(order), l0, l1, trace=tuple(sorted(cells)),
                                   guard=tuple(sorted(real_guard.items()))))
        self.moves[gname] = (links_, d0, d1)

    def corner_generators(self) -> None:
        """``NE <-> EN`` (and ``SE <-> ES``) on links ``i, i+1``, link ``i`` starting at height ``a``."""
        n, w, lab = self.n, self.w, self.lab
        for i in range(1, n):
            if not self.heights:
                self.add(f"NE-EN {i},{i + 1}", (i, i + 1), "NE", "EN", {i: ("N", "E"), i + 1: ("E", "N")}, {})
                continue
            for a in range(0, min(w, i - 1) + 1):
                if a + 1 <= w:
                    self.add(f"NE-EN {i},{i + 1} h{a}", (i, i + 1), "NE", "EN",
                             {i: (lab("N", a + 1), lab("E", a)), i + 1: (lab("E", a + 1), lab("N", a + 1))},
                             _guards(n, i, [lab("E", a), lab("N", a)], [lab("E", a + 1), lab("N", a + 2)]))
                if a >= 1:
                    self.add(f"SE-ES {i},{i + 1} h{a}", (i, i + 1), "SE", "ES",
                             {i: (lab("S", a - 1), lab("E", a)), i + 1: (lab("E", a - 1), lab("S", a - 1))},
                             _guards(n, i, [lab("E", a), lab("S", a)], [lab("E", a - 1), lab("S", a - 2)]))

    def end_generators(self) -> None:
        """``E <-> N`` (and ``E <-> S``) on the end link ``n``, starting at height ``a``."""
        n, w, lab = self.n, self.w, self.lab
        if not self.heights:
            self.add(f"E-N {n}", (n,), "E", "N", {n: ("E", "N")}, {})
            return
        for a in range(0, min(w, n - 1) + 1):
            prev = {n - 1: [lab("E", a), lab("N", a)]} if n > 1 else {}
            if a + 1 <= w:
                self.add(f"E-N {n} h{a}", (n,), "E", "N", {n: (lab("E", a), lab("N", a + 1))}, prev)
            if a >= 1 and "S" in self.alphabet:
                prev_s = {n - 1: [lab("E", a), lab("S", a)]} if n > 1 else {}
                self.add(f"E-S {n} h{a}", (n,), "E", "S", {n: (lab("E", a), lab("S", a - 1))}, prev_s)


def _guards(n: int, i: int, before: list[_Label], after: list[_Label]) -> dict[int, list[_Label]]:
    g: dict[int, list[_Label]] = {}
    if i - 1 >= 1:
        g[i - 1] = before
    if i + 2 <= n:
        g[i + 2] = after
    return g


# -------------------------------------------------------------------- snake
def snake(links: int, width: int, columns: int) -> ReconfigurableSystem:
    """The unpinned snake ``U^l_{m,n}``: ``links`` unit links in a grid of ``width`` rows
    and ``columns`` columns of unit squares.  Vertices are the grid's edges (label 1 where
    the snake lies); home: the snake lying along the bottom from the left corner.  Moves:
    switch a corner across its square, or flip an end by 90 degrees, never touching the
    rest of the snake."""
    _check_size("links", links)
    _check_size("rows (width)", width)
    _check_size("columns", columns)
    if links > columns:
        raise InvalidInputError(f"a snake of {links} links does not lie along the bottom of {columns} columns")
    if width * columns > MAX_SNAKE_SQUARES:
        raise InvalidInputError(f"a snake's grid of {width} x {columns} squares; at most "
                                f"MAX_SNAKE_SQUARES = {MAX_SNAKE_SQUARES}")
    m, n = width, columns

    def h(x: int, y: int) -> str | None:
        return _edge("h", x, y) if 0 <= x < n and 0 <= y <= m else None

    def v(x: int, y: int) -> str | None:
        return _edge("v", x, y) if 0 <= x <= n and 0 <= y < m else None

    def at(p: tuple[int, int]) -> set[str]:
        x, y = p
        return {e for e in (h(x, y), h(x - 1, y), v(x, y), v(x, y - 1)) if e}

    verts = ([_edge("h", x, y) for y in range(m + 1) for x in range(n)]
             + [_edge("v", x, y) for y in range(m) for x in range(n + 1)])
    gens = []
    for x in range(n):
        for y in range(m):
            # the box's corners and the two box edges at each
            low, high, left, right = _edge("h", x, y), _edge("h", x, y + 1), _edge("v", x, y), _edge("v", x + 1, y)
            corner = {(x, y): (low, left), (x + 1, y): (low, right), (x + 1, y + 1): (high, right),
                      (x, y + 1): (high, left)}
            if links >= 2:
                for c1, c2 in (((x, y), (x + 1, y + 1)), ((x + 1, y), (x, y + 1))):
                    tr1, tr2 = corner[c1], corner[c2]
                    ctx = sorted((at(c1) | at(c2)) - set(tr1) - set(tr2))
                    cells = tuple(tr1) + tuple(tr2) + tuple(ctx)
                    gens.append(Generator(f"corner {x},{y} {c1}-{c2}".replace(" ", ""), cells,
                                          (1, 1, 0, 0) + (0,) * len(ctx), (0, 0, 1, 1) + (0,) * len(ctx)))
            for p, (e1, e2) in corner.items():
                far1 = _other_end(e1, p)
                far2 = _other_end(e2, p)
                ctx = sorted((at(far1) - {e1}) | (at(far2) - {e2}))
                cells = (e1, e2) + tuple(ctx)
                gens.append(Generator(f"flip{p[0]},{p[1]}:{e1}-{e2}", cells, (1, 0) + (0,) * len(ctx),
                                      (0, 1) + (0,) * len(ctx)))
    home: dict[Hashable, Hashable] = {e: 0 for e in verts}
    for x in range(links):
        home[_edge("h", x, 0)] = 1
    return ReconfigurableSystem(f"snake U^{links}_{{{m},{n}}}", verts, [0, 1], gens, home,
                                description="the unpinned robotic snake; vertices are grid edges")


def _edge(kind: str, x: int, y: int) -> str:
    """The snake grid's edge ``h`` (horizontal, from ``(x, y)`` to ``(x + 1, y)``) or ``v``
    (vertical, up from ``(x, y)``)."""
    return f"{kind}{x},{y}"


def _other_end(edge: str, p: tuple[int, int]) -> tuple[int, int]:
    kind, rest = edge[0], edge[1:]
    x, y = (int(t) for t in rest.split(","))
    a, b = ((x, y), (x + 1, y)) if kind == "h" else ((x, y), (x, y + 1))
    return b if a == p else a


def hexagonal_robot() -> ReconfigurableSystem:
    """The paper's hexagonal metamorphic robot in a tunnel of width 3 (from YAML)."""
    return load_system(example_path("hexagonal_robot"))


#: Shipped systems by name: a builder taking (size, width, columns) keywords.
SYSTEMS: dict[str, Callable[..., ReconfigurableSystem]] = {
    "hopping": lambda links, **_: hopping_particles(links),
    "repellent": lambda links, **_: repellent_particles(links),
    **{name: (lambda links, width=None, name=name, **_: arm_system(name, links, width)) for name in ARMS},
    "snake": lambda links, width=None, columns=None, **_: snake(links, width or 1, columns or links),
    "hexagonal": lambda **_: hexagonal_robot(),
}


def make_system(name: str, links: int = 1, *, width: int | None = None, columns: int | None = None) -> ReconfigurableSystem:
    """A shipped system by name (see :data:`SYSTEMS`)."""
    try:
        build = SYSTEMS[name]
    except KeyError:
        raise InvalidInputError(f"unknown system {name!r} (choose from: {', '.join(SYSTEMS)})") from None
    return build(links=links, width=width, columns=columns)

