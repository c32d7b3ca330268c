"""The planner node's services ``~/plan`` and ``~/get_pip`` (a base class of
:class:`~robot_pip_planner.ros.planner_node.PlannerNode`).

The services convert messages and call the application layer
(:mod:`robot_pip_planner.app.requests`), which bounds every string by the model's own
limits before reading it; a plan that may be large, and every PIP, is computed and its
response filled in a worker thread (the node's :class:`~robot_pip_planner.ros.offload.Offload`),
so a slow request delays no other.  Errors become ``success: false``
(:func:`~robot_pip_planner.ros.guard.service`).
"""
from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict

from rclpy.node import Node
from robot_pip_planner_interfaces.srv import GetPip, PlanPath

from ..app.requests import PlanRequest, describe_rooted_pip, plan_request, read_metric, timed_durations
from ..app.states import is_blank, read_state
from ..app.tracker import ArmTracker
from ..errors import InvalidInputError, PipPlannerError
from ..models.base import AnyModel, rooted_pip
from ..planning.durations import Durations
from ..planning.planner import Plan
from ..poset.pip import PIP
from .arm_link import RosArmLink
from .conversions import move_to_msg, plan_to_trajectory, response_too_large, steps_to_msgs
from .diagnostics import PlannerCounters
from .guard import service
from .offload import Offload

__all__ = ["PIP_CACHE_SIZE", "PlanningServices", "moves_bound", "small_plan"]

#: Rerooted PIPs kept for ``~/get_pip``.
PIP_CACHE_SIZE = 8

#: Plans of at most this many moves (bounded from the states, :func:`moves_bound`) are
#: computed in the executor's thread: a worker's hand-over would cost them more.
INLINE_MOVES = 2_000

#: Arms of at most this many links plan in the executor's thread (their plans have at
#: most n(n+1)/2 moves or so, a few milliseconds).
INLINE_LINKS = 30


def moves_bound(model: AnyModel, start: str, goal: str) -> int | None:
    """An upper bound of the moves of a plan from ``start`` to ``goal`` (any notation),
    when it is cheap to tell: the plan moves across ``|I(start) ^ I(goal)|`` elements,
    at most the sum of the two states' ranks (:meth:`~robot_pip_planner.models.base.Model.rank_if_cheap`).
    ``None`` for models whose ranks are not cheap and for unreadable states.

    >>> from robot_pip_planner.models.arms import make_arm
    >>> moves_bound(make_arm("strip", 9), "home", "{1,4,7,9}")
    19
    """
    try:
        a = model.rank_if_cheap(read_state(model, start))
        b = model.rank_if_cheap(read_state(model, goal))
    except PipPlannerError:
        return None
    return None if a is None or b is None else a + b


def small_plan(model: AnyModel, start: str, goal: str) -> bool:
    """Whether a plan is small enough (at most :data:`INLINE_MOVES` moves, or an arm of
    at most :data:`INLINE_LINKS` links) to compute without a worker."""
    if model.size <= INLINE_LINKS:
        return True
    bound = moves_bound(model, start, goal)
    return bound is not None and bound <= INLINE_MOVES


class PlanningServices(Node):
    """``~/plan`` and ``~/get_pip`` of the planner node, which sets the attributes
    declared here."""

    model: AnyModel
    tracker: ArmTracker  #: the planner's view of the arm
    _link: RosArmLink
    _offload: Offload
    _counters: PlannerCounters
    _move_duration: float
    _durations: Durations | None  #: the ``durations`` parameter's model (metric ``time``)
    _joint_prefix: str

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]  # rclpy's Node, unannotated
        self._pips: OrderedDict[str, PIP] = OrderedDict()  #: rerooted PIPs, by root
        self._pips_lock = threading.Lock()  # worker threads share the cache

    @property
    def current_state(self) -> str:
        """The planner's view of the arm's state."""
        return self.tracker.word

    # ------------------------------------------------------------------- planning
    def _metric(self, text: str) -> str:
        return read_metric(text)

    def _read_state(self, what: str, text: str) -> str:
        return read_state(self.model, text, what=what)

    def _plan(self, start: str, goal: str, metric: str) -> Plan:
        """Plan between two words (or a request's texts) and count its latency."""
        t0 = time.perf_counter()
        p = plan_request(self.model, PlanRequest(goal=goal, start=start, metric=metric,
                                                 move_duration=self._move_duration,
                                                 durations=timed_durations(read_metric(metric), self._durations)),
                         current=self.current_state)
        self._counters.plan_done(time.perf_counter() - t0)  # latency for /diagnostics
        return p

    def _check_size(self, p: Plan) -> None:
        """Refuse a plan whose response would exceed ``max_response_mb``."""
        why = response_too_large(p, self._joint_prefix, self.get_parameter("max_response_mb").value, self.model,
                                 int(self.get_parameter("points_per_step").value))
        if why:
            raise InvalidInputError(why)

    def _start_note(self) -> str:
        """What the client should know of a plan from the arm's current state."""
        topic = self._link.state_topic
        age = self.tracker.silent_for()
        if age is None:
            return f"; start {self.tracker.word} assumed: no state from the arm on {topic} yet"
        if not self._link.alive():
            return (f"; start {self.tracker.word} stale: the arm on {topic} is not alive "
                    f"(last report {age:.1f} s ago)")
        return ""

    @service("~/plan")
    async def _on_plan(self, request: PlanPath.Request, response: PlanPath.Response) -> PlanPath.Response:
        metric = self._metric(request.metric)
        goal = self._read_state("goal", request.goal)
        if is_blank(self.model, request.start):
            start, note = self.current_state, self._start_note()
        else:
            start, note = self._read_state("start", request.start), ""
        if small_plan(self.model, start, goal):  # a worker's hand-over would cost more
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
        response.steps = steps_to_msgs(p.steps, p.states, self.model)
        response.trajectory = plan_to_trajectory(p, self._joint_prefix, self.model,
                                                 points_per_step=int(self.get_parameter("points_per_step").value))

    def _rooted_pip(self, model: AnyModel, root: str) -> PIP:
        with self._pips_lock:
            pip = self._pips.get(root)
            if pip is not None:
                self._pips.move_to_end(root)
                return pip
        pip = rooted_pip(model, root)
        with self._pips_lock:
            self._pips[root] = pip
            while len(self._pips) > PIP_CACHE_SIZE:
                self._pips.popitem(last=False)
        return pip

    @service("~/get_pip")
    async def _on_get_pip(self, request: GetPip.Request, response: GetPip.Response) -> GetPip.Response:
        response.current_state = current = self.current_state
        root = request.root
        await self._offload.run(self._fill_pip, response, root, current)
        return response

    def _fill_pip(self, response: GetPip.Response, root: str, current: str) -> None:
        """The PIP rooted at ``root`` into ``response`` (in a worker thread)."""
        d = describe_rooted_pip(self.model, root, current=current, rooted=self._rooted_pip)
        response.success = True
        response.message = (f"{len(d.pip)} elements, {len(d.covers)} covers, "
                            f"{len(d.pairs)} minimal inconsistent pairs")
        response.root = d.root
        response.elements = d.names
        response.element_moves = [str(m) for m in d.moves]
        response.element_move_details = [move_to_msg(m, self.model) for m in d.moves]
        response.cover_lower = [int(a) for a, _ in d.covers]
        response.cover_upper = [int(b) for _, b in d.covers]
        response.inconsistent_a = [int(a) for a, _ in d.pairs]
        response.inconsistent_b = [int(b) for _, b in d.pairs]
        response.current_ideal = d.current_ideal
