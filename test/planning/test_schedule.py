"""The earliest-start schedule against independent optima (an exhaustive search over event
orders on the geometric arm, a linear program on random PIPs), replayed with partial
moves; equal durations against the planner's ``time`` metric; the arrays against a
plain dynamic program."""
from __future__ import annotations

import itertools
import json
import random
from functools import cache, partial

import numpy as np
import pytest
from oracles.reference import GeometricArm, reference_arm
from oracles.timing import BrutePIP, arm_seconds, event_search, lp_least_time, precedences, replay_arm, replay_pip

from robot_pip_planner.errors import InvalidInputError, PIPAxiomError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning import timed as timed_module
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.planner import plan
from robot_pip_planner.planning.schedule import least_time_schedule
from robot_pip_planner.planning.timed import plan_least_time
from robot_pip_planner.poset.generate import pip_from_generators
from robot_pip_planner.poset.intervals import interval

#: (arm, links, width): small arms whose every pair of states is planned (on fewer links
#: no plan has moves that gain by overlapping).
SMALL_ARMS = [("quadrant", 4, None), ("strip", 5, None), ("tunnel", 4, 2), ("tunnel", 4, 3)]


def geometric(name: str, n: int, w: int | None) -> GeometricArm:
    return GeometricArm(n, w, "ENS") if name == "tunnel" else reference_arm(name, n)


@cache
def states_of(name: str, n: int, w: int | None) -> tuple[str, ...]:
    return tuple(geometric(name, n, w).states())


def random_rule(rng: random.Random, n: int) -> tuple[list[int], int, int, str]:
    """Integer seconds (sums stay exact): per link, a corner factor, a flip factor, and the
    package's text for them."""
    links = [rng.randint(1, 6) for _ in range(n)]
    corner, flip = rng.randint(1, 3), rng.randint(1, 3)
    return links, corner, flip, f"links:{','.join(map(str, links))}*kind:corner={corner},flip={flip}"


def items_of(tp):
    return [(m.move, m.start, m.end) for m in tp.scheduled_moves()]


def check_chain(tp) -> None:
    """The critical chain: covers of B from a minimal move to the last end, each starting
    when the one below ends, its durations summing (in order) to the length."""
    s, iv = tp.schedule, tp.interval
    chain = s.critical_chain.tolist()
    el, lower = iv.elements, iv.lower
    assert not chain or (not lower[el[chain[0]]] and s.ends[chain[-1]] == s.length)
    for y, x in itertools.pairwise(chain):
        assert el[y] in lower[el[x]] and s.starts[x] == s.ends[y]
    assert sum(s.durations[chain].tolist()) == s.length


@pytest.mark.parametrize("name,n,w", SMALL_ARMS)
def test_least_time_equals_the_exhaustive_search_over_event_orders(name, n, w):
    ref, arm, states = geometric(name, n, w), make_arm(name, n, w), states_of(name, n, w)
    rng = random.Random(f"{name}{n}{w}")
    gains = 0
    for a, b in itertools.product(states, repeat=2):
        links, corner, flip, text = random_rule(rng, n)
        tp = plan_least_time(arm, a, b, parse_durations(text))
        s = tp.schedule
        best = event_search(ref, a, b, partial(arm_seconds, link_seconds=links, corner=corner, flip=flip), monotone=True,
                            bound=s.step_by_step_time)
        assert best == s.length, (a, b, text)
        assert s.length <= s.step_by_step_time
        for m, start, end in items_of(tp):
            assert end - start == arm_seconds(m.links, links, corner, flip)
        replay_arm(ref, a, b, items_of(tp))
        check_chain(tp)
        gains += s.length < s.step_by_step_time
    assert gains >= 5  # overlapping moves beat step by step in some plans (11 to 38 of them)


@pytest.mark.parametrize("name,n,w", [("quadrant", 3, None), ("strip", 4, None)])
def test_detours_never_help(name, n, w):
    """The search with every move allowed (away from the goal too) finds nothing faster."""
    ref, arm, states = geometric(name, n, w), make_arm(name, n, w), states_of(name, n, w)
    rng = random.Random(7)
    for a, b in itertools.product(states, repeat=2):
        links, corner, flip, text = random_rule(rng, n)
        s = plan_least_time(arm, a, b, parse_durations(text)).schedule
        best = event_search(ref, a, b, partial(arm_seconds, link_seconds=links, corner=corner, flip=flip), monotone=False,
                            bound=s.length)
        assert best == s.length, (a, b, text)


