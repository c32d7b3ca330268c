"""Every command in every output mode over every kind of model.

``plan``, ``pip``, ``complex`` and ``geodesic`` (where it takes the model), each in text,
``--json``, ``--dot`` (``pip``) and ``--render`` (``plan``, ``pip``: a picture, and an
animation for ``plan``), ``plan --metric time --durations`` in text, JSON and a Gantt
chart, over the quadrant, strip and tunnel arms, a YAML system, a PIP file and the
snake: each run keeps the CLI's contract (exit 0, or exit 2 with one ``error:`` line;
``forked_cli``), and the runs that must answer answer with the right form: JSON objects
with the keys of the arms, a Graphviz digraph, a picture file; the schedules are the
core's own.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from forked_cli import ForkedCLI, contract_violation, scratch

HEX = str(Path(__file__).resolve().parents[2] / "robot_pip_planner/systems/data/hexagonal_robot.yaml")

#: Each kind of model: its options and a goal (``plan``; ``pip --render --goal``).
MODELS = {
    "quadrant": (["--arm", "quadrant", "--links", "4"], "{2,3}"),
    "strip": (["--arm", "strip", "--links", "5"], "{2,5}"),
    "tunnel": (["--arm", "tunnel", "--links", "5", "--width", "2"], "ENNEE"),
    "system": (["--system", HEX], "000000110000011100000000"),
    "pip": (["--pip", "example_pip"], "{a,b,d,e}"),
    "snake": (["--arm", "snake", "--links", "3", "--width", "2", "--columns", "3"], "home"),
}
#: Each kind of model: a duration model its moves take (``plan --metric time --durations``).
DURATIONS = {
    "quadrant": "linear:2..1*kind:corner=1,flip=0.5",
    "strip": "links:3,1,2,0.5,1.5*kind:corner=1,flip=2",
    "tunnel": "linear:1..3",
    "system": "generator:pivot1@(5,0)=2,pivot2@(4,0)=0.25,1",
    "pip": "element:b=2,c=0.5,0.25",
    "snake": "2",
}
#: The keys ``--durations`` adds to a plan's JSON.
TIMED_KEYS = {"durations", "least_time", "step_by_step_time", "gain", "critical_chain", "schedule"}
PLAN_KEYS = {"arm", "width", "metric", "start", "goal", "num_moves", "num_steps", "duration",
             "euclidean_length", "optimal_move_sequences", "steps", "states"}
PIP_KEYS = {"arm", "width", "root", "elements", "covers", "inconsistent_pairs"}
COMPLEX_KEYS = {"arm", "width", "f_vector", "euler_characteristic", "cat0", "witness", "pip_size",
                "states"}
#: The key of the model's size in JSON: an arm's links, a system's vertices, a PIP's
#: elements (``complex --arm snake`` describes the snake by its links).
SIZE_KEYS = {"system": "vertices", "pip": "elements", "snake": "vertices"}
#: Models drawn without arm geometry (the ideal view, pictures only).
NO_GEOMETRY = {"system", "pip", "snake"}


def _cases() -> list[tuple[str, str, str]]:
    out = []
    for model in MODELS:
        out += [(model, "plan", mode) for mode in ("text", "json", "euclidean", "png", "gif",
                                                   "timed", "timed-json", "timed-png", "timed-gif")]
        out += [(model, "pip", mode) for mode in ("text", "json", "dot", "png")]
        out += [(model, "complex", mode) for mode in ("text", "json")]
    out += [("pip", "geodesic", mode) for mode in ("text", "json")]
    return out


@pytest.fixture(scope="module")
def runner() -> ForkedCLI:
    return ForkedCLI(scratch("output_modes_"))


def _argv(model: str, command: str, mode: str, picture: Path) -> list[str]:
    options, goal = MODELS[model]
    argv = [command, *options]
    if command == "geodesic":
        argv = ["geodesic", *options, "--start", "{a,c}", "--goal", goal]
    elif command == "plan":
        argv += ["--goal", goal] + (["--metric", "euclidean"] if mode == "euclidean" else [])
        if mode.startswith("timed"):
            argv += ["--metric", "time", "--durations", DURATIONS[model]]
    elif command == "pip" and mode == "png":
        argv += ["--goal", goal]
    kind = mode.removeprefix("timed-")
    if kind in ("json", "dot"):
        argv.append(f"--{kind}")
    if kind in ("png", "gif"):
        argv += ["--render", str(picture)]
    return argv


@pytest.mark.parametrize("model,command,mode", _cases(), ids=["-".join(c) for c in _cases()])
def test_every_command_and_output_mode(runner, tmp_path, model, command, mode):
    picture = tmp_path / f"out.{mode.removeprefix('timed-')}"
    run = runner.run(_argv(model, command, mode, picture))
    assert contract_violation(run) is None, (contract_violation(run), run.argv)
    if mode == "gif" and model in NO_GEOMETRY:  # an animation needs an arm's geometry
        assert run.status == 2 and "no arm geometry" in run.stderr, run.stderr
        return
    if mode == "timed-gif":  # the Gantt chart is a picture; animations show the plan step by step
        assert run.status == 2 and "Gantt chart" in run.stderr and not picture.exists(), run.stderr
        return
    assert run.status == 0, run.stderr
    if mode == "timed":
        assert "least time" in run.stdout and "step by step" in run.stdout
    elif mode == "timed-json":
        out = json.loads(run.stdout)
        assert set(out) >= PLAN_KEYS | TIMED_KEYS and out["metric"] == "time"
        assert len(out["schedule"]) == out["num_moves"] and out["duration"] == out["least_time"]
    elif (mode in ("json", "euclidean") and command != "geodesic") or mode == "json":
        if mode == "euclidean":
            run = runner.run(_argv(model, command, mode, picture) + ["--json"])
        out = json.loads(run.stdout)
        keys = {"plan": PLAN_KEYS, "pip": PIP_KEYS, "complex": COMPLEX_KEYS, "geodesic": {"length"}}[command]
        if command != "geodesic":
            keys = keys | {"links" if (model, command) == ("snake", "complex") else SIZE_KEYS.get(model, "links")}
        assert keys <= set(out), keys - set(out)
        if command == "plan":
            assert len(out["states"]) == len(out["steps"]) + 1
    elif mode == "dot":
        assert run.stdout.startswith("digraph PIP {") and run.stdout.rstrip().endswith("}")
    elif mode in ("png", "gif", "timed-png"):
        assert picture.stat().st_size > 1000 and "wrote" in run.stderr
    else:
        assert run.stdout.strip() and "Traceback" not in run.stderr


def test_pyramid_view_shows_the_f_paths_of_the_plan(runner):
    from robot_pip_planner.paper.pyramid import fold, is_f_path

    args = ["plan", "--arm", "strip", "--links", "9", "--start", "{2,4,6,8}", "--goal", "{1,9}"]
    states = json.loads(runner.run(args + ["--json"]).stdout)["states"]
    run = runner.run(args + ["--view", "pyramid"])
    assert run.status == 0, run.stderr
    rows = [line.split() for line in run.stdout.splitlines()[4:]]
    shown = [row[1] for row in rows]
    assert [fold(f) for f in shown] == states and all(is_f_path(f, 9) for f in shown)
    assert all("S" not in " ".join(row[2:]) for row in rows[1:])  # the moves unfold too
    refused = runner.run(["plan", "--arm", "quadrant", "--links", "4", "--goal", "{1}", "--view", "pyramid"])
    assert refused.status == 2 and "strip" in refused.stderr and contract_violation(refused) is None


def test_system_states_are_readable(runner):
    run = runner.run(["plan", *MODELS["system"][0], "--goal", MODELS["system"][1]])
    assert run.status == 0, run.stderr
    assert run.stdout.splitlines()[1] == "start 1 at (3,0) (4,0) (5,0) (6,0) (7,0)  ->  goal 1 at (6,0) (7,0) (5,1) (6,1) (7,1)"


def _model(kind: str):
    from robot_pip_planner.cli import build_parser
    from robot_pip_planner.cli.common import model_from_args

    return model_from_args(build_parser("plan").parse_args(["plan", *MODELS[kind][0], "--goal", "home"]))


def _row(line: str) -> tuple[float, float, str, bool]:
    start, end, move = line.split(maxsplit=2)
    return float(start), float(end), move.removesuffix(" *"), move.endswith(" *")


@pytest.mark.parametrize("kind", list(MODELS))
def test_schedules_are_the_cores_own(runner, kind):
    """Text and JSON of ``--durations`` against the core: the application layer's plan,
    and the schedule of :func:`plan_least_time` (computed apart from the plan)."""
    from robot_pip_planner.app.requests import PlanRequest, plan_request
    from robot_pip_planner.planning.duration_forms import parse_durations
    from robot_pip_planner.planning.timed import plan_least_time

    options, goal = MODELS[kind]
    argv = ["plan", *options, "--goal", goal, "--metric", "time", "--durations", DURATIONS[kind]]
    out = json.loads(runner.run(argv + ["--json"]).stdout)
    model, durations = _model(kind), parse_durations(DURATIONS[kind])
    core = plan_request(model, PlanRequest(goal=goal, metric="time", durations=durations), current=model.home)
    assert out == core.to_json()
    tp = plan_least_time(model, model.home, goal, durations)
    assert out["schedule"] == tp.schedule_json() and out["least_time"] == tp.schedule.length
    assert out["critical_chain"] == tp.critical_indices() and out["step_by_step_time"] == tp.schedule.step_by_step_time
    text = runner.run(argv).stdout.splitlines()
    head = text.index("    start        end  move")
    assert text[head - 2] == tp.summary_lines()[0] and text[head - 3] == f"durations {durations}"
    rows = [_row(line) for line in text[head + 1:]]
    moves = [str(m.move) for m in tp.scheduled_moves()]
    assert [r[2] for r in rows] == moves and len(rows) == tp.schedule.num_moves
    assert [r[3] for r in rows] == [i in set(out["critical_chain"]) for i in range(len(rows))]
    for (start, end, _, _), js in zip(rows, out["schedule"], strict=True):
        assert start == pytest.approx(js["start"], rel=1e-5) and end == pytest.approx(js["end"], rel=1e-5)
