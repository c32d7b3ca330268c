"""Executing a goal: plan from the arm's state, send one command per step, replan after
a failure — without any transport.

:class:`GoalExecutor` runs one goal at a time (a second one while a goal runs ends at
once with ``another goal is executing``; the check and the claim are one locked step).
For a goal it

1. refuses at once when no arm is alive (:meth:`ArmLink.problem <.links.ArmLink.problem>`)
   and waits at most ``step_timeout`` seconds for the arm's first state report;
2. plans from the arm's reported state to the goal (the ``plan`` function it was given,
   which also refuses plans too large to run) and sends the plan's steps one by one
   through its :class:`~.commander.Commander`, each step the moves of the normal cube
   path (or of the plan's metric) with the step's duration; a plan with durations
   (metric ``time``, :attr:`Plan.timed <robot_pip_planner.planning.planner.Plan.timed>`)
   as schedule commands instead, the moves overlapping at their own times — one command
   for the whole goal, or per chunk of a long schedule (:mod:`~.schedule_chunks`), each
   chunk a step of the feedback, unless the chunks would take longer than the steps
   (each as long as its slowest move: :attr:`Plan.times`), which are then sent;
3. between steps honours a cancel request and checks that exactly one live arm listens
   (waiting up to ``arm_lost_timeout`` seconds for a lost one to come back);
4. after a rejected, unanswered or unexpected step replans from the arm's actual state,
   at most ``max_replans`` times, and gives up with the reason; an arm lost for longer
   than ``arm_lost_timeout`` ends the goal at once.

Every ending is a :class:`GoalOutcome`: success or not, a message for people, and how
the goal ends (``succeed``, ``abort`` or ``canceled``).  The planner node runs this in
a worker thread and turns the outcome into the action's result; the tests run it
against an in-process arm (:class:`~.links.InProcessLink`) and over DDS.
"""
from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, NamedTuple

from ..errors import PipPlannerError
from ..planning.planner import Plan
from .commander import Commander
from .schedule_chunks import schedule_chunks

__all__ = ["ANOTHER_GOAL", "ExecutionLimits", "GoalExecutor", "GoalOutcome"]

#: The message of a goal sent while another one runs.
ANOTHER_GOAL = "another goal is executing"

#: Seconds added to ``arm_lost_timeout`` when waiting for a lost arm between steps (so
#: that the loss is confirmed by the watch rather than by the wait's own end).
LOST_MARGIN = 0.04


@dataclass(frozen=True)
class ExecutionLimits:
    """How long a goal waits and how often it replans."""

    #: Seconds to wait for the arm beyond a step's duration (and for its first report).
    step_timeout: float = 10.0
    #: Replans allowed per goal after a rejected or unexpected step.
    max_replans: int = 3
    #: Seconds a running goal waits for an arm whose liveliness lapsed.
    arm_lost_timeout: float = 2.0


class GoalOutcome(NamedTuple):
    """How a goal ended: ``ending`` is ``succeed``, ``abort`` or ``canceled``."""

    success: bool
    message: str
    ending: str


def _abort(message: str) -> GoalOutcome:
    return GoalOutcome(False, message, "abort")


class GoalExecutor:
    """Executes goals on the arm behind ``commander`` (see the module docstring).

    ``plan(start, goal, metric)`` plans between two state words (raising a
    :class:`~robot_pip_planner.errors.PipPlannerError` for a plan that cannot run);
    ``limits()`` gives the current :class:`ExecutionLimits` (parameters may change
    between goals); ``encode(moves)`` turns a step's moves into their wire form;
    ``warn(text)`` logs a warning.
    """

    def __init__(self, commander: Commander, *, plan: Callable[[str, str, str], Plan],
                 encode: Callable[[Any], Any], limits: Callable[[], ExecutionLimits] = ExecutionLimits,
                 warn: Callable[[str], None] = lambda _text: None) -> None:
        self.commander = commander
        self.planner = plan
        self.encode = encode
        self.limits = limits
        self.warn = warn
        self._lock = threading.Lock()
        self._running = False

    @property
    def busy(self) -> bool:
        """Whether a goal is executing."""
        with self._lock:
            return self._running

    def execute(self, goal: str, metric: str, *, cancelled: Callable[[], bool] = lambda: False,
                feedback: Callable[[int, int, str], None] = lambda _k, _n, _state: None) -> GoalOutcome:
        """Execute ``goal`` (a state word) with ``metric``; ``feedback(step, steps,
        state)`` after every step; ``cancelled()`` is asked between steps."""
        with self._lock:
            if self._running:
                return _abort(ANOTHER_GOAL)
            self._running = True
        try:
            return _Run(self, self.limits(), cancelled, feedback).run(goal, metric)
        except PipPlannerError as exc:
            return _abort(str(exc))
        finally:
            with self._lock:
                self._running = False


