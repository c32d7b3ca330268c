"""The laws of the Model and PIPView protocols, checked on every model.

One suite (as geomstats checks every manifold with the same property tests) runs over
every registered arm (small PIPs), the arm in a tunnel with a lazy coral PIP, a
reconfigurable system read from YAML, and PIP files (with short names, and with names
of 40 and 100 characters).  Each law is stated by the protocol's docstrings
in :mod:`robot_pip_planner.models.base` and :mod:`robot_pip_planner.poset.pip`.
"""
from __future__ import annotations

import inspect
import itertools
import random
from collections.abc import Callable

import pytest

from robot_pip_planner.errors import IllegalMoveError, InvalidInputError, InvalidStateError
from robot_pip_planner.models.arms import ARM_NAMES, ARMS, make_arm
from robot_pip_planner.models.base import AnyModel, Model, rooted_pip
from robot_pip_planner.models.pip_file import pip_file_data, pip_model_from_data
from robot_pip_planner.systems.system_model import load_system_model
from robot_pip_planner.models.tunnel import MATERIALIZE_LIMIT
from robot_pip_planner.planning.planner import METRICS, plan
from robot_pip_planner.poset.ideals import is_consistent_ideal
from robot_pip_planner.poset.pip import PIPView

#: How many states of each model the laws are checked at.
SAMPLE_STATES = 40


def _factories() -> list[tuple[str, Callable[[], AnyModel]]]:
    out: list[tuple[str, Callable[[], AnyModel]]] = [
        (name, lambda name=name: make_arm(name, 5, 2 if name == "tunnel" else None)) for name in ARM_NAMES
    ]
    out.append(("tunnel-lazy", lambda: make_arm("tunnel", 40, 3)))
    out.append(("system-yaml", lambda: load_system_model("hexagonal_robot")))
    out.append(("pip-file", _pip_file_model))
    out += [(f"pip-file-{n}", lambda n=n: _pip_file_model(n)) for n in LONG_NAMES]
    return out


#: Lengths of the long element names of the PIP files checked.
LONG_NAMES = (40, 100)


def _pip_file_model(name_chars: int | None = None) -> AnyModel:
    """A PIP file's model: the strip arm's PIP rerooted at {2,4} (inconsistent pairs
    too), its elements named ``(k,t)`` or, with ``name_chars``, ``(k,t)---...`` of that
    many characters."""
    arm = make_arm("strip", 6)
    pip = rooted_pip(arm, arm.parse_state("{2,4}"))
    names = [arm.element_name(i) for i in range(len(pip))]
    if name_chars:
        names = [name.ljust(name_chars, "-") for name in names]
    return pip_model_from_data(pip_file_data(pip, names), "strip6.json")


FACTORIES = _factories()
_BUILT: dict[str, AnyModel] = {}


@pytest.fixture(params=[name for name, _ in FACTORIES])
def model(request: pytest.FixtureRequest) -> AnyModel:
    if request.param not in _BUILT:
        _BUILT[request.param] = dict(FACTORIES)[request.param]()
    return _BUILT[request.param]


