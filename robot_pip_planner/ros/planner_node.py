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
``max_replans``, ``step_timeout``, ``points_per_step``, ``max_response_mb`` (a plan whose PlanPath response
would be larger, estimated by :func:`~robot_pip_planner.ros.conversions.response_bytes`, is
answered ``success: false``, also by ``~/execute``), ``arm_lost_timeout``.

Trajectories (:func:`~robot_pip_planner.ros.conversions.plan_to_trajectory`): the robot
model's movable joints, ``points_per_step`` points per step with positions and
velocities, from the arm's joint values (a function of its state); for ``euclidean``
the geodesic timed by arc length, the whole path taking the plan's ``duration``.

With ``system_file`` the node plans on a reconfigurable system: states are the
system's words of labels, moves are encoded as described in
:mod:`robot_pip_planner.ros.conversions`, and trajectories are empty (a system has no
joints).

The node runs on a single-threaded executor (services answer fastest there); a goal's
execution is a coroutine that awaits the arm's answers, and every plan (for a service
or a goal) is computed in one of ``PLAN_WORKERS`` worker threads
(:mod:`robot_pip_planner.ros.offload`), so a plan of seconds holds up no other client,
cancel request or arm message.  No callback can end the node
(:mod:`robot_pip_planner.ros.guard`); request strings are bounded before parsing.

Liveness (:mod:`robot_pip_planner.ros.arm_watch`): the arm's DDS liveliness on
``arm/state`` lapses one lease after it falls silent.  A goal sent while no arm is alive,
or while several arms share the topics, is aborted at once with the reason; a running
goal whose arm stays lost for ``arm_lost_timeout`` seconds is aborted with a message
naming the arm's topic.  ``~/plan`` from the arm's state says so when that state is
assumed (no report yet) or stale (the arm is not alive).

