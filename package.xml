<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>robot_pip_planner</name>
  <version>0.1.0</version>
  <description>Optimal motion planning for reconfigurable robots whose state complex is a CAT(0) cube complex, using posets with inconsistent pairs (PIPs).</description>
  <maintainer email="maintainers@robot-pip-planner.org">robot_pip_planner maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS packages the code imports (test/test_manifests.py checks the list) -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>robot_pip_planner_interfaces</exec_depend>
  <!-- the launch file -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- Python libraries (rosdep keys; setup.py install_requires and extras) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-networkx</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <!-- what only the tests import -->
  <test_depend>action_msgs</test_depend>
  <test_depend>domain_coordinator</test_depend>
  <test_depend>urdfdom_py</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>mcap-ros2-support</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
