"""The planner node's services ``~/plan`` and ``~/get_pip`` (a base class of
:class:`~robot_pip_planner.ros.planner_node.PlannerNode`).

Each request's strings are bounded before parsing (:func:`state_chars_limit`,
:data:`MAX_METRIC_CHARS`); the plan or PIP is computed and its response filled in a
worker thread (the node's :class:`~robot_pip_planner.ros.offload.Offload`), so a slow
request delays no other.  Errors become ``success: false`` (:func:`~robot_pip_planner.ros.guard.service`).

>>> state_chars_limit(9)
104
"""
from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict

from rclpy.node import Node

from robot_pip_planner_interfaces.srv import GetPip, PlanPath

from ..errors import InvalidInputError, PipPlannerError
from ..poset.pip import PIP
from ..planning.planner import Plan, check_metric, plan
from ..models.base import AnyModel, rooted_pip
from .arm_watch import ArmWatch
from .conversions import move_to_msg, plan_to_trajectory, response_too_large, steps_to_msgs
from .diagnostics import PlannerCounters
from .guard import bounded, quote, service
from .offload import Offload

__all__ = ["PlanningServices", "DEFAULT_METRIC", "GET_PIP_LIMIT", "MAX_METRIC_CHARS",
           "PIP_CACHE_SIZE", "state_chars_limit", "moves_bound", "small_plan"]

DEFAULT_METRIC = "steps"

#: Rerooted PIPs kept for ``~/get_pip``.
PIP_CACHE_SIZE = 8

#: Largest PIP ``~/get_pip`` lists (elements); a larger one answers ``success: false``.
GET_PIP_LIMIT = 100_000

#: Plans of at most this many moves (bounded from the states, :func:`moves_bound`) are
#: computed in the executor's thread: a worker's hand-over would cost them more.
INLINE_MOVES = 2_000

#: Arms of at most this many links plan in the executor's thread (their plans have at
#: most n(n+1)/2 moves or so, a few milliseconds).
INLINE_LINKS = 30

#: Longest metric name a request may carry.
MAX_METRIC_CHARS = 32


def state_chars_limit(links: int) -> int:
    """Longest state string a request may carry for an arm of ``links`` links: a
    vertical set ``{1, 2, ...}`` spends at most a few characters per link.

    >>> state_chars_limit(2000)
    16032
    """
    return 8 * links + 32


def moves_bound(arm: AnyModel, start: str, goal: str) -> int | None:
    """An upper bound of the moves of a plan from ``start`` to ``goal`` (any notation),
    when it is cheap to tell: the plan moves across ``|I(start) ^ I(goal)|`` elements,
    at most the sum of the two states' ranks (:meth:`~robot_pip_planner.models.base.Model.rank_if_cheap`).
    ``None`` for models whose ranks are not cheap and for unreadable states.

    >>> from robot_pip_planner.models.arms import make_arm
    >>> moves_bound(make_arm("strip", 9), "home", "{1,4,7,9}")
    19
    """
    try:
        a, b = arm.rank_if_cheap(arm.parse_state(start)), arm.rank_if_cheap(arm.parse_state(goal))
    except PipPlannerError:
        return None
    return None if a is None or b is None else a + b


def small_plan(arm: AnyModel, start: str, goal: str) -> bool:
    """Whether a plan is small enough (at most :data:`INLINE_MOVES` moves, or an arm of
    at most :data:`INLINE_LINKS` links) to compute without a worker."""
    if arm.size <= INLINE_LINKS:
        return True
    bound = moves_bound(arm, start, goal)
    return bound is not None and bound <= INLINE_MOVES



