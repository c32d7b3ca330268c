"""Duration models: the text grammar and the JSON/YAML form (round trips, every error one
short message, every limit), and the seconds they give each move of a plan against the
test's own reading of the rules."""
from __future__ import annotations

import itertools
import json
import random

import pytest
from oracles.reference import reference_arm

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.pip_file import load_pip_file
from robot_pip_planner.planning import duration_forms as forms
from robot_pip_planner.planning.duration_forms import durations_from_json, load_durations, parse_durations
from robot_pip_planner.planning.durations import (
    MAX_MOVE_SECONDS,
    MIN_MOVE_SECONDS,
    ByKind,
    ByName,
    Linear,
    PerLink,
    Seconds,
    move_durations,
    uniform_durations,
)
from robot_pip_planner.planning.timed import plan_least_time
from robot_pip_planner.systems.library import hopping_particles
from robot_pip_planner.systems.system_model import SystemModel

#: text -> its canonical form.
GOOD = {
    "2.5": "2.5",
    " 2 ": "2",
    ".5": "0.5",
    "1e-3": "0.001",
    "3E2": "300",
    "links:3, 2.5 ,2": "links:3,2.5,2",
    "LINEAR: 2 .. 1": "linear:2..1",
    "kind:flip=0.5,corner=1": "kind:corner=1,flip=0.5",
    "0.5 * linear:2..1 * Kind:corner=1,flip=2": "0.5*linear:2..1*kind:corner=1,flip=2",
    "element:a=1, (1,2)=2 ,0.5": "element:a=1,(1,2)=2,0.5",
    "element:x=y=3": "element:x=y=3",
    "generator: hop 1-2 = 2, enter 3=1": "generator:hop 1-2=2,enter 3=1",
}

#: text -> what its one error says.
BAD = [
    ("", "empty"),
    ("   ", "empty"),
    ("nan", "not a number of seconds"),
    ("inf", "not a number of seconds"),
    ("-1", "not a number of seconds"),
    ("0x10", "not a number of seconds"),
    ("1_000", "not a number of seconds"),
    ("1e400", "1e400 s is out of range"),
    ("x" * 200, "'x+'... \\(200 characters\\) is not a number"),
    ("0", "out of range"),
    ("2e6", "out of range"),
    ("1e-7", "out of range"),
    ("1e6*2", "the product gives moves of 2e\\+06 to 2e\\+06 s"),
    ("linear:1e-3..1*kind:corner=1,flip=1e-4", "the product gives moves of 1e-07"),
    ("links:", "not a number of seconds"),
    ("links:1,,2", "not a number of seconds"),
    ("linear:1", "linear: takes BASE..TIP"),
    ("linear:1..2..3", "linear: takes BASE..TIP"),
    ("kind:corner=1", "needs both corner=SECONDS and flip=SECONDS"),
    ("kind:corner=1,corner=2", "each once"),
    ("kind:side=1,flip=1", "each once"),
    ("kind:corner", "each once"),
    ("wobble:1", "unknown term 'wobble'"),
    ("2*element:a=1", "element: durations stand alone"),
    ("element:a=1*2", "'1\\*2' is not a number"),
    ("element:1,2", "two bare numbers"),
    ("element:=1", "an empty element name"),
    ("element:a=1,a=2", "a repeated element name"),
    ("generator:", "not a number of seconds"),
]


@pytest.mark.parametrize("text,canonical", GOOD.items())
def test_the_text_form_reads_and_writes_back(text, canonical):
    d = parse_durations(text)
    assert str(d) == canonical and parse_durations(str(d)) == d
    assert durations_from_json(json.loads(json.dumps(d.to_json()))) == d
    assert durations_from_json(canonical) == d


@pytest.mark.parametrize("text,why", BAD)
def test_each_mistake_is_one_short_error(text, why):
    with pytest.raises(InvalidInputError, match=why) as err:
        parse_durations(text)
    assert str(err.value).startswith("durations ") and len(str(err.value)) < 300


