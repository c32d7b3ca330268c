"""Typing and lint: mypy (configuration in mypy.ini) and ruff (ruff.toml) find nothing."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Seconds either tool may take.
LINT_TIMEOUT = 600


def run(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=LINT_TIMEOUT)


def test_mypy_finds_nothing():
    pytest.importorskip("mypy", reason="mypy is in requirements.txt")
    res = run("mypy", "--config-file", "mypy.ini", "--cache-dir", str(ROOT / ".mypy_cache"))
    assert res.returncode == 0, res.stdout + res.stderr


def test_ruff_finds_nothing():
    pytest.importorskip("ruff", reason="ruff is in requirements.txt")
    res = run("ruff", "check", "--no-cache", "robot_pip_planner", "test", "benchmarks", "tools")
    assert res.returncode == 0, res.stdout + res.stderr


def test_the_package_says_it_is_typed():
    assert (ROOT / "robot_pip_planner" / "py.typed").exists()
    assert '"py.typed"' in (ROOT / "setup.py").read_text()