class PlanningServices(Node):
    """``~/plan`` and ``~/get_pip`` of the planner node, which sets the attributes
    declared here."""

    arm: AnyModel
    _offload: Offload
    _watch: ArmWatch
    _word: str  #: the planner's view of the arm's state
    _arm_reported: bool
    _report_time: float
    _counters: PlannerCounters
    _pips: OrderedDict[str, PIP]  #: rerooted PIPs, by root
    _pips_lock: threading.Lock
    _state_limit: int
    _move_duration: float
    _joint_prefix: str

    @property
    def current_state(self) -> str:
        """The planner's view of the arm's state."""
        return self._word

    # ------------------------------------------------------------------- planning
    def _metric(self, text: str) -> str:
        metric = bounded("metric", text, MAX_METRIC_CHARS).strip().lower() or DEFAULT_METRIC
        return check_metric(metric, shown=quote(text))

    def _state(self, field: str, text: str) -> str:
        """A request's state string, bounded (parsing is the core's)."""
        return bounded(field, text, self._state_limit)

    def _plan(self, start: str, goal: str, metric: str) -> Plan:
        t0 = time.perf_counter()
        p = plan(self.arm, start, goal, metric, move_duration=self._move_duration)
        self._counters.plan_done(time.perf_counter() - t0)  # latency for /diagnostics
        return p

    def _check_size(self, p: Plan) -> None:
        """Refuse a plan whose response would exceed ``max_response_mb``."""
        why = response_too_large(p, self._joint_prefix, self.get_parameter("max_response_mb").value, self.arm,
                                 int(self.get_parameter("points_per_step").value))
        if why:
            raise InvalidInputError(why)

    def _start_note(self) -> str:
        """What the client should know of a plan from the arm's current state."""
        topic = self._watch.state_topic
        if not self._arm_reported:
            return f"; start {self._word} assumed: no state from the arm on {topic} yet"
        if not self._watch.alive:
            age = time.monotonic() - self._report_time
            return (f"; start {self._word} stale: the arm on {topic} is not alive "
                    f"(last report {age:.1f} s ago)")
        return ""

    @service("~/plan")
    async def _on_plan(self, request: PlanPath.Request, response: PlanPath.Response) -> PlanPath.Response:
        metric = self._metric(request.metric)
        goal = self._state("goal", request.goal)
        start = self._state("start", request.start)
        note = ""
        if not start.strip():
            start, note = self.current_state, self._start_note()
        if small_plan(self.arm, start, goal):  # a worker's hand-over would cost more
            self._fill_plan(response, start, goal, metric)
        else:
            await self._offload.run(self._fill_plan, response, start, goal, metric)
        response.message += note
        return response

    def _fill_plan(self, response: PlanPath.Response, start: str, goal: str,
                   metric: str) -> None:
        """Plan and fill ``response`` (in a worker thread)."""
        p = self._plan(start, goal, metric)
        self._check_size(p)
        response.success = True
        response.message = (f"{p.num_moves} moves in {len(p.steps)} steps, "
                            f"{p.duration:g} s ({p.metric})")
        response.metric = p.metric
        response.start = p.start
        response.goal = p.goal
        response.num_moves = p.num_moves
        response.num_steps = p.num_steps
        response.duration = float(p.duration)
        euclidean = p.euclidean_length
        response.euclidean_length = math.nan if euclidean is None else float(euclidean)
        response.steps = steps_to_msgs(p.steps, p.states, self.arm)
        response.trajectory = plan_to_trajectory(p, self._joint_prefix, geometry=self.arm.geometry is not None,
                                                 points_per_step=int(self.get_parameter("points_per_step").value))

    def _rooted_pip(self, root: str) -> PIP:
        with self._pips_lock:  # worker threads share the cache
            pip = self._pips.get(root)
            if pip is not None:
                self._pips.move_to_end(root)
                return pip
        pip = rooted_pip(self.arm, root)
        with self._pips_lock:
            self._pips[root] = pip
            while len(self._pips) > PIP_CACHE_SIZE:
                self._pips.popitem(last=False)
        return pip

    @service("~/get_pip")
    async def _on_get_pip(self, request: GetPip.Request, response: GetPip.Response) -> GetPip.Response:
        response.current_state = current = self.current_state
        size = self.arm.pip.size
        if size > GET_PIP_LIMIT:
            response.success = False
            response.message = (f"the PIP has {size} elements, too large to list (the limit is "
                                f"{GET_PIP_LIMIT}); ~/plan works on it")
            return response
        root = self._state("root", request.root)
        await self._offload.run(self._fill_pip, response, root, current)
        return response

    def _fill_pip(self, response: GetPip.Response, root_text: str, current: str) -> None:
        """The PIP rooted at ``root_text`` into ``response`` (in a worker thread)."""
        root = self.arm.parse_state(root_text)
        pip = self._rooted_pip(root)
        root_ideal = self.arm.ideal(root)
        current_ideal = self.arm.ideal(current) ^ root_ideal
        moves = []
        for i in range(len(pip)):
            m = self.arm.describe_element(i)
            moves.append(m.inverse() if i in root_ideal else m)
        covers = pip.covers()
        pairs = pip.minimal_inconsistent_pairs()
        response.success = True
        response.message = (f"{len(pip)} elements, {len(covers)} covers, "
                            f"{len(pairs)} minimal inconsistent pairs")
        response.root = root
        response.elements = [self.arm.element_name(i) for i in range(len(pip))]
        response.element_moves = [str(m) for m in moves]
        response.element_move_details = [move_to_msg(m, self.arm) for m in moves]
        response.cover_lower = [int(a) for a, _ in covers]
        response.cover_upper = [int(b) for _, b in covers]
        response.inconsistent_a = [int(a) for a, _ in pairs]
        response.inconsistent_b = [int(b) for _, b in pairs]
        response.current_ideal = sorted(int(i) for i in current_ideal)

