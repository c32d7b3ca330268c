"""The launch file is for real ROS installs (no launch_ros here): compile-check it only."""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_launch_file_compiles_and_starts_both_entry_points():
    files = sorted((ROOT / "launch").glob("*.launch.py"))
    assert files
    for path in files:
        source = path.read_text()
        compile(source, str(path), "exec")
        tree = ast.parse(source)
        names = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
        assert "generate_launch_description" in names
        executables = {kw.value.value for n in ast.walk(tree) if isinstance(n, ast.Call)
                       for kw in n.keywords if kw.arg == "executable"}
        assert executables == {"planner_node", "sim_arm_node"}
        assert "robot_pip_planner.yaml" in source
    assert (ROOT / "config" / "robot_pip_planner.yaml").is_file()
