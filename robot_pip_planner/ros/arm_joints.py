"""What the simulated arm shows of its body: ``joint_states`` at ``publish_rate`` and
``arm/markers``, both from the motion model's pose of the arm now.

At rest the joint values are those of the state (:func:`~robot_pip_planner.models.kinematics.state_positions`);
while the arm carries out a command, those of the motion model at the command's fraction
done, with their rates (:class:`~robot_pip_planner.models.joint_motion.MovingChain`), and
the markers show the arm in space; during a schedule command, every move in progress at
its own fraction and rate, from the state of the moves ended so far
(:meth:`SimulatedArm.progress <robot_pip_planner.app.simulated_arm.SimulatedArm.progress>`).  :meth:`ArmJoints.configure` takes a new frame, joint
prefix or rate at run time (the timer is made again at the new rate).
"""
from __future__ import annotations

from typing import Any

from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from ..app.simulated_arm import SimulatedArm
from ..models.base import require_geometry
from ..models.joint_motion import MovingChain
from ..models.kinematics import joint_names, movable_joints, state_positions
from .guard import callback
from .markers import arm_markers
from .qos import STATE_QOS

__all__ = ["JOINT_STATES_DEPTH", "ArmJoints"]

#: Depth of the ``joint_states`` publisher's history.
JOINT_STATES_DEPTH = 10


class ArmJoints:
    """``joint_states`` and ``arm/markers`` of ``arm`` on ``node`` (see the module docstring)."""

    def __init__(self, node: Any, arm: SimulatedArm, *, frame_id: str, joint_prefix: str, rate: float,
                 callback_group: Any = None) -> None:
        self.node, self.arm = node, arm
        self.geometry = require_geometry(arm.model, "joint_states")
        self.frame_id, self.joint_prefix = frame_id, joint_prefix
        self._slots = [j.slot for j in movable_joints(self.geometry)]
        self._names = joint_names(joint_prefix, self.geometry)
        self._chain: tuple[tuple[str, tuple[str, ...]], MovingChain] | None = None
        self._group = callback_group
        self._joints = node.create_publisher(JointState, "joint_states", JOINT_STATES_DEPTH)
        self._markers = node.create_publisher(MarkerArray, "arm/markers", STATE_QOS)
        self._timer = node.create_timer(1.0 / rate, self._tick, callback_group=callback_group)

    def get_logger(self) -> Any:
        return self.node.get_logger()

    def configure(self, *, frame_id: str | None = None, joint_prefix: str | None = None,
                  publish_rate: float | None = None) -> None:
        """Take a new frame, joint prefix or ``joint_states`` rate."""
        if frame_id is not None:
            self.frame_id = frame_id
        if joint_prefix is not None:
            self.joint_prefix = joint_prefix
            self._names = joint_names(joint_prefix, self.geometry)
        if publish_rate is not None:
            self.node.destroy_timer(self._timer)
            self._timer = self.node.create_timer(1.0 / float(publish_rate), self._tick, callback_group=self._group)

    @property
    def period(self) -> float:
        """Seconds between two ``joint_states``."""
        return float(self._timer.timer_period_ns) / 1e9

    @callback("joint_states")
    def _tick(self) -> None:
        self.publish(self.node.get_clock().now().to_msg(), state_changed=False)

    def publish(self, stamp: Any, *, state_changed: bool = True) -> None:
        """The joints now, and the markers: in space while moving, at rest when the
        state changed."""
        arm = self.arm
        with arm.lock:
            now = arm.progress()
        velocities = [0.0] * len(self._slots)
        if not now.moves:
            positions = state_positions(now.word, self.geometry)
            if state_changed:
                self._markers.publish(arm_markers(now.word, self.geometry, frame_id=self.frame_id, stamp=stamp))
        else:
            chain = self._moving(now.word, now.moves)
            positions = chain.values(now.fractions)[self._slots]
            if min(now.fractions) < 1.0:
                velocities = chain.rates(now.fractions, now.rates)[self._slots].tolist()
            self._markers.publish(arm_markers(now.word, self.geometry, frame_id=self.frame_id, stamp=stamp,
                                              moves=now.moves, fraction=now.fractions))
        msg = JointState(name=self._names, position=positions.tolist(), velocity=velocities)
        msg.header.stamp = stamp
        self._joints.publish(msg)

    def _moving(self, word: str, moves: list[Any]) -> MovingChain:
        """The joint chain of ``moves`` in progress from ``word`` (made once per set of moves)."""
        key = (word, tuple(str(m) for m in moves))
        if self._chain is None or self._chain[0] != key:
            self._chain = (key, MovingChain(word, moves))
        return self._chain[1]
