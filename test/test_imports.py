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


#: The package's parts, lowest layer first: a part may import only parts before it
#: (and itself).  The README's layer table lists the same order.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors",),
    ("text",),
    ("inputs", "outputs"),
    ("poset",),
    ("models",),
    ("systems",),
    ("planning",),
    ("paper",),
    ("draw",),
    ("rosbag",),
    ("app",),
    ("ros",),
    ("cli",),
    ("__main__",),
)


def part_of(module: str) -> str:
    """The top-level part of the package a module belongs to (``robot_pip_planner``
    itself is its own part)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def layer_of(part: str) -> int:
    for k, parts in enumerate(LAYERS):
        if part in parts:
            return k
    raise AssertionError(f"part {part!r} is in no layer of LAYERS")


def layer_violations() -> list[str]:
    """Imports from a part into a part of a higher layer (or of the same layer but
    another part, except ``inputs`` -> ``outputs`` order: outputs may use inputs)."""
    g = graph()
    mods = modules()
    bad = []
    for a, b in g.edges:
        if a not in mods or b not in mods or a == NAME or b == NAME:
            continue
        pa, pb = part_of(a), part_of(b)
        if pa == pb:
            continue
        la, lb = layer_of(pa), layer_of(pb)
        if lb > la or (lb == la and (pa, pb) != ("outputs", "inputs")):
            bad.append(f"{a} -> {b}")
    return sorted(bad)


def test_every_part_is_in_a_layer():
    parts = {part_of(m) for m in modules() if m != NAME}
    assert parts and all(layer_of(part) >= 0 for part in parts)


def test_the_parts_import_in_one_direction():
    bad = layer_violations()
    assert not bad, "imports against the layer order: " + "; ".join(bad[:20])


def test_the_layer_test_sees_function_level_imports():
    # cli imports ros inside functions only (so that plans never load rclpy)
    g = graph()
    assert any(part_of(a) == "cli" and part_of(b) == "ros" for a, b in g.edges)
    assert layer_of("cli") > layer_of("ros")
