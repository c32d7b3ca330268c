"""The planner node: holds the arm's PIP, answers plan requests and executes plans.

Node ``robot_pip_planner``.  Interfaces (all relative names):

``~/plan`` (PlanPath)        an optimal plan as steps and a JointTrajectory; bad requests
                             answer ``success: false`` with a message.
``~/get_pip`` (GetPip)       the PIP rooted at a state, as parallel arrays; a PIP of more
                             than :data:`GET_PIP_LIMIT` elements (a long tunnel arm's
                             coral PIP) answers ``success: false`` instead (plans still work).
``~/execute`` (ExecutePlan)  plans from the arm's reported state, sends one MoveCommand per
                             step on ``arm/move_command``, waits for the arm, publishes
                             feedback per step, honours cancel between steps, and replans
                             from the actual state (at most ``max_replans`` times) when the
                             arm rejects a command or ends up somewhere unexpected.
``~/state`` (ArmState)       the planner's view of the arm's state (transient-local).

It follows the arm on ``arm/state`` and ``arm/command_status``.  Parameters: ``arm``,
``links``, ``width``, ``system_file``, ``initial_state`` (see
:mod:`robot_pip_planner.ros.params`), ``move_duration`` (s per move), ``joint_prefix``,
``max_replans``, ``step_timeout``, ``max_response_mb`` (a plan whose PlanPath response
would be larger, estimated by :func:`~robot_pip_planner.ros.conversions.response_bytes`, is
answered ``success: false``, also by ``~/execute``).

Trajectories: for ``moves``/``steps``/``time`` one point per state at ``k *
move_duration``; for ``euclidean`` one point per breakpoint of the geodesic, partial
moves interpolated, at times proportional to arc length with the whole path taking the
plan's ``duration`` (see :func:`~robot_pip_planner.ros.conversions.plan_to_trajectory`).

With ``system_file`` the node plans on a reconfigurable system: states are the
system's words of labels, moves are encoded as described in
:mod:`robot_pip_planner.ros.conversions`, and trajectories are empty (a system has no
joints).

The node runs on a single-threaded executor (services answer fastest there); a goal's
execution is a coroutine that awaits the arm's answers, so services, cancel requests
and the arm's messages are handled while a goal runs.
"""
from __future__ import annotations

import math
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence

from rcl_interfaces.msg import IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.task import Future

from robot_pip_planner_interfaces.action import ExecutePlan
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand
from robot_pip_planner_interfaces.srv import GetPip, PlanPath

from ..errors import InvalidInputError, PipPlannerError
from ..models.base import rooted_pip
from ..poset.pip import PIP
from ..planning.planner import METRICS, Plan, plan
from ._main import run_node
from .conversions import (DEFAULT_MAX_RESPONSE_MB, IN_PROGRESS, arm_state_msg, move_to_msg, plan_to_trajectory,
                          response_too_large, steps_to_msgs)
from .params import ParameterError, declare_arm, declare_float, declare_string
from .qos import COMMAND_QOS, STATE_QOS

__all__ = ["PlannerNode", "main", "DEFAULT_METRIC", "GET_PIP_LIMIT"]

DEFAULT_METRIC = "steps"

#: Rerooted PIPs kept for ``~/get_pip``.
PIP_CACHE_SIZE = 8

#: Largest PIP ``~/get_pip`` lists (elements); a larger one answers ``success: false``.
GET_PIP_LIMIT = 100_000


