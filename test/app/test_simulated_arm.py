"""The arm's side of the protocol in-process: a rejected command changes nothing,
rejections are answered from a budget and summed up, and no command is accepted that
the arm could not remember (a real state file in a directory that comes and goes)."""
from __future__ import annotations

import math
import shutil

import pytest

from robot_pip_planner.app.arm_rules import MAX_COMMANDER_CHARS
from robot_pip_planner.app.protocol import Code, Command
from robot_pip_planner.app.simulated_arm import AnswerBudget, SimulatedArm
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.moves import WireMove
from robot_pip_planner.ros.state_file import load_state, save_state

ARM = make_arm("strip", 3)
HOME = "EEE"
TIP_UP = (WireMove((3,), "E", "N"),)
BIGGEST = 2**64 - 1


class Arm:
    """A simulated arm whose motions wait for :meth:`finish` and whose answers are kept."""

    def __init__(self, save=None, budget_clock=None) -> None:
        self.answers = []
        self.reports = []
        self.pending = []
        self.sim = SimulatedArm(ARM, HOME, status=self.answers.append,
                                report=lambda word, last: self.reports.append((word, last)), save=save,
                                schedule=lambda seconds, f: self.pending.append(f))

    def send(self, *args, budget=None):
        self.sim.handle(Command(*args), budget)
        return self.answers[-1] if self.answers else None

    def finish(self):
        self.pending.pop(0)()
        return self.answers[-1]


BAD = [
    ("wrong state", Command("p", BIGGEST, "NEE", TIP_UP, 0.0), Code.REJECTED_WRONG_STATE),
    ("no moves", Command("p", BIGGEST, HOME, (), 0.0), Code.REJECTED_ILLEGAL_MOVE),
    ("illegal move", Command("p", BIGGEST, HOME, (WireMove((1,), "N", "E"),), 0.0), Code.REJECTED_ILLEGAL_MOVE),
    ("NaN duration", Command("p", BIGGEST, HOME, TIP_UP, math.nan), Code.REJECTED_BAD_DURATION),
    ("endless duration", Command("p", BIGGEST, HOME, TIP_UP, math.inf), Code.REJECTED_BAD_DURATION),
    ("long commander", Command("p" * (MAX_COMMANDER_CHARS + 1), BIGGEST, HOME, TIP_UP, 0.0), Code.REJECTED_MALFORMED),
]


@pytest.mark.parametrize(("what", "command", "code"), BAD, ids=[b[0] for b in BAD])
def test_a_rejected_command_changes_nothing(what, command, code):
    arm = Arm()
    answer = arm.send(*command)
    assert answer.code == code, (what, answer)
    assert arm.sim.word == HOME and arm.reports == [] and arm.sim.rejected == 1
    # the largest number was not recorded: the same commander goes on from 1
    assert arm.send("p", 1, HOME, TIP_UP, 0.0).code == Code.DONE
    assert arm.sim.word == "EEN"


def test_a_busy_arm_and_a_duplicate_record_nothing():
    arm = Arm()
    assert arm.send("p", 5, HOME, TIP_UP, 1.0).code == Code.ACCEPTED
    assert arm.send("p", 5, HOME, TIP_UP, 1.0).code == Code.REJECTED_DUPLICATE
    assert arm.send("q", BIGGEST, HOME, TIP_UP, 1.0).code == Code.REJECTED_BUSY
    assert arm.finish().code == Code.DONE and arm.sim.word == "EEN"
    # q's number was refused while busy: not recorded
    assert arm.send("q", 1, "EEN", (WireMove((3,), "N", "E"),), 0.0).code == Code.DONE
    assert arm.send("p", 5, HOME, TIP_UP, 0.0).code == Code.REJECTED_STALE


def test_answers_to_rejections_come_from_the_budget_and_all_are_counted():
    arm = Arm()
    budget = AnswerBudget(4.0, clock=lambda: 0.0)  # time stands still: 4 answers in all
    for k in range(10):
        arm.send("flood", k + 1, "NNN", TIP_UP, 0.0, budget=budget)
    assert len(arm.answers) == 4 and (arm.sim.rejected, arm.sim.unanswered) == (10, 6)
    assert arm.send("p", 1, HOME, TIP_UP, 0.0, budget=budget).code == Code.DONE  # accepted: always answered
    line = arm.sim.rejections.summary()
    assert line == ("rejected 10 commands (10 wrong_state); the last: expected state 'NNN' is not the arm's state 'EEE'")
    assert arm.sim.rejections.summary() is None  # summed up once


def test_no_command_is_accepted_that_could_not_be_saved(tmp_path):
    folder = tmp_path / "state"
    path = folder / "arm.json"
    arm = Arm(save=lambda word, last: save_state(path, ARM, word, last))
    # no directory: the arm cannot save, so it does not move
    answer = arm.send("p", 1, HOME, TIP_UP, 1.0)
    assert answer.code == Code.REJECTED_CANNOT_PERSIST and "cannot save its state" in answer.message
    assert arm.sim.word == HOME and arm.pending == [] and arm.sim.persist_error
    folder.mkdir()
    assert arm.sim.retry_save() and load_state(path, ARM) == (HOME, 0)
    assert arm.send("p", 1, HOME, TIP_UP, 1.0).code == Code.ACCEPTED
    # the disk goes away while the arm moves: DONE says so, the next command is refused
    shutil.rmtree(folder)
    done = arm.finish()
    assert done.code == Code.DONE and "could not be saved" in done.message and arm.sim.word == "EEN"
    assert arm.send("p", 2, "EEN", (WireMove((3,), "N", "E"),), 0.0).code == Code.REJECTED_CANNOT_PERSIST
    assert arm.sim.word == "EEN"
    # space is back: the state in memory is written, nothing was lost
    folder.mkdir()
    assert arm.sim.retry_save() and load_state(path, ARM) == ("EEN", 1)
    assert arm.send("p", 2, "EEN", (WireMove((3,), "N", "E"),), 0.0).code == Code.DONE
    assert load_state(path, ARM) == (HOME, 2)
