"""The declared interface of what the planner plans on, and the physical moves of an arm.

:class:`Model` is the one interface that the planner
(:func:`~robot_pip_planner.planning.planner.plan`), both ROS nodes, the message
conversions, the command line and the pictures use: a model has states (words, one
letter per link of an arm or vertex of a system), moves between them, the PIP of its
state complex rooted at :attr:`Model.home` (a :class:`~robot_pip_planner.poset.pip.PIPView`:
an ordinary :class:`~robot_pip_planner.poset.pip.PIP` or the lazy coral PIP of the
tunnel arm), the bijection between states and consistent order ideals (Theorem
``th:poset``), and a plane geometry or none.  The arms
(:mod:`~robot_pip_planner.models.arms`, :mod:`~robot_pip_planner.models.tunnel`) and
the systems (:mod:`~robot_pip_planner.systems.system_model`) and PIP files
(:mod:`~robot_pip_planner.models.pip_model`) implement it; the registry of arms is
:data:`robot_pip_planner.models.arms.ARMS`.

A :class:`Move` of an arm names the links it changes (1-based, consecutive) and their
directions before and after, e.g. the corner switch ``NE -> EN`` of links 3, 4 or the
end flip ``E -> N`` of link 9.  A system's move is a
:class:`~robot_pip_planner.systems.system_model.SystemMove`, a PIP file's a
:class:`~robot_pip_planner.models.pip_moves.PipMove`; all are :class:`ModelMove`.

An arm's state is labelled in the paper by its *vertical set*, the positions of its vertical links
(:func:`vertical_positions`), written ``{1,4,7,9}`` (:func:`format_vertical`).

Examples
--------
>>> m = Move((3, 4), "NE", "EN")
>>> m.inverse()
Move(links=(3, 4), from_dirs='EN', to_dirs='NE')
>>> m.to_json()
{'links': [3, 4], 'from': 'NE', 'to': 'EN'}
>>> str(m)
'links 3,4 NE->EN'
>>> vertical_positions("NEESEENES"), format_vertical(vertical_positions("NEESEENES"))
((1, 4, 7, 9), '{1,4,7,9}')
"""
from __future__ import annotations

import enum
from collections.abc import Iterable, Sequence
from typing import Any, Protocol, TypeVar

from ..errors import InvalidInputError
from ..poset.intervals import Interval
from ..poset.pip import PIP, PIPView
from ..poset.reroot import reroot
from ..text import excerpt
from .moves import Move, MoveArrays, MoveTable, WireMove

__all__ = [
    "AnyModel",
    "Feature",
    "Geometry",
    "Model",
    "ModelMove",
    "Move",
    "MoveArrays",
    "MoveTable",
    "PIPView",
    "WireMove",
    "format_vertical",
    "require_geometry",
    "rooted_pip",
    "vertical_positions",
]


def vertical_positions(word: str) -> tuple[int, ...]:
    """The vertical set of a direction word: the 1-based positions of its vertical links
    (for the particle views, the slots holding a particle).

    >>> vertical_positions("EENEN")
    (3, 5)
    """
    return tuple(i for i, d in enumerate(word, 1) if d != "E")


def format_vertical(positions: Iterable[int]) -> str:
    """A vertical set as the paper writes it: ``{1,4,7,9}`` (``{}`` for none).

    >>> format_vertical([2, 5]), format_vertical(())
    ('{2,5}', '{}')
    """
    return "{" + ",".join(map(str, positions)) + "}"


class Feature(enum.Flag):
    """What a model can do besides planning (:attr:`Model.features`): consumers ask
    for the feature they need, never whether a model is an arm.

    >>> Feature.JOINTS in Feature.GRID | Feature.JOINTS, Feature.GRID in Feature.NONE
    (True, False)
    """

    NONE = 0
    #: Unit links in a plane grid with walls (:attr:`Model.geometry`): states written as
    #: direction words and vertical sets, the arm's pictures, markers and particle view,
    #: a grid's width in ``ArmState``.
    GRID = enum.auto()
    #: Joints: a URDF robot model, ``joint_states`` and joint trajectories.
    JOINTS = enum.auto()


class Geometry(Protocol):
    """An arm's plane geometry (:class:`~robot_pip_planner.models.geometry.ArmGeometry`):
    ``links`` unit links in a grid ``width`` high, facing the letters of ``directions``."""

    @property
    def links(self) -> int: ...

    @property
    def width(self) -> int: ...

    @property
    def directions(self) -> str: ...

    @property
    def extent(self) -> tuple[int, int, int, int]: ...

    def points(self, word: str) -> list[tuple[int, int]]: ...


_M = TypeVar("_M", bound="ModelMove")


class ModelMove(Protocol):
    """What every model's move offers: its inverse, a JSON form and a one-line text."""

    def inverse(self: _M) -> _M:
        """The move that undoes this one."""
        ...

    def to_json(self) -> dict[str, Any]:
        """The move as a JSON object (the CLI's ``steps`` entries)."""
        ...


M = TypeVar("M", bound=ModelMove)


