"""Plans of the ``time`` metric with durations: :func:`plan` keeps the earliest-start
schedule (``Plan.timed``) beside the normal cube path, through the application layer too;
its JSON streams piece by piece and equals ``json.dumps`` of the whole; equal durations
give the ``time`` metric's plan and JSON exactly."""
from __future__ import annotations

import itertools
import json
import random

import numpy as np
import pytest

from robot_pip_planner.app.requests import PlanRequest, plan_request
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.pip_file import load_pip_file
from robot_pip_planner.planning import planner as planner_module
from robot_pip_planner.planning import timed as timed_module
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.durations import uniform_durations
from robot_pip_planner.planning.planner import METRICS, TIMED_METRIC, plan
from robot_pip_planner.planning.timed import plan_least_time

#: The keys durations add to a plan's JSON, in order, after ``states``.
TIMED_KEYS = ["durations", "least_time", "step_by_step_time", "gain", "critical_chain", "schedule"]


def _states(arm, count: int, seed: int) -> list[str]:
    """``count`` states of ``arm`` reached by random walks from home."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        word = arm.home
        for _ in range(rng.randint(0, 3 * arm.size)):
            word = arm.apply(word, [rng.choice(arm.moves_at(word))])
        out.append(word)
    return out


@pytest.mark.parametrize("name,n,w", [("quadrant", 5, None), ("strip", 6, None), ("tunnel", 5, 2)])
def test_the_plan_carries_the_schedule_of_plan_least_time(name, n, w):
    arm = make_arm(name, n, w)
    rng = random.Random(n)
    for a, b in itertools.product(_states(arm, 5, seed=n), repeat=2):
        d = parse_durations(f"links:{','.join(str(rng.randint(1, 5)) for _ in range(n))}*kind:corner=1,flip=0.5")
        p = plan(arm, a, b, TIMED_METRIC, durations=d)
        tp = plan_least_time(arm, a, b, d)
        assert p.steps == plan(arm, a, b, TIMED_METRIC).steps and p.states[-1] == tp.goal
        assert np.array_equal(p.timed.schedule.starts, tp.schedule.starts)
        assert np.array_equal(p.timed.schedule.ends, tp.schedule.ends)
        assert p.duration == tp.schedule.length and p.schedule == list(tp.scheduled_moves())
        assert p.times[-1] == pytest.approx(tp.schedule.step_by_step_time) and len(p.times) == len(p.states)
        js = p.to_json()
        assert list(js)[-len(TIMED_KEYS):] == TIMED_KEYS and js["schedule"] == tp.schedule_json()
        assert {k: js[k] for k in TIMED_KEYS[:-1]} == tp.summary_json()


def test_equal_durations_give_the_time_metric_exactly():
    for arm in (make_arm("quadrant", 5), make_arm("strip", 6), make_arm("tunnel", 5, 3), load_pip_file("example_pip")):
        for a, b in itertools.product(_states(arm, 4, seed=1), repeat=2):
            old = plan(arm, a, b, TIMED_METRIC, move_duration=0.1)
            new = plan(arm, a, b, TIMED_METRIC, durations=uniform_durations(0.1))
            js = new.to_json()
            assert {k: v for k, v in js.items() if k not in TIMED_KEYS} == old.to_json()
            assert new.schedule == old.schedule and new.duration == old.duration == js["least_time"]
            assert js["gain"] == 1.0 and js["step_by_step_time"] == old.duration


def test_the_json_streams_and_equals_dumps_of_the_whole(monkeypatch):
    arm = make_arm("strip", 9)
    d = parse_durations("linear:2..1*kind:corner=1,flip=0.5")
    monkeypatch.setattr(timed_module, "JSON_CHUNK_MOVES", 3)
    monkeypatch.setattr(planner_module, "_CHUNK", 2)
    p = plan(arm, "{2,4,6,8}", "{1,9}", TIMED_METRIC, durations=d)
    tp = plan_least_time(arm, "{2,4,6,8}", "{1,9}", d)
    whole = (plan(arm, "{2,4,6,8}", "{1,9}", TIMED_METRIC).to_json() | {"duration": tp.schedule.length}
             | tp.summary_json() | {"schedule": tp.schedule_json()})
    pieces = list(p.iter_json())
    assert "".join(pieces) == json.dumps(whole, allow_nan=False)
    schedule = pieces[pieces.index(next(x for x in pieces if x.endswith('"schedule": '))):]
    assert len(schedule) > p.num_moves // 3 and all(x.count('"start"') <= 3 for x in schedule)
    short = "".join(p.iter_json(states=False))
    assert json.loads(short) == {k: v for k, v in whole.items() if k != "states"}


def test_moves_are_rendered_once_per_distinct_move():
    arm = make_arm("quadrant", 30)
    tp = plan_least_time(arm, "home", "N" * 30, parse_durations("linear:2..1"))
    calls = []

    def render(m):
        calls.append(m)
        return str(m)

    rows = [r for chunk in tp.iter_rows(render, chunk=50) for r in chunk]
    assert [r.text for r in rows] == [str(m.move) for m in tp.scheduled_moves()]
    assert len(calls) == len(set(calls)) < len(rows) == tp.schedule.num_moves == 465
    assert [(r.start, r.end) for r in rows] == [(m.start, m.end) for m in tp.scheduled_moves()]
    assert sum(r.critical for r in rows) == len(tp.schedule.critical_chain)


@pytest.mark.parametrize("metric", [m for m in METRICS if m != TIMED_METRIC])
def test_other_metrics_refuse_durations(metric):
    arm = make_arm("strip", 5)
    with pytest.raises(InvalidInputError, match=f"go with the metric time, not {metric}"):
        plan(arm, "home", "{2,5}", metric, durations=parse_durations("2"))
    with pytest.raises(InvalidInputError, match="go with the metric time"):
        plan_request(arm, PlanRequest(goal="{2,5}", metric=metric, durations=parse_durations("2")), current=arm.home)


def test_the_application_layer_plans_with_durations():
    arm = make_arm("tunnel", 6, 2)
    d = parse_durations("linear:3..1")
    p = plan_request(arm, PlanRequest(goal="ENNESE", start=" ", metric="Time", durations=d), current="EEEEEE")
    tp = plan_least_time(arm, "EEEEEE", "ENNESE", d)
    assert p.timed is not None and p.timed.schedule_json() == tp.schedule_json() and p.start == "EEEEEE"
    assert plan_request(arm, PlanRequest(goal="ENNESE", metric="time"), current=arm.home).timed is None
    for bad, why in ((parse_durations("links:1,2"), "2 numbers for an arm of 6 links"),
                     (parse_durations("element:a=1"), "need moves named by element")):
        with pytest.raises(InvalidInputError, match=why):
            plan_request(arm, PlanRequest(goal="ENNESE", metric="time", durations=bad), current=arm.home)


def test_pieces_stay_short_however_big_the_steps(monkeypatch):
    """A piece of the JSON holds at most about JSON_CHUNK_CHARS characters (plus the step
    or the chunk of schedule that passes them), so writing a plan never holds it whole."""
    arm = make_arm("quadrant", 60)
    d = parse_durations("linear:2..1")
    whole = json.dumps(plan(arm, "home", "N" * 60, TIMED_METRIC, durations=d).to_json(), allow_nan=False)
    monkeypatch.setattr(planner_module, "JSON_CHUNK_CHARS", 2000)
    monkeypatch.setattr(timed_module, "JSON_CHUNK_MOVES", 20)
    p = plan(arm, "home", "N" * 60, TIMED_METRIC, durations=d)
    longest_step = max(len(s) for s in p.course.iter_step_json())
    pieces = list(p.iter_json())
    assert "".join(pieces) == whole and len(whole) > 100 * 2000
    assert max(map(len, pieces)) <= 2 * 2000 + longest_step and len(pieces) > len(whole) // 4000
