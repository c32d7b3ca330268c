"""Plane geometry of an arm: joint coordinates, the grid, partial moves, particles.

Pure functions of direction words (no plotting library): the pictures
(:mod:`robot_pip_planner.draw.render`) and the RViz markers of the simulated arm use the
same code.  The base sits at ``(0, 0)``, the lower-left corner of the grid; a link
facing ``E`` goes one unit in ``+x``, ``N`` in ``+y``, ``S`` in ``-y``.  The arm in
space (a corner switch lifts its middle joint over the plane) is
:mod:`robot_pip_planner.models.motion`; its shadow on the plane is what this module draws.

Partial moves (the ``time`` metric lets every move of a step run at once, and a
point inside a cube of the state complex is a set of partially done moves):

* a *corner switch* of links ``i, i+1`` keeps joints ``i-1`` and ``i+1`` fixed and
  carries the middle joint across the unit square they span, from one corner to the
  opposite one.  It is the plane shadow of the rigid flip of the two links about the
  square's diagonal: at ``fraction`` ``f`` the joint sits at
  ``centre + cos(pi f) (start - centre)`` (both links keep length 1 in space);
* an *end flip* turns the last link about the previous joint by ``90 f`` degrees,
  the short way.

The particle view (sections ``sec:Qparticles`` and ``sec:Sparticles`` of the paper):
vertical link ``a`` is a particle in slot ``a`` of a board of ``n`` slots.

Drawn sizes (the RViz markers and the URDF robot model,
:mod:`robot_pip_planner.models.urdf`, share them): a grid unit is :data:`UNIT` metres, a link
is :data:`LINK_WIDTH` units thick, a joint :data:`JOINT_DIAMETER` units wide, and the
workspace is closed by the four :func:`grid_walls` just outside the grid.

Examples
--------
The paper's states ``3568`` of ``QR_9`` and ``1479`` of ``SR_9``:

>>> arm_points("EENENNENE")
[(0, 0), (1, 0), (2, 0), (2, 1), (3, 1), (3, 2), (3, 3), (4, 3), (4, 4), (5, 4)]
>>> particle_slots("NEESEENES")
(1, 4, 7, 9)
>>> grid_extent(9, 1)
(0, 9, 0, 1)

Half-way through flipping the end of ``EE`` up:

>>> from robot_pip_planner.models.base import Move
>>> [(round(x, 3), round(y, 3)) for x, y in interpolated_points("EE", [Move((2,), "E", "N")], 0.5)]
[(0.0, 0.0), (1.0, 0.0), (1.707, 0.707)]
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from ..errors import IllegalMoveError, InvalidInputError
from .base import vertical_positions

__all__ = [
    "HEIGHT",
    "JOINT_DIAMETER",
    "LINK_WIDTH",
    "STEP",
    "UNIT",
    "WALL_HEIGHT",
    "WALL_THICKNESS",
    "ArmGeometry",
    "MoveLike",
    "Particle",
    "Wall",
    "arm_points",
    "check_move",
    "direction_angle",
    "grid_extent",
    "grid_lines",
    "grid_walls",
    "interpolated_points",
    "link_vectors",
    "move_fractions",
    "moving_links",
    "particle_hop",
    "particle_positions",
    "particle_slots",
]

#: Unit vector of each direction.
STEP: dict[str, tuple[int, int]] = {"E": (1, 0), "N": (0, 1), "S": (0, -1)}

#: How much a link facing each direction raises the arm.
HEIGHT: dict[str, int] = {d: dy for d, (_, dy) in STEP.items()}

#: Metres per grid unit (the length of a link) in the markers and the robot model.
UNIT = 0.1
#: Thickness of a link, in grid units (the markers' line width, the model's boxes).
LINK_WIDTH = 0.15
#: Diameter of a joint, in grid units (the markers' spheres, the model's cylinders).
JOINT_DIAMETER = 0.3
#: Thickness of a wall, in grid units.
WALL_THICKNESS = 0.1
#: Height of a wall above and below the plane of the arm, in grid units.
WALL_HEIGHT = 0.5


class MoveLike(Protocol):
    """What the geometry reads of a move: its links and their directions before and after."""

    @property
    def links(self) -> tuple[int, ...]: ...

    @property
    def from_dirs(self) -> str: ...

    @property
    def to_dirs(self) -> str: ...


@dataclass(frozen=True)
class ArmGeometry:
    """The plane geometry of an arm of ``links`` unit links in a grid ``width`` high
    whose links face the ``directions`` (what
    :attr:`~robot_pip_planner.models.base.Model.geometry` is for an arm).

    >>> g = ArmGeometry(links=3, width=1)
    >>> g.extent, g.points("NES"), g.directions
    ((0, 3, 0, 1), [(0, 0), (0, 1), (1, 1), (1, 0)], 'ENS')
    """

    links: int
    width: int
    #: The directions a link may face (``EN`` in the quadrant, ``ENS`` in a strip or tunnel).
    directions: str = "ENS"

    def __post_init__(self) -> None:
        for what, v in (("links", self.links), ("width", self.width)):
            if v < 1:
                raise InvalidInputError(f"{what} must be a positive integer, got {v!r}")

    @property
    def extent(self) -> tuple[int, int, int, int]:
        """``(xmin, xmax, ymin, ymax)`` of the grid."""
        return (0, self.links, 0, self.width)

    def points(self, word: str) -> list[tuple[int, int]]:
        """The base, every joint and the tip of the state ``word``."""
        return arm_points(word)


def _step(d: str) -> tuple[int, int]:
    try:
        return STEP[d]
    except KeyError:
        raise InvalidInputError(f"{d!r} is not a direction (E, N or S)") from None


def arm_points(word: str) -> list[tuple[int, int]]:
    """The base, every joint and the tip of the arm ``word``: ``len(word) + 1`` points.

    >>> arm_points("NES")
    [(0, 0), (0, 1), (1, 1), (1, 0)]
    """
    x = y = 0
    pts = [(0, 0)]
    for d in word:
        dx, dy = _step(d)
        x, y = x + dx, y + dy
        pts.append((x, y))
    return pts


class HasGeometry(Protocol):
    """Something that may have an arm's geometry: a model or a plan."""

    @property
    def geometry(self) -> ArmGeometry | None: ...