class Model(Protocol[M]):
    """A reconfigurable robot the planner plans on (see the module docstring).

    States are words of :attr:`size` letters; ``M`` is the model's move type.  The laws
    (checked for every model by ``test/models/test_model_contract.py``):
    ``state(ideal(w)) == w``; every move of :meth:`moves_at` applied and then its inverse
    gives the state back; :meth:`describe_element` ``(i)`` applied to a state whose ideal
    lacks ``i`` (and holds its lower covers) gives the state whose ideal adds ``i``.
    """

    @property
    def name(self) -> str:
        """The model's name (``strip``, ``tunnel``, a system's name)."""
        ...

    @property
    def size(self) -> int:
        """Letters of a state word: the links of an arm, the vertices of a system (a PIP
        file's model: its elements; its states are sets of names, not words)."""
        ...

    @property
    def size_unit(self) -> str:
        """What :attr:`size` counts, the key of the size in JSON output: ``links``,
        ``vertices`` (a system) or ``elements`` (a PIP file)."""
        ...

    @property
    def width(self) -> int | None:
        """The height of the grid an arm lives in; ``None`` for a model without a grid."""
        ...

    @property
    def home(self) -> str:
        """The root state of :attr:`pip` (the horizontal arm, a system's home)."""
        ...

    @property
    def pip(self) -> PIPView:
        """The PIP of the state complex rooted at :attr:`home`."""
        ...

    @property
    def features(self) -> Feature:
        """What the model can do besides planning (:class:`Feature`)."""
        ...

    @property
    def geometry(self) -> Geometry | None:
        """The arm's plane geometry (joints, grid): present exactly when
        :attr:`features` has :attr:`Feature.GRID` (use :func:`require_geometry`)."""
        ...

    @property
    def max_state_chars(self) -> int:
        """The longest state text :meth:`parse_state` accepts: longer text is refused
        with :class:`InvalidStateError` before it is read (an arm's:
        :func:`~robot_pip_planner.models.notation.max_state_chars` of its links)."""
        ...

    def parse_state(self, text: str) -> str:
        """A state in any accepted notation, as its word; :class:`InvalidStateError` if
        none (at most :attr:`max_state_chars` characters)."""
        ...

    def is_legal(self, word: str) -> bool:
        """Whether ``word`` is a state."""
        ...

    def describe_state(self, word: str) -> str:
        """The state for people, next to its word: an arm's vertical set ``{1,4,7,9}``, a
        system's word itself."""
        ...

    def state_json(self, word: str) -> Any:
        """The state in JSON output: its word (a PIP file's model: the sorted list of
        its elements)."""
        ...

    @property
    def title(self) -> str:
        """What the model is, for people: ``strip arm, 9 links``, ``system 'name' (24
        vertices)``, ``PIP file p.json (4 elements)``."""
        ...

    def ideal(self, word: str) -> frozenset[int]:
        """The consistent order ideal of :attr:`pip` of state ``word``."""
        ...

    def state(self, ideal: Iterable[int]) -> str:
        """The state of a consistent order ideal (inverse of :meth:`ideal`)."""
        ...

    def rank_if_cheap(self, word: str) -> int | None:
        """The rank of state ``word`` in the poset of states (``def:posetR``): its
        distance from home, ``len(ideal(word))``, when it can be told in time linear in
        :attr:`size` without building the ideal; ``None`` when it cannot."""
        ...

    def moves_at(self, word: str) -> list[M]:
        """Every single legal move in state ``word``."""
        ...

    def apply(self, word: str, moves: Sequence[M]) -> str:
        """Apply simultaneous moves, checked (:class:`IllegalMoveError` says why not)."""
        ...

    def advance(self, word: str, moves: Iterable[M]) -> str:
        """Apply moves known to be legal together, unchecked (what a plan does)."""
        ...

    def describe_element(self, i: int) -> M:
        """The move that adds PIP element ``i`` to an ideal."""
        ...

    def element_name(self, i: int) -> str:
        """A short name of PIP element ``i`` for people."""
        ...

    def element_slot(self, i: int) -> int | None:
        """In the particle views (sections ``sec:Qparticles``, ``sec:Sparticles``): the
        slot to which PIP element ``i``'s move brings its particle; ``None`` for a model
        whose elements are not particle moves."""
        ...

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` of the moves between the states ``a`` and ``b`` (Proposition
        ``prop:reroot``): the ideal of ``b`` in the PIP rerooted at ``a``."""
        ...

    def move_arrays(self, iv: Interval) -> MoveTable | None:
        """The moves adding the elements of ``iv`` as arrays, in ``iv``'s order (an arm's
        :class:`MoveArrays`, a PIP file's toggles), or ``None`` for a model that plans
        with move objects (a system)."""
        ...

    def encode_move(self, move: M) -> WireMove:
        """The move's wire form: the 1-based positions of the letters it changes and the
        letters there before and after (how a move travels in messages and bags)."""
        ...

    def decode_move(self, move: WireMove) -> M:
        """Inverse of :meth:`encode_move` (:class:`IllegalMoveError` if no move matches)."""
        ...


#: A model with any move type (what consumers take).
AnyModel = Model[Any]


def require_geometry(model: AnyModel, what: str) -> Geometry:
    """The plane geometry of ``model``, which ``what`` needs; an
    :class:`~robot_pip_planner.errors.InvalidInputError` for a model without one.

    >>> from robot_pip_planner.models.arms import make_arm
    >>> require_geometry(make_arm("strip", 3), "a picture").extent
    (0, 3, 0, 1)
    """
    geometry = model.geometry
    if geometry is None or Feature.GRID not in model.features:
        raise InvalidInputError(f"{excerpt(model.title)} has no arm geometry (no joints, no grid): "
                                f"{what} needs one")
    return geometry


def rooted_pip(model: AnyModel, word: str) -> PIP:
    """The whole PIP of ``model`` rooted at the state ``word`` (Corollary ``cor:reroot``):
    :attr:`Model.pip` materialized (an :class:`InvalidInputError` if it is too large)
    and rerooted unless ``word`` is :attr:`Model.home`.

    >>> from robot_pip_planner.models.arms import make_arm
    >>> rooted_pip(make_arm("strip", 4), "ENEE").covers()
    [(1, 0), (2, 1), (4, 5), (3, 5)]
    """
    ideal = model.ideal(word)
    whole = model.pip.materialize()
    return reroot(whole, ideal) if ideal else whole