def test_the_terms_and_their_forms():
    d = parse_durations("0.5*links:3,2*linear:2..1*kind:corner=1,flip=0.25")
    assert d.terms == (Seconds(0.5), PerLink((3.0, 2.0)), Linear(2.0, 1.0), ByKind(1.0, 0.25))
    assert d.extremes() == (0.5 * 2 * 1 * 0.25, 0.5 * 3 * 2 * 1) and d.uniform is None
    named = parse_durations("element:(1,2)=3,1")
    assert named.terms == (ByName.of("element", {"(1,2)": 3.0}, 1.0),) and named.terms[0].table == {"(1,2)": 3.0}
    assert len({named, parse_durations("element:(1,2)=3, 1"), d, parse_durations(str(d))}) == 2  # hashable
    assert parse_durations("2*0.5").uniform == 1.0 and uniform_durations(3).uniform == 3.0
    for bad in (0, -1.0, float("nan"), float("inf"), True, "1"):
        with pytest.raises(InvalidInputError, match="move duration must be a positive number"):
            uniform_durations(bad)


def test_the_limits():
    top = forms.MAX_DURATIONS_CHARS
    assert parse_durations("1" + " " * (top - 1)).uniform == 1.0
    with pytest.raises(InvalidInputError, match=f"longer than MAX_DURATIONS_CHARS = {top}") as err:
        parse_durations("1" + " " * top)
    assert len(str(err.value)) < 200
    most = forms.MAX_DURATION_ENTRIES
    assert len(parse_durations("links:" + ",".join(["1"] * most)).terms[0].values) == most
    with pytest.raises(InvalidInputError, match=f"{most + 1} numbers; at most MAX_DURATION_ENTRIES"):
        parse_durations("links:" + ",".join(["1"] * (most + 1)))
    with pytest.raises(InvalidInputError, match="MAX_DURATION_ENTRIES"):
        parse_durations("element:" + ",".join(f"e{i}=1" for i in range(most + 1)))
    width = forms.MAX_NUMBER_CHARS
    assert parse_durations("1." + "0" * (width - 2)).uniform == 1.0
    with pytest.raises(InvalidInputError, match=f"a number of {width + 1} characters; at most MAX_NUMBER_CHARS"):
        parse_durations("1." + "0" * (width - 1))
    assert parse_durations(repr(MIN_MOVE_SECONDS)).uniform == MIN_MOVE_SECONDS
    assert parse_durations(repr(MAX_MOVE_SECONDS)).uniform == MAX_MOVE_SECONDS
    for outside in (MIN_MOVE_SECONDS * 0.99, MAX_MOVE_SECONDS * 1.01):
        with pytest.raises(InvalidInputError, match=r"MIN_MOVE_SECONDS..MAX_MOVE_SECONDS = 1e-06..1e\+06 s"):
            parse_durations(repr(outside))


def test_the_json_and_yaml_forms(tmp_path):
    want = parse_durations("linear:2..1*kind:corner=1,flip=0.5")
    (tmp_path / "d.json").write_text(json.dumps({"linear": [2, 1], "kind": {"flip": 0.5, "corner": 1}}))
    (tmp_path / "d.yaml").write_text("linear: [2, 1]\nkind: {corner: 1, flip: 0.5}\n")
    assert load_durations(tmp_path / "d.json") == want == load_durations(tmp_path / "d.yaml")
    (tmp_path / "n.yml").write_text("element: {a: 2, '(1,2)': 0.5}\ndefault: 1\n")
    assert str(load_durations(tmp_path / "n.yml")) == "element:a=2,(1,2)=0.5,1"
    assert durations_from_json(0.25) == uniform_durations(0.25) and durations_from_json("3").uniform == 3.0
    bad = [
        (True, "not a number of seconds"), ([1], "not a number of seconds"), ({}, "an empty object"),
        ({"links": []}, "links takes a list of one or more numbers"), ({"linear": [1]}, "linear takes a list of 2"),
        ({"links": [1, "2"]}, "'2' is not a number"), ({"kind": {"corner": 1}}, "kind takes"),
        ({"speed": 1}, "unknown key 'speed'"), ({"element": {"a": 1}, "linear": [1, 2]}, "element stands alone"),
        ({"element": {"": 1}}, "maps names"), ({"element": ["a"]}, "maps names"), ({"seconds": 1e7}, "out of range"),
        ({"seconds": 1e6, "kind": {"corner": 2, "flip": 1}}, "the product gives"),
        ({"links": [1] * (forms.MAX_DURATION_ENTRIES + 1)}, "MAX_DURATION_ENTRIES"),
    ]
    for data, why in bad:
        with pytest.raises(InvalidInputError, match=why):
            durations_from_json(data, "durations file x.json")
    (tmp_path / "bad.json").write_text('{"seconds": NaN}')
    with pytest.raises(InvalidInputError, match=r"durations file .*bad.json.*NaN is not a JSON number"):
        load_durations(tmp_path / "bad.json")
    with pytest.raises(InvalidInputError, match=r"durations file .*missing.json.* does not exist"):
        load_durations(tmp_path / "missing.json")


