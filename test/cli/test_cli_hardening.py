"""Regression cases of the CLI hardening: one or more fixed cases per failure class.

Each runs in a forked child with memory, CPU and time limits (``forked_cli``) and must
exit 2 with exactly one ``error:`` line naming what is wrong (or exit 0 where the input
is fine), never with a traceback, a kill or a runaway.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from bag_support import STORAGES, write_bag
from forked_cli import ForkedCLI, contract_violation, scratch

from robot_pip_planner.cli.cmd_geodesic import MAX_POSET_ELEMENTS

HUGE = "9" * 5000


@pytest.fixture(scope="module")
def cli():
    import robot_pip_planner.cli as c

    c.build_parser()
    runner = ForkedCLI(scratch("cli_hardening_"))

    def run(*argv: str, stdin: bytes = b"", cwd: Path | None = None, status: int = 2, says: str = ""):
        done = runner.run(list(argv), stdin=stdin, cwd=cwd)
        why = contract_violation(done)
        assert why is None, why
        assert done.status == status, (done.status, done.stderr)
        assert says in done.stderr, done.stderr
        return done
    return run


def _file(tmp_path: Path, name: str, text: str | bytes) -> str:
    p = tmp_path / name
    p.write_bytes(text.encode() if isinstance(text, str) else text)
    return str(p)


# 1. integers of thousands of digits
def test_huge_integers_in_json(cli, tmp_path):
    cli("geodesic", "--poset", _file(tmp_path, "p.json", '{"elements": [' + HUGE + "]}"),
        says="MAX_NUMBER_DIGITS")
    cli("shorten", "--moves", _file(tmp_path, "m.json", '[{"links": [' + HUGE + '], "from": "E", "to": "N"}]'),
        says="MAX_NUMBER_DIGITS")


# 2. integers only
@pytest.mark.parametrize("links", ["[1e400]", "[9.5]", '"99"', "[true]", "[NaN]"])
def test_moves_take_integer_links_only(cli, tmp_path, links):
    cli("shorten", "--links", "9", "--moves", _file(tmp_path, "m.json", f'[{{"links": {links}, "from": "E", "to": "N"}}]'),
        says="error: moves file")


# 3. nesting
def test_deep_nesting_is_refused_before_parsing(cli, tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    cli("geodesic", "--poset", _file(tmp_path, "p.json", deep), says="MAX_NESTING")
    cli("shorten", "--moves", "-", stdin=deep.encode(), says="MAX_NESTING")
    cli("complex", "--system", _file(tmp_path, "s.yaml", "a: " + deep), says="nest")


# 4. encodings
def test_non_utf8_files(cli, tmp_path):
    cli("complex", "--system", _file(tmp_path, "s.yaml", "name: x".encode("utf-16")), says="UTF-16")
    cli("geodesic", "--poset", _file(tmp_path, "p.json", b'{"elements": ["\xe9"]}'), says="not UTF-8")


# 7. non-finite results
def test_infinite_duration_is_refused(cli):
    cli("plan", "--goal", "{1}", "--move-duration", "1e308", "--json", says="out of range")


# 8. absurd bag metadata
@pytest.mark.parametrize("storage", STORAGES)
def test_bag_info_on_absurd_metadata(cli, tmp_path, storage):
    bag = tmp_path / "bag"
    write_bag(bag, storage)
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text()
                    .replace("nanoseconds: 500000000", "nanoseconds: 99999999999999999999999999")
                    .replace("message_count: 3", "message_count: 99999999999999999999"))
    done = cli("bag", "info", str(bag), status=0)
    assert "Messages:          6" in done.stdout and "Count: 3" in done.stdout
    assert "the metadata lists 99999999999999999999 messages, the storage holds 3" in done.stdout
    meta.write_text(meta.read_text().replace("nanoseconds_since_epoch: 1700000000000000000",
                                             "nanoseconds_since_epoch: " + "9" * 30))
    cli("bag", "info", str(bag), status=0)
    cli("bag", "info", "--json", str(bag), status=0)


# 9. replay rate
@pytest.mark.parametrize("rate", ["1e-300", "1e300", "0", "nan"])
def test_replay_rate_is_bounded(cli, tmp_path, rate):
    cli("bag", "replay", str(tmp_path), "--rate", rate, says="MIN_RATE")


# 10. memory
def test_memory_bounds(cli, tmp_path):
    chain = {"elements": [f"e{i}" for i in range(MAX_POSET_ELEMENTS + 1)], "covers": []}
    cli("geodesic", "--poset", _file(tmp_path, "chain.json", json.dumps(chain)), says="MAX_POSET_ELEMENTS")
    cli("complex", "--arm", "snake", "--links", "3", "--columns", "1000000", says="MAX_SNAKE_SQUARES")
    grid = "name: g\nlabels: [0, 1]\nvertices: {grid: [[1, 1000000000]]}\nhome: {default: 0}\ngenerators: []\n"
    cli("complex", "--system", _file(tmp_path, "grid.yaml", grid), says="MAX_SYSTEM_VERTICES")
    cli("geodesic", "--poset", "/dev/zero", says="MAX_INPUT_BYTES")
    cli("complex", "--arm", "quadrant", "--links", "2000", says="MAX_STATE_CELLS")


# 11. YAML aliases, and no echo of parsed input
def test_yaml_aliases_are_refused(cli, tmp_path):
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefg", "bcdefgh"))
    done = cli("complex", "--system", _file(tmp_path, "bomb.yaml", bomb), says="aliases")
    assert len(done.stderr) < 300
    cli("plan", "--system", "hexagonal_robot", "--goal", "{default: &a [1], where: *a}", says="aliases")
    for move in ({"links": list(range(1, 100_000)), "from": "E", "to": "N"},
                 {"links": [9], "from": "E" * 100_000, "to": "N"}):
        done = cli("shorten", "--moves", _file(tmp_path, "m.json", json.dumps([move])), says="error: moves file")
        assert len(done.stderr) < 300
    long = "name: " + "n" * 100_000 + "\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\ngenerators: []\n"
    done = cli("complex", "--system", _file(tmp_path, "long.yaml", long), says="MAX_NAME_CHARS")
    assert len(done.stderr) < 300


# 11b. a key given twice (JSON would keep the last one silently, and so would PyYAML)
def test_a_key_given_twice_is_refused(cli, tmp_path):
    cli("geodesic", "--poset", _file(tmp_path, "p.json", '{"elements": ["a"], "elements": ["b"]}'),
        says="the key 'elements' appears twice in one object")
    cli("plan", "--pip", _file(tmp_path, "pip.json", '{"elements": ["a", "b"], "less": [], "less": [["a", "b"]]}'),
        "--goal", "{a}", says="the key 'less' appears twice")
    cli("shorten", "--moves", _file(tmp_path, "m.json", '[{"links": [9], "from": "E", "from": "S", "to": "N"}]'),
        says="the key 'from' appears twice")
    system = "name: x\nlabels: [0, 1]\nvertices: [a]\nhome: [0]\nhome: [1]\ngenerators: []\n"
    cli("complex", "--system", _file(tmp_path, "s.yaml", system), says="the key 'home' appears twice in one mapping (line 5")
    cli("pip", "--pip", _file(tmp_path, "p.yaml", "elements: [a, b]\nless: [[a, b]]\nless: []\n"),
        says="the key 'less' appears twice in one mapping (line 3")
    done = cli("pip", "--pip", _file(tmp_path, "ok.yaml", "elements: [a, b]\nless: [[a, b]]\n"), status=0)
    assert "2 elements" in done.stdout


# 12. runaway work
def test_runaway_work_is_refused_up_front(cli, tmp_path):
    steps = [[{"links": [9], "from": "E", "to": "N"}], [{"links": [9], "from": "N", "to": "E"}]] * 50_000
    cli("shorten", "--moves", _file(tmp_path, "m.json", json.dumps(steps)), says="MAX_SHORTEN_MOVES")
    cli("pip", "--arm", "tunnel", "--links", "36", "--width", "3", says="MAX_DESCRIBED_ELEMENTS")
    cli("pip", "--arm", "tunnel", "--links", "300", "--width", "5", says="MAX_DESCRIBED_ELEMENTS")  # size > sys.maxsize
    cli("plan", "--arm", "quadrant", "--links", "1000", "--goal", "N" * 1000,  # |B| = 500 500
        "--metric", "euclidean", says="MAX_EUCLIDEAN_MOVES")


# 13. a path is a path
def test_a_newline_in_a_path(cli, tmp_path):
    cli("complex", "--system", "name: x\nlabels: [0, 1]", says="cannot contain a newline")
    cli("geodesic", "--poset", str(tmp_path / "a\nb.json"), says="cannot contain a newline")


# 14. output files
def test_pictures_never_overwrite_nor_follow_symlinks(cli, tmp_path):
    target = tmp_path / "target.png"
    target.write_text("someone else's")
    os.symlink(target, tmp_path / "link.png")
    os.symlink(tmp_path / "nowhere.png", tmp_path / "dangling.png")
    for name in ("target.png", "link.png", "dangling.png"):
        cli("plan", "--goal", "{1}", "--render", str(tmp_path / name), says="exists already")
    cli("demo", "--picture", str(tmp_path / "link.png"), says="exists already")
    assert target.read_text() == "someone else's"
    cli("plan", "--goal", "{1}", "--render", str(tmp_path / "link.png"), "--force", status=0)
    assert target.read_text() == "someone else's" and not (tmp_path / "link.png").is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dangling.png", "link.png", "target.png"]


def test_the_demo_refuses_a_system_before_ros_starts(cli):
    for argv in (["--arm", "snake", "--links", "3"], ["--system", "hexagonal_robot"]):
        cli("demo", *argv, "--goal", "home", "--picture", "", says="the demo drives a simulated arm")


def test_a_bag_is_never_written_over_a_dangling_symlink(tmp_path):
    from robot_pip_planner.errors import InvalidInputError
    from robot_pip_planner.rosbag.bagfile import BagWriter

    os.symlink(tmp_path / "nowhere", tmp_path / "bag")
    with pytest.raises(InvalidInputError, match="exists already"):
        BagWriter(tmp_path / "bag")
    writer = BagWriter(tmp_path / "later")
    os.symlink(tmp_path / "nowhere", tmp_path / "later")
    with pytest.raises(InvalidInputError, match="appeared while recording"):
        writer.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag", "later"]
