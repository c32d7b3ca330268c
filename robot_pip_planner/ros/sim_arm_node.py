"""The simulated arm: checks every move command on its own model and carries it out.

Node ``sim_arm``.  Subscribes ``arm/move_command`` (MoveCommand); for each command it
publishes ``arm/command_status`` with a ``code`` (``CommandStatus`` constants).  A command
is accepted only if its strings and arrays are within bounds, its sequence number is
larger than its commander's last one, the arm is idle, ``expected_state`` is the arm's
state, the duration is finite, ``>= 0`` and ``<= max_command_duration``, and the moves are
legal and pairwise commuting there (checked with the core's :meth:`Arm.apply`; see
:mod:`robot_pip_planner.ros.command_rules`); the arm then answers ``ACCEPTED``, moves for
``duration * time_scale`` seconds and answers ``DONE`` (at once ``DONE`` if that is 0).
A rejected command leaves the state untouched.  An unexpected failure while handling a
command or a timer is logged and answered ``REJECTED_INTERNAL``; the node goes on.

Publishes ``arm/state`` (ArmState; reliable, transient-local, depth 1),
``joint_states`` (the robot model's movable joints, positions and velocities of the motion
model's pose: :mod:`robot_pip_planner.models.joint_motion`, the same values as the
planner's trajectories at the same times), ``arm/markers`` (the arm in space,
:mod:`robot_pip_planner.ros.markers`, on every state change and at every
``joint_states`` while moving) and ``robot_description``
(std_msgs/String, reliable, transient-local: the URDF of :mod:`robot_pip_planner.models.urdf`,
joints named like ``joint_states``, root link ``frame_id``; published again when
``joint_prefix`` or ``frame_id`` changes), and ``/diagnostics`` once a second (state,
busy/idle, commands accepted and rejected, the last command; see
:mod:`robot_pip_planner.ros.diagnostics`).

Parameters: ``arm``, ``links``, ``width``, ``system_file``, ``initial_state`` (see
:mod:`robot_pip_planner.ros.params`), ``time_scale`` (0: instantaneous),
``joint_prefix``, ``frame_id`` (not a link of the robot model, such as ``base_link``),
``publish_rate`` (Hz of ``joint_states``),
``max_command_duration`` (s, default 60), ``state_file`` (empty: none; else the arm
resumes from it and rewrites it after every completed command, see
:mod:`robot_pip_planner.ros.state_file`).

With ``system_file`` the node simulates a reconfigurable system: it checks commands
with the system's :meth:`~robot_pip_planner.systems.SystemModel.apply` (moves decoded as
in :mod:`robot_pip_planner.ros.conversions`), its states are the system's words of
labels (``ArmState.arm`` is the system's name, ``links`` its number of vertices,
``width`` 0, ``vertical`` empty), and as a system has no arm geometry it publishes no
``joint_states``, no ``arm/markers`` and no ``robot_description`` (it says so once, at
start-up).
"""
from __future__ import annotations

import os
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from ..errors import PipPlannerError
from ..models.joint_motion import MovingChain
from ..models.kinematics import joint_names, movable_joints, state_positions
from ..models.urdf import arm_urdf, check_frame
from ..text import bounded_message, excerpt
from ._main import ServedNode, run_node
from .command_rules import (
    DEFAULT_MAX_COMMAND_DURATION,
    MAX_COMMAND_DURATION_LIMIT,
    MAX_COMMANDER_CHARS,
    Rejection,
    SequenceBook,
    check_duration,
    check_shape,
)
from .conversions import IN_PROGRESS, arm_state_msg, move_from_msg
from .diagnostics import ArmCounters, DiagnosticsPublisher, arm_status
from .guard import callback
from .markers import arm_markers
from .params import ParameterError, declare_float, declare_model, declare_string
from .qos import ARM_ASSERT_PERIOD, ARM_STATE_QOS, COMMAND_QOS, STATE_QOS
from .state_file import load_state, save_state

__all__ = ["MAX_STATUS_CHARS", "SimArmNode", "main"]

#: Longest ``CommandStatus.message`` (the reasons quote at most 60 characters of input).
MAX_STATUS_CHARS = 240


@dataclass
class _Motion:
    commander: str
    sequence: int
    start: str
    target: str
    t0: float
    duration: float
    #: The joint values while moving (an arm's moves; ``None`` for a system).
    chain: MovingChain | None = None