def grid_extent(arm: HasGeometry | int, width: int | None = None) -> tuple[int, int, int, int]:
    """``(xmin, xmax, ymin, ymax)`` of the grid: of a model's or a plan's
    :class:`ArmGeometry`, or of ``arm`` links in a grid ``width`` high.
    Raises :class:`ValueError` for a model without geometry or a grid of no size.

    >>> grid_extent(6, 2)
    (0, 6, 0, 2)
    """
    if isinstance(arm, int):
        if width is None:
            raise InvalidInputError("a grid needs a width (its height)")
        return ArmGeometry(arm, width).extent
    geometry = arm.geometry
    if geometry is None:
        raise InvalidInputError(f"{arm!r} has no grid")
    return geometry.extent


def move_fractions(moves: Sequence[MoveLike], fraction: float | Sequence[float]) -> list[float]:
    """One fraction per move: ``fraction`` itself, or its entries (one per move), each
    checked to be in ``[0, 1]``.

    >>> from robot_pip_planner.models.base import Move
    >>> move_fractions([Move((1,), "E", "N"), Move((3, 4), "NE", "EN")], 0.5)
    [0.5, 0.5]
    """
    if isinstance(fraction, (int, float, np.floating, np.integer)):
        if not 0.0 <= fraction <= 1.0:
            raise InvalidInputError(f"fraction must be between 0 and 1, got {fraction!r}")
        out = [float(fraction)] * len(moves)
    else:
        out = [float(f) for f in fraction]
        if len(out) != len(moves):
            raise InvalidInputError(f"{len(out)} fractions for {len(moves)} moves")
    for f in out:
        if not 0.0 <= f <= 1.0:
            raise InvalidInputError(f"fraction must be between 0 and 1, got {f!r}")
    return out


