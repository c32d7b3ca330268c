"""The package's import graph: acyclic (function-level imports included), and only
``robot_pip_planner/ros/`` imports rclpy."""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

PACKAGE = Path(__file__).resolve().parents[1] / "robot_pip_planner"
NAME = PACKAGE.name

#: The only subpackage that may import ROS client libraries.
ROS_PACKAGE = f"{NAME}.ros"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imports_of(name: str, path: Path, known: set[str]) -> set[str]:
    """Every module of the package (or outside it, by top-level name) that ``path``
    imports anywhere, functions included; ``from pkg import sub`` names the submodule."""
    is_package = path.name == "__init__.py"
    base = name.split(".") if is_package else name.split(".")[:-1]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                target = ".".join(base[: len(base) - node.level + 1] + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            subs = {f"{target}.{alias.name}" for alias in node.names} & known
            out.update(subs or {target})
    return out


def graph() -> nx.DiGraph:
    mods = modules()
    known = set(mods)
    g = nx.DiGraph()
    g.add_nodes_from(mods)
    for name, path in mods.items():
        for target in imports_of(name, path, known):
            g.add_edge(name, target)
    return g


def test_the_import_graph_is_acyclic():
    g = graph().subgraph(modules())
    # a package's __init__ re-exporting its modules is not a cycle with them
    edges = [(a, b) for a, b in g.edges if not b.startswith(a + ".") and a != b]
    cycles = list(nx.simple_cycles(nx.DiGraph(edges)))
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c + c[:1]) for c in cycles[:5])


def test_only_the_ros_package_imports_rclpy():
    g = graph()
    users = sorted(a for a, b in g.edges if b.split(".")[0] in ("rclpy", "launch", "launch_ros")
                   and a in modules())
    assert users and all(u == ROS_PACKAGE or u.startswith(ROS_PACKAGE + ".") for u in users), users


def test_the_graph_sees_function_level_imports():
    g = graph()
    assert g.has_edge(f"{NAME}.cli.cmd_plan", f"{NAME}.cli.render")  # imported inside run()
