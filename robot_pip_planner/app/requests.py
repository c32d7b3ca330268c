"""Requests every front end serves: plan between two states, and describe the PIP
rooted at a state.

:func:`plan_request` reads a :class:`PlanRequest` (the metric bounded and checked, the
states read by :func:`~.states.read_state`, an empty start meaning the state the caller
gives as ``current``) and plans it, with the moves' own durations when the request has
them (metric ``time``: the earliest-start schedule,
:attr:`~robot_pip_planner.planning.planner.Plan.timed`); :func:`describe_rooted_pip`
describes the PIP rooted at a state — each element's name and the move it stands for
(undone where the root's ideal holds it), the covers, the minimal inconsistent pairs
and the ideal of a current state — for ``pip`` on the command line and ``~/get_pip``
alike, refusing a PIP of more than :data:`MAX_DESCRIBED_ELEMENTS` elements before
anything is built.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("strip", 4)
>>> p = plan_request(arm, PlanRequest(goal="{2}"), current=arm.home)
>>> p.num_moves, p.metric
(3, 'steps')
>>> from robot_pip_planner.planning.duration_forms import parse_durations
>>> t = plan_request(arm, PlanRequest(goal="{2}", metric="time", durations=parse_durations("linear:2..1")),
...                  current=arm.home)
>>> t.duration, t.timed.schedule.step_by_step_time
(4.0, 4.0)
>>> d = describe_rooted_pip(arm, "{2}")
>>> d.root, d.names[0], str(d.moves[0]), d.covers[:2]
('ENEE', '(1,1)', 'links 4 N->E', [(1, 0), (2, 1)])
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import InvalidInputError
from ..models.base import AnyModel, rooted_pip
from ..planning.duration_forms import parse_durations
from ..planning.durations import Durations
from ..planning.planner import TIMED_METRIC, Plan, check_metric, plan
from ..poset.pip import PIP
from ..text import excerpt
from .states import is_blank, read_state

__all__ = [
    "DEFAULT_METRIC",
    "MAX_DESCRIBED_ELEMENTS",
    "MAX_METRIC_CHARS",
    "PlanRequest",
    "RootedPip",
    "check_describable",
    "describe_rooted_pip",
    "plan_request",
    "read_durations",
    "read_metric",
    "timed_durations",
]

#: The metric of a request that names none.
DEFAULT_METRIC = "steps"

#: Longest metric name a request may carry.
MAX_METRIC_CHARS = 32

#: Most elements of a PIP that is described (printed, drawn as text, sent by ``~/get_pip``).
MAX_DESCRIBED_ELEMENTS = 200_000


@dataclass(frozen=True)
class PlanRequest:
    """A plan request: states in any notation of the model (``start`` ``None`` or
    blank: the caller's current state), a metric name (empty: :data:`DEFAULT_METRIC`),
    the seconds of a move, and ``durations``: how long each move takes instead
    (metric ``time`` only; read with :mod:`~robot_pip_planner.planning.duration_forms`;
    ``None``: every move ``move_duration``)."""

    goal: str
    start: str | None = None
    metric: str = ""
    move_duration: float = 1.0
    durations: Durations | None = None


def read_metric(text: object) -> str:
    """A request's metric: at most :data:`MAX_METRIC_CHARS` characters, any case, blank
    for :data:`DEFAULT_METRIC`.

    >>> read_metric(" Moves "), read_metric("")
    ('moves', 'steps')
    """
    if not isinstance(text, str):
        raise InvalidInputError(f"the metric must be a string, got {type(text).__name__}")
    if len(text) > MAX_METRIC_CHARS:
        raise InvalidInputError(f"metric {excerpt(text)} is too long (at most {MAX_METRIC_CHARS} characters)")
    return check_metric(text.strip().lower() or DEFAULT_METRIC, shown=excerpt(text))


def read_durations(text: object) -> Durations | None:
    """A duration model in the text form of the command line's ``--durations``
    (:mod:`~robot_pip_planner.planning.duration_forms`; a node's ``durations``
    parameter); blank: ``None``, every move ``move_duration`` seconds.

    >>> str(read_durations(" linear:2..1 ")), read_durations("")
    ('linear:2..1', None)
    """
    if not isinstance(text, str):
        raise InvalidInputError(f"durations must be a string, got {type(text).__name__}")
    return parse_durations(text) if text.strip() else None


def timed_durations(metric: str, durations: Durations | None) -> Durations | None:
    """The ``durations`` a request of ``metric`` plans with: a standing duration model
    (a node's parameter) times the moves of the ``time`` metric only; the other metrics
    count moves, steps or length.

    >>> d = read_durations("2"); timed_durations("time", d) is d, timed_durations("steps", d)
    (True, None)
    """
    return durations if metric == TIMED_METRIC else None


def plan_request(model: AnyModel, request: PlanRequest, *, current: str) -> Plan:
    """The plan ``request`` asks for (see the module docstring); an
    :class:`InvalidInputError` for a bad state, metric or duration."""
    metric = read_metric(request.metric)
    goal = read_state(model, request.goal, what="goal")
    start = current if is_blank(model, request.start) else read_state(model, request.start, what="start")
    p = plan(model, start, goal, metric, move_duration=request.move_duration, durations=request.durations)
    if not math.isfinite(p.duration):
        raise InvalidInputError(f"the plan's duration, {p.num_steps} steps of {request.move_duration:g} s, "
                                "is out of range: choose a smaller move duration")
    return p


@dataclass(frozen=True)
class RootedPip:
    """The PIP rooted at ``root`` (a word) described element by element (see the module
    docstring); ``current_ideal`` is the ideal of ``current`` in it (sorted)."""

    root: str
    pip: PIP
    names: list[str]
    moves: list[Any]
    undone: list[bool]
    covers: list[tuple[int, int]]
    pairs: list[tuple[int, int]]
    current: str
    current_ideal: list[int]


def check_describable(model: AnyModel) -> None:
    """Refuse a model whose PIP has more than :data:`MAX_DESCRIBED_ELEMENTS` elements (a
    lazy PIP tells its size without being built)."""
    size = model.pip.size
    if size > MAX_DESCRIBED_ELEMENTS:
        raise InvalidInputError(f"the PIP of {model.title} has {size} elements; at most "
                                f"MAX_DESCRIBED_ELEMENTS = {MAX_DESCRIBED_ELEMENTS} are described (plans work on it)")


def describe_rooted_pip(model: AnyModel, root: str | None, *, current: str | None = None,
                        rooted: Callable[[AnyModel, str], PIP] = rooted_pip) -> RootedPip:
    """The PIP of ``model`` rooted at the state ``root`` (any notation; ``None``: home),
    with the ideal of ``current`` (a word; default: the root); ``rooted(model, word)``
    makes the rerooted PIP (a node passes its cache)."""
    check_describable(model)
    word = model.home if root is None else read_state(model, root, what="root")
    ideal = model.ideal(word)
    pip = rooted(model, word)
    moves, undone = [], []
    for i in range(len(pip)):
        move = model.describe_element(i)
        undone.append(i in ideal)
        moves.append(move.inverse() if i in ideal else move)
    here = word if current is None else current
    return RootedPip(root=word, pip=pip, names=[model.element_name(i) for i in range(len(pip))],
                     moves=moves, undone=undone, covers=pip.covers(), pairs=pip.minimal_inconsistent_pairs(),
                     current=here, current_ideal=sorted(int(i) for i in model.ideal(here) ^ ideal))