def link_vectors(word: str, moves: Iterable[MoveLike] = (), fraction: float | Sequence[float] = 0.0) -> np.ndarray:
    """The ``len(word) x 2`` array of link vectors with ``moves`` done to ``fraction``
    (one number for all, or one per move: a point of the geodesic runs its moves at
    different paces).

    The moves are legal in ``word``, on disjoint links, and span a cube (a step of a
    plan, or the moves in progress at a point of the state complex).
    Raises :class:`ValueError` if a move does not fit ``word``.
    """
    moves = list(moves)
    fracs = move_fractions(moves, fraction)
    n = len(word)
    vec = np.array([_step(d) for d in word], dtype=float).reshape(n, 2)
    for m, f in zip(moves, fracs, strict=True):
        check_move(word, m)
        if len(m.links) == 2:
            i = m.links[0] - 1
            a = np.array(_step(m.from_dirs[0]), dtype=float)
            b = np.array(_step(m.from_dirs[1]), dtype=float)
            centre = (a + b) / 2
            mid = centre + math.cos(math.pi * f) * (a - centre)
            vec[i] = mid
            vec[i + 1] = a + b - mid
        elif len(m.links) == 1:
            i = m.links[0] - 1
            a0, a1 = _step(m.from_dirs)
            b0, b1 = _step(m.to_dirs)
            cross = a0 * b1 - a1 * b0  # +1: counter-clockwise
            t = cross * f * math.pi / 2
            c, s = math.cos(t), math.sin(t)
            vec[i] = (c * a0 - s * a1, s * a0 + c * a1)
    return vec


def check_move(word: str, move: MoveLike) -> None:
    """Raise :class:`IllegalMoveError` unless ``move`` is a corner switch or an end flip
    whose letters before fit ``word`` (what the geometry can draw; legality in the grid
    is the arm's business).

    >>> from robot_pip_planner.models.base import Move
    >>> check_move("EN", Move((1, 2), "EN", "NE"))
    >>> check_move("EN", Move((2,), "E", "N"))
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.IllegalMoveError: move links 2 E->N does not fit the state 'EN'
    """
    n = len(word)
    have = "".join(word[i - 1] for i in move.links if 1 <= i <= n)
    if have != move.from_dirs or len(move.to_dirs) != len(move.links):
        raise IllegalMoveError(f"move {move} does not fit the state {word!r}")
    if len(move.links) == 2:
        a, b = move.from_dirs[0], move.from_dirs[1]
        if move.links[1] != move.links[0] + 1 or move.to_dirs != b + a or a == b or "E" not in (a, b):
            raise IllegalMoveError(f"move {move} is not a corner switch")
    elif len(move.links) == 1:
        if move.links[0] != n or {move.from_dirs, move.to_dirs} not in ({"E", "N"}, {"E", "S"}):
            raise IllegalMoveError(f"move {move} is not a quarter turn of the last link")
    else:
        raise IllegalMoveError(f"move {move} must change one or two links")


def interpolated_points(word: str, moves: Iterable[MoveLike] = (),
                        fraction: float | Sequence[float] = 0.0) -> list[tuple[float, float]]:
    """Joint coordinates of ``word`` with the simultaneous ``moves`` done to ``fraction``
    (``0``: ``word`` itself; ``1``: the state after the step; or one fraction per move).

    >>> from robot_pip_planner.models.base import Move
    >>> interpolated_points("NE", [Move((1, 2), "NE", "EN")], 1.0)
    [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]
    """
    vec = link_vectors(word, moves, fraction)
    pts = np.vstack([np.zeros((1, 2)), np.cumsum(vec, axis=0)])
    pts = np.round(pts, 12) + 0.0  # no -0.0, no 0.9999999999
    return [(float(x), float(y)) for x, y in pts]


def moving_links(moves: Iterable[MoveLike]) -> set[int]:
    """The links (1-based) that ``moves`` change.

    >>> from robot_pip_planner.models.base import Move
    >>> sorted(moving_links([Move((3, 4), "NE", "EN"), Move((9,), "E", "N")]))
    [3, 4, 9]
    """
    return {i for m in moves for i in m.links}


#: The slots (1-based) holding a particle: the vertical set, the vertical links.
particle_slots = vertical_positions


def particle_hop(move: MoveLike, n: int) -> tuple[int, int]:
    """The slots a move carries its particle from and to on a board of ``n`` slots
    (``n + 1``: off the board, where a particle enters or leaves by an end flip).

    >>> from robot_pip_planner.models.base import Move
    >>> particle_hop(Move((3, 4), "EN", "NE"), 9), particle_hop(Move((9,), "E", "S"), 9)
    ((4, 3), (10, 9))
    """
    if len(move.links) == 1:
        return (n + 1, n) if move.from_dirs == "E" else (n, n + 1)
    i, j = move.links
    return (j, i) if move.from_dirs[0] == "E" else (i, j)


class Particle(NamedTuple):
    """A particle on the board: its (possibly fractional) slot and its link's direction."""

    slot: float
    direction: str


