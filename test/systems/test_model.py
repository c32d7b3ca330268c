"""Reconfigurable systems in Python and YAML: definitions, round trips, clear errors."""
from __future__ import annotations

import pytest

from robot_pip_planner.errors import InvalidStateError
from robot_pip_planner.systems import (
    Generator,
    ReconfigurableSystem,
    SystemDefinitionError,
    explore,
    hexagonal_robot,
    hopping_particles,
    load_system,
)
from robot_pip_planner.systems.yaml_io import example_path

HOPPING_YAML = """
name: hopping particles on 4 slots
labels: [0, 1]
vertices: {grid: [[1, 4]]}
home: "0000"
generators:
  - {name: hop, cells: [[0], [1]], from: "10", to: "01"}
  - {name: enter, cells: [[4]], from: [0], to: [1], at: [[0]]}
"""


def test_yaml_round_trip_matches_python_definition(tmp_path):
    f = tmp_path / "hop.yaml"
    f.write_text(HOPPING_YAML)
    a, b = explore(load_system(f)), explore(hopping_particles(4))
    assert (a.num_states, a.num_edges, a.f_vector) == (b.num_states, b.num_edges, b.f_vector)
    assert load_system(f).parse_state("0110") == (0, 1, 1, 0)


def test_shipped_hexagonal_robot_is_yaml_only():
    R = hexagonal_robot()
    assert example_path("hexagonal_robot").exists()
    assert len(R.vertices) == 24 and sum(R.home) == 5
    assert all(g.name.startswith("pivot") for g in R.generators)
    g = R.generators[0]
    assert len(g.support) == 6 and len(g.trace) == 2  # trace {a, b}; pivot cell and 3 obstructers
    # no generator reaches the top row from an empty top row: the top row stays empty
    X = explore(R)
    top = [R.vertex_index(v) for v in R.vertices if v[1] == 2]
    assert not X.labels[:, top].any()


def test_admissibility_action_commuting():
    g = Generator("g", (1, 2), (1, 0), (0, 1))
    h = Generator("h", (3, 4), (1, 0), (0, 1))
    k = Generator("k", (2, 3), (1, 0), (0, 1))
    R = ReconfigurableSystem("r", [1, 2, 3, 4], [0, 1], [g, h, k], (1, 0, 1, 0))
    assert R.commute(g, h) and not R.commute(g, k) and not R.commute(g, g)
    assert R.act(R.act(R.home, g), g) == R.home
    assert [x.name for x in R.admissible_generators(R.home)] == ["g", "h", "k"]
    # a guard allowing both of k's labels at 2 does not block commuting
    gg = Generator("gg", (3, 4), (1, 0), (0, 1), guard={2: {0, 1}})
    R2 = ReconfigurableSystem("r2", [1, 2, 3, 4], [0, 1], [g, gg], (1, 0, 1, 0))
    assert R2.commute(g, gg)


@pytest.mark.parametrize("kwargs, message", [
    ({"name": "g", "cells": ("a", "a"), "local0": (0, 1), "local1": (1, 1)}, "vertex 'a' appears twice"),
    ({"name": "g", "cells": ("a",), "local0": (0, 1), "local1": (1,)}, "first local state has 2 labels for 1 support"),
    ({"name": "g", "cells": ("a", "b"), "local0": (0, 0), "local1": (0, 0)}, "equal, so it moves nothing"),
    ({"name": "g", "cells": ("a", "b"), "local0": (0, 0), "local1": (1, 1), "trace": ("a",)}, "differ at 'b', outside the trace"),
    ({"name": "g", "cells": ("a",), "local0": (0,), "local1": (1,), "trace": ("z",)}, "trace vertex 'z' is not in its support"),
    ({"name": "g", "cells": ("a",), "local0": (0,), "local1": (1,), "guard": {"b": {0}}}, "allows 1 label"),
    ({"name": "", "cells": ("a",), "local0": (0,), "local1": (1,)}, "needs a non-empty name"),
])
def test_ill_formed_generators(kwargs, message):
    with pytest.raises(SystemDefinitionError, match=message):
        Generator(**kwargs)