@pytest.mark.parametrize("name,n,w", SMALL_ARMS)
def test_equal_durations_give_the_normal_cube_path_and_its_times(name, n, w):
    arm = make_arm(name, n, w)
    for a, b in itertools.product(states_of(name, n, w), repeat=2):
        p = plan(arm, a, b, "time", move_duration=0.1)
        tp = plan_least_time(arm, a, b, move_duration=0.1)
        assert list(tp.scheduled_moves()) == p.schedule
        assert tp.schedule.length == p.duration == tp.schedule.step_by_step_time and tp.schedule.gain == 1.0
        assert tp.schedule.num_steps == p.num_steps


def test_equal_durations_written_as_a_rule_give_the_same_times():
    arm = make_arm("quadrant", 6)
    for text in ("0.1", "links:" + ",".join(["0.1"] * 6), "kind:corner=0.1,flip=0.1", "linear:0.1..0.1"):
        tp = plan_least_time(arm, "home", "NNENNE", parse_durations(text))
        assert list(tp.scheduled_moves()) == plan(arm, "home", "NNENNE", "time", move_duration=0.1).schedule


def random_pip(rng: random.Random, n: int) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """Random generating relations and pairs that the PIP axioms accept."""
    while True:
        less = [(x, y) for x in range(n) for y in range(x + 1, n) if rng.random() < 0.25]
        pairs = [(x, y) for x in range(n) for y in range(x + 1, n) if rng.random() < 0.15]
        try:
            pip_from_generators([str(i) for i in range(n)], less, pairs)
        except PIPAxiomError:
            continue
        return less, pairs


@pytest.mark.parametrize("seed", range(12))
def test_random_pips_against_a_linear_program(seed):
    rng = random.Random(seed)
    n = rng.randint(3, 8)
    less, pairs = random_pip(rng, n)
    pip = pip_from_generators([str(i) for i in range(n)], less, pairs)
    brute = BrutePIP(n, less, pairs)
    vertices = brute.vertices()
    for a, b in (rng.sample(vertices, 2) for _ in range(8)):
        iv = interval(pip, a, b)
        d = np.array([rng.choice([0.5, 1.0, 1.5]) * rng.uniform(0.1, 3.0) for _ in range(len(iv))])
        s = least_time_schedule(iv, d)
        moves, before = precedences(brute, a, b)
        assert list(iv.elements) == moves
        assert s.length == pytest.approx(lp_least_time(d.tolist(), before), rel=1e-9, abs=1e-12)
        replay_pip(brute, a, b, [(moves[p], s.starts[p], s.ends[p]) for p in range(len(iv))])
        for t in s.event_times().tolist():  # the moves in progress are pairwise incomparable
            running = s.in_progress(t + 1e-12).tolist()
            assert not any((x, y) in before for x in running for y in running)
        assert s.length <= s.step_by_step_time * (1 + 1e-12)


def reference_ends(iv, d) -> list[float]:
    """e(x) = d(x) + max e(y) over the lower covers, element by element in a Kahn order."""
    el, lower = list(iv.elements), iv.lower
    pos = {x: p for p, x in enumerate(el)}
    upper: dict[int, list[int]] = {x: [] for x in el}
    for x in el:
        for y in lower[x]:
            upper[y].append(x)
    waiting = {x: len(lower[x]) for x in el}
    queue, ends = [x for x in el if not lower[x]], {}
    for x in queue:  # grows while it is read
        ends[x] = max((ends[y] for y in lower[x]), default=0.0) + float(d[pos[x]])
        for z in upper[x]:
            waiting[z] -= 1
            if not waiting[z]:
                queue.append(z)
    return [ends[x] for x in el]


@pytest.mark.parametrize("name,n,w", [("quadrant", 14, None), ("strip", 20, None), ("tunnel", 14, 2),
                                      ("tunnel", 12, 3)])
