"""The launch file is for real ROS installs (no launch_ros here): compile-check it, and
check the URDF it hands to robot_state_publisher (built by the package from the same
parameters file as the simulated arm's)."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.urdf import arm_urdf, params_file_urdf

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "config" / "robot_pip_planner.yaml"


def _calls(tree: ast.AST) -> list[ast.Call]:
    return [n for n in ast.walk(tree) if isinstance(n, ast.Call)]


def _keyword(call: ast.Call, name: str):
    return next((kw.value.value for kw in call.keywords
                 if kw.arg == name and isinstance(kw.value, ast.Constant)), None)


def test_launch_file_compiles_and_starts_both_entry_points():
    files = sorted((ROOT / "launch").glob("*.launch.py"))
    assert files
    for path in files:
        source = path.read_text()
        compile(source, str(path), "exec")
        tree = ast.parse(source)
        names = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
        assert "generate_launch_description" in names
        executables = {_keyword(c, "executable") for c in _calls(tree)} - {None}
        assert executables == {"planner_node", "sim_arm_node", "robot_state_publisher"}
        assert "robot_pip_planner.yaml" in source
    assert CONFIG.is_file()


def test_launch_file_declares_state_publisher_false_by_default():
    tree = ast.parse((ROOT / "launch" / "robot_pip_planner.launch.py").read_text())
    declared = {c.args[0].value: _keyword(c, "default_value") for c in _calls(tree)
                if getattr(c.func, "id", None) == "DeclareLaunchArgument"}
    assert declared == {"namespace": "", "state_publisher": "false"}
    called = {getattr(c.func, "id", None) for c in _calls(tree)}
    assert {"params_file_urdf", "OpaqueFunction", "get_package_share_directory"} <= called
    # robot_state_publisher gets the URDF as its robot_description parameter
    params = [k.value for c in _calls(tree) if _keyword(c, "executable") == "robot_state_publisher"
              for kw in c.keywords if kw.arg == "parameters" for d in kw.value.elts
              if isinstance(d, ast.Dict) for k in d.keys]
    assert {"robot_description", "frame_prefix"} <= set(params)


def test_the_shipped_parameters_give_the_sim_arms_urdf():
    assert params_file_urdf(CONFIG) == arm_urdf(make_arm("strip", 9), joint_prefix="joint", frame="world")


def test_parameters_for_the_sim_arm_beat_those_for_every_node(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("/**:\n  ros__parameters: {arm: strip, links: 9, joint_prefix: a}\n"
                 "/**/sim_arm:\n  ros__parameters: {arm: tunnel, links: 4, width: 3, frame_id: map}\n"
                 "/**/robot_pip_planner:\n  ros__parameters: {links: 7, joint_prefix: b}\n")
    assert params_file_urdf(f) == arm_urdf(make_arm("tunnel", 4, 3), joint_prefix="a", frame="map")
    f.write_text("/**:\n  ros__parameters: {arm: strip, links: 9, system_file: hexagonal_robot}\n")
    assert params_file_urdf(f) is None
    f.write_text("/**:\n  ros__parameters: {links: 9}\n")
    with pytest.raises(InvalidInputError, match="sets no arm for sim_arm"):
        params_file_urdf(f)
