"""Planning on any CAT(0) reconfigurable system: an adapter with the arm interface.

:class:`SystemModel` wraps a :class:`~robot_pip_planner.systems.model.ReconfigurableSystem`:
it builds the explicit state complex, extracts the PIP rooted at the home state
(:func:`~robot_pip_planner.systems.cat0.extract_pip`) and offers what
:func:`robot_pip_planner.planning.planner.plan` and the CLI use (``parse_state``, ``ideal``,
``state``, ``describe_element``, ``advance``, ``pip``, ``moves_at``, ``apply``, ``home``,
``name``, ``size``, ``width``, ``geometry``: the
:class:`~robot_pip_planner.models.base.Model` protocol).  A move is a :class:`SystemMove`: a generator and the
local states it switches between.  :func:`load_system_model` reads a YAML file.

Examples
--------
>>> from robot_pip_planner.planning.planner import plan
>>> from robot_pip_planner.systems.library import repellent_particles
>>> arm = SystemModel(repellent_particles(5))
>>> p = plan(arm, "home", "10101")
>>> p.num_moves, p.num_steps, str(p.steps[0][0])
(9, 7, 'enter 5: 00->01')
>>> SystemModel(repellent_particles(5)).parse_state("11000")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state 11000 is not reachable from the home state of 'repellent particles on 5 slots'
"""
from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from functools import cached_property
from typing import Any, NamedTuple, cast

import numpy as np

from ..errors import IllegalMoveError, InvalidInputError
from ..inputs import check_path
from .cat0 import ExtractedPIP, extract_pip
from ..poset.intervals import Interval, interval
from ..poset.pip import PIP
from ..models.base import Feature
from ..models.moves import WireMove
from ..text import excerpt
from ..models.geometry import ArmGeometry
from .complex import DEFAULT_MAX_STATES, StateComplex, explore
from .model import Generator, ReconfigurableSystem
from .yaml_io import example_path, load_system

__all__ = ["SystemMove", "SystemModel", "load_system_model"]


class SystemMove(NamedTuple):
    """A generator applied where the support shows ``from_state``, leaving ``to_state``
    (local states written like states: a word, or labels joined by commas)."""

    generator: str
    from_state: str
    to_state: str

    def inverse(self) -> "SystemMove":
        return SystemMove(self.generator, self.to_state, self.from_state)

    def to_json(self) -> dict[str, Any]:
        return {"generator": self.generator, "from": self.from_state, "to": self.to_state}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "SystemMove":
        return cls(str(data["generator"]), str(data["from"]), str(data["to"]))

    def __str__(self) -> str:
        return f"{self.generator}: {self.from_state}->{self.to_state}"


