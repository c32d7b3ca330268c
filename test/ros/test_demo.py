"""``robot-pip-planner demo`` runs both nodes, executes the plan and exits 0."""
from __future__ import annotations

import re
import subprocess

from ros_support import BIN_DIR

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.planning.planner import plan


def _demo(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN_DIR / "robot-pip-planner"), "demo", *args],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


def test_default_demo_executes_the_papers_example(tmp_path):
    done = _demo("--move-duration", "0.05", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    expected = plan(make_arm("strip", links=9), "home", "{1,4,7,9}")
    out = done.stdout
    assert f"{expected.num_moves} moves in {expected.num_steps} steps" in out
    steps = re.findall(r"^step +(\d+)/(\d+)  ([ENS]+) ", out, re.M)
    assert [(int(k), int(n), w) for k, n, w in steps] == [
        (k, expected.num_steps, w) for k, w in enumerate(expected.states[1:], 1)]
    assert re.search(r"^done: the arm reports NEESEENES \{1,4,7,9\}; 19 moves, \d+ steps", out, re.M)
    assert out.rstrip().endswith("picture of the plan: demo_plan.png")
    assert (tmp_path / "demo_plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_default_picture_is_replaced_but_not_through_a_symlink(tmp_path):
    """A second demo in the same folder replaces its own ``demo_plan.png``; a symlink
    there is replaced itself, and the file it points to is left alone."""
    (tmp_path / "demo_plan.png").write_bytes(b"old picture")
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    (tmp_path / "other.png").symlink_to(victim)
    done = _demo("--arm", "strip", "--links", "3", "--goal", "{3}", "--move-duration", "0.02", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert (tmp_path / "demo_plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "demo_plan.png").unlink()
    (tmp_path / "demo_plan.png").symlink_to(victim)
    done = _demo("--arm", "strip", "--links", "3", "--goal", "{3}", "--move-duration", "0.02", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert victim.read_text() == "keep me"
    assert not (tmp_path / "demo_plan.png").is_symlink()
    assert (tmp_path / "demo_plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_demo_with_another_arm_and_metric(tmp_path):
    done = _demo("--arm", "quadrant", "--links", "5", "--start", "{2}", "--goal", "{1,3,5}",
                 "--metric", "moves", "--move-duration", "0.02", "--time-scale", "0.5",
                 "--picture", "", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    expected = plan(make_arm("quadrant", links=5), "{2}", "{1,3,5}", "moves")
    assert len(re.findall(r"^step ", done.stdout, re.M)) == expected.num_moves
    assert f"done: the arm reports {expected.goal} {{1,3,5}}" in done.stdout
    assert "picture" not in done.stdout and not list(tmp_path.iterdir())


def test_demo_rejects_bad_input_before_starting_ros():
    done = _demo("--goal", "{3,4}")
    assert done.returncode == 2
    assert done.stderr.startswith("error: vertical positions 3 and 4 are adjacent")
    assert "demo:" not in done.stdout
    done = _demo("--metric", "fastest")
    assert done.returncode == 2 and "unknown metric 'fastest'" in done.stderr