class PlannerNode(Node):
    """Plans with the core and drives the arm through ``arm/move_command``."""

    def __init__(self, **kwargs) -> None:
        super().__init__("robot_pip_planner", **kwargs)
        self.arm, initial = declare_arm(self)
        self._move_duration = declare_float(self, "move_duration", 1.0, "Seconds per move",
                                            low=1e-3, high=3600.0)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint",
                                            "Trajectory joint names are <joint_prefix>1..n")
        if not self._joint_prefix:
            raise ParameterError("parameter 'joint_prefix' must not be empty")
        self._step_timeout = declare_float(
            self, "step_timeout", 10.0,
            "Seconds to wait for the arm beyond a step's duration before replanning",
            low=0.01, high=3600.0)
        self.declare_parameter("max_replans", 3, ParameterDescriptor(
            type=ParameterType.PARAMETER_INTEGER,
            description="Replans allowed per goal after a rejected or unexpected step",
            integer_range=[IntegerRange(from_value=0, to_value=1000, step=1)]))
        self._max_replans = int(self.get_parameter("max_replans").value)
        declare_float(self, "max_response_mb", DEFAULT_MAX_RESPONSE_MB,
                      "Largest plan answered (MB of its PlanPath response); larger ones: success false",
                      low=0.001, high=1e6)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.arm.pip  # noqa: B018 - build the PIP once, before serving

        self._word = initial
        self._arm_reported = False
        self._arm_last_command = 0
        self._arm_reports = 0  # ArmState messages received
        # Sequence numbers the arm reported as its last applied command (a replay or
        # another client may have used any numbers, larger or smaller than ours).
        self._applied: OrderedDict[int, None] = OrderedDict()
        self._statuses: OrderedDict[int, CommandStatus] = OrderedDict()
        self._sequence = time.time_ns() // 1000  # increasing across restarts
        self._busy = False
        self._closing = False
        self._pips: OrderedDict[str, PIP] = OrderedDict()
        #: Coroutines waiting for a condition on the arm's messages.
        self._waiters: list[tuple[Callable[[], bool], Future]] = []

        # Reentrant: a goal's coroutine must not keep the arm's messages out.
        self._group = group = ReentrantCallbackGroup()
        self._state_pub = self.create_publisher(ArmState, "~/state", STATE_QOS)
        self._command_pub = self.create_publisher(MoveCommand, "arm/move_command", COMMAND_QOS)
        self.create_subscription(ArmState, "arm/state", self._on_arm_state, STATE_QOS,
                                 callback_group=group)
        self.create_subscription(CommandStatus, "arm/command_status", self._on_status,
                                 COMMAND_QOS, callback_group=group)
        self.create_service(PlanPath, "~/plan", self._on_plan, callback_group=group)
        self.create_service(GetPip, "~/get_pip", self._on_get_pip, callback_group=group)
        self._action = ActionServer(
            self, ExecutePlan, "~/execute", execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=group)
        self._publish_state()
        what = (f"{self.arm.name} arm, {self.arm.size} links" if self.arm.geometry is not None
                else f"system {self.arm.name!r}, {self.arm.size} vertices")
        self.get_logger().info(
            f"{what}: PIP of {self.arm.pip.size} elements; "
            f"state {self._word} until the arm reports")

    # ------------------------------------------------------------------ parameters
    def _on_set_parameters(self, params: Sequence) -> SetParametersResult:
        for p in params:
            if p.name == "joint_prefix" and not p.value:
                return SetParametersResult(successful=False, reason="joint_prefix must not be empty")
        for p in params:
            if p.name == "move_duration":
                self._move_duration = float(p.value)
            elif p.name == "joint_prefix":
                self._joint_prefix = str(p.value)
            elif p.name == "step_timeout":
                self._step_timeout = float(p.value)
            elif p.name == "max_replans":
                self._max_replans = int(p.value)
        return SetParametersResult(successful=True)

    @property
    def busy(self) -> bool:
        """Whether a goal is executing."""
        return self._busy

    def close(self) -> None:
        """Wake every coroutine waiting for the arm so that the node can shut down."""
        self._closing = True
        self._notify()

    def _notify(self) -> None:
        for predicate, future in list(self._waiters):
            if not future.done() and (self._closing or predicate()):
                future.set_result(True)

    async def _wait(self, predicate: Callable[[], bool], timeout: float, *,
                    poll: float | None = None) -> bool:
        """Wait until ``predicate()`` holds (checked on every message from the arm, and
        every ``poll`` seconds if given) or ``timeout`` seconds pass; return whether it
        holds.  Returns at once when the node is closing."""
        if self._closing or predicate():
            return predicate()
        future = Future()
        entry = (predicate, future)
        self._waiters.append(entry)
        deadline = self.create_timer(timeout, lambda: future.done() or future.set_result(False),
                                     callback_group=self._group)
        ticker = None
        if poll is not None:
            ticker = self.create_timer(poll, self._notify, callback_group=self._group)
        try:
            await future
        finally:
            self._waiters.remove(entry)
            for timer in (deadline, ticker):
                if timer is not None:
                    timer.cancel()
                    self.destroy_timer(timer)
        return predicate()

    # -------------------------------------------------------------- arm tracking
    def _on_arm_state(self, msg: ArmState) -> None:
        if msg.arm != self.arm.name or msg.links != self.arm.size or not self.arm.is_legal(msg.word):
            self.get_logger().error(
                f"ignoring state {msg.word!r} of a {msg.arm} arm with {msg.links} links: "
                f"this planner is for a {self.arm.name} arm with {self.arm.size} links",
                throttle_duration_sec=5.0)
            return
        changed = msg.word != self._word or not self._arm_reported
        self._word = msg.word
        self._arm_reported = True
        self._arm_last_command = int(msg.last_command)
        self._arm_reports += 1
        self._applied[int(msg.last_command)] = None
        while len(self._applied) > 1000:
            self._applied.popitem(last=False)
        if changed:
            self._publish_state()
        self._notify()

    def _on_status(self, msg: CommandStatus) -> None:
        seq = int(msg.sequence)
        known = self._statuses.get(seq)
        if known is not None and known.accepted and not msg.accepted:
            return  # the arm applied this number already: the rejection is of someone else's copy
        self._statuses[seq] = msg
        while len(self._statuses) > 1000:
            self._statuses.popitem(last=False)
        self._notify()

    def _publish_state(self) -> None:
        msg = arm_state_msg(self.arm, self._word, self._arm_last_command)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._state_pub.publish(msg)

    @property
    def current_state(self) -> str:
        """The planner's view of the arm's state."""
        return self._word

    # ------------------------------------------------------------------- planning
    def _metric(self, text: str) -> str:
        metric = text.strip().lower() or DEFAULT_METRIC
        if metric not in METRICS:
            raise InvalidInputError(f"unknown metric {text!r} (choose from: {', '.join(METRICS)})")
        return metric

    def _plan(self, start: str, goal: str, metric: str) -> Plan:
        return plan(self.arm, start, goal, metric, move_duration=self._move_duration)

    def _check_size(self, p: Plan) -> None:
        """Refuse a plan whose response would exceed ``max_response_mb``."""
        why = response_too_large(p, self._joint_prefix, self.get_parameter("max_response_mb").value, self.arm)
        if why:
            raise InvalidInputError(why)

    def _on_plan(self, request: PlanPath.Request, response: PlanPath.Response) -> PlanPath.Response:
        try:
            metric = self._metric(request.metric)
            start = request.start if request.start.strip() else self.current_state
            p = self._plan(start, request.goal, metric)
            self._check_size(p)
        except PipPlannerError as exc:
            response.success = False
            response.message = str(exc)
            return response
        except Exception as exc:  # keep serving; report instead of dying
            self.get_logger().error(f"plan request {request.start!r} -> {request.goal!r} failed: {exc!r}")
            response.success = False
            response.message = f"internal error: {exc}"
            return response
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
        response.trajectory = plan_to_trajectory(p, self._joint_prefix,
                                                 geometry=self.arm.geometry is not None)
        return response

    def _rooted_pip(self, root: str) -> PIP:
        pip = self._pips.get(root)
        if pip is None:
            pip = rooted_pip(self.arm, root)
            self._pips[root] = pip
            while len(self._pips) > PIP_CACHE_SIZE:
                self._pips.popitem(last=False)
        else:
            self._pips.move_to_end(root)
        return pip

    def _on_get_pip(self, request: GetPip.Request, response: GetPip.Response) -> GetPip.Response:
        size = self.arm.pip.size
        if size > GET_PIP_LIMIT:
            response.success = False
            response.message = (f"the PIP has {size} elements, too large to list (the limit is "
                                 f"{GET_PIP_LIMIT}); ~/plan works on it")
            response.current_state = self.current_state
            return response
        try:
            root = self.arm.parse_state(request.root)
            pip = self._rooted_pip(root)
            root_ideal = self.arm.ideal(root)
            current = self.current_state
            current_ideal = self.arm.ideal(current) ^ root_ideal
        except PipPlannerError as exc:
            response.success = False
            response.message = str(exc)
            return response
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
        response.current_state = current
        response.current_ideal = sorted(int(i) for i in current_ideal)
        return response

    # ------------------------------------------------------------------ execution
    def _on_goal(self, _request: ExecutePlan.Goal) -> GoalResponse:
        if self._busy:
            self.get_logger().warning("rejecting a goal: another goal is executing")
            return GoalResponse.REJECT
        self._busy = True
        return GoalResponse.ACCEPT

    async def _execute(self, goal_handle) -> ExecutePlan.Result:
        try:
            return await self._run_goal(goal_handle)
        except Exception as exc:  # never leave a goal hanging
            self.get_logger().error(f"execute failed: {exc!r}")
            if goal_handle.is_active:
                goal_handle.abort()
            return ExecutePlan.Result(success=False, message=f"internal error: {exc}",
                                      final_state=self.current_state)
        finally:
            self._busy = False

    async def _run_goal(self, goal_handle) -> ExecutePlan.Result:
        request = goal_handle.request

        def finish(success: bool, message: str, how: str = "succeed") -> ExecutePlan.Result:
            getattr(goal_handle, how)()
            # (rclpy wants one severity per logging call site)
            if success:
                self.get_logger().info(f"goal {request.goal!r}: {message}")
            else:
                self.get_logger().warning(f"goal {request.goal!r}: {message}")
            return ExecutePlan.Result(success=success, message=message, final_state=self.current_state)

        try:
            metric = self._metric(request.metric)
            goal = self.arm.parse_state(request.goal)
        except PipPlannerError as exc:
            return finish(False, str(exc), "abort")
        if not await self._wait(lambda: self._arm_reported, self._step_timeout):
            topic = self.resolve_topic_name("arm/state")
            return finish(False, f"no state from the arm on {topic} within "
                                 f"{self._step_timeout:g} s", "abort")
        replans = 0
        done = 0
        while True:
            current = self.current_state
            if current == goal:
                return finish(True, f"reached {goal} in {done} steps"
                                    + (f" ({replans} replans)" if replans else ""))
            try:
                p = self._plan(current, goal, metric)
                self._check_size(p)
            except PipPlannerError as exc:
                return finish(False, str(exc), "abort")
            failure = None
            for k, step in enumerate(p.steps):
                if goal_handle.is_cancel_requested:
                    return finish(False, f"canceled after {done} steps", "canceled")
                duration = p.times[k + 1] - p.times[k]
                failure = await self._do_step(p.states[k], step, p.states[k + 1], duration)
                if failure is not None:
                    break
                done += 1
                goal_handle.publish_feedback(ExecutePlan.Feedback(
                    step=k + 1, num_steps=len(p.steps), state=p.states[k + 1]))
            if failure is None:
                continue  # the loop's head checks the goal was reached
            if self._closing:
                return finish(False, f"{failure} after {done} steps", "abort")
            replans += 1
            if replans > self._max_replans:
                return finish(False, f"{failure}; giving up after {replans - 1} replans", "abort")
            self.get_logger().warning(f"{failure}; replanning from {self.current_state}")

    async def _do_step(self, before: str, step, after: str, duration: float) -> str | None:
        """Send one step and wait for the arm; return why it failed, or ``None``."""
        # A command published before the arm's subscription matched would be lost.
        if not await self._wait(lambda: self._command_pub.get_subscription_count() > 0,
                                self._step_timeout, poll=0.01):
            if self._closing:
                return "the planner is shutting down"
            return f"no arm subscribed to {self.resolve_topic_name('arm/move_command')}"
        self._sequence += 1
        seq = self._sequence
        cmd = MoveCommand(sequence=seq, expected_state=before,
                          moves=[move_to_msg(m, self.arm) for m in step],
                          duration=float(duration))
        cmd.header.stamp = self.get_clock().now().to_msg()
        # What the arm said of this number before we used it was about someone else's command.
        self._statuses.pop(seq, None)
        self._applied.pop(seq, None)
        self._command_pub.publish(cmd)
        timeout = 2 * duration + self._step_timeout

        def answered() -> bool:
            # Applied once the arm reports the command; rejected once its status says so.
            if seq in self._applied:
                return True
            status = self._statuses.get(seq)
            return status is not None and not status.accepted

        if not await self._wait(answered, timeout):
            if self._closing:
                return "the planner is shutting down"
            return f"command {seq}: no answer from the arm within {timeout:g} s"
        why = self._statuses[seq].message if seq in self._statuses else ""
        if seq not in self._applied and why.endswith(f"({IN_PROGRESS})"):
            # someone else's copy of our number was rejected; our command goes on
            await self._wait(lambda: seq in self._applied, timeout)
        if seq not in self._applied:
            if why.startswith("busy"):  # let the arm finish what it is doing before replanning
                reports = self._arm_reports
                await self._wait(lambda: self._arm_reports > reports, timeout)
            return f"command {seq} rejected by the arm: {why}"
        if self._word != after:
            return f"command {seq}: the arm reports {self._word}, the plan expected {after}"
        return None


def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``planner_node``."""
    return run_node(PlannerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