``/diagnostics`` (once a second, :mod:`robot_pip_planner.ros.diagnostics`): whether the
arm is seen and the age of its last report, goals run/succeeded/aborted, plan latency.
"""
from __future__ import annotations

import sys
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter

from robot_pip_planner_interfaces.action import ExecutePlan
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand
from robot_pip_planner_interfaces.srv import GetPip, PlanPath

from ..errors import PipPlannerError
from ..planning.trajectory import DEFAULT_POINTS_PER_STEP, MAX_POINTS_PER_STEP
from ..poset.pip import PIP
from ._main import ServedNode, run_node
from .arm_watch import ArmWatch
from .command_rules import is_rejection
from .conversions import DEFAULT_MAX_RESPONSE_MB, arm_state_msg, move_to_msg
from .diagnostics import DiagnosticsPublisher, PlannerCounters, hardware_id, planner_status
from .guard import callback, quote, short
from .offload import Offload
from .params import ParameterError, declare_arm, declare_float, declare_int, declare_string
from .planner_services import (DEFAULT_METRIC, GET_PIP_LIMIT, MAX_METRIC_CHARS, PlanningServices,
                               state_chars_limit)
from .qos import COMMAND_QOS, PLANNER_ARM_STATE_QOS, SERVICE_QOS, STATE_QOS
from .waits import Waits

__all__ = ["PlannerNode", "main", "DEFAULT_METRIC", "GET_PIP_LIMIT", "PLAN_WORKERS",
           "MAX_METRIC_CHARS", "state_chars_limit"]

#: Seconds between checks of the waits' deadlines.
WAIT_TICK = 0.02

#: Executor threads (callbacks; the arm's messages run one at a time).
EXECUTOR_THREADS = 4

#: Seconds the interpreter lets a thread run before another may take over (Python's
#: default is 5 ms); short, so that a plan in a worker delays a quick request little.
SWITCH_INTERVAL = 0.001

#: Worker threads computing plans; more plans at once queue.
PLAN_WORKERS = 4

class PlannerNode(PlanningServices, ServedNode):
    """Plans with the core and drives the arm through ``arm/move_command``."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("robot_pip_planner", **kwargs)
        self.arm, initial = declare_arm(self)
        self._declare_parameters()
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
        self._state_limit = state_chars_limit(self.arm.size)
        self._pips: OrderedDict[str, PIP] = OrderedDict()
        self._pips_lock = threading.Lock()
        self._report_time = 0.0  # time.monotonic() of the arm's last state
        #: Coroutines waiting for a condition on the arm's messages.
        self._waits = Waits()
        self._counters = PlannerCounters()  # for /diagnostics

        self._create_entities()
        self._publish_state()
        what = (f"{self.arm.name} arm, {self.arm.size} links" if self.arm.geometry is not None
                else f"system {self.arm.name!r}, {self.arm.size} vertices")
        self.get_logger().info(
            f"{what}: PIP of {self.arm.pip.size} elements; "
            f"state {self._word} until the arm reports")

    def _declare_parameters(self) -> None:
        """The node's own parameters (the arm's are :func:`~.params.declare_arm`'s)."""
        self._move_duration = declare_float(self, "move_duration", 1.0, "Seconds per move",
                                            low=1e-3, high=3600.0)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint",
                                            "Trajectory joint names are <joint_prefix><i>_<axis>")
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
        declare_int(self, "points_per_step", DEFAULT_POINTS_PER_STEP, "Trajectory points per step of a plan",
                    low=1, high=MAX_POINTS_PER_STEP)
        declare_float(self, "max_response_mb", DEFAULT_MAX_RESPONSE_MB,
                      "Largest plan answered (MB of its PlanPath response); larger ones: success false",
                      low=0.001, high=1e6)
        self._arm_lost_timeout = declare_float(
            self, "arm_lost_timeout", 2.0,
            "Seconds a running goal waits for an arm whose liveliness lapsed before aborting",
            low=0.0, high=3600.0)

    def _create_entities(self) -> None:
        """Timers, publishers, subscriptions, services and the action."""
        # The arm's messages, liveliness and the wait ticker one at a time; services and
        # the action in parallel with them (a goal's coroutine must not keep them out).
        self._tracking = group = MutuallyExclusiveCallbackGroup()
        parallel = ReentrantCallbackGroup()
        self._offload = Offload(self, PLAN_WORKERS, group)
        self.create_timer(WAIT_TICK, self._notify, callback_group=group)
        self._watch = ArmWatch(self, self.resolve_topic_name("arm/state"),
                               self.resolve_topic_name("arm/move_command"))
        self._state_pub = self.create_publisher(ArmState, "~/state", STATE_QOS)
        self._command_pub = self.create_publisher(MoveCommand, "arm/move_command", COMMAND_QOS)
        self.create_subscription(
            ArmState, "arm/state", self._on_arm_state, PLANNER_ARM_STATE_QOS,
            callback_group=group,
            event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness))
        self.create_subscription(CommandStatus, "arm/command_status", self._on_status,
                                 COMMAND_QOS, callback_group=group)
        self.create_service(PlanPath, "~/plan", self._on_plan, qos_profile=SERVICE_QOS,
                            callback_group=parallel)
        self.create_service(GetPip, "~/get_pip", self._on_get_pip, qos_profile=SERVICE_QOS,
                            callback_group=parallel)
        self._action = ActionServer(
            self, ExecutePlan, "~/execute", execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=parallel)
        DiagnosticsPublisher(self, self._diagnostics, callback_group=group)

    # ------------------------------------------------------------------ parameters
    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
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
            elif p.name == "arm_lost_timeout":
                self._arm_lost_timeout = float(p.value)
        return SetParametersResult(successful=True)

    @property
    def busy(self) -> bool:
        """Whether a goal is executing."""
        return self._busy

    def close(self) -> None:
        """Wake every coroutine waiting for the arm so that the node can shut down."""
        self._closing = True
        self._offload.close()
        self._notify()

    def _arm_gone(self) -> bool:
        """Whether the arm has been lost for longer than ``arm_lost_timeout``."""
        return not self._watch.alive and self._watch.silent_for() > self._arm_lost_timeout

    def _notify(self) -> None:
        """Resolve the waits whose condition holds or whose time is up (on every message
        from the arm and every ``WAIT_TICK`` seconds, in the tracking group)."""
        self._waits.notify(self._closing)

    async def _wait(self, predicate: Callable[[], bool], timeout: float) -> bool:
        """Wait until ``predicate()`` holds (checked on every message from the arm and
        every ``WAIT_TICK`` seconds) or ``timeout`` seconds pass; return whether it holds.
        Returns at once when the node is closing, and while a goal runs, once the arm has
        been lost for ``arm_lost_timeout`` seconds."""
        if self._closing or predicate():
            return predicate()
        if self._busy:
            predicate = self._or_arm_gone(predicate)
        await self._waits.wait(predicate, timeout)
        return predicate()

    def _or_arm_gone(self, predicate: Callable[[], bool]) -> Callable[[], bool]:
        return lambda: predicate() or self._arm_gone()

    # -------------------------------------------------------------- arm tracking
    @callback("liveliness event")
    def _on_liveliness(self, info: Any) -> None:
        self._watch.on_liveliness(info)
        self._notify()

    @callback("arm/state")
    def _on_arm_state(self, msg: ArmState) -> None:
        if msg.arm != self.arm.name or msg.links != self.arm.size or not self.arm.is_legal(msg.word):
            self.get_logger().error(
                f"ignoring state {quote(msg.word)} of a {quote(msg.arm)} arm with {msg.links} links: "
                f"this planner is for a {self.arm.name} arm with {self.arm.size} links",
                throttle_duration_sec=5.0)
            return
        changed = msg.word != self._word or not self._arm_reported
        self._word = msg.word
        self._report_time = time.monotonic()
        self._arm_reported = True
        self._arm_last_command = int(msg.last_command)
        self._arm_reports += 1
        self._applied[int(msg.last_command)] = None
        while len(self._applied) > 1000:
            self._applied.popitem(last=False)
        if changed:
            self._publish_state()
        self._notify()

    @callback("arm/command_status")
    def _on_status(self, msg: CommandStatus) -> None:
        if msg.commander != self.get_fully_qualified_name():
            return  # an answer to someone else's command
        seq = int(msg.sequence)
        known = self._statuses.get(seq)
        if known is not None and not is_rejection(known) and is_rejection(msg):
            return  # the arm took this number already: the rejection is of someone else's copy
        self._statuses[seq] = msg
        while len(self._statuses) > 1000:
            self._statuses.popitem(last=False)
        self._notify()

    def _publish_state(self) -> None:
        msg = arm_state_msg(self.arm, self._word, self._arm_last_command)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._state_pub.publish(msg)

    def _diagnostics(self) -> DiagnosticStatus:
        """The planner's status on ``/diagnostics`` (:mod:`robot_pip_planner.ros.diagnostics`)."""
        age = time.monotonic() - self._report_time if self._arm_reported else None
        return planner_status(self.get_fully_qualified_name(), hardware_id(self.arm),
                              arm_topic=self._watch.state_topic, arm_alive=self._watch.alive,
                              report_age=age, counters=self._counters)

    # ------------------------------------------------------------------ execution
    def _on_goal(self, _request: ExecutePlan.Goal) -> GoalResponse:
        # Every goal is accepted; one that cannot run is aborted with the reason.
        return GoalResponse.ACCEPT

    async def _execute(self, goal_handle: ServerGoalHandle) -> ExecutePlan.Result:
        if self._busy:
            return self._finish(goal_handle, False, "another goal is executing", "abort")
        self._busy = True
        try:
            return await self._run_goal(goal_handle)
        except PipPlannerError as exc:
            return self._finish(goal_handle, False, str(exc), "abort")
        except Exception as exc:  # noqa: BLE001 - never leave a goal hanging
            text = short(f"{type(exc).__name__}: {exc}")
            self.get_logger().error(f"execute failed: {text}")
            return self._finish(goal_handle, False, f"internal error: {text}", "abort")
        finally:
            self._busy = False

    def _finish(self, goal_handle: ServerGoalHandle, success: bool, message: str,
                how: str = "succeed") -> ExecutePlan.Result:
        """End the goal (``how``: succeed, abort, canceled), log and build its result."""
        message = short(message)
        if goal_handle.is_active:
            getattr(goal_handle, how)()
        self._counters.goal_ended(how)
        goal = quote(goal_handle.request.goal)
        # (rclpy wants one severity per logging call site)
        if success:
            self.get_logger().info(f"goal {goal}: {message}")
        else:
            self.get_logger().warning(f"goal {goal}: {message}")
        return ExecutePlan.Result(success=success, message=message, final_state=self.current_state)

    def _lost_arm(self) -> str:
        return (f"the arm on {self._watch.state_topic} is not alive "
                f"(for {self._watch.silent_for():.1f} s)")

    async def _arm_ready(self) -> str | None:
        """Why a goal cannot run now (waiting a little for a lost arm), or ``None``."""
        if not self._watch.alive and self._busy:
            await self._wait(lambda: self._watch.alive, self._arm_lost_timeout + 2 * WAIT_TICK)
        return self._watch.problem()

    async def _run_goal(self, goal_handle: ServerGoalHandle) -> ExecutePlan.Result:
        request = goal_handle.request

        def finish(success: bool, message: str, how: str = "succeed") -> ExecutePlan.Result:
            return self._finish(goal_handle, success, message, how)

        metric = self._metric(request.metric)
        goal = self.arm.parse_state(self._state("goal", request.goal))
        if not self._watch.alive:  # at once: no waiting for an arm that is not there
            return finish(False, self._watch.no_arm(), "abort")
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
            p = await self._offload.run(self._plan, current, goal, metric)
            self._check_size(p)
            failure = None
            for k, step in enumerate(p.steps):
                if goal_handle.is_cancel_requested:
                    return finish(False, f"canceled after {done} steps", "canceled")
                problem = await self._arm_ready()
                if problem is not None:
                    return finish(False, f"{problem} after {done} steps", "abort")
                duration = p.times[k + 1] - p.times[k]
                failure = await self._do_step(p.states[k], step, p.states[k + 1], duration)
                if failure is not None:
                    break
                done += 1
                goal_handle.publish_feedback(ExecutePlan.Feedback(
                    step=k + 1, num_steps=len(p.steps), state=p.states[k + 1]))
            if failure is None:
                continue  # the loop's head checks the goal was reached
            if self._arm_gone():
                return finish(False, f"{self._lost_arm()} after {done} steps", "abort")
            if self._closing:
                return finish(False, f"{failure} after {done} steps", "abort")
            replans += 1
            if replans > self._max_replans:
                return finish(False, f"{failure}; giving up after {replans - 1} replans", "abort")
            self.get_logger().warning(f"{failure}; replanning from {self.current_state}")

    async def _do_step(self, before: str, step: Sequence[Any], after: str, duration: float) -> str | None:
        """Send one step and wait for the arm; return why it failed, or ``None``."""
        # A command published before the arm's subscription matched would be lost.
        if not await self._wait(lambda: self._command_pub.get_subscription_count() > 0,
                                self._step_timeout):
            if self._closing:
                return "the planner is shutting down"
            return f"no arm subscribed to {self.resolve_topic_name('arm/move_command')}"
        self._sequence += 1
        seq = self._sequence
        cmd = MoveCommand(commander=self.get_fully_qualified_name(), sequence=seq, expected_state=before,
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
            return status is not None and is_rejection(status)

        if not await self._wait(answered, timeout):
            if self._closing:
                return "the planner is shutting down"
            return f"command {seq}: no answer from the arm within {timeout:g} s"
        status = self._statuses.get(seq)
        why, code = (status.message, status.code) if status is not None else ("", 0)
        if seq not in self._applied and code == CommandStatus.REJECTED_DUPLICATE:
            # a copy of our command (same commander and number) was rejected; ours goes on
            await self._wait(lambda: seq in self._applied, timeout)
        if seq not in self._applied:
            if code == CommandStatus.REJECTED_BUSY:  # let the arm finish what it is doing first
                reports = self._arm_reports
                await self._wait(lambda: self._arm_reports > reports, timeout)
            return f"command {seq} rejected by the arm: {why}"
        if self._word != after:
            return f"command {seq}: the arm reports {self._word}, the plan expected {after}"
        return None


def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``planner_node``."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    return run_node(PlannerNode, args,
                    executor=lambda: MultiThreadedExecutor(num_threads=EXECUTOR_THREADS))


if __name__ == "__main__":
    raise SystemExit(main())
