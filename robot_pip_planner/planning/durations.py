"""How long each move of a plan takes: duration models, and the seconds of every move of ``B``.

The paper's least time (section ``sec:optimization``) counts every move as one unit of
time.  A real arm is slower near its base, and an end flip (a quarter turn of one link)
is not a corner switch (two links turned over together), so a :class:`Durations` gives
every move its own duration in seconds, as a product of terms:

``Seconds(2.5)``                   every move 2.5 s (the default: the planner's ``move_duration``)
``PerLink((3, 2.5, 2, 1.5))``      link ``i``'s seconds, base to tip, one number per link
``Linear(3, 1)``                   link 1 takes 3 s, link ``n`` 1 s, linear in between
``ByKind(corner=1.5, flip=0.5)``   by kind of move: a corner switch, an end flip
``ByName("element", ...)``         a PIP file's moves by element name (alone, not in a product)
``ByName("generator", ...)``       a system's moves by generator name (alone)

The text and JSON forms are in :mod:`robot_pip_planner.planning.duration_forms`
(``linear:3..1*kind:corner=1,flip=0.5``).  A move and its inverse take equally long.
With a per-link rule a corner switch of links ``i, i+1`` takes ``max(d_i, d_{i+1})``: the
two links turn over together as one rigid body (about the axis through joints ``i-1``
and ``i+1``), so the move goes as fast as the slower of them allows -- with a rule that
slows down towards the base, the base-side link's duration, the link that carries the
rest of the arm.  An end flip of link ``n`` takes ``d_n``.

:func:`move_durations` gives the seconds of every element of an interval ``B`` (its
positions), in time linear in ``|B|`` for an arm (from its
:class:`~robot_pip_planner.models.moves.MoveArrays`).

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("strip", links=4)
>>> iv = arm.interval_between("EEEE", "ENEE")     # links 4 E->N, 3,4 EN->NE, 2,3 EN->NE
>>> move_durations(arm, iv, Durations((Linear(4.0, 1.0),))).tolist()   # links take 4, 3, 2, 1 s
[1.0, 2.0, 3.0]
>>> move_durations(arm, iv, Durations((Linear(4.0, 1.0), ByKind(1.0, 0.5)))).tolist()
[0.5, 2.0, 3.0]
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np

from ..errors import InvalidInputError
from ..models.base import AnyModel
from ..models.moves import MoveArrays
from ..poset.intervals import Interval
from ..text import excerpt

__all__ = [
    "MAX_MOVE_SECONDS",
    "MIN_MOVE_SECONDS",
    "NAME_KEYS",
    "ByKind",
    "ByName",
    "Durations",
    "Linear",
    "PerLink",
    "Seconds",
    "Term",
    "move_durations",
    "uniform_durations",
]

#: Shortest duration of a move that a duration model may give, in seconds.
MIN_MOVE_SECONDS = 1e-6
#: Longest duration of a move that a duration model may give, in seconds (11.6 days).
MAX_MOVE_SECONDS = 1e6
#: The keys by which a move's JSON names it, for :class:`ByName`.
NAME_KEYS: tuple[str, ...] = ("element", "generator")


def _text(x: float) -> str:
    """A number as the text forms write it: shortest round trip, no trailing ``.0``.

    >>> _text(2.0), _text(0.25), _text(1e-06)
    ('2', '0.25', '1e-06')
    """
    s = repr(float(x))
    return s[:-2] if s.endswith(".0") else s


@dataclass(frozen=True)
class Seconds:
    """Every move takes ``value`` seconds (a factor, in a product)."""

    value: float

    def extremes(self) -> tuple[float, float]:
        return self.value, self.value

    def text(self) -> str:
        return _text(self.value)

    def to_json(self) -> dict[str, Any]:
        return {"seconds": self.value}


def _by_links(seconds: np.ndarray, arrays: MoveArrays) -> np.ndarray:
    """Per move: its link's seconds for an end flip, the larger of its two links' for a
    corner switch (the two links turn together)."""
    first = seconds[arrays.link - 1]
    second = seconds[np.minimum(arrays.link, len(seconds) - 1)]
    out: np.ndarray = np.where(arrays.nl == 2, np.maximum(first, second), first)
    return out


@dataclass(frozen=True)
class PerLink:
    """Link ``i`` (1-based, from the base) takes ``values[i-1]`` seconds; one value per link."""

    values: tuple[float, ...]

    def extremes(self) -> tuple[float, float]:
        return min(self.values), max(self.values)

    def link_seconds(self, links: int) -> np.ndarray:
        if links != len(self.values):
            raise InvalidInputError(f"durations per link give {len(self.values)} numbers for an arm of {links} links; "
                                    "give one number per link, base to tip")
        return np.array(self.values, dtype=np.float64)

    def factors(self, arrays: MoveArrays, links: int) -> np.ndarray:
        return _by_links(self.link_seconds(links), arrays)

    def text(self) -> str:
        return "links:" + ",".join(map(_text, self.values))

    def to_json(self) -> dict[str, Any]:
        return {"links": list(self.values)}


@dataclass(frozen=True)
class Linear:
    """Link 1 takes ``base`` seconds, link ``n`` takes ``tip``, linearly in between (one
    link: ``base``)."""

    base: float
    tip: float

    def extremes(self) -> tuple[float, float]:
        return min(self.base, self.tip), max(self.base, self.tip)

    def link_seconds(self, links: int) -> np.ndarray:
        if links == 1:
            return np.array([self.base])
        out: np.ndarray = self.base + (self.tip - self.base) * np.arange(links) / (links - 1)
        return out

    def factors(self, arrays: MoveArrays, links: int) -> np.ndarray:
        return _by_links(self.link_seconds(links), arrays)

    def text(self) -> str:
        return f"linear:{_text(self.base)}..{_text(self.tip)}"

    def to_json(self) -> dict[str, Any]:
        return {"linear": [self.base, self.tip]}


@dataclass(frozen=True)
class ByKind:
    """A corner switch takes ``corner`` seconds, an end flip ``flip``."""

    corner: float
    flip: float

    def extremes(self) -> tuple[float, float]:
        return min(self.corner, self.flip), max(self.corner, self.flip)

    def factors(self, arrays: MoveArrays, links: int) -> np.ndarray:
        out: np.ndarray = np.where(arrays.nl == 2, self.corner, self.flip)
        return out

    def text(self) -> str:
        return f"kind:corner={_text(self.corner)},flip={_text(self.flip)}"

    def to_json(self) -> dict[str, Any]:
        return {"kind": {"corner": self.corner, "flip": self.flip}}


@dataclass(frozen=True)
class ByName:
    """Moves by the name their JSON gives under ``key`` (``element``: a PIP file's,
    ``generator``: a system's): ``entries`` pairs names with seconds, ``default`` is for
    the others (``None``: every move must be named).  :meth:`of` builds one from a mapping."""

    key: Literal["element", "generator"]
    entries: tuple[tuple[str, float], ...]
    default: float | None = None

    @classmethod
    def of(cls, key: Literal["element", "generator"], table: Mapping[str, float],
           default: float | None = None) -> ByName:
        return cls(key, tuple(table.items()), default)

    @cached_property
    def table(self) -> dict[str, float]:
        """``name -> seconds``."""
        return dict(self.entries)

    def extremes(self) -> tuple[float, float]:
        values = [*self.table.values(), *([] if self.default is None else [self.default])]
        return min(values), max(values)

    def text(self) -> str:
        entries = [f"{name}={_text(v)}" for name, v in self.entries]
        return f"{self.key}:" + ",".join(entries + ([] if self.default is None else [_text(self.default)]))

    def to_json(self) -> dict[str, Any]:
        return {self.key: dict(self.table)} | ({} if self.default is None else {"default": self.default})


#: One term of a :class:`Durations` product.
Term = Seconds | PerLink | Linear | ByKind | ByName


@dataclass(frozen=True)
class Durations:
    """A duration model: every move takes the product of its terms' seconds.

    ``str(d)`` is its text form, :meth:`to_json` its JSON form
    (:mod:`~robot_pip_planner.planning.duration_forms` reads both back).

    >>> d = Durations((Linear(2.0, 1.0), ByKind(1.0, 0.5)))
    >>> str(d), d.to_json(), d.extremes(), d.uniform
    ('linear:2..1*kind:corner=1,flip=0.5', {'linear': [2.0, 1.0], 'kind': {'corner': 1.0, 'flip': 0.5}}, (0.5, 2.0), None)
    >>> uniform_durations(0.25).uniform
    0.25
    """

    terms: tuple[Term, ...]

    def __str__(self) -> str:
        return "*".join(t.text() for t in self.terms)

    def to_json(self) -> dict[str, Any]:
        """The JSON form: one key per term (:class:`ByName` with ``default``)."""
        out: dict[str, Any] = {}
        for t in self.terms:
            out |= t.to_json()
        return out

    def extremes(self) -> tuple[float, float]:
        """Bounds on any move's duration: the products of the terms' smallest and largest."""
        lows, highs = zip(*(t.extremes() for t in self.terms), strict=True)
        return math.prod(lows), math.prod(highs)

    @property
    def uniform(self) -> float | None:
        """The seconds of every move when all take the same (only :class:`Seconds` terms)."""
        if all(isinstance(t, Seconds) for t in self.terms):
            return math.prod(t.value for t in self.terms if isinstance(t, Seconds))
        return None


def uniform_durations(seconds: float) -> Durations:
    """Every move takes ``seconds`` (the planner's ``move_duration``: any finite positive
    number, as :func:`~robot_pip_planner.planning.planner.plan` accepts)."""
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not (math.isfinite(seconds) and seconds > 0):
        raise InvalidInputError(f"move duration must be a positive number of seconds, got {excerpt(seconds)}")
    return Durations((Seconds(float(seconds)),))


def move_durations(model: AnyModel, iv: Interval, durations: Durations, *,
                   arrays: MoveArrays | None = None) -> np.ndarray:
    """The seconds of every element of ``iv`` (by position); see the module docstring.
    ``arrays``: ``model.move_arrays(iv)`` if already computed.  An
    :class:`InvalidInputError` if the model cannot take the terms (a per-link rule for a
    PIP file, names not in the model, a list of another length than the arm's links)."""
    out = np.ones(len(iv), dtype=np.float64)
    for t in durations.terms:
        if isinstance(t, Seconds):
            out *= t.value
        elif isinstance(t, ByName):
            out *= _named_seconds(model, iv, t)
        else:
            if arrays is None:
                arrays = _arm_moves(model, iv, t)
            out *= t.factors(arrays, model.size)
    return out


def _arm_moves(model: AnyModel, iv: Interval, term: PerLink | Linear | ByKind) -> MoveArrays:
    arrays = model.move_arrays(iv)
    if not isinstance(arrays, MoveArrays):  # a PIP file's toggles, or a system's move objects
        raise InvalidInputError(f"durations {excerpt(term.text(), 40)} need an arm's links, and the moves of "
                                f"{model.title} have none: give one number, or durations by "
                                f"{' or '.join(NAME_KEYS)}")
    return arrays


def _move_name(model: AnyModel, i: int, key: str) -> str:
    js: dict[str, Any] = model.describe_element(i).to_json()
    if key not in js:
        raise InvalidInputError(f"durations by {key} need moves named by {key}, and the moves of {model.title} "
                                f"are named by {', '.join(js)}")
    return str(js[key])


def _named_seconds(model: AnyModel, iv: Interval, term: ByName) -> np.ndarray:
    """Seconds per position from the names of the moves; every name of ``term`` must be
    one of ``model``'s."""
    size = model.pip.size
    if size:
        _move_name(model, 0, term.key)
    known = {_move_name(model, i, term.key) for i in range(size)}
    unknown = [name for name in term.table if name not in known]
    if unknown:
        raise InvalidInputError(f"durations: no {term.key} {excerpt(unknown[0])} in {model.title}")
    names = [_move_name(model, x, term.key) for x in iv.elements]
    missing = [name for name in names if name not in term.table]
    if missing and term.default is None:
        raise InvalidInputError(f"durations: no duration for the {term.key} {excerpt(missing[0])} "
                                "(give one, or a bare number for every other)")
    default = 0.0 if term.default is None else term.default
    return np.array([term.table.get(name, default) for name in names], dtype=np.float64)
