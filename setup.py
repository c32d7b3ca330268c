"""ament_python / setuptools build of robot_pip_planner."""
from glob import glob

from setuptools import find_packages, setup

package_name = "robot_pip_planner"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*", "benchmarks"]),
    package_data={"robot_pip_planner": ["py.typed"], "robot_pip_planner.systems": ["data/*.yaml"],
                  "robot_pip_planner.models": ["data/*.json"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/launch", glob("launch/*.py")),
    ],
    install_requires=["setuptools", "numpy", "networkx", "scipy", "PyYAML"],
    extras_require={
        "pictures": ["matplotlib", "Pillow"],
        "bags": ["rosbags"],
        "test": ["pytest", "urdf-parser-py", "mcap", "mcap-ros2-support", "catkin_pkg"],
    },
    zip_safe=False,  # py.typed (PEP 561)
    maintainer="robot_pip_planner maintainers",
    maintainer_email="maintainers@robot-pip-planner.org",
    description="Optimal motion planning for CAT(0) reconfigurable robots via posets with inconsistent pairs.",
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        "console_scripts": [
            "robot-pip-planner = robot_pip_planner.cli:main",
            "planner_node = robot_pip_planner.ros.planner_node:main",
            "sim_arm_node = robot_pip_planner.ros.sim_arm_node:main",
        ],
    },
)
