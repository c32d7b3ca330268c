"""Schedule commands on the transport-free simulated arm: the planner's earliest-start
schedules are accepted and carried out at their times; every illegal kind is rejected
with its code and changes nothing; the arm's decisions agree with the test's own replay
of a schedule on the geometric arm (``oracles.timing.replay_arm``); the executor sends a
plan with durations as schedule commands and replans after a rejected one."""
from __future__ import annotations

import itertools
import math
import random

import pytest
from oracles.reference import reference_arm
from oracles.timing import replay_arm, written

from robot_pip_planner.app.arm_rules import DEFAULT_MAX_COMMAND_DURATION
from robot_pip_planner.app.commander import Commander, addressed_to
from robot_pip_planner.app.executor import ExecutionLimits, GoalExecutor
from robot_pip_planner.app.links import InProcessLink
from robot_pip_planner.app.protocol import ArmReport, Code, schedule_command
from robot_pip_planner.app.schedule_chunks import schedule_chunks
from robot_pip_planner.app.schedule_rules import MAX_SCHEDULE_MOVES, START_TOLERANCE
from robot_pip_planner.app.simulated_arm import SimulatedArm
from robot_pip_planner.app.tracker import ArmTracker
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.moves import WireMove
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.planner import plan

DURATIONS = parse_durations("linear:2..1*kind:corner=1,flip=0.5")


class Clock:
    """A clock and timers the test moves by hand."""

    def __init__(self) -> None:
        self.now = 0.0
        self.pending: list[tuple[float, int, object]] = []

    def schedule(self, seconds, function):
        self.pending.append((self.now + seconds, len(self.pending), function))

    def run_until(self, t: float) -> None:
        while True:
            due = sorted(p for p in self.pending if p[0] <= t)
            if not due:
                self.now = t
                return
            self.pending.remove(due[0])
            self.now = due[0][0]
            due[0][2]()


def make(model, word, clock=None):
    answers, reports = [], []
    clock = clock or Clock()
    arm = SimulatedArm(model, word, status=answers.append, report=lambda w, last: reports.append((clock.now, w, last)),
                       schedule=clock.schedule, clock=lambda: clock.now)
    return arm, answers, reports, clock


def wire(model, moves):
    return tuple(WireMove(*model.encode_move(m)) for m in moves)


def snapshot(arm):
    return arm.word, arm.last_command, arm.motion, arm.book.last("p"), len(arm.book)


def reference_goal(start, items):
    """The state after every move, applied in order of end (the test's own letters)."""
    word = start
    for m, _s, _e in sorted(items, key=lambda it: it[2]):
        word = written(word, (m.links, m.to_dirs))
    return word


def legal_by_reference(ref, start, items) -> bool:
    try:
        replay_arm(ref, start, reference_goal(start, items), items)
    except AssertionError:
        return False
    return True


@pytest.mark.parametrize(("kind", "links"), [("strip", 4), ("quadrant", 4), ("strip", 5)])
def test_every_planned_schedule_is_carried_out_at_its_times(kind, links):
    model = make_arm(kind, links)
    words = reference_arm(kind, links).states()
    for a, b in itertools.product(words, repeat=2):
        if a == b:
            continue
        p = plan(model, a, b, "time", durations=DURATIONS)
        (chunk,) = schedule_chunks(p.timed)
        arm, answers, reports, clock = make(model, a)
        arm.handle(schedule_command("p", 1, a, wire(model, chunk.moves), chunk.starts, chunk.durations))
        assert answers[-1].code == Code.ACCEPTED, (a, b, answers[-1])
        ends = sorted({s + d for s, d in zip(chunk.starts, chunk.durations, strict=True)})
        clock.run_until(p.duration)
        assert answers[-1].code == Code.DONE and arm.word == b and arm.last_command == 1
        assert [t for t, _w, _l in reports] == ends  # a report whenever moves end
        assert [w for _t, w, _l in reports] == [p.timed.at(t)[0] for t in ends]
        assert [last for *_, last in reports] == [0] * (len(ends) - 1) + [1]