def particle_positions(word: str, moves: Sequence[MoveLike] = (),
                       fraction: float | Sequence[float] = 0.0) -> list[Particle]:
    """The particles of ``word`` with the ``moves`` done to ``fraction`` (one number,
    or one per move).

    A corner switch hops a particle one slot (left for ``EV -> VE``); an end flip
    lets a particle enter at slot ``n`` from slot ``n + 1`` (off the board) or leave
    that way.

    >>> from robot_pip_planner.models.base import Move
    >>> particle_positions("EEN", [Move((2, 3), "EN", "NE")], 0.25)
    [Particle(slot=2.75, direction='N')]
    >>> particle_positions("EE", [Move((2,), "E", "S")], 0.5)
    [Particle(slot=2.5, direction='S')]
    """
    moves = list(moves)
    fracs = move_fractions(moves, fraction)
    n = len(word)
    moved: dict[int, Particle] = {}  # keyed by the particle's slot in ``word`` (n + 1: entering)
    for m, f in zip(moves, fracs, strict=True):
        if len(m.links) == 2:
            i = m.links[0]
            if m.from_dirs[0] == "E":  # E V -> V E: particle at i + 1 hops to i
                moved[i + 1] = Particle(i + 1 - f, m.from_dirs[1])
            else:  # V E -> E V: particle at i hops to i + 1
                moved[i] = Particle(i + f, m.from_dirs[0])
        elif len(m.links) == 1:
            if m.from_dirs == "E":
                moved[n + 1] = Particle(n + 1 - f, m.to_dirs)
            else:
                moved[n] = Particle(n + f, m.from_dirs)
    out = [moved.get(a, Particle(float(a), word[a - 1])) for a in particle_slots(word)]
    if n + 1 in moved:
        out.append(moved[n + 1])
    return out



def direction_angle(d: str) -> float:
    """The angle (radians, counter-clockwise from ``E``) of a link facing ``d``.

    >>> direction_angle("E"), direction_angle("N") == math.pi / 2, direction_angle("S") == -math.pi / 2
    (0.0, True, True)
    """
    dx, dy = _step(d)
    return math.atan2(dy, dx)


def grid_lines(extent: tuple[int, int, int, int]) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The segments of the unit grid of ``extent`` (``(xmin, xmax, ymin, ymax)``, as
    :func:`grid_extent` gives it): every vertical line, then every horizontal one.

    >>> grid_lines((0, 2, 0, 1))
    [((0, 0), (0, 1)), ((1, 0), (1, 1)), ((2, 0), (2, 1)), ((0, 0), (2, 0)), ((0, 1), (2, 1))]
    """
    xmin, xmax, ymin, ymax = extent
    return ([((x, ymin), (x, ymax)) for x in range(xmin, xmax + 1)]
            + [((xmin, y), (xmax, y)) for y in range(ymin, ymax + 1)])


class Wall(NamedTuple):
    """A wall of the workspace: an axis-parallel rectangle of the plane (grid units)."""

    name: str
    xmin: float
    ymin: float
    xmax: float
    ymax: float

    @property
    def centre(self) -> tuple[float, float]:
        return ((self.xmin + self.xmax) / 2, (self.ymin + self.ymax) / 2)

    @property
    def size(self) -> tuple[float, float]:
        return (self.xmax - self.xmin, self.ymax - self.ymin)


def grid_walls(extent: tuple[int, int, int, int]) -> list[Wall]:
    """The four walls around the grid of ``extent`` (the tunnel's floor and ceiling, the
    back wall behind the base and the front wall past the reach of the arm), each
    :data:`WALL_THICKNESS` thick with its inner face half a joint (``JOINT_DIAMETER / 2``)
    outside the grid, so that an arm lying along a side just touches it.

    >>> [(w.name, w.ymin, w.ymax) for w in grid_walls((0, 3, 0, 1))][:2]
    [('floor', -0.25, -0.15), ('ceiling', 1.15, 1.25)]
    """
    xmin, xmax, ymin, ymax = extent
    c, t = JOINT_DIAMETER / 2, WALL_THICKNESS
    lo_x, hi_x, lo_y, hi_y = xmin - c, xmax + c, ymin - c, ymax + c
    return [
        Wall("floor", lo_x - t, lo_y - t, hi_x + t, lo_y),
        Wall("ceiling", lo_x - t, hi_y, hi_x + t, hi_y + t),
        Wall("back", lo_x - t, lo_y, lo_x, hi_y),
        Wall("front", hi_x, lo_y, hi_x + t, hi_y),
    ]