class _Run:
    """One goal's execution (a replan loop over the plan's steps)."""

    def __init__(self, owner: GoalExecutor, limits: ExecutionLimits, cancelled: Callable[[], bool],
                 feedback: Callable[[int, int, str], None]) -> None:
        self.owner, self.limits, self.cancelled, self.feedback = owner, limits, cancelled, feedback
        self.commander = owner.commander
        self.link, self.tracker = self.commander.link, self.commander.tracker
        self.done = 0  # steps carried out

    def arm_gone(self) -> bool:
        """Whether the arm has been lost for longer than ``arm_lost_timeout``."""
        return not self.link.alive() and self.link.silent_for() > self.limits.arm_lost_timeout

    def lost(self) -> str:
        return f"the arm on {self.link.state_topic} is not alive (for {self.link.silent_for():.1f} s)"

    def run(self, goal: str, metric: str) -> GoalOutcome:
        problem = self.link.problem()
        if not self.link.alive() and problem is not None:  # at once: no waiting for an absent arm
            return _abort(problem)
        if not self.tracker.wait(lambda: self.tracker.reported or self.arm_gone(), self.limits.step_timeout) \
                or not self.tracker.reported:
            return _abort(f"no state from the arm on {self.link.state_topic} within "
                          f"{self.limits.step_timeout:g} s")
        replans = 0
        while True:
            current = self.tracker.word
            if current == goal:
                return GoalOutcome(True, f"reached {goal} in {self.done} steps"
                                   + (f" ({replans} replans)" if replans else ""), "succeed")
            p = self.owner.planner(current, goal, metric)
            failure = self.run_plan(p)
            if isinstance(failure, GoalOutcome):
                return failure
            if failure is None:
                continue  # the loop's head checks the goal was reached
            if self.arm_gone():
                return _abort(f"{self.lost()} after {self.done} steps")
            if self.tracker.closed:
                return _abort(f"{failure} after {self.done} steps")
            replans += 1
            if replans > self.limits.max_replans:
                return _abort(f"{failure}; giving up after {replans - 1} replans")
            self.owner.warn(f"{failure}; replanning from {self.tracker.word}")

    def run_plan(self, p: Plan) -> GoalOutcome | str | None:
        """Send the plan's steps (or its schedule's chunks); an ending, why a command
        failed, or ``None`` when all were done."""
        count, commands = _commands(p)
        for k, (before, moves, after, duration, timing) in enumerate(commands):
            if self.cancelled():
                return GoalOutcome(False, f"canceled after {self.done} steps", "canceled")
            problem = self.arm_ready()
            if problem is not None:
                return _abort(f"{problem} after {self.done} steps")
            failure = self.commander.step(before, self.owner.encode(moves), after, duration,
                                          step_timeout=self.limits.step_timeout, stop=self.arm_gone, timing=timing)
            if failure is not None:
                return failure
            self.done += 1
            self.feedback(k + 1, count, after)
        return None

    def arm_ready(self) -> str | None:
        """Why the next step cannot be sent (waiting a little for a lost arm), or ``None``."""
        if not self.link.alive():
            self.tracker.wait(self.link.alive, self.limits.arm_lost_timeout + LOST_MARGIN)
        return self.link.problem()


#: The moves' starts and durations of a schedule command (``None``: a step).
_Timing = tuple[tuple[float, ...], tuple[float, ...]] | None


def _commands(p: Plan) -> tuple[int, Iterable[tuple[str, Any, str, float, _Timing]]]:
    """How many commands ``p`` is sent as, and each: the state before, the moves, the
    state after, its seconds and its timing — the plan's steps, or its schedule's
    chunks (:mod:`~.schedule_chunks`) when they are faster."""
    chunks = [] if p.timed is None else schedule_chunks(p.timed)
    steps_time = math.inf if p.timed is None else p.timed.schedule.step_by_step_time
    if chunks and (len(chunks) == 1 or sum(c.length for c in chunks) < steps_time):
        return len(chunks), [(c.before, c.moves, c.after, c.length, (c.starts, c.durations)) for c in chunks]
    times, states = p.times, p.states
    return len(p.steps), ((states[k], step, states[k + 1], times[k + 1] - times[k], None)
                          for k, step in enumerate(p.steps))
