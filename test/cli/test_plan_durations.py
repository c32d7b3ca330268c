"""``plan --metric time --durations SPEC`` / ``--durations-file FILE`` on the command line:
equal durations give today's ``--metric time`` output exactly (the schedule comes after
it), no option gives today's output, files read like the text, every mistake is one
``error:`` line that writes nothing, and the Gantt chart goes through the safe output path.
"""
from __future__ import annotations

import json
import os

import pytest
from forked_cli import ForkedCLI, contract_violation, scratch

STRIP = ["plan", "--arm", "strip", "--links", "9", "--start", "{2,4,6,8}", "--goal", "{1,9}"]
TIMED = [*STRIP, "--metric", "time"]
SPEC = "linear:2..1*kind:corner=1,flip=0.5"
TIMED_KEYS = {"durations", "least_time", "step_by_step_time", "gain", "critical_chain", "schedule"}


@pytest.fixture(scope="module")
def runner() -> ForkedCLI:
    return ForkedCLI(scratch("plan_durations_"))


def ok(runner: ForkedCLI, argv: list[str]) -> str:
    run = runner.run(argv)
    assert run.status == 0 and contract_violation(run) is None, (run.argv, run.stderr)
    return run.stdout


#: Equal durations written in several ways: every move 0.5 s.
EQUAL = ["0.5", "links:" + ",".join(["0.5"] * 9), "kind:corner=0.5,flip=0.5", "linear:0.5..0.5", "2*linear:0.25..0.25"]


@pytest.mark.parametrize("goal", ["{1,9}", "{2,4,6,8}", "NEESEENES"])
def test_equal_durations_give_todays_time_output_then_the_schedule(runner, goal):
    argv = [*STRIP[:-1], goal, "--metric", "time"]
    today = ok(runner, [*argv, "--move-duration", "0.5"])
    old = json.loads(ok(runner, [*argv, "--move-duration", "0.5", "--json"]))
    expected = [(k * 0.5, (k + 1) * 0.5) for k, step in enumerate(old["steps"]) for _ in step]
    for spec in EQUAL:
        timed = ok(runner, [*argv, "--durations", spec])
        assert timed.startswith(today), spec
        extra = timed[len(today):].splitlines()
        assert extra[0].startswith("durations ") and extra[1].startswith("least time")
        assert [tuple(map(float, line.split()[:2])) for line in extra[4:]] == expected
        new = json.loads(ok(runner, [*argv, "--durations", spec, "--json"]))
        assert {k: v for k, v in new.items() if k not in TIMED_KEYS} == old
        assert [(m["start"], m["end"]) for m in new["schedule"]] == expected and new["gain"] == 1.0


@pytest.mark.parametrize("metric", ["moves", "steps", "time", "euclidean"])
def test_without_durations_nothing_changes(runner, metric):
    out = json.loads(ok(runner, [*STRIP, "--metric", metric, "--json"]))
    assert not TIMED_KEYS - {"schedule"} & set(out) and ("schedule" in out) == (metric == "euclidean")
    assert "durations" not in ok(runner, [*STRIP, "--metric", metric])


def test_durations_files_read_like_the_text(runner, tmp_path):
    text = ok(runner, [*TIMED, "--durations", SPEC, "--json"])
    files = {"d.json": json.dumps({"linear": [2, 1], "kind": {"corner": 1, "flip": 0.5}}),
             "d.yaml": "linear: [2, 1]\nkind: {corner: 1, flip: 0.5}\n", "d.yml": f"'{SPEC}'\n",
             "s.json": json.dumps(SPEC)}
    for name, body in files.items():
        (tmp_path / name).write_text(body)
        assert ok(runner, [*TIMED, "--durations-file", str(tmp_path / name), "--json"]) == text, name


def test_the_text_shows_the_schedule_and_the_gain(runner):
    lines = ok(runner, [*TIMED, "--durations", SPEC]).splitlines()
    out = json.loads(ok(runner, [*TIMED, "--durations", SPEC, "--json"]))
    assert lines[2].startswith(f"{out['num_moves']} moves, {out['num_steps']} steps of simultaneous moves, "
                               f"{out['least_time']:g} s;")
    k = lines.index(f"durations {SPEC}")
    assert lines[k + 1].startswith(f"least time {out['least_time']:g} s (a critical chain of "
                                   f"{len(out['critical_chain'])} moves); step by step {out['step_by_step_time']:g} s")
    assert lines[k + 1].endswith(f": {out['gain']:.3g}x") and out["gain"] > 1
    rows = lines[k + 4:]
    assert len(rows) == out["num_moves"] and sum(r.endswith(" *") for r in rows) == len(out["critical_chain"])


