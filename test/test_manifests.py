"""The manifests list what the code imports: package.xml (ROS packages and rosdep keys),
setup.py (install_requires and extras) and requirements.txt.

Imports are read with ``ast`` from the package (``robot_pip_planner/**/*.py`` and the
launch file) and from the tests.  A module is a ROS package when the ament index of the
environment has it (the ROS wheels and the interface package register there); any other
non-standard module is mapped to the distribution that installed it.
"""
from __future__ import annotations

import ast
import importlib.metadata
import re
import sys
from functools import cache
from pathlib import Path

import pytest
from catkin_pkg.package import parse_package

ROOT = Path(__file__).resolve().parents[1]
PACKAGE_CODE = sorted((ROOT / "robot_pip_planner").rglob("*.py")) + sorted((ROOT / "launch").glob("*.py"))
TEST_CODE = sorted((ROOT / "test").rglob("*.py"))
#: Modules of the tests themselves (helpers imported by name).
LOCAL = ({p.stem for p in TEST_CODE} | {p.name for p in (ROOT / "test").iterdir() if p.is_dir()}
         | {"robot_pip_planner"})
AMENT_INDEX = Path(sys.prefix, "share", "ament_index", "resource_index", "packages")
#: ROS packages the launch file imports that the PyPI wheels do not provide.
NOT_ON_PYPI = {"launch", "launch_ros"}
#: The rosdep key of each Python distribution (ros/rosdistro rosdep/python.yaml; for
#: urdf_parser_py, the Jazzy package that ships it).
ROSDEP_KEYS = {
    "numpy": "python3-numpy", "networkx": "python3-networkx", "scipy": "python3-scipy",
    "pyyaml": "python3-yaml", "matplotlib": "python3-matplotlib", "pillow": "python3-pil",
    "rosbags": "python3-rosbags-pip", "pytest": "python3-pytest", "mcap": "mcap-ros2-support",
    "mcap-ros2-support": "mcap-ros2-support", "urdf-parser-py": "urdfdom_py",
    "catkin-pkg": "python3-catkin-pkg",
}


def normalize(name: str) -> str:
    """A distribution's name as PEP 503 compares them (``PyYAML`` -> ``pyyaml``)."""
    return re.sub(r"[-_.]+", "-", re.split(r"[\s<>=!~\[;]", name.strip(), maxsplit=1)[0]).lower()


def imported(files: list[Path]) -> dict[str, set[str]]:
    """Top-level module -> files importing it (absolute imports, stdlib and local left out)."""
    out: dict[str, set[str]] = {}
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top not in LOCAL:
                    out.setdefault(top, set()).add(str(path.relative_to(ROOT)))
    return out


@cache
def _distributions() -> dict[str, list[str]]:
    return importlib.metadata.packages_distributions()


def classify(modules: dict[str, set[str]]) -> tuple[set[str], set[str]]:
    """(ROS packages, normalized Python distributions) of ``modules``."""
    distributions = _distributions()
    ros, python = set(), set()
    for module, where in modules.items():
        if (AMENT_INDEX / module).exists() or module in NOT_ON_PYPI:
            ros.add(module)
        elif module in distributions:
            python.update(normalize(d) for d in distributions[module])
        else:
            pytest.fail(f"{module} (imported by {sorted(where)}) is neither a ROS package nor installed")
    return ros, python


@pytest.fixture(scope="module")
def manifest():
    warnings: list[str] = []
    package = parse_package(ROOT, warnings=warnings)
    assert warnings == []
    return package


@pytest.fixture(scope="module")
def setup_requirements() -> dict[str, set[str]]:
    """``install_requires`` and every extra of setup.py, normalized."""
    tree = ast.parse((ROOT / "setup.py").read_text())
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "setup")
    kw = {k.arg: ast.literal_eval(k.value) for k in call.keywords
          if k.arg in ("install_requires", "extras_require")}
    out = {"install_requires": {normalize(r) for r in kw["install_requires"]}}
    out.update({extra: {normalize(r) for r in reqs} for extra, reqs in kw["extras_require"].items()})
    return out


def _split(depends) -> tuple[set[str], set[str]]:
    """(ROS packages, rosdep keys of Python libraries) of package.xml dependencies."""
    names = {d.name for d in depends}
    keys = names & set(ROSDEP_KEYS.values())
    return names - keys, keys


def test_package_xml_lists_every_ros_package_and_python_library_the_code_imports(manifest):
    ros, python = classify(imported(PACKAGE_CODE))
    assert {"rclpy", "std_msgs", "robot_pip_planner_interfaces", "launch_ros"} <= ros
    listed_ros, listed_keys = _split(manifest.exec_depends)
    assert listed_ros == ros
    unknown = python - set(ROSDEP_KEYS)
    assert not unknown, f"give {sorted(unknown)} a rosdep key in ROSDEP_KEYS and package.xml"
    assert listed_keys == {ROSDEP_KEYS[d] for d in python}


def test_package_xml_test_depends_are_what_only_the_tests_import(manifest):
    package_ros, package_python = classify(imported(PACKAGE_CODE))
    ros, python = classify(imported(TEST_CODE))
    listed_ros, listed_keys = _split(manifest.test_depends)
    assert listed_ros == ros - package_ros
    unknown = python - set(ROSDEP_KEYS)
    assert not unknown, f"give {sorted(unknown)} a rosdep key in ROSDEP_KEYS and package.xml"
    assert listed_keys == {ROSDEP_KEYS[d] for d in python - package_python}
    assert {"python3-pytest", "urdfdom_py"} <= listed_keys


def test_setup_py_requires_exactly_the_libraries_imported(setup_requirements):
    _, python = classify(imported(PACKAGE_CODE))
    _, tests = classify(imported(TEST_CODE))
    required = setup_requirements.pop("install_requires") - {"setuptools"}
    test_extra = setup_requirements.pop("test")
    extras = set().union(*setup_requirements.values())
    assert required | extras == python
    assert {"numpy", "networkx", "scipy", "pyyaml"} <= required  # the core's
    assert extras == {"matplotlib", "pillow", "rosbags"}  # pictures, bags
    assert test_extra == tests - python


def test_requirements_txt_installs_every_library_imported():
    lines = [line.split("#")[0].strip() for line in (ROOT / "requirements.txt").read_text().splitlines()]
    listed = {normalize(line) for line in lines if line}
    _, python = classify(imported(PACKAGE_CODE))
    _, tests = classify(imported(TEST_CODE))
    assert python | tests <= listed
