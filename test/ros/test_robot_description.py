"""The simulated arm publishes its URDF on ``robot_description`` (reliable, transient
local, in its namespace) for robot_state_publisher; a system publishes none; a
``frame_id`` named like a link of the model is refused, at start and when set."""
from __future__ import annotations

import pytest
from oracles.urdf_kinematics import forward_kinematics, parse
from ros_support import wait_until

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import UNIT
from robot_pip_planner.models.kinematics import joint_names
from robot_pip_planner.models.urdf import arm_urdf

NS = "/urdftest"
ARM = make_arm("tunnel", 4, 2)
START = "NNES"


def _description_qos():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


@pytest.fixture(scope="module")
def sim(module_processes, ros):
    from robot_pip_planner_interfaces.msg import ArmState

    from robot_pip_planner.ros.qos import STATE_QOS

    proc = module_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={NS}", "-p", "arm:=tunnel",
                            "-p", "links:=4", "-p", "width:=2", "-p", f"initial_state:={START}",
                            "-p", "joint_prefix:=j", "-p", "time_scale:=0.0")
    states = ros.collect(ArmState, f"{NS}/arm/state", STATE_QOS)
    wait_until(lambda: not proc.alive() or states, 20, what=f"the arm's state\n{proc.output()}")
    assert proc.alive(), proc.output()
    return proc


def test_a_late_subscriber_gets_the_urdf_and_it_matches_the_joint_states(ros, sim):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    # subscribed only after the arm is up: transient local delivers the one message
    received = ros.collect(String, f"{NS}/robot_description", _description_qos())
    wait_until(lambda: received, 10, what=f"robot_description\n{sim.output()}")
    assert received[-1].data == arm_urdf(ARM, joint_prefix="j")
    info = ros.node.get_publishers_info_by_topic(f"{NS}/robot_description")
    assert len(info) == 1 and info[0].node_namespace == NS
    qos = info[0].qos_profile
    assert (qos.reliability, qos.durability) == (_description_qos().reliability,
                                                 _description_qos().durability)
    # the joint states the arm publishes, put through the URDF, draw the arm's state
    joints = ros.collect(JointState, f"{NS}/joint_states")
    msg = wait_until(lambda: joints and joints[-1], 10, what="joint_states")
    poses = forward_kinematics(parse(received[-1].data), dict(zip(msg.name, msg.position, strict=True)))
    at = [tuple(round(c / UNIT, 9) + 0.0 for c in poses[f"link{i}"][:2, 3]) for i in range(1, 5)]
    at.append(tuple(round(c / UNIT, 9) + 0.0 for c in poses["tip"][:2, 3]))
    assert at == [(0, 0), (0, 1), (0, 2), (1, 2), (1, 1)]


def test_changing_the_joint_prefix_publishes_the_urdf_again(ros, sim):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from std_msgs.msg import String

    received = ros.collect(String, f"{NS}/robot_description", _description_qos())
    pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="k")
    answer = ros.call(SetParameters, f"{NS}/sim_arm/set_parameters",
                      SetParameters.Request(parameters=[Parameter(name="joint_prefix", value=pv)]))
    assert answer.results[0].successful
    wanted = arm_urdf(ARM, joint_prefix="k")
    wait_until(lambda: any(m.data == wanted for m in received), 10, what="the new robot_description")
    assert [j.name for j in parse(wanted).joints if j.type == "revolute"] == joint_names("k", ARM.geometry)
    assert joint_names("k", ARM.geometry)[:3] == ["k1_ne", "k2_ne", "k3_ne"]