def own_link_seconds(rule: str, n: int) -> list[float]:
    """The test's reading of a per-link rule: a list, or linear from base to tip."""
    kind, _, args = rule.partition(":")
    if kind == "links":
        return [float(x) for x in args.split(",")]
    base, tip = (float(x) for x in args.split(".."))
    return [base + (tip - base) * (i - 1) / (n - 1) if n > 1 else base for i in range(1, n + 1)]


@pytest.mark.parametrize("name,n,w", [("quadrant", 5, None), ("strip", 6, None), ("tunnel", 5, 2), ("strip", 1, None)])
def test_per_link_rules_give_the_slower_link_of_a_corner(name, n, w):
    arm = make_arm(name, n, w)
    rng = random.Random(n)
    states = reference_arm(name, n).states() if name != "tunnel" else [arm.random_state(rng) for _ in range(12)]
    for a, b in itertools.islice(itertools.product(states, repeat=2), 150):
        rule = rng.choice([f"linear:{rng.uniform(0.5, 3):.4g}..{rng.uniform(0.5, 3):.4g}",
                           "links:" + ",".join(f"{rng.uniform(0.5, 3):.4g}" for _ in range(n))])
        secs = own_link_seconds(rule, n)
        corner, flip = rng.uniform(0.5, 2), rng.uniform(0.5, 2)
        tp = plan_least_time(arm, a, b, parse_durations(f"{rule}*kind:corner={corner!r},flip={flip!r}"))
        for m, start, end in ((m.move, m.start, m.end) for m in tp.scheduled_moves()):
            want = max(secs[i - 1] for i in m.links) * (corner if len(m.links) == 2 else flip)
            assert end - start == pytest.approx(want, rel=1e-12)


def test_rules_that_do_not_fit_the_model():
    arm = make_arm("strip", 4)
    iv = arm.interval_between("EEEE", "ENEE")
    with pytest.raises(InvalidInputError, match="durations per link give 3 numbers for an arm of 4 links"):
        move_durations(arm, iv, parse_durations("links:1,2,3"))
    with pytest.raises(InvalidInputError, match="durations by element need moves named by element, and the moves "
                                                "of strip arm, 4 links are named by links, from, to"):
        move_durations(arm, iv, parse_durations("element:a=1"))
    pip = load_pip_file("example_pip")
    piv = pip.interval_between(pip.parse_state("{a,c}"), pip.parse_state("{a,b,d,e}"))
    for text in ("linear:2..1", "kind:corner=1,flip=2"):
        with pytest.raises(InvalidInputError, match=r"need an arm's links, and the moves of PIP file example_pip.json"):
            move_durations(pip, piv, parse_durations(text))
    with pytest.raises(InvalidInputError, match=r"no element 'z' in PIP file example_pip.json"):
        move_durations(pip, piv, parse_durations("element:z=1,1"))
    with pytest.raises(InvalidInputError, match="no duration for the element 'c'"):
        move_durations(pip, piv, parse_durations("element:b=1,d=2,e=3"))


def test_names_of_pip_elements_and_system_generators():
    pip = load_pip_file("example_pip")
    tp = plan_least_time(pip, "{a,c}", "{a,b,d,e}", parse_durations("element:b=2,c=0.5,0.25"))
    got = {m.move.element: m.end - m.start for m in tp.scheduled_moves()}
    assert got == {"b": 2.0, "c": 0.5, "d": 0.25, "e": 0.25}
    assert tp.schedule.length == 2.25  # b (2 s) below d (0.25 s); c and e alongside
    system = SystemModel(hopping_particles(3))
    tp = plan_least_time(system, "000", "111", parse_durations("generator:enter 3=1,hop 2-3=2,hop 1-2=3"))
    seconds = {"enter 3": 1.0, "hop 2-3": 2.0, "hop 1-2": 3.0}
    assert all(m.end - m.start == seconds[m.move.generator] for m in tp.scheduled_moves())
    assert tp.schedule.length == 1 + 2 + 3 + 2 + 1  # particle 1 in and to slot 1, then 2 to slot 2, 3 in
    with pytest.raises(InvalidInputError, match="named by generator, from, to"):
        plan_least_time(system, "000", "111", parse_durations("element:a=1"))
