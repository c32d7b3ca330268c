"""The planner node: holds the model's PIP, answers plan requests and executes plans.

Node ``robot_pip_planner``.  Interfaces (all relative names):

``~/plan`` (PlanPath)        an optimal plan as steps and a JointTrajectory; bad requests
                             answer ``success: false`` with a message.
``~/get_pip`` (GetPip)       the PIP rooted at a state, as parallel arrays; a PIP of more
                             than :data:`~robot_pip_planner.app.requests.MAX_DESCRIBED_ELEMENTS`
                             elements (a long tunnel arm's coral PIP) answers ``success:
                             false`` instead (plans still work).
``~/execute`` (ExecutePlan)  plans from the arm's reported state, sends one MoveCommand per
                             step on ``arm/move_command``, waits for the arm, publishes
                             feedback per step, honours cancel between steps, and replans
                             from the actual state (at most ``max_replans`` times) when the
                             arm rejects a command or ends up somewhere unexpected.  With
                             the metric ``time`` and a ``durations`` model, the moves
                             overlap: one ScheduleCommand (per chunk of a long schedule)
                             on ``arm/schedule_command``, each move at its own start and
                             duration (:mod:`robot_pip_planner.app.schedule_chunks`).
``~/state`` (ArmState)       the planner's view of the arm's state (transient-local).

It follows the arm on ``arm/state`` and ``arm/command_status``
(:class:`~robot_pip_planner.ros.arm_link.RosArmLink`).  Parameters: the model's
(:mod:`robot_pip_planner.ros.params`), ``move_duration`` (s per move), ``durations`` (the
duration model of the ``time`` metric, as the command line's ``--durations``; empty:
``move_duration`` per move), ``joint_prefix``,
``max_replans``, ``step_timeout``, ``points_per_step``, ``max_response_mb`` (a plan whose PlanPath response
would be larger, estimated by :func:`~robot_pip_planner.ros.conversions.response_bytes`,
is answered ``success: false``, also by ``~/execute``), ``arm_lost_timeout``.

Trajectories (:func:`~robot_pip_planner.ros.conversions.plan_to_trajectory`): the robot
model's movable joints, ``points_per_step`` points per step with positions and
velocities, from the arm's joint values (a function of its state); for ``euclidean``
the geodesic timed by arc length, the whole path taking the plan's ``duration``.

The node is thin: requests are parsed, bounded and planned by the application layer
(:mod:`robot_pip_planner.app.requests`), and a goal is executed by the transport-free
:class:`~robot_pip_planner.app.executor.GoalExecutor` in a thread of its own, which
talks to the arm through the ROS link; the node converts messages.  The executor runs
one goal at a time: a goal sent while one runs is aborted with ``another goal is
executing`` (the check and the claim are one locked step).

Threads: a multi-threaded executor of :data:`EXECUTOR_THREADS` threads; the arm's
messages and liveliness in one exclusive callback group, services and the action in
parallel; a plan that may be large is computed in one of :data:`PLAN_WORKERS` worker
threads (:mod:`robot_pip_planner.ros.offload`), and a goal's execution in a thread of
its own, so a plan of seconds holds up no other client, cancel request or arm message.
No callback can end the node (:mod:`robot_pip_planner.ros.guard`).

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
from collections.abc import Sequence
from typing import Any

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from robot_pip_planner_interfaces.action import ExecutePlan
from robot_pip_planner_interfaces.msg import ArmState
from robot_pip_planner_interfaces.srv import GetPip, PlanPath

from ..app.commander import Commander, addressed_to
from ..app.executor import ANOTHER_GOAL, ExecutionLimits, GoalExecutor, GoalOutcome
from ..app.tracker import ArmTracker
from ..errors import PipPlannerError
from ..planning.planner import Plan
from ..planning.trajectory import DEFAULT_POINTS_PER_STEP, MAX_POINTS_PER_STEP
from ..text import bounded_message, excerpt
from ._main import ServedNode, run_node
from .arm_link import RosArmLink
from .command_intake import PLANNER_COMMAND_TOPIC, SCHEDULE_TOPICS
from .conversions import DEFAULT_MAX_RESPONSE_MB, arm_state_msg, wire_move
from .diagnostics import DiagnosticsPublisher, PlannerCounters, planner_status
from .offload import Offload
from .params import (
    ParameterError,
    declare_durations,
    declare_float,
    declare_int,
    declare_model,
    declare_string,
    durations_parameter,
)
from .planner_services import PlanningServices
from .qos import SERVICE_QOS, STATE_QOS

__all__ = ["EXECUTOR_THREADS", "PLAN_WORKERS", "PlannerNode", "main"]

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
        self.model, initial = declare_model(self)
        self._declare_parameters()
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.model.pip  # noqa: B018 - build the PIP once, before serving
        self._counters = PlannerCounters()  # for /diagnostics
        self._goals_in_progress = 0  # action callbacks not yet returned (results unsent)
        self._goals_lock = threading.Lock()
        name = self.get_fully_qualified_name()
        self.tracker = ArmTracker(initial, accepts=lambda who: addressed_to(name, who))
        self._create_entities()
        commander = Commander(name, self._link, self.tracker, warn=self.get_logger().warning)
        self._executor = GoalExecutor(
            commander, plan=self._goal_plan,
            encode=lambda step: [wire_move(m, self.model) for m in step],
            limits=self._limits, warn=self.get_logger().warning)
        self._publish_state()
        self.get_logger().info(f"{self.model.title}: PIP of {self.model.pip.size} elements; "
                               f"state {self.tracker.word} until the arm reports")

    def _declare_parameters(self) -> None:
        """The node's own parameters (the model's are :func:`~.params.declare_model`'s)."""
        self._move_duration = declare_float(self, "move_duration", 1.0, "Seconds per move",
                                            low=1e-3, high=3600.0)
        self._durations = declare_durations(self)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint",
                                            "Trajectory joint names are <joint_prefix><i>_<axis>")
        if not self._joint_prefix:
            raise ParameterError("parameter 'joint_prefix' must not be empty")
        defaults = ExecutionLimits()
        self._step_timeout = declare_float(
            self, "step_timeout", defaults.step_timeout,
            "Seconds to wait for the arm beyond a step's duration before replanning",
            low=0.01, high=3600.0)
        self.declare_parameter("max_replans", defaults.max_replans, ParameterDescriptor(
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
            self, "arm_lost_timeout", defaults.arm_lost_timeout,
            "Seconds a running goal waits for an arm whose liveliness lapsed before aborting",
            low=0.0, high=3600.0)

    def _create_entities(self) -> None:
        """Publishers, the arm link, services and the action."""
        # The arm's messages and liveliness one at a time; services and the action in
        # parallel with them.
        tracking = MutuallyExclusiveCallbackGroup()
        parallel = ReentrantCallbackGroup()
        self._offload = Offload(self, PLAN_WORKERS, tracking)
        self._goal_thread = Offload(self, 1, tracking, nice=0)  # a goal waits more than it computes
        self._state_pub = self.create_publisher(ArmState, "~/state", STATE_QOS)
        self._link = RosArmLink(self, [self.tracker], callback_group=tracking, accept=self._accept_state,
                                on_report=lambda changed: self._publish_state() if changed else None,
                                copies_to=(PLANNER_COMMAND_TOPIC,), schedule_topics=tuple(SCHEDULE_TOPICS))
        self.create_service(PlanPath, "~/plan", self._on_plan, qos_profile=SERVICE_QOS,
                            callback_group=parallel)
        self.create_service(GetPip, "~/get_pip", self._on_get_pip, qos_profile=SERVICE_QOS,
                            callback_group=parallel)
        self._action = ActionServer(
            self, ExecutePlan, "~/execute", execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=parallel)
        DiagnosticsPublisher(self, self._diagnostics, callback_group=tracking)

    # ------------------------------------------------------------------ parameters
    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
        for p in params:
            if p.name == "joint_prefix" and not p.value:
                return SetParametersResult(successful=False, reason="joint_prefix must not be empty")
        try:
            durations = [durations_parameter(p.value) for p in params if p.name == "durations"]
        except ParameterError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        if durations:
            self._durations = durations[-1]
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

    def _limits(self) -> ExecutionLimits:
        return ExecutionLimits(self._step_timeout, self._max_replans, self._arm_lost_timeout)

    @property
    def busy(self) -> bool:
        """Whether a goal is executing or its result is not yet sent."""
        return self._executor.busy or self._goals_in_progress > 0

    def close(self) -> None:
        """End every wait of a running goal so that the node can shut down."""
        self.tracker.close()
        self._offload.close()
        self._goal_thread.close()

    # -------------------------------------------------------------- arm tracking
    def _accept_state(self, msg: ArmState) -> bool:
        """Whether a state report is of this planner's model (others are ignored)."""
        if msg.arm == self.model.name and msg.links == self.model.size and self.model.is_legal(msg.word):
            return True
        self.get_logger().error(
            f"ignoring state {excerpt(msg.word)} of a {excerpt(msg.arm)} arm with {msg.links} links: "
            f"this planner is for a {self.model.name} arm with {self.model.size} links",
            throttle_duration_sec=5.0)
        return False

    def _publish_state(self) -> None:
        msg = arm_state_msg(self.model, self.tracker.word, self.tracker.last_command)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._state_pub.publish(msg)

    def _diagnostics(self) -> DiagnosticStatus:
        """The planner's status on ``/diagnostics`` (:mod:`robot_pip_planner.ros.diagnostics`)."""
        return planner_status(self.get_fully_qualified_name(), self.model.title,
                              arm_topic=self._link.state_topic, arm_alive=self._link.alive(),
                              report_age=self.tracker.silent_for(), counters=self._counters)

    # ------------------------------------------------------------------ execution
    def _on_goal(self, _request: ExecutePlan.Goal) -> GoalResponse:
        # Every goal is accepted; one that cannot run is aborted with the reason.
        return GoalResponse.ACCEPT

    def _goal_plan(self, start: str, goal: str, metric: str) -> Plan:
        """A goal's plan (in the goal's thread), refused when too large to send."""
        p = self._plan(start, goal, metric)
        self._check_size(p)
        return p

    async def _execute(self, goal_handle: ServerGoalHandle) -> ExecutePlan.Result:
        with self._goals_lock:
            self._goals_in_progress += 1
        try:
            return self._finish(goal_handle, await self._outcome(goal_handle))
        finally:
            with self._goals_lock:
                self._goals_in_progress -= 1

    async def _outcome(self, goal_handle: ServerGoalHandle) -> GoalOutcome:
        """How the goal ends (run in the goal's thread)."""
        request = goal_handle.request
        try:
            if self._executor.busy:  # the executor refuses it too; this spares the parsing
                outcome = GoalOutcome(False, ANOTHER_GOAL, "abort")
            else:
                metric = self._metric(request.metric)
                goal = self._read_state("goal", request.goal)
                outcome = await self._goal_thread.run(self._run_goal, goal_handle, goal, metric)
        except PipPlannerError as exc:
            outcome = GoalOutcome(False, str(exc), "abort")
        except Exception as exc:
            text = bounded_message(f"{type(exc).__name__}: {exc}")
            self.get_logger().error(f"execute failed: {text}")
            outcome = GoalOutcome(False, f"internal error: {text}", "abort")
        return outcome

    def _run_goal(self, goal_handle: ServerGoalHandle, goal: str, metric: str) -> GoalOutcome:
        """The goal's execution (in the goal's thread)."""
        def feedback(step: int, steps: int, state: str) -> None:
            goal_handle.publish_feedback(ExecutePlan.Feedback(step=step, num_steps=steps, state=state))

        return self._executor.execute(goal, metric, cancelled=lambda: bool(goal_handle.is_cancel_requested),
                                      feedback=feedback)

    def _finish(self, goal_handle: ServerGoalHandle, outcome: GoalOutcome) -> ExecutePlan.Result:
        """End the goal as ``outcome`` says, log and build its result."""
        message = bounded_message(outcome.message)
        if goal_handle.is_active:
            getattr(goal_handle, outcome.ending)()
        self._counters.goal_ended(outcome.ending)
        goal = excerpt(goal_handle.request.goal)
        # (rclpy wants one severity per logging call site)
        if outcome.success:
            self.get_logger().info(f"goal {goal}: {message}")
        else:
            self.get_logger().warning(f"goal {goal}: {message}")
        return ExecutePlan.Result(success=outcome.success, message=message, final_state=self.tracker.word)


def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``planner_node``."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    return run_node(PlannerNode, args,
                    executor=lambda: MultiThreadedExecutor(num_threads=EXECUTOR_THREADS))


if __name__ == "__main__":
    raise SystemExit(main())
