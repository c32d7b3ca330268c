"""``robot-pip-planner geodesic`` through a real subprocess."""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", "geodesic", *args],
                          capture_output=True, text=True, timeout=120)


def _write(tmp_path: Path, obj: object, name: str = "poset.json") -> str:
    path = tmp_path / name
    path.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(path)


def test_json_output(tmp_path: Path) -> None:
    f = _write(tmp_path, {"elements": ["a", "b", "c"], "covers": [["a", "c"]]})
    out = _run("--poset", f, "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["length"] == pytest.approx(math.sqrt(5), rel=1e-14)
    assert 0 <= data["certified_gap"] <= 1e-9 * data["length"]
    assert data["breakpoints"] == [
        {"a": 0.0, "b": 0.0, "c": 0.0},
        {"a": 1.0, "b": 0.5, "c": 0.0},
        {"a": 1.0, "b": 1.0, "c": 1.0},
    ]
    assert data["times"] == [0.0, 0.5, 1.0]
    assert data["intervals"] == {"a": [0.0, 0.5], "b": [0.0, 1.0], "c": [0.5, 1.0]}


def test_text_output(tmp_path: Path) -> None:
    f = _write(tmp_path, {"elements": ["x", "y", "z"], "covers": [["x", "y"], ["y", "z"]]})
    out = _run("--poset", f)
    assert out.returncode == 0, out.stderr
    assert "length: 3.0" in out.stdout
    assert "certified_gap: 0" in out.stdout
    assert "x=1  y=1  z=1" in out.stdout.splitlines()[-1]


def test_empty_poset_and_missing_covers(tmp_path: Path) -> None:
    out = _run("--poset", _write(tmp_path, {"elements": []}), "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["length"] == 0.0
    out = _run("--poset", _write(tmp_path, {"elements": ["p", "q"]}, "anti.json"), "--json")
    assert json.loads(out.stdout)["length"] == pytest.approx(math.sqrt(2))


@pytest.mark.parametrize("content,match", [
    ('{"elements": ["a", "b"], "covers": [["a", "b"], ["b", "a"]]}', r"cycle: 'a' < 'b' < 'a'"),
    ('{"elements": ["a", "b"], "covers": [["a", "nope"]]}', r"unknown element 'nope'"),
    ('{"elements": ["a", "b"], "covers": [["a"]]}', r"cover #0 must be a pair"),
    ('{"elements": ["a", "a"]}', r"element 'a' is listed twice"),
    ('{"elements": ["a", 3]}', r"element #1 must be a string"),
    ('{"elements": "abc"}', r"'elements' must be a list"),
    ('{"covers": []}', r"missing key 'elements'"),
    ('{"elements": [], "cover": []}', r"unknown key 'cover'"),
    ('[1, 2]', r"expected a JSON object"),
    ('{"elements": [', r"not valid JSON"),
])
def test_bad_files(tmp_path: Path, content: str, match: str) -> None:
    out = _run("--poset", _write(tmp_path, content))
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), out.stderr
    assert re.search(match, lines[0]), lines[0]


def test_missing_file(tmp_path: Path) -> None:
    out = _run("--poset", str(tmp_path / "absent.json"))
    assert out.returncode == 2
    assert out.stderr.startswith("error: poset file") and "does not exist" in out.stderr


def test_poset_option_is_required() -> None:
    out = _run()
    assert out.returncode == 2
    assert "--poset" in out.stderr