def sample_states(model: AnyModel) -> list[str]:
    """Home, its neighbourhood breadth first, and the ends of random walks."""
    seen = [model.home]
    frontier = [model.home]
    while frontier and len(seen) < SAMPLE_STATES // 2:
        nxt = []
        for w in frontier:
            for m in model.moves_at(w):
                v = model.advance(w, [m])
                if v not in seen:
                    seen.append(v)
                    nxt.append(v)
        frontier = nxt
    rng = random.Random(11)
    for _ in range(SAMPLE_STATES // 2):
        w = model.home
        for _ in range(rng.randrange(1, 4 * model.size)):
            w = model.advance(w, [rng.choice(model.moves_at(w))])
        if w not in seen:
            seen.append(w)
    return seen


def test_every_registered_arm_is_covered():
    assert set(ARM_NAMES) == set(ARMS) <= {name for name, _ in FACTORIES}
    assert make_arm("tunnel", 40, 3).pip.size > MATERIALIZE_LIMIT  # the lazy case is lazy


def test_members_of_the_protocols_exist(model):
    members = [n for n in dir(Model) if not n.startswith("_")]
    assert {"name", "size", "width", "home", "pip", "geometry", "ideal", "state", "apply"} <= set(members)
    for name in members:
        inspect.getattr_static(model, name)  # AttributeError if missing (without building it)
    for name in [n for n in dir(PIPView) if not n.startswith("_")]:
        inspect.getattr_static(model.pip, name)


def test_states_parse_as_themselves_and_round_trip_through_ideals(model):
    assert model.parse_state("home") == model.home
    assert model.ideal(model.home) == frozenset()
    for w in sample_states(model):
        assert len(w) == model.size or model.name == "pip"  # a PIP file's states are sets of names
        assert model.is_legal(w)
        assert model.parse_state(w) == w
        assert isinstance(model.describe_state(w), str)
        ideal = model.ideal(w)
        assert model.state(ideal) == w


def _spelled_out(model: AnyModel, word: str) -> str:
    """A long way to write ``word``: a PIP file's state with a space after each comma."""
    return "{" + ", ".join(model.state_json(word)) + "}" if model.name == "pip" else word


def test_the_longest_state_text_is_read_and_one_character_more_is_refused(model):
    limit = model.max_state_chars
    assert isinstance(limit, int) and limit >= len(model.home)
    for w in sample_states(model)[:8]:
        text = _spelled_out(model, w)
        assert len(text) <= limit
        padded = " " * ((limit - len(text)) // 2) + text
        padded += " " * (limit - len(padded))
        assert len(padded) == limit and model.parse_state(padded) == w
        with pytest.raises(InvalidStateError):
            model.parse_state(padded + " ")
    with pytest.raises(InvalidStateError):
        model.parse_state(model.home + "x" * limit)


@pytest.mark.parametrize("name_chars", LONG_NAMES)
def test_the_whole_ideal_of_long_names_at_the_limit(name_chars):
    """A chain and an antichain of names of ``name_chars`` characters: the whole ideal,
    spelled out with ", " and padded with spaces to exactly the limit, is read."""
    names = [f"n{i}".ljust(name_chars, "x") for i in range(30)]
    for less in ([[a, b] for a, b in itertools.pairwise(names)], []):
        model = pip_model_from_data({"elements": names, "less": less})
        text = "{" + ", ".join(names) + "}"
        padded = text.ljust(model.max_state_chars)
        assert model.parse_state(padded) == model.parse_state(text) == "{" + ",".join(sorted(names)) + "}"
        with pytest.raises(InvalidStateError, match="longer than any state"):
            model.parse_state(padded + " ")
        p = plan(model, "root", padded, "steps")
        assert p.num_moves == len(names) and p.goal == model.parse_state(text)


def test_every_move_applied_then_undone(model):
    for w in sample_states(model):
        moves = model.moves_at(w)
        assert moves, "a connected complex with more than one state has a move everywhere"
        for m in moves:
            v = model.apply(w, [m])
            assert v != w and model.is_legal(v)
            assert model.advance(w, [m]) == v
            assert m.inverse() in model.moves_at(v)
            assert model.apply(v, [m.inverse()]) == w
            assert model.decode_move(model.encode_move(m)) == m
            assert isinstance(m.to_json(), dict) and str(m)


def test_a_move_that_does_not_fit_is_refused(model):
    w = model.home
    m = model.moves_at(w)[0]
    with pytest.raises(IllegalMoveError):
        model.apply(w, [m.inverse()])  # the inverse of a move from w belongs to the state after it


def _addable(model: AnyModel, ideal: frozenset[int], i: int) -> bool:
    pip = model.pip
    return (i not in ideal and all(j in ideal for j in pip.lower_covers(i))
            and not any(j in ideal for j in pip.inconsistent_partners(i)))


def _removable(model: AnyModel, ideal: frozenset[int], i: int) -> bool:
    return i in ideal and not any(j in ideal for j in model.pip.upper_covers(i))


def _candidates(model: AnyModel, ideal: frozenset[int]) -> set[int]:
    """Elements that can enter or leave ``ideal``: its members, their upper covers, and
    the minimal elements of the PIP."""
    pip = model.pip
    out = set(ideal)
    for i in ideal:
        out.update(pip.upper_covers(i))
    out.update(pip.index(nm) for nm in _minimal_names(model))
    return out


def _minimal_names(model: AnyModel) -> list:
    """Labels of the minimal elements: the elements whose moves start at home."""
    home_ideal = model.ideal(model.home)
    out = []
    for m in model.moves_at(model.home):
        v = model.advance(model.home, [m])
        (i,) = model.ideal(v) - home_ideal
        out.append(model.pip.name(i))
    return out


def test_describe_element_is_the_move_that_adds_it(model):
    for w in sample_states(model):
        ideal = model.ideal(w)
        addable = removable = 0
        for i in _candidates(model, ideal):
            if _addable(model, ideal, i):
                m = model.describe_element(i)
                assert model.apply(w, [m]) == model.state(ideal | {i})
                addable += 1
            elif _removable(model, ideal, i):
                m = model.describe_element(i).inverse()
                assert model.apply(w, [m]) == model.state(ideal - {i})
                removable += 1
        assert addable + removable == len(model.moves_at(w))  # the vertex's degree in X(P)


def test_pip_view_is_consistent(model):
    pip = model.pip
    elements = set()
    for w in sample_states(model):
        elements |= _candidates(model, model.ideal(w))
    for i in sorted(elements):
        assert pip.index(pip.name(i)) == i
        for j in pip.lower_covers(i):
            assert i in pip.upper_covers(j)
        for j in pip.upper_covers(i):
            assert i in pip.lower_covers(j)
        for j in pip.inconsistent_partners(i):
            assert i in pip.inconsistent_partners(j)
        assert isinstance(model.element_name(i), str)
    if any(pip.inconsistent_partners(i) for i in elements):
        assert pip.has_inconsistent_pairs


def test_materialized_pip_agrees_with_the_view(model):
    pip = model.pip
    if pip.size > MATERIALIZE_LIMIT:
        with pytest.raises(InvalidInputError, match="elements, more than"):
            pip.materialize()
        return
    whole = pip.materialize()
    assert len(whole) == pip.size
    for i in range(pip.size):
        assert whole.name(i) == pip.name(i)
        assert sorted(whole.lower_covers(i)) == sorted(pip.lower_covers(i))
        assert sorted(whole.inconsistent_partners(i)) == sorted(pip.inconsistent_partners(i))
    for w in sample_states(model)[:5]:
        assert len(rooted_pip(model, w)) == pip.size
    for w in sample_states(model):
        assert is_consistent_ideal(whole, model.ideal(w))


@pytest.mark.parametrize("metric", METRICS)
def test_plans_replay(model, metric):
    states = sample_states(model)
    for a, b in itertools.islice(zip(states, reversed(states)), 4):
        p = plan(model, a, b, metric)
        assert (p.start, p.goal) == (a, b)
        assert p.num_moves == len(model.ideal(a) ^ model.ideal(b))
        w = a
        for step, after in zip(p.steps, p.states[1:]):
            w = model.apply(w, list(step))
            assert w == after
        assert w == b
        assert (p.model_name, p.size, p.size_unit, p.width) == (model.name, model.size, model.size_unit, model.width)


def test_a_cheap_rank_is_the_size_of_the_ideal(model):
    ranks = {w: model.rank_if_cheap(w) for w in sample_states(model)}
    assert all(r is None or r == len(model.ideal(w)) for w, r in ranks.items())
    assert (None in ranks.values()) == (model.name not in ("quadrant", "strip")), ranks


def test_json_names_the_size_by_its_unit(model):
    head = plan(model, model.home, sample_states(model)[-1], "moves").to_json()
    units = {"links", "vertices", "elements"}
    assert model.size_unit in units and (model.size_unit == "links") == (model.geometry is not None)
    assert list(head)[:2] == ["arm", model.size_unit] and head[model.size_unit] == model.size
    assert not (units - {model.size_unit}) & set(head)


def test_geometry_is_the_grid_or_none(model):
    g = model.geometry
    if g is None:
        assert model.width is None
        return
    assert (g.links, g.width) == (model.size, model.width)
    assert g.extent == (0, model.size, 0, model.width)
    for w in sample_states(model):
        pts = g.points(w)
        assert len(pts) == model.size + 1
        assert all(0 <= y <= model.width for _, y in pts)
