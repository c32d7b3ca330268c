"""The simulated arm: checks every move command on its own model and carries it out.

Node ``sim_arm``.  The arm's side of the command protocol is the transport-free
:class:`~robot_pip_planner.app.simulated_arm.SimulatedArm` (what is accepted, what is
rejected and why, persistence); this node converts messages and publishes:
``arm/command_status`` (CommandStatus, one ``code`` per command), ``arm/state`` (ArmState;
reliable, transient-local, depth 1, with DDS liveliness), ``joint_states`` (the robot
model's movable joints, positions and velocities of the motion model's pose:
:mod:`robot_pip_planner.models.joint_motion`, the same values as the planner's
trajectories at the same times), ``arm/markers`` (the arm in space,
:mod:`robot_pip_planner.ros.markers`, on every state change and at every ``joint_states``
while moving), ``robot_description`` (std_msgs/String, reliable, transient-local: the URDF
of :mod:`robot_pip_planner.models.urdf`, joints named like ``joint_states``, root link
``frame_id``; published again whenever ``joint_prefix`` or ``frame_id`` changes) and
``/diagnostics`` once a second (state, busy/idle, commands accepted and rejected, the
last command, whether the state can be saved; :mod:`robot_pip_planner.ros.diagnostics`).

Commands come from ``arm/move_command`` and the planner's own ``arm/planner/move_command``,
and schedule commands (``ScheduleCommand``: every move at its own start and duration,
checked and carried out by the application layer) from ``arm/schedule_command`` and
``arm/planner/schedule_command``, each topic a keep-last queue of its own, drained in
batches (:mod:`robot_pip_planner.ros.command_intake`: what rate the arm keeps up with, and
what is dropped beyond it; move commands are read from their serialized bytes);
rejections are not logged one by one: a summary line every :data:`REJECTION_LOG_PERIOD`
seconds, and their answers spent from a budget of ``rejection_answers`` a second per
topic (the others are counted in ``/diagnostics``, ``rejections unanswered``).

Parameters: the model's (:mod:`robot_pip_planner.ros.params`), ``time_scale`` (0:
instantaneous), ``joint_prefix`` and ``frame_id`` (names of letters, digits and ``_ - . /``;
``frame_id`` not a link of the robot model, such as ``base_link``), ``publish_rate`` (Hz
of ``joint_states``, changed at run time too), ``max_command_duration`` (s, default 60),
``rejection_answers`` (per second and topic, default 200), ``state_file`` (empty: none;
else the arm resumes from it — reading it needs no space on the disk — and rewrites it
after every completed command; a command it could not save makes the arm refuse
commands with ``REJECTED_CANNOT_PERSIST`` until a save succeeds; see
:mod:`robot_pip_planner.ros.state_file`).

With ``system_file`` or ``pip_file`` the node simulates a model without joints: no
``joint_states``, ``arm/markers`` or ``robot_description`` (it says so once, at start-up).
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.parameter import Parameter
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus
from std_msgs.msg import String

from ..app.arm_rules import DEFAULT_MAX_COMMAND_DURATION, MAX_COMMAND_DURATION_LIMIT
from ..app.protocol import Status
from ..app.simulated_arm import DEFAULT_ANSWERS_PER_SECOND, AnswerBudget, SimulatedArm
from ..errors import PipPlannerError
from ..models.base import Feature, require_geometry
from ..models.urdf import arm_urdf, check_frame
from ._main import ServedNode, run_node
from .arm_joints import ArmJoints
from .command_intake import CommandIntake
from .conversions import arm_state_msg, status_msg
from .diagnostics import DiagnosticsPublisher, arm_status
from .guard import callback
from .params import ParameterError, declare_float, declare_model, declare_string
from .qos import ARM_ASSERT_PERIOD, ARM_STATE_QOS, COMMAND_QOS, STATE_QOS
from .state_file import StateFileError, open_state, save_state

__all__ = ["NAME_PATTERN", "PERSIST_RETRY_PERIOD", "REJECTION_LOG_PERIOD", "SimArmNode", "main"]

#: Seconds between two summary lines of rejected commands (none when there were none).
REJECTION_LOG_PERIOD = 5.0

#: Seconds between two attempts to save a state the arm could not save.
PERSIST_RETRY_PERIOD = 1.0

#: What ``joint_prefix`` and ``frame_id`` may be: names that URDF, TF and XML take as they are.
NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-/]*")


class SimArmNode(ServedNode):
    """A simulated arm that validates and applies ``MoveCommand`` messages."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("sim_arm", **kwargs)
        self.model, word = declare_model(self)
        self._declare_parameters()
        last, self._resumed = 0, False
        if self._state_file:
            try:
                word, last, self._resumed = open_state(self._state_file, self.model, word)
            except StateFileError as exc:
                raise ParameterError(f"parameter 'state_file': {exc}") from None
        group = ReentrantCallbackGroup()
        self._state_pub = self.create_publisher(ArmState, "arm/state", ARM_STATE_QOS)
        self._status_pub = self.create_publisher(CommandStatus, "arm/command_status", COMMAND_QOS)
        self.arm = SimulatedArm(self.model, word, last_command=last, status=self._publish_status,
                                report=self._on_report, save=self._save if self._state_file else None)
        self.arm.time_scale, self.arm.max_duration = self._time_scale, self._max_duration
        self._joints = ArmJoints(self, self.arm, frame_id=self._frame_id, joint_prefix=self._joint_prefix,
                                 rate=self._rate, callback_group=group) \
            if Feature.JOINTS in self.model.features else None
        self._description_pub = self.create_publisher(String, "robot_description", STATE_QOS) \
            if self._joints is not None else None
        self._publish_description()
        # Liveliness on arm/state: asserted from this executor, so it lapses when the
        # node dies, is cut off or stops spinning (the planner watches it).
        self.create_timer(ARM_ASSERT_PERIOD, self._assert_alive, callback_group=group)
        self.create_timer(REJECTION_LOG_PERIOD, self._log_rejections, callback_group=group)
        self.create_timer(PERSIST_RETRY_PERIOD, self._retry_save, callback_group=group)
        self._intake = CommandIntake(self, self.arm, callback_group=group,
                                     make_budget=lambda: AnswerBudget(self._answers),
                                     on_error=lambda text: self.get_logger().error(text, throttle_duration_sec=1.0))
        DiagnosticsPublisher(self, self._diagnostics, callback_group=group)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        with self.arm.lock:
            self._on_report(self.arm.word, self.arm.last_command)
        self._log_start()

    def _declare_parameters(self) -> None:
        self._time_scale = declare_float(
            self, "time_scale", 1.0, "Commands take duration * time_scale seconds (0: at once)", low=0.0, high=1000.0)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint", "Joint names start with <joint_prefix>")
        self._frame_id = declare_string(self, "frame_id", "world", "Frame of the markers, root of the robot model")
        for name, value in (("joint_prefix", self._joint_prefix), ("frame_id", self._frame_id)):
            why = self._bad_name(name, value)
            if why:
                raise ParameterError(f"parameter '{name}': {why}")
        self._rate = declare_float(self, "publish_rate", 10.0, "joint_states per second", low=0.1, high=1000.0)
        self._max_duration = declare_float(
            self, "max_command_duration", DEFAULT_MAX_COMMAND_DURATION,
            "Longest duration (s) a command may ask for; longer ones are rejected",
            low=0.0, high=MAX_COMMAND_DURATION_LIMIT)
        self._answers = declare_float(
            self, "rejection_answers", DEFAULT_ANSWERS_PER_SECOND,
            "Answers to rejected commands per second and command topic (more are only counted)", low=1.0, high=1e6)
        self._state_file = declare_string(
            self, "state_file", "", "Resume from this file and rewrite it after every command (empty: none)")

    def _log_start(self) -> None:
        where = f" (resumed from {self._state_file})" if self._resumed else ""
        without = "" if self._joints is not None else "; no joints, so no joint_states, arm/markers or robot_description"
        self.get_logger().info(f"{self.model.title}, in state {self.arm.word} "
                               f"{self.model.describe_state(self.arm.word)}{where}{without}")

    # ------------------------------------------------------------------ parameters
    def _bad_name(self, name: str, value: str) -> str | None:
        """Why ``value`` cannot be the ``joint_prefix`` or ``frame_id`` (``None``: it can)."""
        if not NAME_PATTERN.fullmatch(value):
            return f"{value[:60]!r} is not a name (letters, digits and _ - . /, not starting with a digit)"
        if name == "frame_id" and Feature.GRID in self.model.features:
            try:
                check_frame(require_geometry(self.model, "a frame"), value)
            except PipPlannerError as exc:
                return str(exc)
        return None

    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
        for p in params:
            if p.name == "state_file":
                return SetParametersResult(successful=False, reason="state_file is read at start only")
            if p.name in ("joint_prefix", "frame_id"):
                why = self._bad_name(p.name, str(p.value))
                if why:
                    return SetParametersResult(successful=False, reason=why)
        with self.arm.lock:
            for p in params:
                self._apply(p)
        if any(p.name in ("frame_id", "joint_prefix") for p in params):
            self._publish_description()
        return SetParametersResult(successful=True)

    def _apply(self, p: Parameter) -> None:
        if p.name == "time_scale":
            self.arm.time_scale = float(p.value)
        elif p.name == "max_command_duration":
            self.arm.max_duration = float(p.value)
        elif p.name == "rejection_answers":
            self._answers = float(p.value)
            for budget in self._intake.budgets.values():
                budget.rate = self._answers
        elif self._joints is not None and p.name in ("frame_id", "joint_prefix", "publish_rate"):
            self._frame_id = str(p.value) if p.name == "frame_id" else self._frame_id
            self._joint_prefix = str(p.value) if p.name == "joint_prefix" else self._joint_prefix
            self._joints.configure(**{p.name: p.value})

    # ------------------------------------------------------------------ the arm's voice
    @callback("liveliness")
    def _assert_alive(self) -> None:
        self._state_pub.assert_liveliness()

    def _publish_status(self, status: Status) -> None:
        self._status_pub.publish(status_msg(status))

    def _on_report(self, word: str, last_command: int) -> None:
        now = self.get_clock().now().to_msg()
        msg = arm_state_msg(self.model, word, last_command)
        msg.header.stamp = now
        msg.header.frame_id = self._frame_id
        self._state_pub.publish(msg)
        if self._joints is not None:
            self._joints.publish(now)

    def _save(self, word: str, last_command: int) -> None:
        save_state(self._state_file, self.model, word, last_command)

    @callback("state file")
    def _retry_save(self) -> None:
        if self.arm.persist_error is not None and self.arm.retry_save():
            self.get_logger().info(f"the state is saved in {self._state_file} again; commands are accepted")

    @callback("rejection summary")
    def _log_rejections(self) -> None:
        with self.arm.lock:
            line = self.arm.rejections.summary()
            error = self.arm.persist_error
        if line:
            self.get_logger().warning(line)
        if error is not None:
            self.get_logger().error(f"cannot save the state in {self._state_file} ({error}): commands are refused "
                                    "with REJECTED_CANNOT_PERSIST until a save succeeds")

    def _publish_description(self) -> None:
        """The URDF on ``robot_description`` (models with joints only)."""
        if self._description_pub is None:
            return
        try:
            text = arm_urdf(self.model, joint_prefix=self._joint_prefix, frame=self._frame_id)
        except PipPlannerError as exc:
            self.get_logger().warning(f"no robot_description: {exc}")
            return
        self._description_pub.publish(String(data=text))

    def _diagnostics(self) -> DiagnosticStatus:
        """The arm's status on ``/diagnostics`` (:mod:`robot_pip_planner.ros.diagnostics`)."""
        with self.arm.lock:
            return arm_status(self.get_fully_qualified_name(), self.model.title, self.arm)


def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``sim_arm_node``."""
    return run_node(SimArmNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
