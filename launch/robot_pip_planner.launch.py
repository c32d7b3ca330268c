"""Start the planner and the simulated arm with the package's parameters file.

    ros2 launch robot_pip_planner robot_pip_planner.launch.py [namespace:=robot1]

Needs a ROS 2 install with launch_ros (not part of the PyPI wheels this repository
tests with); the test suite only compiles this file.
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    params = os.path.join(get_package_share_directory("robot_pip_planner"), "config",
                          "robot_pip_planner.yaml")
    namespace = LaunchConfiguration("namespace")
    return LaunchDescription([
        DeclareLaunchArgument("namespace", default_value="",
                              description="Namespace of the planner + arm pair"),
        Node(package="robot_pip_planner", executable="sim_arm_node", name="sim_arm",
             namespace=namespace, parameters=[params], output="screen"),
        Node(package="robot_pip_planner", executable="planner_node", name="robot_pip_planner",
             namespace=namespace, parameters=[params], output="screen"),
    ])