BAD = [
    (["--durations", "linear:2..0"], "0 s is out of range"),
    (["--durations", "linear:2..x"], "'x' is not a number of seconds"),
    (["--durations", ""], "empty"),
    (["--durations", "links:1,2"], "2 numbers for an arm of 9 links"),
    (["--durations", "element:a=1"], "named by element"),
    (["--durations", "kind:corner=1"], "needs both"),
    (["--durations", "1e400"], "out of range"),
    (["--durations", "x" * 200_000], "MAX_DURATIONS_CHARS"),
    (["--durations", "links:" + ",".join(["1"] * 10_001)], "MAX_DURATION_ENTRIES"),
    (["--durations", "2", "--move-duration", "1"], "replaces --move-duration"),
    (["--durations", "2", "--durations-file", "d.json"], "not allowed with"),
    (["--durations-file", "/dev/zero"], "MAX_INPUT_BYTES"),
    (["--durations-file", "/nonexistent/d.json"], "durations file"),
]


@pytest.mark.parametrize("extra,why", BAD, ids=[w for _, w in BAD])
def test_each_mistake_is_one_error_line(runner, tmp_path, extra, why):
    run = runner.run([*TIMED, *extra, "--render", str(tmp_path / "chart.png")])
    assert run.status == 2 and contract_violation(run) is None, (run.stderr, run.argv[-5:])
    assert why in run.stderr and run.stdout == "" and not list(tmp_path.iterdir())


@pytest.mark.parametrize("metric", ["moves", "steps", "euclidean"])
def test_another_metric_is_refused_with_the_reason(runner, metric):
    run = runner.run([*STRIP, "--metric", metric, "--durations", SPEC])
    assert run.status == 2 and contract_violation(run) is None
    assert f"they go with the metric time, not {metric}" in run.stderr


def test_the_gantt_chart_is_a_picture_of_times(runner, tmp_path):
    chart = tmp_path / "chart.png"
    assert ok(runner, [*TIMED, "--durations", SPEC, "--render", str(chart), "--json"]).startswith("{")
    assert chart.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and chart.stat().st_size > 10_000
    svg = tmp_path / "chart.svg"
    ok(runner, [*TIMED, "--durations", SPEC, "--render", str(svg)])
    assert "least time" in svg.read_text()  # the chart's header, not a plan's panels
    for extra, why in ((["--render", str(tmp_path / "a.gif")], "Gantt chart"),
                       (["--render", str(tmp_path / "p.png"), "--view", "pyramid"], "not the pyramid view")):
        run = runner.run([*TIMED, "--durations", SPEC, *extra])
        assert run.status == 2 and why in run.stderr and contract_violation(run) is None
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chart.png", "chart.svg"]


def test_the_chart_goes_through_the_safe_output_path(runner, tmp_path):
    argv = [*TIMED, "--durations", SPEC, "--render"]
    existing = tmp_path / "existing.png"
    existing.write_text("mine")
    target = tmp_path / "target.png"
    target.write_text("someone else's")
    link = tmp_path / "link.png"
    link.symlink_to(target)
    dangling = tmp_path / "dangling.png"
    dangling.symlink_to(tmp_path / "nowhere.png")
    for path in (existing, link, dangling, tmp_path / "no" / "chart.png"):
        run = runner.run([*argv, str(path)])
        assert run.status == 2 and contract_violation(run) is None and run.stdout == "", run.stderr
    assert existing.read_text() == "mine" and target.read_text() == "someone else's"
    ok(runner, [*argv, str(link), "--force"])  # replaces the link itself, not the file it points to
    assert not link.is_symlink() and link.stat().st_size > 1000 and target.read_text() == "someone else's"
    ok(runner, [*argv, str(existing), "--force"])
    assert existing.stat().st_size > 1000
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".")]  # no hidden file left behind
