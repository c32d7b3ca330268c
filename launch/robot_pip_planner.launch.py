"""Start the planner and the simulated arm with the package's parameters file.

    ros2 launch robot_pip_planner robot_pip_planner.launch.py [namespace:=robot1] [state_publisher:=true]

``state_publisher:=true`` also starts ``robot_state_publisher`` (where it is installed)
with the arm's URDF, built from the same parameters file as the simulated arm's
``robot_description`` (in a namespace its TF frames get the prefix ``<namespace>/``).
Needs a ROS 2 install with launch_ros (not part of the PyPI wheels this repository
tests with); the test suite only compiles this file.
"""
import os

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
from launch.actions import DeclareLaunchArgument, LogInfo, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from launch import LaunchDescription
from robot_pip_planner.models.urdf import params_file_urdf


def _state_publisher(context, params):
    """robot_state_publisher with the arm's URDF, if asked for and possible."""
    if LaunchConfiguration("state_publisher").perform(context) != "true":
        return []
    try:
        get_package_share_directory("robot_state_publisher")
    except PackageNotFoundError:
        return [LogInfo(msg="state_publisher:=true, but robot_state_publisher is not installed: not started")]
    description = params_file_urdf(params)
    if description is None:
        return [LogInfo(msg="a system_file has no arm geometry: robot_state_publisher not started")]
    namespace = LaunchConfiguration("namespace").perform(context).strip("/")
    return [Node(package="robot_state_publisher", executable="robot_state_publisher",
                 namespace=namespace, output="screen",
                 parameters=[{"robot_description": description,
                              "frame_prefix": f"{namespace}/" if namespace else ""}])]


def generate_launch_description():
    params = os.path.join(get_package_share_directory("robot_pip_planner"), "config",
                          "robot_pip_planner.yaml")
    namespace = LaunchConfiguration("namespace")
    return LaunchDescription([
        DeclareLaunchArgument("namespace", default_value="",
                              description="Namespace of the planner + arm pair"),
        DeclareLaunchArgument("state_publisher", default_value="false", choices=["true", "false"],
                              description="Also start robot_state_publisher with the arm's URDF"),
        Node(package="robot_pip_planner", executable="sim_arm_node", name="sim_arm",
             namespace=namespace, parameters=[params], output="screen"),
        Node(package="robot_pip_planner", executable="planner_node", name="robot_pip_planner",
             namespace=namespace, parameters=[params], output="screen"),
        OpaqueFunction(function=_state_publisher, args=[params]),
    ])
