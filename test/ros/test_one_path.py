"""One path from a request to the core: the same requests, for every kind of model,
through the command line, the ``~/plan`` service, an action goal and a bag replay, get
the same answers or the same error (the application layer, ``robot_pip_planner/app``,
is the only place that builds models, reads states and plans requests).

The kinds: the three arms, a YAML system, and PIP files whose element names are 40 and
100 characters long (states far longer than an arm of as many links could write)."""
from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from ros_support import Execution, plan_request, start_pair, wait_until

CLI = [sys.executable, "-m", "robot_pip_planner"]


def _pip_file(tmp: Path, width: int) -> tuple[list[str], list[str], str]:
    """A PIP file of six elements named with ``width`` characters: its CLI options, its
    node parameters and a goal."""
    names = [f"e{k}_".ljust(width, "x") for k in range(6)]
    a, b, c, d, e, f = names
    path = tmp / f"names{width}.json"
    path.write_text(json.dumps({"elements": names, "less": [[a, b], [a, c], [b, d], [c, e]],
                                "inconsistent": [[d, e]]}))
    return ["--pip", str(path)], ["-p", f"pip_file:={path}"], "{" + ",".join([a, b, d, f]) + "}"


def _kinds(tmp: Path) -> dict[str, tuple[list[str], list[str], str]]:
    """Each kind of model: CLI options, node parameters, a goal from home."""
    return {
        "quadrant": (["--arm", "quadrant", "--links", "4"], ["-p", "arm:=quadrant", "-p", "links:=4"], "{2,3}"),
        "strip": (["--arm", "strip", "--links", "6"], ["-p", "arm:=strip", "-p", "links:=6"], "{2,5}"),
        "tunnel": (["--arm", "tunnel", "--links", "5", "--width", "2"],
                   ["-p", "arm:=tunnel", "-p", "links:=5", "-p", "width:=2"], "NNEEE"),
        "system": (["--system", "hexagonal_robot"], ["-p", "system_file:=hexagonal_robot"], "000000110000011100000000"),
        "pip40": _pip_file(tmp, 40),
        "pip100": _pip_file(tmp, 100),
    }


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=60)


def _bad_goals(goal: str) -> list[str]:
    """Requests every front end must refuse with the same message."""
    return ["{no such element}" if goal.startswith("{") and "_" in goal else "NZQ", goal + "x" * 20_000]


@pytest.mark.parametrize("kind", ["quadrant", "strip", "tunnel", "system", "pip40", "pip100"])
def test_the_same_request_gets_the_same_answer_everywhere(ros, node_processes, tmp_path, kind):
    from action_msgs.msg import GoalStatus

    options, params, goal = _kinds(tmp_path)[kind]
    planned = _cli("plan", *options, "--goal", goal, "--json")
    assert planned.returncode == 0, planned.stderr
    cli = json.loads(planned.stdout)
    ns = f"/onepath_{kind}"
    pair = start_pair(node_processes, ros, ns=ns, planner_args=tuple(params),
                      sim_args=(*params, "-p", "time_scale:=0.0"))
    service = plan_request(ros, pair, goal, start="home")
    assert service.success, service.message
    assert (service.num_moves, service.num_steps) == (cli["num_moves"], cli["num_steps"])
    assert [service.start] + [s.state for s in service.steps] == [_word(w) for w in cli["states"]]
    for bad in _bad_goals(goal):
        refused = _cli("plan", *options, "--goal", bad)
        assert refused.returncode == 2 and refused.stderr.startswith("error: "), refused.stderr
        message = refused.stderr.strip().removeprefix("error: ")
        answer = plan_request(ros, pair, bad, start="home")
        assert not answer.success and answer.message == message
        status, result = Execution(ros, pair, bad).result()
        assert status == GoalStatus.STATUS_ABORTED and result.message == message
    bag = tmp_path / "bag"
    # the command protocol's topics (a system has no joint_states or markers)
    topics = ["arm/move_command", "arm/state", "arm/command_status", "robot_pip_planner/state"]
    recorder = subprocess.Popen([*CLI, "bag", "record", str(bag), "--namespace", ns, "--duration", "60",
                                 "--topics", *topics], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        _wait_for_line(recorder, "every topic has a publisher")
        time.sleep(1.0)  # (and the planner's command publisher matched the recorder)
        status, result = Execution(ros, pair, goal).result()
        assert status == GoalStatus.STATUS_SUCCEEDED and result.final_state == service.goal, result.message
        wait_until(lambda: pair.word() == service.goal, 5, what="the arm at the goal")
        time.sleep(0.5)
    finally:
        recorder.send_signal(2)
        recorder.wait(20)
    replay_ns = f"{ns}_replay"
    node_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={replay_ns}", *params, "-p", "time_scale:=0.0")
    replayed = _cli("bag", "replay", str(bag), "--namespace", replay_ns, "--arm-wait", "20")
    assert replayed.returncode == 0, replayed.stdout + replayed.stderr
    last = replayed.stdout.strip().splitlines()[-1]
    assert f"{cli['num_steps']} accepted, 0 rejected" in last and service.goal in last, replayed.stdout


def _word(state: object) -> str:
    """A state of ``plan --json`` as the services write it (a PIP file's as ``{a,b}``)."""
    if isinstance(state, list):
        return "{" + ",".join(state) + "}"
    return str(state)


def _wait_for_line(proc: subprocess.Popen[str], text: str, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    assert proc.stdout is not None
    seen = []
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        seen.append(line)
        if text in line:
            return
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"no {text!r} from the recorder: {''.join(seen)}")