class SimArmNode(ServedNode):
    """A simulated arm that validates and applies :class:`MoveCommand` messages."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("sim_arm", **kwargs)
        self.arm, self._word = declare_model(self)
        #: Joints and a grid (an arm of direction words), or none (a system).
        self._geometry = self.arm.geometry is not None
        self._time_scale = declare_float(
            self, "time_scale", 1.0, "Commands take duration * time_scale seconds (0: at once)",
            low=0.0, high=1000.0)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint", "Joint names are <joint_prefix>1..n")
        self._frame_id = declare_string(self, "frame_id", "world", "Frame of the markers, root of the robot model")
        if self._geometry:
            self._check_frame(self._frame_id)
        rate = declare_float(self, "publish_rate", 10.0, "joint_states per second",
                             low=0.1, high=1000.0)
        self._declare_command_limits()
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self._lock = threading.Lock()
        self._last_command = 0
        self._book = SequenceBook()
        self._motion: _Motion | None = None
        self._counters = ArmCounters()  # for /diagnostics
        self._names = self._joint_names()
        self._resumed = False
        #: An arm's moves turn one or two links; a system's are bounded like states.
        self._move_bounds = {"move_links": 2, "move_chars": 2} if self._geometry else {}
        self._resume()

        group = ReentrantCallbackGroup()
        # Liveliness on arm/state: asserted from this executor, so it lapses when the
        # node dies, is cut off or stops spinning (the planner watches it).
        self._state_pub = self.create_publisher(ArmState, "arm/state", ARM_STATE_QOS)
        self.create_timer(ARM_ASSERT_PERIOD, self._assert_alive, callback_group=group)
        self._status_pub = self.create_publisher(CommandStatus, "arm/command_status", COMMAND_QOS)
        self._joint_pub: Publisher | None = None
        self._marker_pub: Publisher | None = None
        self._description_pub: Publisher | None = None
        if self._geometry:
            self._joint_pub = self.create_publisher(JointState, "joint_states", 10)
            self._marker_pub = self.create_publisher(MarkerArray, "arm/markers", STATE_QOS)
            self._description_pub = self.create_publisher(String, "robot_description", STATE_QOS)
            self._publish_description()
        self.create_subscription(MoveCommand, "arm/move_command", self._on_command, COMMAND_QOS,
                                 callback_group=group)
        if self._geometry:
            self.create_timer(1.0 / rate, self._publish_joints, callback_group=group)
        DiagnosticsPublisher(self, self._diagnostics, callback_group=group)
        with self._lock:
            self._publish_state()
        self._log_start()

    def _declare_command_limits(self) -> None:
        """The parameters ``max_command_duration`` and ``state_file``."""
        self._max_duration = declare_float(
            self, "max_command_duration", DEFAULT_MAX_COMMAND_DURATION,
            "Longest duration (s) a command may ask for; longer ones are rejected",
            low=0.0, high=MAX_COMMAND_DURATION_LIMIT)
        self._state_file = declare_string(
            self, "state_file", "", "Resume from this file and rewrite it after every command (empty: none)")

    def _log_start(self) -> None:
        where = f" (resumed from {self._state_file})" if self._resumed else ""
        if self._geometry:
            self.get_logger().info(
                f"{self.arm.name} arm, {self.arm.size} links, in state {self._word} "
                f"{self.arm.describe_state(self._word)}{where}")
        else:
            self.get_logger().info(f"system {self.arm.name!r}, {self.arm.size} vertices, "
                                   f"in state {self._word}{where}; no arm geometry, so no joint_states, "
                                   "arm/markers or robot_description")

    # ------------------------------------------------------------------ parameters
    def _on_set_parameters(self, params: Sequence[Parameter]) -> SetParametersResult:
        for p in params:
            if p.name == "state_file":
                return SetParametersResult(successful=False, reason="state_file is read at start only")
            if p.name == "joint_prefix" and not p.value:
                return SetParametersResult(successful=False, reason="joint_prefix must not be empty")
            if p.name == "frame_id" and self._geometry:
                try:
                    self._check_frame(str(p.value))
                except ParameterError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        for p in params:
            if p.name == "time_scale":
                self._time_scale = float(p.value)
            elif p.name == "max_command_duration":
                self._max_duration = float(p.value)
            elif p.name == "frame_id":
                self._frame_id = str(p.value)
            elif p.name == "joint_prefix":
                self._joint_prefix = str(p.value)
                self._names = self._joint_names()
        if any(p.name in ("frame_id", "joint_prefix") for p in params):
            self._publish_description()
        return SetParametersResult(successful=True)

    def _joint_names(self) -> list[str]:
        geometry = self.arm.geometry
        return [] if geometry is None else joint_names(self._joint_prefix, geometry)

    def _check_frame(self, frame: str) -> None:
        """A ``frame_id`` that is not a link of the robot model (or a ParameterError)."""
        geometry = self.arm.geometry
        try:
            if geometry is not None:
                check_frame(geometry, frame)
        except PipPlannerError as exc:
            raise ParameterError(f"parameter 'frame_id': {exc}") from None

    @callback("liveliness")
    def _assert_alive(self) -> None:
        self._state_pub.assert_liveliness()

    def _resume(self) -> None:
        """Take the state from ``state_file`` if it exists; (re)write it either way."""
        if not self._state_file:
            return
        try:
            try:
                self._word, self._last_command = load_state(self._state_file, self.arm)
                self._resumed = True
            except PipPlannerError:
                if os.path.lexists(self._state_file):
                    raise
            save_state(self._state_file, self.arm, self._word, self._last_command)
        except PipPlannerError as exc:
            raise ParameterError(f"parameter 'state_file': {exc}") from None
        except OSError as exc:
            raise ParameterError(f"parameter 'state_file': cannot write {self._state_file}: "
                                 f"{exc.strerror}") from None

    # -------------------------------------------------------------------- commands
    @callback("arm/move_command")
    def _on_command(self, msg: MoveCommand) -> None:
        with self._lock:
            try:
                self._handle(msg)
            except Exception as exc:  # never let one message take the arm down
                self.get_logger().error(f"command {int(msg.sequence)} failed: {excerpt(repr(exc))}",
                                        throttle_duration_sec=1.0)
                self._status(msg, CommandStatus.REJECTED_INTERNAL, f"internal error: {excerpt(str(exc))}")

    def _handle(self, msg: MoveCommand) -> None:
        seq = int(msg.sequence)
        try:
            check_shape(msg, self.arm.size, state_chars=self.arm.max_state_chars, **self._move_bounds)
            commander = str(msg.commander)
            running = self._motion
            if running is not None and (running.commander, running.sequence) == (commander, seq):
                raise Rejection("REJECTED_DUPLICATE", f"duplicate sequence number {seq}: ignored ({IN_PROGRESS})")
            self._book.admit(commander, seq)
            target = self._check(msg)
        except Rejection as r:
            self.get_logger().warning(f"command {seq} rejected: {r.why}", throttle_duration_sec=0.2)
            self._status(msg, getattr(CommandStatus, r.code), r.why)
            return
        seconds = float(msg.duration) * self._time_scale
        if seconds <= 0.0:
            self._finish_locked(msg, target)
            return
        chain = MovingChain(self._word, [move_from_msg(m, self.arm) for m in msg.moves]) if self._geometry else None
        self._motion = _Motion(commander, seq, self._word, target, time.monotonic(), seconds, chain)
        self._status(msg, CommandStatus.ACCEPTED, f"accepted: moving for {seconds:g} s")
        timer = threading.Timer(seconds, self._finish, args=(msg, target))
        timer.daemon = True
        timer.start()

    def _check(self, msg: MoveCommand) -> str:
        """The state ``msg`` leads to; raises :class:`Rejection` if it cannot be applied now."""
        if self._motion is not None:
            raise Rejection("REJECTED_BUSY", f"busy: still carrying out command {self._motion.sequence}")
        if msg.expected_state != self._word:
            raise Rejection("REJECTED_WRONG_STATE", f"expected state {excerpt(msg.expected_state)} is "
                                                    f"not the arm's state {excerpt(self._word)}")
        check_duration(float(msg.duration), self._max_duration)
        if not msg.moves:
            raise Rejection("REJECTED_ILLEGAL_MOVE", "the command has no moves")
        try:
            return self.arm.apply(self._word, [move_from_msg(m, self.arm) for m in msg.moves])
        except PipPlannerError as exc:
            raise Rejection("REJECTED_ILLEGAL_MOVE", bounded_message(str(exc), MAX_STATUS_CHARS)) from None

    def _finish(self, msg: MoveCommand, target: str) -> None:
        with self._lock:
            try:
                self._finish_locked(msg, target)
            except Exception as exc:  # the motion must end, whatever happens
                self._motion = None
                self.get_logger().error(f"finishing command {int(msg.sequence)} failed: {excerpt(repr(exc))}",
                                        throttle_duration_sec=1.0)
                self._status(msg, CommandStatus.REJECTED_INTERNAL, f"internal error: {excerpt(str(exc))}")

    def _finish_locked(self, msg: MoveCommand, target: str) -> None:
        self._word = target
        self._last_command = int(msg.sequence)
        self._motion = None
        self._save()
        self._publish_state()
        self._status(msg, CommandStatus.DONE, "ok")

    def _save(self) -> None:
        if not self._state_file:
            return
        try:
            save_state(self._state_file, self.arm, self._word, self._last_command)
        except OSError as exc:
            self.get_logger().error(f"cannot write the state file {self._state_file}: {exc.strerror}",
                                    throttle_duration_sec=5.0)

    # ------------------------------------------------------------------ publishing
    def _publish_description(self) -> None:
        """The URDF on ``robot_description`` (arms only)."""
        if self._description_pub is None:
            return
        try:
            text = arm_urdf(self.arm, joint_prefix=self._joint_prefix, frame=self._frame_id)
        except PipPlannerError as exc:
            self.get_logger().warning(f"no robot_description: {exc}")
            return
        self._description_pub.publish(String(data=text))

    def _status(self, msg: MoveCommand, code: int, message: str) -> None:
        commander = msg.commander if len(msg.commander) <= MAX_COMMANDER_CHARS else ""
        accepted, message = code in (CommandStatus.ACCEPTED, CommandStatus.DONE), bounded_message(message, MAX_STATUS_CHARS)
        if code != CommandStatus.ACCEPTED:  # count each command once, by its final answer
            self._counters.record(int(msg.sequence), accepted, message)
        self._status_pub.publish(CommandStatus(
            sequence=int(msg.sequence), commander=commander, code=code, message=message,
            accepted=accepted, state=self._word))

    def _publish_state(self) -> None:
        now = self.get_clock().now().to_msg()
        msg = arm_state_msg(self.arm, self._word, self._last_command)
        msg.header.stamp = now
        msg.header.frame_id = self._frame_id
        self._state_pub.publish(msg)
        geometry = self.arm.geometry
        if geometry is None or self._marker_pub is None:  # a system: no joints, no grid
            return
        self._marker_pub.publish(arm_markers(self._word, geometry, frame_id=self._frame_id,
                                             stamp=now))
        self._publish_joints_locked()

    def _diagnostics(self) -> DiagnosticStatus:
        """The arm's status on ``/diagnostics`` (:mod:`robot_pip_planner.ros.diagnostics`)."""
        with self._lock:
            return arm_status(self.get_fully_qualified_name(), self.arm.title,
                              state=self._word, busy=self._motion is not None,
                              counters=self._counters)

    @callback("joint_states")
    def _publish_joints(self) -> None:
        with self._lock:
            try:
                self._publish_joints_locked()
            except Exception as exc:  # a timer must never take the arm down
                self.get_logger().error(f"publishing joint_states failed: {excerpt(repr(exc))}",
                                        throttle_duration_sec=5.0)

    def _publish_joints_locked(self) -> None:
        """The joints of the arm's pose now (and, while it moves, its markers)."""
        geometry = self.arm.geometry
        if self._joint_pub is None or geometry is None:  # a system: no joints
            return
        slots = [j.slot for j in movable_joints(geometry)]
        positions, velocities = state_positions(self._word, geometry), [0.0] * len(slots)
        motion = self._motion
        now = self.get_clock().now().to_msg()
        if motion is not None and motion.chain is not None:
            f = min(1.0, (time.monotonic() - motion.t0) / motion.duration)
            positions = motion.chain.values(f)[slots]
            velocities = motion.chain.rates(f, 1.0 / motion.duration)[slots].tolist() if f < 1.0 else velocities
            if self._marker_pub is not None:
                self._marker_pub.publish(arm_markers(motion.start, geometry, frame_id=self._frame_id, stamp=now,
                                                     moves=motion.chain.moves, fraction=f))
        msg = JointState(name=self._names, position=positions.tolist(), velocity=velocities)
        msg.header.stamp = now
        self._joint_pub.publish(msg)



def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``sim_arm_node``."""
    return run_node(SimArmNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