def test_a_frame_id_named_like_a_link_of_the_model_is_refused(ros, sim):
    import subprocess

    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from ros_support import BIN_DIR

    done = subprocess.run([str(BIN_DIR / "sim_arm_node"), "--ros-args", "-p", "frame_id:=base_link"],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1] == (
        "error: parameter 'frame_id': the frame 'base_link' is a link of the robot model: "
        "choose another root frame (default world)")
    pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="link2")
    answer = ros.call(SetParameters, f"{NS}/sim_arm/set_parameters",
                      SetParameters.Request(parameters=[Parameter(name="frame_id", value=pv)]))
    assert not answer.results[0].successful and "'link2' is a link of the robot model" in answer.results[0].reason


def test_a_system_publishes_no_robot_description_and_says_so_once(ros, node_processes):
    from robot_pip_planner_interfaces.msg import ArmState

    from robot_pip_planner.ros.qos import STATE_QOS

    ns = "/urdfsys"
    proc = node_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={ns}",
                          "-p", "system_file:=hexagonal_robot", "-p", "time_scale:=0.0")
    states = ros.collect(ArmState, f"{ns}/arm/state", STATE_QOS)
    wait_until(lambda: not proc.alive() or states, 30, what=f"the system's state\n{proc.output()}")
    assert proc.alive(), proc.output()
    # the node's command subscription, created after every publisher, is seen: so would be
    # a robot_description publisher
    wait_until(lambda: any(name == f"{ns}/arm/move_command" for name, _ in
                           ros.node.get_subscriber_names_and_types_by_node("sim_arm", ns)),
               10, what="the node's subscription")
    published = {name for name, _ in ros.node.get_publisher_names_and_types_by_node("sim_arm", ns)}
    assert f"{ns}/arm/state" in published and f"{ns}/robot_description" not in published
    wait_until(lambda: "robot_description" in proc.output(), 10, what=f"the log line\n{proc.output()}")
    assert proc.output().count("robot_description") == 1, proc.output()


def _set(ros, name: str, value):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    pv = (ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value) if isinstance(value, str)
          else ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(value)))
    answer = ros.call(SetParameters, f"{NS}/sim_arm/set_parameters",
                      SetParameters.Request(parameters=[Parameter(name=name, value=pv)]))
    return answer.results[0]


@pytest.mark.parametrize("name", ["joint_prefix", "frame_id"])
@pytest.mark.parametrize("value", ['j"/><joint name="x', "a<b", "a&b", "", "1st", "a b"])
def test_names_urdf_and_xml_cannot_take_are_refused_at_start_and_when_set(ros, sim, name, value):
    import subprocess

    from ros_support import BIN_DIR
    from std_msgs.msg import String

    received = ros.collect(String, f"{NS}/robot_description", _description_qos())
    before = wait_until(lambda: received, 10, what="robot_description")[-1].data
    result = _set(ros, name, value)
    assert not result.successful and "is not a name" in result.reason, result.reason
    done = subprocess.run([str(BIN_DIR / "sim_arm_node"), "--ros-args", "-p", f"{name}:='{value}'"],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1].startswith(f"error: parameter '{name}': "), done.stderr
    # nothing was published again: the description is the one before
    assert received[-1].data == before and len(received) == 1


def test_publish_rate_set_at_run_time_changes_the_rate_of_joint_states(ros, sim):
    import time

    from sensor_msgs.msg import JointState

    def rate(seconds: float = 3.0) -> float:
        joints = ros.collect(JointState, f"{NS}/joint_states")
        wait_until(lambda: joints, 10, what="joint_states")
        joints.clear()
        time.sleep(seconds)
        return len(joints) / seconds

    try:
        assert _set(ros, "publish_rate", 2.0).successful
        time.sleep(0.5)
        slow = rate()
        assert _set(ros, "publish_rate", 40.0).successful
        time.sleep(0.5)
        fast = rate()
        # a loaded machine may lose a few ticks, never a factor of 20 in rate
        assert slow <= 3.0 and fast >= 15.0, (slow, fast)
        assert not _set(ros, "publish_rate", 0.0).successful  # out of its range: refused, rate unchanged
        assert rate(2.0) >= 15.0
    finally:
        _set(ros, "publish_rate", 10.0)