def test_arrays_against_a_plain_dynamic_program_and_replayed(name, n, w):
    arm, ref = make_arm(name, n, w), geometric(name, n, w)
    rng = random.Random(n)
    for _ in range(6):
        a, b = arm.random_state(rng), arm.random_state(rng)
        tp = plan_least_time(arm, a, b, parse_durations(f"linear:{rng.uniform(1, 3):.3f}..0.5*kind:corner=1,flip=0.3"))
        assert tp.schedule.ends.tolist() == reference_ends(tp.interval, tp.schedule.durations)
        replay_arm(ref, tp.start, tp.goal, items_of(tp), full_cubes=False)
        check_chain(tp)


def test_big_plans():
    """QR_60 home -> every link north: |B| = 1830 in 119 steps; a tunnel plan run by run."""
    arm = make_arm("quadrant", 60)
    tp = plan_least_time(arm, "home", "N" * 60, parse_durations("linear:3..1*kind:corner=1,flip=0.5"))
    assert tp.schedule.num_moves == 1830 and tp.schedule.num_steps == 119
    assert tp.schedule.ends.tolist() == reference_ends(tp.interval, tp.schedule.durations)
    check_chain(tp)
    tunnel = make_arm("tunnel", 200, 3)
    tp = plan_least_time(tunnel, "home", "NNNESSSE" * 25, parse_durations("linear:2..1"))
    assert tp.interval.data is not None and tp.schedule.num_moves == plan(tunnel, "home", tp.goal).num_moves
    assert tp.schedule.ends.tolist() == reference_ends(tp.interval, tp.schedule.durations)
    assert tp.schedule.length <= tp.schedule.step_by_step_time
    check_chain(tp)


def test_the_json_streams_and_ties_back_to_the_moves(monkeypatch):
    arm = make_arm("strip", 9)
    tp = plan_least_time(arm, "home", "{1,4,7,9}", parse_durations("linear:2..1"))
    rows = tp.schedule_json()
    assert [r["start"] for r in rows] == sorted(r["start"] for r in rows) and len(rows) == 19
    monkeypatch.setattr(timed_module, "JSON_CHUNK_MOVES", 4)  # several pieces
    pieces = list(tp.iter_schedule_json())
    assert len(pieces) > 4 and "".join(pieces) == json.dumps(rows)
    summary = tp.summary_json()
    chain = [rows[i] for i in summary["critical_chain"]]
    assert sum(r["end"] - r["start"] for r in chain) == pytest.approx(summary["least_time"])
    assert summary["durations"] == "linear:2..1" and summary["gain"] >= 1


def test_the_motion_at_any_instant():
    arm = make_arm("quadrant", 5)
    tp = plan_least_time(arm, "home", "NNENN", parse_durations("links:5,4,3,2,1"))
    assert tp.at(0.0) == ("EEEEE", []) and tp.at(tp.schedule.length) == ("NNENN", [])
    for t in np.linspace(0, tp.schedule.length, 23).tolist():
        word, running = tp.at(t)
        assert arm.is_legal(word) and all(0 < f < 1 for _, f in running)
        assert arm.apply(word, [m for m, _ in running])  # legal together, on the state of the moves done


def test_bad_durations_for_a_schedule():
    iv = interval(make_arm("strip", 4).pip, set(), {0, 1})
    for bad, why in (([1.0], "durations for 1 moves, but B has 2"), ([1.0, 0.0], "finite positive"),
                     ([1.0, np.nan], "finite positive"), ([1.0, np.inf], "finite positive")):
        with pytest.raises(InvalidInputError, match=why):
            least_time_schedule(iv, np.array(bad))
    with pytest.raises(InvalidInputError, match="longer than any number of seconds"):
        least_time_schedule(iv, np.array([1e308, 1.7e308]))
    empty = least_time_schedule(interval(make_arm("strip", 4).pip, set(), set()), np.zeros(0))
    assert (empty.length, empty.step_by_step_time, empty.gain, empty.critical_chain.tolist()) == (0.0, 0.0, 1.0, [])