def test_ill_formed_systems():
    g = Generator("g", ("a",), (0,), (1,))
    with pytest.raises(SystemDefinitionError, match="vertex 'z' is not a vertex"):
        ReconfigurableSystem("r", ["a"], [0, 1], [Generator("g", ("z",), (0,), (1,))], [0])
    with pytest.raises(SystemDefinitionError, match="label 7 is not one of the labels"):
        ReconfigurableSystem("r", ["a"], [0, 1], [Generator("g", ("a",), (0,), (7,))], [0])
    with pytest.raises(SystemDefinitionError, match="'g' and 'h' are the same move"):
        ReconfigurableSystem("r", ["a"], [0, 1], [g, Generator("h", ("a",), (1,), (0,))], [0])
    with pytest.raises(SystemDefinitionError, match="two generators are named 'g'"):
        ReconfigurableSystem("r", ["a", "b"], [0, 1], [g, Generator("g", ("b",), (0,), (1,))], [0, 0])
    with pytest.raises(InvalidStateError, match="home state has 2 labels"):
        ReconfigurableSystem("r", ["a"], [0, 1], [g], [0, 0])
    two = [Generator("g", ("a",), (0,), (1,)), Generator("h", ("a", "b"), (0, 0), (1, 0), trace=("a", "b"))]
    with pytest.raises(SystemDefinitionError, match="both take state 00 to 10"):
        explore(ReconfigurableSystem("r", ["a", "b"], [0, 1], two, [0, 0]))


BAD_YAML = [
    ("name: [unclosed\n", "not valid YAML at line"),
    ("- just\n- a list\n", "must be a YAML mapping"),
    ("name: x\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\n", "missing key 'generators'"),
    ("name: x\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\ngenerators: []\ncolour: red\n", r"unknown key\(s\) \['colour'\]"),
    ("name: x\nlabels: [0, 1]\nvertices: [a, b]\nhome: [0, 0]\ngenerators:\n  - {name: g, cells: [a], from: [0]}\n",
     r"generators\[0\] \('g'\): missing key 'to'"),
    ("name: x\nlabels: [0, 1]\nvertices: [a, b]\nhome: [0, 0]\ngenerators:\n  - {name: g, cells: [a, b], from: [0], to: [1, 0]}\n",
     "'from': 1 labels given for 2 vertices"),
    ("name: x\nlabels: [0, 1]\nvertices: [a, b]\nhome: [0, 2]\ngenerators:\n  - {name: g, cells: [a], from: [0], to: [1]}\n",
     "home: 2 is not one of the labels"),
    ("name: x\nlabels: [0, 1]\nvertices: {grid: [[0, 2]]}\nhome: '000'\ngenerators:\n  - {name: g, cells: [[0, 0]], from: [0], to: [1]}\n",
     "cells are offsets"),
    ("name: x\nlabels: [0, 1]\nvertices: {grid: [[0, 2]]}\nhome: '000'\ngenerators:\n  - {name: g, cells: [[0]], from: [0], to: [1], at: [[5]]}\n",
     r"placed at \[5\] its support vertex \[5\] is not a vertex"),
    ("name: x\nlabels: [0, 1]\nvertices: {grid: [[0, 2]]}\nhome: '000'\ngenerators:\n  - {name: g, cells: [[0]], from: [0], to: [1], at: [a]}\n",
     r"'at' lists offsets \[dx, ...\] of length 1, got 'a'"),
    ("name: x\nlabels: [0, 1]\nvertices: {grid: [[0, 2], [0, 1]]}\nhome: '000000'\ngenerators:\n"
     "  - {name: g, cells: [[0, 0]], from: [0], to: [1], at: [[0, 0, 0]]}\n",
     r"'at' lists offsets \[dx, ...\] of length 2, got \(0, 0, 0\)"),
    ("name: x\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\ngenerators:\n  - {name: g, cells: [a], from: [0], to: [0]}\n",
     "moves nothing"),
    ("name: x\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\ngenerators:\n  - {name: g, cells: [a], from: [0], to: [1], guard: [{at: b}]}\n",
     r"guard\[0\] must be \{at: vertex, allowed: \[labels\]\}"),
]


@pytest.mark.parametrize("text, message", BAD_YAML)
def test_malformed_yaml(tmp_path, text, message):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(SystemDefinitionError, match=message):
        load_system(f)


def test_missing_file():
    with pytest.raises(SystemDefinitionError, match=r"system file '/nonexistent/x\.yaml' does not exist"):
        load_system("/nonexistent/x.yaml")


def test_state_notations():
    R = hexagonal_robot()
    s = R.parse_state("{default: 0, where: {1: [[3, 0], [4, 0], [5, 0], [6, 0], [7, 0]]}}")
    assert s == R.home and R.parse_state(R.format_state(s)) == s
    with pytest.raises(InvalidStateError, match="'2' at vertex 1 is not a label"):
        R.parse_state("2" * 24)