def test_progress_has_every_move_at_its_own_fraction_and_time_scale_stretches_it():
    model = make_arm("strip", 9)
    p = plan(model, "home", "{1,4,7,9}", "time", durations=DURATIONS)
    (chunk,) = schedule_chunks(p.timed)
    arm, _answers, _reports, clock = make(model, model.home)
    arm.time_scale = 2.0
    arm.handle(schedule_command("p", 1, model.home, wire(model, chunk.moves), chunk.starts, chunk.durations))
    for t in [0.3, 0.7, 3.1, 6.3, 12.9]:  # (not at an instant where a move starts or ends)
        clock.run_until(2.0 * t)
        word, running = p.timed.at(t)
        now = arm.progress()
        assert now.word == word and [str(m) for m in now.moves] == [str(m) for m, _ in running]
        assert now.fractions == pytest.approx([f for _, f in running], abs=1e-12)
        durations = {str(m): d for m, d in zip(chunk.moves, chunk.durations, strict=True)}
        assert now.rates == pytest.approx([1.0 / (2.0 * durations[str(m)]) for m in now.moves])
    clock.run_until(2.0 * p.duration)
    assert arm.progress().word == arm.word == model.parse_state("{1,4,7,9}") and not arm.progress().moves


def _shifted(rng, starts, durations):
    """A schedule with some moves started earlier or later (illegal ones among them)."""
    out = list(starts)
    for k in rng.sample(range(len(out)), k=max(1, len(out) // 3)):
        out[k] = max(0.0, out[k] + rng.choice([-1.0, -0.5, -0.25, 0.25, 1.0]) * durations[k])
    return tuple(out)


@pytest.mark.parametrize("seed", range(3))
def test_the_arm_accepts_exactly_the_schedules_the_reference_replay_accepts(seed):
    rng = random.Random(seed)
    model, ref = make_arm("strip", 5), reference_arm("strip", 5)
    words = ref.states()
    verdicts = set()
    for _ in range(150):
        a, b = rng.sample(words, 2)
        (chunk,) = schedule_chunks(plan(model, a, b, "time", durations=DURATIONS).timed)
        starts = _shifted(rng, chunk.starts, chunk.durations)
        items = [(m, s, s + d) for m, s, d in zip(chunk.moves, starts, chunk.durations, strict=True)]
        legal = legal_by_reference(ref, a, items)
        arm, answers, _reports, clock = make(model, a)
        before = snapshot(arm)
        arm.handle(schedule_command("p", 1, a, wire(model, chunk.moves), starts, chunk.durations))
        if legal:
            assert answers[-1].code == Code.ACCEPTED, (a, items, answers[-1])
            clock.run_until(max(e for *_, e in items))
            assert arm.word == reference_goal(a, items) and answers[-1].code == Code.DONE
        else:
            assert answers[-1].code == Code.REJECTED_BAD_SCHEDULE, (a, items, answers[-1])
            assert snapshot(arm) == before and not clock.pending
        verdicts.add(legal)
    assert verdicts == {True, False}  # both kinds were tried


@pytest.mark.parametrize(("kind", "links", "max_moves"), [("quadrant", 6, 3), ("strip", 7, 4), ("quadrant", 5, 1)])
def test_chunks_of_a_schedule_are_legal_and_lose_at_most_their_overhangs(kind, links, max_moves):
    model, ref = make_arm(kind, links), reference_arm(kind, links)
    rng = random.Random(links)
    for a, b in [(model.home, ref.states()[-1]), *(rng.sample(ref.states(), 2) for _ in range(30))]:
        p = plan(model, a, b, "time", durations=DURATIONS)
        chunks = schedule_chunks(p.timed, max_moves=max_moves)
        assert [c.before for c in chunks[1:]] == [c.after for c in chunks[:-1]] and chunks[-1].after == b
        assert sum(len(c.moves) for c in chunks) == p.num_moves and all(len(c.moves) <= max_moves for c in chunks)
        longest = max(p.timed.schedule.durations)
        assert p.duration - 1e-9 <= sum(c.length for c in chunks) <= p.duration + (len(chunks) - 1) * longest + 1e-9
        for c in chunks:  # (the shifted times rounded: START_TOLERANCE)
            items = [(m, round(s, 9), round(s + d, 9)) for m, s, d in zip(c.moves, c.starts, c.durations, strict=True)]
            assert min(c.starts) == 0.0 and legal_by_reference(ref, c.before, items)
            arm, answers, _reports, clock = make(model, c.before)
            arm.handle(schedule_command("p", 1, c.before, wire(model, c.moves), c.starts, c.durations))
            clock.run_until(c.length)
            assert answers[-1].code == Code.DONE and arm.word == c.after


ARM5 = make_arm("strip", 3)
FLIP = WireMove((3,), "E", "N")
CORNER = WireMove((2, 3), "EN", "NE")


@pytest.mark.parametrize(("moves", "starts", "durations", "code"), [
    ((FLIP, CORNER), (0.0, 1.0), (1.0,), Code.REJECTED_BAD_SCHEDULE),             # lengths
    ((FLIP, CORNER), (0.0,), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),
    ((FLIP, CORNER), (0.0, math.nan), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),    # not finite
    ((FLIP, CORNER), (0.0, 1.0), (1.0, math.inf), Code.REJECTED_BAD_SCHEDULE),
    ((FLIP, CORNER), (-0.5, 1.0), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),        # negative start
    ((FLIP, CORNER), (0.0, 1.0), (0.0, 1.0), Code.REJECTED_BAD_SCHEDULE),         # zero duration
    ((FLIP, CORNER), (0.0, 1.0), (1.0, -1.0), Code.REJECTED_BAD_SCHEDULE),
    ((FLIP, CORNER), (0.0, DEFAULT_MAX_COMMAND_DURATION), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),  # too late
    ((FLIP, CORNER), (0.0, 1.0 - 1e-6), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),  # starts on an illegal state
    ((FLIP, WireMove((3,), "E", "S")), (0.0, 0.5), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),  # same link at once
    ((FLIP, WireMove((2,), "E", "N")), (0.0, 2.0), (1.0, 1.0), Code.REJECTED_BAD_SCHEDULE),  # never legal
    ((), (), (), Code.REJECTED_ILLEGAL_MOVE),                                        # no moves
    ((FLIP,) * (MAX_SCHEDULE_MOVES + 1), (0.0,) * (MAX_SCHEDULE_MOVES + 1), (1.0,) * (MAX_SCHEDULE_MOVES + 1),
     Code.REJECTED_MALFORMED),
])
def test_every_illegal_kind_is_rejected_with_its_code_and_changes_nothing(moves, starts, durations, code):
    arm, answers, reports, clock = make(ARM5, "EEE")
    arm.book.record("p", 5)  # a commander with a number
    before, n = snapshot(arm), len(reports)
    arm.handle(schedule_command("p", 6, "EEE", moves, starts, durations))
    assert answers[-1].code == code, answers[-1]
    assert len(answers[-1].message) <= 240 and snapshot(arm) == before and len(reports) == n and not clock.pending


def test_a_move_may_start_within_the_start_tolerance_of_the_end_it_waits_for():
    arm, answers, _reports, clock = make(ARM5, "EEE")
    arm.handle(schedule_command("p", 1, "EEE", (FLIP, CORNER), (0.0, 1.0 - START_TOLERANCE / 2), (1.0, 1.0)))
    assert answers[-1].code == Code.ACCEPTED
    clock.run_until(1.0 - START_TOLERANCE / 4)
    assert arm.progress().word == "EEN" and [str(m) for m in arm.progress().moves] == ["links 2,3 EN->NE"]
    clock.run_until(2.0)
    assert arm.word == "ENE" and answers[-1].code == Code.DONE


def test_overlapping_corner_switch_and_end_flip_on_disjoint_links_are_legal():
    model = make_arm("strip", 4)
    flip, corner = WireMove((4,), "E", "S"), WireMove((1, 2), "EN", "NE")
    arm, answers, reports, clock = make(model, "ENEE")
    arm.handle(schedule_command("p", 1, "ENEE", (corner, flip), (0.0, 0.4), (1.0, 1.0)))
    assert answers[-1].code == Code.ACCEPTED
    clock.run_until(0.7)
    now = arm.progress()
    assert now.word == "ENEE" and now.fractions == pytest.approx([0.7, 0.3])
    clock.run_until(1.4)
    assert arm.word == "NEES" and [w for _, w, _ in reports] == ["NEEE", "NEES"]


def rig(time_scale=0.0, link=None):
    model = make_arm("strip", 9)
    link = link or InProcessLink()
    tracker = ArmTracker(model.home, accepts=lambda who: addressed_to("planner", who))
    link.attach(tracker)
    arm = SimulatedArm(model, model.home, status=link.publish_status,
                       report=lambda w, last: link.publish_report(ArmReport(w, last)))
    arm.time_scale = time_scale
    link.connect(arm)
    link.publish_report(ArmReport(model.home, 0))
    commander = Commander("planner", link, tracker, first_sequence=100)
    return model, link, arm, commander


def test_the_executor_sends_a_plan_with_durations_as_one_schedule_command():
    model, link, arm, commander = rig(time_scale=0.01)
    executor = GoalExecutor(commander, plan=lambda a, b, metric: plan(model, a, b, metric, durations=DURATIONS),
                            encode=lambda moves: wire(model, moves),
                            limits=lambda: ExecutionLimits(step_timeout=2.0))
    goal = model.parse_state("{1,4,7,9}")
    feedback = []
    out = executor.execute(goal, "time", feedback=lambda k, n, s: feedback.append((k, n, s)))
    assert out.success and arm.word == goal and feedback == [(1, 1, goal)]
    (sent,) = link.sent
    p = plan(model, model.home, goal, "time", durations=DURATIONS)
    assert sent.is_schedule and sent.duration == p.duration and len(sent.moves) == p.num_moves


class Corrupting(InProcessLink):
    """Starts every move of the first command at 0: an illegal overlap."""

    def send(self, command):
        if not self.sent:
            command = command._replace(starts=(0.0,) * len(command.moves))
        super().send(command)


def test_a_rejected_schedule_command_is_replanned_from_the_arms_state():
    model, link, arm, commander = rig(link=Corrupting())
    goal = model.parse_state("{1,4,7,9}")
    warnings = []
    executor = GoalExecutor(commander, plan=lambda a, b, metric: plan(model, a, b, metric, durations=DURATIONS),
                            encode=lambda moves: wire(model, moves),
                            limits=lambda: ExecutionLimits(step_timeout=1.0), warn=warnings.append)
    out = executor.execute(goal, "time")
    assert out.success and arm.word == goal and "(1 replans)" in out.message
    assert len(link.sent) == 2 and arm.rejected == 1
    assert "rejected by the arm: move" in warnings[0] and link.sent[1].expected_state == model.home


def run_goal(model, start, goal):
    """Execute ``goal`` from ``start`` on an instantaneous in-process arm; the commands sent."""
    link = InProcessLink()
    tracker = ArmTracker(start, accepts=lambda who: addressed_to("planner", who))
    link.attach(tracker)
    arm = SimulatedArm(model, start, status=link.publish_status,
                       report=lambda w, last: link.publish_report(ArmReport(w, last)))
    arm.time_scale = 0.0
    link.connect(arm)
    link.publish_report(ArmReport(start, 0))
    feedback = []
    executor = GoalExecutor(Commander("planner", link, tracker, first_sequence=1),
                            plan=lambda a, b, metric: plan(model, a, b, metric, durations=DURATIONS),
                            encode=lambda moves: wire(model, moves))
    out = executor.execute(goal, "time", feedback=lambda k, n, s: feedback.append((k, n, s)))
    assert out.success and arm.word == goal, out
    return link.sent, feedback


def test_a_long_schedule_goes_in_chunks_when_they_beat_the_steps_else_step_by_step():
    model = make_arm("tunnel", 50, 2)
    rng = random.Random(50)
    a, b = model.random_state(rng), model.random_state(rng)
    p = plan(model, a, b, "time", durations=DURATIONS)
    chunks = schedule_chunks(p.timed)
    assert len(chunks) > 1 and sum(c.length for c in chunks) < p.timed.schedule.step_by_step_time
    sent, feedback = run_goal(model, a, b)
    assert [len(c.moves) for c in sent] == [len(c.moves) for c in chunks] and all(c.is_schedule for c in sent)
    assert [(k, n) for k, n, _ in feedback] == [(k, len(chunks)) for k in range(1, len(chunks) + 1)]
    # QR_30 to every link north: dense overlaps, each cut overhangs: the steps are faster
    model = make_arm("quadrant", 30)
    p = plan(model, model.home, "N" * 30, "time", durations=DURATIONS)
    assert sum(c.length for c in schedule_chunks(p.timed)) > p.timed.schedule.step_by_step_time
    sent, _ = run_goal(model, model.home, "N" * 30)
    assert len(sent) == p.num_steps and not any(c.is_schedule for c in sent)
    assert [c.duration for c in sent] == pytest.approx([t1 - t0 for t0, t1 in itertools.pairwise(p.times)])
