"""The simulated arm: checks every move command on its own model and carries it out.

Node ``sim_arm``.  Subscribes ``arm/move_command`` (MoveCommand); for each command it
publishes ``arm/command_status``.  A command is accepted only if its sequence number is
new, the arm is idle, ``expected_state`` is the arm's state, and the moves are legal and
pairwise commuting there (checked with the core's :meth:`Arm.apply`); the arm then moves
for ``duration * time_scale`` seconds and reports.  A rejected command leaves the state
untouched.  Publishes ``arm/state`` (ArmState; reliable, transient-local, depth 1),
``joint_states`` (interpolated while moving), ``arm/markers`` (drawn with
:mod:`robot_pip_planner.models.geometry`, on every state change) and ``robot_description``
(std_msgs/String, reliable, transient-local: the URDF of :mod:`robot_pip_planner.models.urdf`,
joints named like ``joint_states``, root link ``frame_id``; published again when
``joint_prefix`` or ``frame_id`` changes), and ``/diagnostics`` once a second (state,
busy/idle, commands accepted and rejected, the last command; see
:mod:`robot_pip_planner.ros.diagnostics`).

Parameters: ``arm``, ``links``, ``width``, ``system_file``, ``initial_state`` (see
:mod:`robot_pip_planner.ros.params`), ``time_scale`` (0: instantaneous),
``joint_prefix``, ``frame_id``, ``publish_rate`` (Hz of ``joint_states``).

With ``system_file`` the node simulates a reconfigurable system: it checks commands
with the system's :meth:`~robot_pip_planner.systems.SystemArm.apply` (moves decoded as
in :mod:`robot_pip_planner.ros.conversions`), its states are the system's words of
labels (``ArmState.arm`` is the system's name, ``links`` its number of vertices,
``width`` 0, ``vertical`` empty), and as a system has no arm geometry it publishes no
``joint_states``, no ``arm/markers`` and no ``robot_description`` (it says so once, at
start-up).
"""
from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rcl_interfaces.msg import SetParametersResult
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand

from ..errors import PipPlannerError
from ..models.urdf import arm_urdf
from ._main import run_node
from .guard import callback
from .conversions import IN_PROGRESS, arm_state_msg, joint_angles, joint_names, move_from_msg
from .diagnostics import ArmCounters, DiagnosticsPublisher, arm_status, hardware_id
from .markers import arm_markers
from .params import declare_arm, declare_float, declare_string
from .qos import ARM_ASSERT_PERIOD, ARM_STATE_QOS, COMMAND_QOS, STATE_QOS

__all__ = ["SimArmNode", "main"]

#: How many past sequence numbers are remembered to spot duplicates.
SEEN_LIMIT = 100_000


@dataclass
class _Motion:
    sequence: int
    start: str
    target: str
    t0: float
    duration: float