class SystemModel:
    """A reconfigurable system seen as an arm by the planner (see the module docstring)."""

    def __init__(self, system: ReconfigurableSystem, *, max_states: int = DEFAULT_MAX_STATES) -> None:
        self.system = system
        self.max_states = max_states
        self.name = system.name
        #: Letters of a state word: the system's vertices.
        self.size = len(system.vertices)
        self.size_unit = "vertices"
        #: A system has no grid.
        self.width: int | None = None
        #: ... and no plane geometry, no joints.
        self.geometry: ArmGeometry | None = None
        self.features = Feature.NONE

    def __repr__(self) -> str:
        return f"SystemModel({self.system.name!r})"

    # ---------------------------------------------------------- complex
    @cached_property
    def complex(self) -> StateComplex:
        """The explicit state complex (built on first use)."""
        return explore(self.system, max_states=self.max_states)

    @cached_property
    def extracted(self) -> ExtractedPIP:
        """The PIP and its embedding; :class:`~robot_pip_planner.systems.cat0.NotCAT0Error` if not CAT(0)."""
        return extract_pip(self.complex)

    @property
    def pip(self) -> PIP:
        return self.extracted.pip

    @cached_property
    def _by_ideal(self) -> dict[bytes, int]:
        packed = np.packbits(self.extracted.phi, axis=1)
        return {row.tobytes(): i for i, row in enumerate(packed)}

    # ------------------------------------------------------------ states
    @property
    def home(self) -> str:
        return self.system.format_state(self.system.home)

    def describe_state(self, word: str) -> str:
        """A system's state for people: the vertices whose label is not the one most
        common at home, by label (``all 0`` when none).

        >>> from robot_pip_planner.systems.library import repellent_particles
        >>> SystemModel(repellent_particles(5)).describe_state("10100")
        '1 at 1 3'
        """
        state = self.system.parse_state(word)
        home = list(self.system.home)
        default = max(self.system.labels, key=lambda a: (home.count(a), -self.system.labels.index(a)))
        groups: dict[object, list[str]] = {}
        for v, a in zip(self.system.vertices, state):
            if a != default:
                groups.setdefault(a, []).append(_vertex_text(v))
        return "; ".join(f"{a} at {' '.join(vs)}" for a, vs in groups.items()) or f"all {default}"

    @property
    def max_state_chars(self) -> int:
        """The longest state text :meth:`parse_state` reads: the system's
        (:attr:`~robot_pip_planner.systems.model.ReconfigurableSystem.max_state_chars`)."""
        return self.system.max_state_chars

    def parse_state(self, text: str) -> str:
        """A state in the system's notation (a word, comma-separated labels, ``home`` or a
        ``{default, where}`` mapping), checked to be reachable; returned as text."""
        state = self.system.parse_state(text)
        self.complex.index(state)
        return self.system.format_state(state)

    def state_json(self, word: str) -> str:
        """A state in JSON output: its text."""
        return word

    @property
    def title(self) -> str:
        """What the model is, for people."""
        return f"system {self.name!r} ({self.size} vertices)"

    def _index(self, word: str) -> int:
        return self.complex.index(self.system.parse_state(word))

    def is_legal(self, word: str) -> bool:
        try:
            self._index(word)
        except InvalidInputError:
            return False
        return True

    def check_word(self, word: str) -> None:
        self._index(word)

    def rank_if_cheap(self, word: str) -> int | None:
        """Not told without the ideal."""
        return None

    def ideal(self, word: str) -> frozenset[int]:
        """The consistent order ideal of a state."""
        return self.extracted.ideal(self._index(word))

    def state(self, ideal: Iterable[int]) -> str:
        """The state of a consistent order ideal."""
        row = np.zeros(len(self.pip), dtype=bool)
        idx = list(ideal)
        if idx:
            row[np.array(idx, dtype=np.int64)] = True
        i = self._by_ideal.get(np.packbits(row).tobytes())
        if i is None:
            raise InvalidInputError("the set is not a consistent order ideal of the PIP")
        return self.complex.format(i)

    # ------------------------------------------------------------- moves
    def _local(self, g: Generator, side: int) -> str:
        labels = g.local1 if side else g.local0
        if self.system.single_character_labels:
            return "".join(str(a) for a in labels)
        return ",".join(str(a) for a in labels)

    def describe_element(self, i: int) -> SystemMove:
        """The move that adds element ``i``: its hyperplane's generator, crossed away from home."""
        e = self.extracted
        g = self.system.generators[int(e.generator[i])]
        s = int(e.side[i])
        return SystemMove(g.name, self._local(g, s), self._local(g, 1 - s))

    def interval_between(self, a: str, b: str) -> Interval:
        """The poset ``B`` from ``a`` to ``b``."""
        return interval(self.pip, self.ideal(a), self.ideal(b))

    def move_arrays(self, iv: Interval) -> None:
        """A system's moves are not arm moves: none as arrays."""
        return None

    def element_slot(self, i: int) -> int | None:
        """A system's elements are not particle moves."""
        return None

    def element_name(self, i: int) -> str:
        """The generator of element ``i``'s hyperplane, numbered if it has several."""
        names = cast("list[tuple[str, int]]", self.pip.names)
        name, k = names[i]
        return name if sum(1 for other, _ in names if other == name) == 1 else f"{name}#{k}"

    def moves_at(self, word: str) -> list[SystemMove]:
        """Every generator admissible at ``word``, as a move."""
        state = self.system.parse_state(word)
        out = []
        for g in self.system.generators:
            s = self.system.side(state, g)
            if s is not None:
                out.append(SystemMove(g.name, self._local(g, s), self._local(g, 1 - s)))
        return out

    @cached_property
    def _codec(self) -> tuple[dict[str, tuple[int, ...]], dict[WireMove, SystemMove]]:
        """``generator name -> cell indices`` and ``encoded move -> move``."""
        system = self.system
        cells: dict[str, tuple[int, ...]] = {}
        moves: dict[WireMove, SystemMove] = {}
        for g in system.generators:
            idx = tuple(system.vertex_index(v) + 1 for v in g.cells)
            cells[g.name] = idx
            for side in (0, 1):
                m = SystemMove(g.name, self._local(g, side), self._local(g, 1 - side))
                moves.setdefault(WireMove(idx, m.from_state, m.to_state), m)
        return cells, moves

    def encode_move(self, move: SystemMove) -> WireMove:
        """The move as its generator's cells (1-based, in vertex order) and the local
        states there before and after."""
        cells, _ = self._codec
        return WireMove(cells[move.generator], move.from_state, move.to_state)

    def decode_move(self, move: WireMove) -> SystemMove:
        """The system's move that :meth:`encode_move` gives ``move``."""
        _, moves = self._codec
        found = moves.get(WireMove(tuple(move.positions), move.before, move.after))
        if found is None:
            raise IllegalMoveError(
                f"no generator of system {self.name!r} has cells {excerpt(list(move.positions))} with local "
                f"states {excerpt(move.before)} and {excerpt(move.after)}")
        return found

    def _gen(self, m: SystemMove) -> Generator:
        if not isinstance(m, SystemMove):
            raise IllegalMoveError(f"{m!r} is not a move of system {self.system.name!r}")
        try:
            return self.system.generator(m.generator)
        except InvalidInputError as exc:
            raise IllegalMoveError(str(exc)) from None

    def advance(self, word: str, moves: Iterable[SystemMove]) -> str:
        """Apply moves known to be legal together."""
        state = self.system.parse_state(word)
        for m in moves:
            state = self.system.act(state, self._gen(m))
        return self.system.format_state(state)

    def apply(self, word: str, moves: Sequence[SystemMove]) -> str:
        """Apply simultaneous moves, checking each is admissible as written and that they
        pairwise commute (so they span a cube); :class:`IllegalMoveError` otherwise."""
        state = self.system.parse_state(word)
        gens = []
        for m in moves:
            g = self._gen(m)
            s = self.system.side(state, g)
            if s is None or self._local(g, s) != m.from_state or self._local(g, 1 - s) != m.to_state:
                raise IllegalMoveError(f"move '{m}' is not admissible at state {word}")
            gens.append(g)
        for i, g in enumerate(gens):
            for h in gens[i + 1:]:
                if not self.system.commute(g, h):
                    raise IllegalMoveError(f"generators {g.name!r} and {h.name!r} do not commute")
        for g in gens:
            state = self.system.act(state, g)
        return self.system.format_state(state)


def _vertex_text(v: object) -> str:
    """A vertex for people: a point as ``(3,0)``, a name as itself."""
    if isinstance(v, tuple):
        return "(" + ",".join(map(str, v)) + ")" if len(v) > 1 else str(v[0])
    return str(v)


def load_system_model(path: str | os.PathLike[str], *, max_states: int = DEFAULT_MAX_STATES) -> SystemModel:
    """A :class:`SystemModel` for the system in a YAML file (or a shipped example's name,
    e.g. ``"hexagonal_robot"``).  The complex and the PIP are built on first use."""
    p = check_path(path, "system file")
    if not os.path.exists(p) and "/" not in p and example_path(p).exists():
        p = os.fspath(example_path(p))
    return SystemModel(load_system(p), max_states=max_states)