class SimArmNode(Node):
    """A simulated arm that validates and applies :class:`MoveCommand` messages."""

    def __init__(self, **kwargs) -> None:
        super().__init__("sim_arm", **kwargs)
        self.arm, self._word = declare_arm(self)
        #: Joints and a grid (an arm of direction words), or none (a system).
        self._geometry = self.arm.geometry is not None
        self._time_scale = declare_float(
            self, "time_scale", 1.0, "Commands take duration * time_scale seconds (0: at once)",
            low=0.0, high=1000.0)
        self._joint_prefix = declare_string(self, "joint_prefix", "joint", "Joint names are <joint_prefix>1..n")
        self._frame_id = declare_string(self, "frame_id", "world", "Frame of the markers")
        rate = declare_float(self, "publish_rate", 10.0, "joint_states per second",
                             low=0.1, high=1000.0)
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self._lock = threading.Lock()
        self._last_command = 0
        self._seen: set[int] = set()
        self._seen_order: deque[int] = deque()
        self._motion: _Motion | None = None
        self._counters = ArmCounters()  # for /diagnostics
        self._names = joint_names(self._joint_prefix, self.arm.size)

        group = ReentrantCallbackGroup()
        # Liveliness on arm/state: asserted from this executor, so it lapses when the
        # node dies, is cut off or stops spinning (the planner watches it).
        self._state_pub = self.create_publisher(ArmState, "arm/state", ARM_STATE_QOS)
        self.create_timer(ARM_ASSERT_PERIOD, self._assert_alive, callback_group=group)
        self._status_pub = self.create_publisher(CommandStatus, "arm/command_status", COMMAND_QOS)
        self._joint_pub = self._marker_pub = self._description_pub = None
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
        if self._geometry:
            self.get_logger().info(
                f"{self.arm.name} arm, {self.arm.size} links, in state {self._word} "
                f"{self.arm.describe_state(self._word)}")
        else:
            self.get_logger().info(f"system {self.arm.name!r}, {self.arm.size} vertices, "
                                   f"in state {self._word}; no arm geometry, so no joint_states, "
                                   "arm/markers or robot_description")

    # ------------------------------------------------------------------ parameters
    def _on_set_parameters(self, params: Sequence) -> SetParametersResult:
        for p in params:
            if p.name == "time_scale":
                self._time_scale = float(p.value)
            elif p.name == "frame_id":
                self._frame_id = str(p.value)
            elif p.name == "joint_prefix":
                if not p.value:
                    return SetParametersResult(successful=False, reason="joint_prefix must not be empty")
                self._joint_prefix = str(p.value)
                self._names = joint_names(self._joint_prefix, self.arm.size)
        if any(p.name in ("frame_id", "joint_prefix") for p in params):
            self._publish_description()
        return SetParametersResult(successful=True)

    @callback("liveliness")
    def _assert_alive(self) -> None:
        self._state_pub.assert_liveliness()

    # -------------------------------------------------------------------- commands
    @callback("arm/move_command")
    def _on_command(self, msg: MoveCommand) -> None:
        with self._lock:
            seq = int(msg.sequence)
            if seq in self._seen:
                running = self._motion is not None and self._motion.sequence == seq
                self._status(seq, False, f"duplicate sequence number {seq}: ignored"
                             + (f" ({IN_PROGRESS})" if running else ""))
                return
            self._remember(seq)
            why, target = self._check(msg)
            if why is not None:
                self.get_logger().warning(f"command {seq} rejected: {why}")
                self._status(seq, False, why)
                return
            seconds = float(msg.duration) * self._time_scale
            if seconds <= 0.0:
                self._finish_locked(seq, target)
                return
            self._motion = _Motion(seq, self._word, target, time.monotonic(), seconds)
            timer = threading.Timer(seconds, self._finish, args=(seq, target))
            timer.daemon = True
            timer.start()

    def _check(self, msg: MoveCommand) -> tuple[str | None, str]:
        """Why ``msg`` cannot be applied now (``None`` if it can) and the new state."""
        if self._motion is not None:
            return f"busy: still carrying out command {self._motion.sequence}", ""
        if msg.expected_state != self._word:
            return (f"expected state {msg.expected_state!r} is not the arm's state "
                    f"{self._word!r}"), ""
        if not msg.moves:
            return "the command has no moves", ""
        if not math.isfinite(msg.duration) or msg.duration < 0:
            return f"duration must be a non-negative number of seconds, got {msg.duration}", ""
        try:
            return None, self.arm.apply(self._word, [move_from_msg(m, self.arm) for m in msg.moves])
        except PipPlannerError as exc:
            return str(exc), ""

    def _remember(self, seq: int) -> None:
        self._seen.add(seq)
        self._seen_order.append(seq)
        if len(self._seen_order) > SEEN_LIMIT:
            self._seen.discard(self._seen_order.popleft())

    def _finish(self, seq: int, target: str) -> None:
        with self._lock:
            self._finish_locked(seq, target)

    def _finish_locked(self, seq: int, target: str) -> None:
        self._word = target
        self._last_command = seq
        self._motion = None
        self._publish_state()
        self._status(seq, True, "ok")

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

    def _status(self, seq: int, accepted: bool, message: str) -> None:
        self._counters.record(seq, accepted, message)
        self._status_pub.publish(CommandStatus(sequence=seq, accepted=accepted, message=message,
                                               state=self._word))

    def _publish_state(self) -> None:
        now = self.get_clock().now().to_msg()
        msg = arm_state_msg(self.arm, self._word, self._last_command)
        msg.header.stamp = now
        msg.header.frame_id = self._frame_id
        self._state_pub.publish(msg)
        if not self._geometry:
            return
        self._marker_pub.publish(arm_markers(self._word, self.arm, frame_id=self._frame_id,
                                             stamp=now))
        self._publish_joints_locked()

    def _diagnostics(self):
        """The arm's status on ``/diagnostics`` (:mod:`robot_pip_planner.ros.diagnostics`)."""
        with self._lock:
            return arm_status(self.get_fully_qualified_name(), hardware_id(self.arm),
                              state=self._word, busy=self._motion is not None,
                              counters=self._counters)

    @callback("joint_states")
    def _publish_joints(self) -> None:
        with self._lock:
            self._publish_joints_locked()

    def _publish_joints_locked(self) -> None:
        positions = joint_angles(self._word)
        motion = self._motion
        if motion is not None:
            f = min(1.0, (time.monotonic() - motion.t0) / motion.duration)
            goal = joint_angles(motion.target)
            positions = [a + f * (b - a) for a, b in zip(positions, goal)]
        msg = JointState(name=self._names, position=positions)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._joint_pub.publish(msg)


def main(args: Sequence[str] | None = None) -> int:
    """Entry point ``sim_arm_node``."""
    return run_node(SimArmNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
