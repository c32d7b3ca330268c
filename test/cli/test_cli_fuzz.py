"""A seeded fuzz of every subcommand: exit 0 with a verified answer, or one error line.

:data:`CASES` argument sets (seed :data:`SEED`, or ``CLI_FUZZ_SEED`` from the
environment) mix valid options with hostile ones: wrong types, huge and non-finite
numbers, numbers of thousands of digits, absurd sizes, malformed and hostile files
(deep nesting, YAML aliases, UTF-16, /dev/zero, directories, paths with newlines),
existing output files and symlinks, damaged bags.  Each runs in a child forked from this
process with limits on memory, CPU and wall time (``forked_cli``).  Every run must exit
0 or exit 2 with exactly one ``error:`` line and no traceback; every exit-0 plan and
shortened path is replayed move by move on the independent geometric model of
``test/oracles/reference.py`` (legal moves, cubes, optimal length by breadth-first
search), complexes are compared with it and geodesics checked against bounds.  Plans
with ``--durations`` (or ``--durations-file``) are checked against the test's own
rule: every move's seconds, the step-by-step time, the critical chain, the schedule
replayed with partial moves (``test/oracles/timing.py``) and, for small plans, its
length against an exhaustive search over event orders; a duration model the test
knows to be wrong for the arm must be refused.

``demo`` and ``bag record``/``replay`` are only given arguments that fail before ROS
starts (a real session is tested in ``test/ros``).
"""
from __future__ import annotations

import itertools
import json
import math
import os
import random
import shutil
from functools import cache
from pathlib import Path

import networkx as nx
import pytest
from bag_support import STORAGES, write_bag
from forked_cli import ForkedCLI, contract_violation, scratch
from oracles.reference import GeometricArm
from oracles.timing import arm_seconds, event_search, replay_arm

from robot_pip_planner.models.base import Move

SEED = int(os.environ.get("CLI_FUZZ_SEED", "20261216"))
CASES = 1200
HUGE = "9" * 5000

# ----------------------------------------------------------------------- the model
@cache
def model(arm: str, links: int, width: int) -> GeometricArm:
    return GeometricArm(links, links if arm == "quadrant" else width, "EN" if arm == "quadrant" else "ENS")


@cache
def graphs(arm: str, links: int, width: int) -> tuple[nx.Graph, nx.Graph]:
    m = model(arm, links, width)
    return m.move_graph(), m.step_graph()


def replay_steps(m: GeometricArm, word: str, steps: list) -> list[str]:
    """The states after each step; every move must be a legal single move of the model
    and every step a cube."""
    states = [word]
    for k, step in enumerate(steps, 1):
        singles = set(m.single_moves(word))
        moves = []
        for mv in step:
            links = frozenset(mv["links"])
            assert all(word[i - 1] == c for i, c in zip(sorted(links), mv["from"], strict=True)), (k, mv, word)
            new = list(word)
            for i, c in zip(sorted(links), mv["to"], strict=True):
                new[i - 1] = c
            new = "".join(new)
            assert (links, new) in singles, f"step {k}: {mv} is not a move of {word}"
            moves.append((links, new))
        after = m.apply_set(word, moves)
        assert after is not None, f"step {k}: {step} is not a cube at {word}"
        word = after
        states.append(word)
    return states


def check_plan(opts: dict, out: dict) -> None:
    m = model(opts["arm"], opts["links"], opts["width"])
    assert m.legal(out["start"]) and m.legal(out["goal"])
    states = replay_steps(m, out["start"], out["steps"])
    assert states[-1] == out["goal"]
    if "states" in out:
        assert out["states"] == states
    moves, steps = graphs(opts["arm"], opts["links"], opts["width"])
    assert out["num_moves"] == sum(map(len, out["steps"])) == nx.shortest_path_length(moves, states[0], states[-1])
    if out["metric"] == "moves":
        assert all(len(s) == 1 for s in out["steps"])
    else:
        assert len(out["steps"]) == nx.shortest_path_length(steps, states[0], states[-1])
    assert math.isfinite(out["duration"]) and out["duration"] >= 0


#: (seconds of each link, corner factor, flip factor): the test's own duration rule.
Rule = tuple[list[float], float, float]
#: Plans of at most this many moves with durations are checked against the exhaustive search.
SEARCHED_MOVES = 6


def check_schedule(opts: dict, out: dict) -> None:
    """``out``'s schedule against the rule ``opts["durations"]`` (a :data:`Rule`)."""
    link_seconds, corner, flip = opts["durations"]
    m = model(opts["arm"], opts["links"], opts["width"])
    sched = out["schedule"]

    def seconds(links) -> float:
        return arm_seconds(tuple(links), link_seconds, corner, flip)

    def key(mv: dict) -> str:
        return json.dumps({k: mv[k] for k in ("links", "from", "to")})

    assert sorted(map(key, sched)) == sorted(key(mv) for step in out["steps"] for mv in step)
    for mv in sched:
        assert mv["end"] - mv["start"] == pytest.approx(seconds(mv["links"]), rel=1e-9), mv
    least = max((mv["end"] for mv in sched), default=0.0)
    assert out["least_time"] == out["duration"] == least
    by_steps = math.fsum(max(seconds(mv["links"]) for mv in step) for step in out["steps"])
    assert out["step_by_step_time"] == pytest.approx(by_steps, rel=1e-9) and least <= out["step_by_step_time"] + 1e-9
    chain = [sched[i] for i in out["critical_chain"]]
    assert not chain or (chain[0]["start"] == 0 and chain[-1]["end"] == least)
    assert all(a["end"] == b["start"] for a, b in itertools.pairwise(chain))
    items = [(Move(tuple(mv["links"]), mv["from"], mv["to"]), mv["start"], mv["end"]) for mv in sched]
    replay_arm(m, out["start"], out["goal"], items, full_cubes=False)
    if 0 < len(sched) <= SEARCHED_MOVES:
        best = event_search(m, out["start"], out["goal"], seconds, monotone=True, bound=least * (1 + 1e-9))
        assert best == pytest.approx(least, rel=1e-9), (best, least)


def check_text_plan(opts: dict, text: str) -> None:
    m = model(opts["arm"], opts["links"], opts["width"])
    _moves, steps = graphs(opts["arm"], opts["links"], opts["width"])
    rows = [line.split()[1] for line in text.splitlines()
            if line[:4].strip().isdigit() and len(line.split()) > 1 and m.legal(line.split()[1])]
    assert rows, text[:200]
    for a, b in itertools.pairwise(rows):
        assert steps.has_edge(a, b), (a, b)


# ----------------------------------------------------------------------- the files
class Files:
    """Input files, good and hostile, made once per run."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        w = self.write
        self.hostile = {
            "deep json": w("deep.json", "[" * 50_000 + "]" * 50_000),
            "huge number": w("huge.json", '{"elements": [' + HUGE + "]}"),
            "1e400": w("e400.json", '[{"links": [1e400], "from": "E", "to": "N"}]'),
            "NaN": w("nan.json", '[{"links": [NaN], "from": "E", "to": "N"}]'),
            "utf16": self.write_bytes("u16.json", "[]".encode("utf-16")),
            "latin1": self.write_bytes("latin.json", b'["\xe9"]'),
            "not json": w("junk.json", "{[oops"),
            "empty": w("empty.json", ""),
            "dev zero": "/dev/zero",
            "directory": str(folder),
            "missing": str(folder / "missing.json"),
            "newline": str(folder / "a\nb.json"),
            "nul": "a\0b",
            "deep yaml": w("deep.yaml", "a: " + "[" * 50_000 + "]" * 50_000),
            "alias bomb": w("bomb.yaml", "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
                f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefg", "bcdefgh", strict=True))),
            "huge grid": w("grid.yaml", "name: g\nlabels: [0, 1]\nvertices: {grid: [[1, 1000000000]]}\n"
                                        "home: {default: 0}\ngenerators: []\n"),
            "huge yaml int": w("bigint.yaml", f"name: g\nlabels: [0, {HUGE}]\nvertices: [a]\nhome: [0]\n"
                                              "generators: []\n"),
            "long name": w("longname.yaml", f"name: {'n' * 100_000}\nlabels: [0, 1]\nvertices: [a]\n"
                                            "home: [0]\ngenerators: [{name: g, cells: [a], from: [0], to: [1]}]\n"),
            "yaml list": w("list.yaml", "[1, 2, 3]\n"),
        }
        self.system = w("hop.yaml", "name: hopping particles on 3 slots\nlabels: [0, 1]\nvertices: {grid: [[1, 3]]}\n"
                                    "home: [0, 0, 0]\ngenerators:\n"
                                    "  - {name: hop, cells: [[0], [1]], from: [1, 0], to: [0, 1]}\n"
                                    "  - {name: enter, cells: [[3]], from: [0], to: [1], at: [[0]]}\n")
        self.existing = w("existing.png", "not a picture")
        self.target = w("target.png", "someone else's file")
        self.link = str(folder / "link.png")
        os.symlink(self.target, self.link)
        self.dangling = str(folder / "dangling.png")
        os.symlink(folder / "nowhere.png", self.dangling)
        self.count = 0

    def write(self, name: str, text: str) -> str:
        return self.write_bytes(name, text.encode())

    def write_bytes(self, name: str, data: bytes) -> str:
        path = self.folder / name
        path.write_bytes(data)
        return str(path)

    def fresh(self, suffix: str) -> str:
        self.count += 1
        return str(self.folder / f"out{self.count}{suffix}")


# ------------------------------------------------------------------- the arguments
def _number(r: random.Random, good: list[str]) -> str:
    return r.choice(good) if r.random() < 0.85 else r.choice(
        ["0", "-1", "-0", "1e308", "inf", "nan", "-inf", "1e-320", HUGE, "1e400", "x", "", "1_0", "0x10"])


def arm_options(r: random.Random, *, systems: bool) -> tuple[list[str], dict | None]:
    """``--arm ...`` options and, when they name a valid small arm, its description."""
    if r.random() < 0.8:
        arm = r.choice(["quadrant", "strip", "tunnel"])
        links = r.randint(1, 7 if arm != "strip" else 9)
        width = r.randint(1, 3) if arm == "tunnel" else (links if arm == "quadrant" else 1)
        argv = ["--arm", arm, "--links", str(links)] + (["--width", str(width)] if arm == "tunnel" else [])
        return argv, {"arm": arm, "links": links, "width": width}
    choices = [["--arm", r.choice(["", "bogus", "QUADRANT", "snake " * 3])],
               ["--links", r.choice(["0", "-1", "2001", "99999999999999999999", HUGE, "1e3", "x", ""])],
               ["--arm", "tunnel", "--width", r.choice(["0", "65", "-1", HUGE, "1000000"])],
               ["--arm", "quadrant", "--links", "2000"], ["--arm", "tunnel", "--links", "36", "--width", "3"]]
    if systems:
        choices += [["--arm", "snake", "--links", r.choice(["1", "3", "1000000"]), "--columns",
                     r.choice(["1", "3", "1000000", "0"]), "--width", r.choice(["1", "2", "1000"])]]
    return r.choice(choices), None


def state(r: random.Random, opts: dict | None) -> str:
    if opts is not None and r.random() < 0.75:
        word = r.choice(model(opts["arm"], opts["links"], opts["width"]).states())
        if r.random() < 0.3:
            return "{" + ",".join(str(i + 1) for i, d in enumerate(word) if d != "E") + "}"
        return word if r.random() < 0.8 else word.lower()
    return r.choice(["home", "", " ", "{,}", "{1,4", "1,4}", "{1,1}", "{4,1}", "{" + HUGE + "}", HUGE,
                     "N" * 100_000, "{default: 0}", "É", "\n", "NNNNNNNNNNNNNNNNNNNNNNN", "{-1}", "{0}"])


#: Seconds the rules are made of (sums of a few stay exact enough to compare).
SECONDS = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0]
#: Duration models refused for every arm.
BAD_DURATIONS = ["linear:2..0", "kind:corner=1", "element:a=1", "generator:hop=1", "", "  ", "nan", "inf", "-1",
                 "0", "1e400", HUGE, "x" * 100_001, "1,2", "links:1,,2", "kind:corner=1,flip=1,corner=2", "*", "2*",
                 "element:a=1*2", "linear:1..2..3", "1e-7", "links:" + ",".join(["1"] * 10_001), "1_0", "0x10"]


def durations_rule(r: random.Random, n: int) -> tuple[str, object, Rule]:
    """A valid duration model for an arm of ``n`` links: its text, its JSON and the rule.
    At most one per-link term (the package takes each term's slower link of a corner)."""
    link_seconds, corner, flip = [1.0] * n, 1.0, 1.0
    terms, data = [], {}
    if r.random() < 0.4:
        x = r.choice(SECONDS)
        corner, flip = corner * x, flip * x
        terms.append(format(x, "g"))
        data["seconds"] = x
    form = r.choice(["links", "linear", None])
    if form == "links":
        link_seconds = [r.choice(SECONDS) for _ in range(n)]
        terms.append("links:" + ",".join(format(x, "g") for x in link_seconds))
        data["links"] = link_seconds
    elif form == "linear":
        base, tip = r.choice(SECONDS), r.choice(SECONDS)
        link_seconds = [base + (tip - base) * i / (n - 1) for i in range(n)] if n > 1 else [base]
        terms.append(f"linear:{base:g}..{tip:g}")
        data["linear"] = [base, tip]
    if r.random() < 0.5 or not terms:
        c, fl = r.choice(SECONDS), r.choice(SECONDS)
        corner, flip = corner * c, flip * fl
        terms.append(f"kind:flip={fl:g},corner={c:g}" if r.random() < 0.3 else f"kind:corner={c:g},flip={fl:g}")
        data["kind"] = {"corner": c, "flip": fl}
    r.shuffle(terms)
    return "*".join(terms), data, (link_seconds, corner, flip)


def durations_options(r: random.Random, f: Files, links: int) -> tuple[list[str], Rule | None]:
    """``--durations`` or ``--durations-file`` and the rule (``None``: to be refused)."""
    if r.random() < 0.3:
        bad = r.choice(BAD_DURATIONS + [f"links:{','.join(['1'] * (links + 1))}"])
        if r.random() < 0.3:
            return ["--durations-file", r.choice([*f.hostile.values(), f.write(f"bad{r.random()}.json", json.dumps(bad))])], None
        return ["--durations", bad], None
    text, data, rule = durations_rule(r, links)
    kind = r.random()
    if kind < 0.7:
        return ["--durations", text], rule
    if kind < 0.85:
        return ["--durations-file", f.write(f"d{r.random()}.json", json.dumps(data if r.random() < 0.7 else text))], rule
    yaml = "".join(f"{k}: {json.dumps(v)}\n" for k, v in data.items())  # JSON values are YAML flow values
    return ["--durations-file", f.write(f"d{r.random()}.yaml", yaml)], rule


def plan_case(r: random.Random, f: Files) -> tuple[list[str], dict | None]:
    argv, opts = arm_options(r, systems=r.random() < 0.1)
    if r.random() < 0.05:
        argv, opts = ["--system", r.choice([f.system, "hexagonal_robot"] + list(f.hostile.values()))], None
    argv = ["plan", *argv, "--start", state(r, opts), "--goal", state(r, opts)]
    metric = r.choice(["steps", "moves", "time", "euclidean", "steps", "bogus"])
    if r.random() < 0.35:  # the moves' own durations
        timing, rule = durations_options(r, f, opts["links"] if opts else 9)
        metric = "time" if r.random() < 0.85 else metric
        argv += ["--metric", metric, *timing]
        refused = rule is None or metric != "time" or r.random() < 0.05
        if refused and rule is not None and metric == "time":
            argv += ["--move-duration", "1"]
        if opts is not None:
            opts = {**opts, "durations": None if refused else rule}
    else:
        argv += ["--metric", metric, "--move-duration", _number(r, ["1", "0.5", "2.25"])]
    if r.random() < 0.7:
        argv.append("--json")
    if r.random() < 0.2:
        argv.append("--no-states")
    if r.random() < 0.03:
        argv += _render(r, f)
    return argv, opts


def _render(r: random.Random, f: Files) -> list[str]:
    target = r.choice([f.fresh(".png"), f.fresh(".svg"), f.existing, f.link, f.dangling, f.fresh(".txt"),
                       str(f.folder / "no" / "such.png"), str(f.folder), f.fresh(".png") + "\n"])
    return ["--render", target] + (["--force"] if r.random() < 0.3 else [])


def pip_case(r: random.Random, f: Files) -> list[str]:
    argv, opts = arm_options(r, systems=r.random() < 0.1)
    if r.random() < 0.05:
        argv, opts = ["--system", r.choice([f.system, "hexagonal_robot"] + list(f.hostile.values()))], None
    argv = ["pip", *argv]
    if r.random() < 0.7:
        argv += ["--root", state(r, opts)]
    argv += r.choice([[], ["--json"], ["--dot"], ["--json", "--dot"]])
    if r.random() < 0.1:
        argv += ["--goal", state(r, opts)]
    if r.random() < 0.02:
        argv += _render(r, f)
    return argv


def complex_case(r: random.Random, f: Files) -> list[str]:
    if r.random() < 0.3:
        argv = ["--system", r.choice([f.system, "hexagonal_robot"] + list(f.hostile.values()))]
    else:
        argv, opts = arm_options(r, systems=True)
        if opts is not None and opts["links"] > 6:
            argv[argv.index("--links") + 1] = "6"
    argv = ["complex", *argv]
    if r.random() < 0.3:
        argv += ["--max-states", _number(r, ["100", "5", "300000"])]
    return argv + (["--json"] if r.random() < 0.6 else [])


def geodesic_case(r: random.Random, f: Files) -> tuple[list[str], int | None]:
    if r.random() < 0.4:
        return ["geodesic", "--poset", r.choice(list(f.hostile.values()))], None
    n = r.randint(0, 12)
    names = [f"e{i}" for i in range(n)]
    covers = [[names[a], names[b]] for a in range(n) for b in range(a + 1, n) if r.random() < 0.25]
    data: object = {"elements": names, "covers": covers}
    if r.random() < 0.2:  # damage it
        data = r.choice([{"elements": names + [names[0]] if names else [1]}, {"elements": [[]]},
                         {"elements": names, "covers": [["e0"]]}, {"elements": names, "extra": 1},
                         {"elements": names, "covers": [[names[-1], names[0]]] + covers} if n > 1 else [],
                         {"elements": [f"e{i}" for i in range(1001)]}, {"elements": "abc"}])
    return ["geodesic", "--poset", f.write(f"poset{r.random()}.json", json.dumps(data))] + (
        ["--json"] if r.random() < 0.7 else []), (n if isinstance(data, dict) and data.get("covers") is covers else None)


def shorten_case(r: random.Random, f: Files) -> tuple[list[str], bytes, dict | None, list | None]:
    argv, opts = arm_options(r, systems=False)
    if opts is None or r.random() < 0.15:
        return ["shorten", *argv, "--moves", r.choice(list(f.hostile.values()))], b"", None, None
    m = model(opts["arm"], opts["links"], opts["width"])
    word = r.choice(m.states())
    start, steps = word, []
    for _ in range(r.randint(0, 25)):
        links, new = r.choice(m.single_moves(word))
        idx = sorted(links)
        steps.append([{"links": idx, "from": "".join(word[i - 1] for i in idx),
                       "to": "".join(new[i - 1] for i in idx)}])
        word = new
    data: object = steps if r.random() < 0.5 else {"start": start, "steps": steps}
    if r.random() < 0.2 and steps:  # numbers that are not links
        steps[0][0]["links"] = r.choice([[9.5], "99", [True], [10**30], [], [-1], [0], [1, 3], None])
        opts = None
    text = json.dumps(data).encode()
    argv = ["shorten", *argv, "--start", start] + (["--json"] if r.random() < 0.7 else [])
    if r.random() < 0.3:
        return argv + ["--moves", "-"], text, opts, steps
    return argv + ["--moves", f.write(f"moves{r.random()}.json", text.decode())], b"", opts, steps


def demo_case(r: random.Random, f: Files) -> list[str]:
    """Arguments of ``demo`` with at least one that must be refused before ROS starts."""
    argv, _opts = arm_options(r, systems=False)
    bad = r.choice([["--goal", r.choice(["{,}", HUGE, "bogus", "{" + HUGE + "}"])], ["--metric", "bogus"],
                    ["--move-duration", r.choice(["0", "-1", "nan"])], ["--time-scale", "-1"],
                    ["--picture", r.choice([f.existing, f.link, f.dangling, f.fresh(".txt"),
                                            str(f.folder / "no" / "x.png")])],
                    ["--arm", "bogus"], ["--links", "0"]])
    return ["demo", *argv, *bad]


class Bags:
    """A good bag per storage and damaged copies of it."""

    def __init__(self, folder: Path, r: random.Random) -> None:
        self.damaged: list[Path] = []
        good = {s: folder / f"good_{s}" for s in STORAGES}
        for s, path in good.items():
            write_bag(path, s)
        for k in range(24):
            s = STORAGES[k % 2]
            path = folder / f"bag{k}_{s}"
            shutil.copytree(good[s], path)
            _damage(r, path, good[STORAGES[1 - k % 2]])
            self.damaged.append(path)
        self.good = list(good.values())
        self.other = [folder / "missing_bag", Path(folder / "not_a_bag.txt")]
        self.other[1].write_text("hello")


def _storage(path: Path) -> Path:
    return next(p for p in path.iterdir() if p.name != "metadata.yaml")


def _damage(r: random.Random, path: Path, other: Path) -> None:
    meta = path / "metadata.yaml"
    kind = r.choice(["truncate", "flip", "metadata", "swap", "metadata", "flip"])
    if kind == "truncate":
        f = _storage(path)
        os.truncate(f, r.randrange(f.stat().st_size))
    elif kind == "flip":
        f = _storage(path)
        data = bytearray(f.read_bytes())
        for _ in range(r.randint(1, 8)):
            data[r.randrange(len(data))] ^= 1 << r.randrange(8)
        f.write_bytes(bytes(data))
    elif kind == "swap":
        f = _storage(path)
        f.write_bytes(_storage(other).read_bytes())
    else:
        text = meta.read_text()
        edits = [("message_count: 3", "message_count: 99999999999999999999"),
                 ("nanoseconds: 500000000", "nanoseconds: 99999999999999999999999999"),
                 ("nanoseconds_since_epoch: 1700000000000000000", "nanoseconds_since_epoch: -1" + "0" * 30),
                 ("version: 9", "version: 99"), ("storage_identifier: mcap", "storage_identifier: sqlite3"),
                 ("storage_identifier: sqlite3", "storage_identifier: mcap"),
                 ("cdr", "xml"), ("type: robot_pip_planner_interfaces/msg/ArmState", "type: nope/msg/Nope"),
                 ("rosbag2_bagfile_information:", "rosbag2_bagfile_information: &a\n  x: [*a]\n  y:"),
                 ("message_count: 6", f"message_count: {HUGE}")]
        old, new = r.choice(edits)
        meta.write_text(text.replace(old, new))


def bag_case(r: random.Random, bags: Bags) -> tuple[list[str], bool]:
    """A ``bag`` argument set; the flag says whether it may start ROS (then it is skipped)."""
    sub = r.choice(["info", "info", "replay", "record"])
    pool = bags.damaged + bags.other + bags.good
    if sub == "info":
        return ["bag", "info", str(r.choice(pool))] + (["--json"] if r.random() < 0.5 else []), False
    if sub == "record":
        return ["bag", "record", str(r.choice(pool)), "--duration", r.choice(["0", "-1", "1e300", "nan"])], False
    bag = r.choice(pool)
    rate = r.choice(["1e-300", "0", "-1", "inf", "nan", "1e9"]) if r.random() < 0.5 else "1"
    from robot_pip_planner.errors import InvalidInputError
    from robot_pip_planner.rosbag.session import load_session

    safe = rate != "1"
    if not safe:
        try:
            load_session(bag)
        except InvalidInputError:
            safe = True  # refused before ROS
    return ["bag", "replay", str(bag), "--rate", rate], not safe


# ------------------------------------------------------------------------ the test
def _verify(kind: str, extra, run) -> None:
    if run.status != 0:
        return
    if kind == "plan" and extra is not None:
        assert extra.get("durations", ()) is not None, "a duration model that must be refused was accepted"
        if "--json" in run.argv:
            check_plan(extra, json.loads(run.stdout))
            if "durations" in extra:
                check_schedule(extra, json.loads(run.stdout))
        elif "--no-states" not in run.argv:
            check_text_plan(extra, run.stdout)
    elif kind == "shorten" and extra is not None and "--json" in run.argv:
        opts, steps = extra
        out = json.loads(run.stdout)
        m = model(opts["arm"], opts["links"], opts["width"])
        end = replay_steps(m, out["start"], steps)[-1]
        assert replay_steps(m, out["start"], out["steps"])[-1] == end == out["states"][-1]
        assert out["num_moves"] <= sum(map(len, steps))
    elif kind == "geodesic" and extra is not None and "--json" in run.argv:
        out = json.loads(run.stdout)
        n = extra
        assert math.sqrt(n) - 1e-9 <= out["length"] <= n + 1e-9 and out["certified_gap"] <= 1e-6 * max(1, n)
    elif kind == "complex" and "--json" in run.argv and run.argv[2] in ("quadrant", "strip", "tunnel"):
        out = json.loads(run.stdout)
        m = model(out["arm"], out["links"], out["width"] if out["arm"] != "quadrant" else out["links"])
        assert out["states"] == len(m.states()) and out["f_vector"] == m.f_vector() and out["cat0"]


def _cases(r: random.Random, f: Files, bags: Bags):
    makers = ["plan"] * 5 + ["pip"] * 2 + ["complex"] * 2 + ["geodesic", "shorten", "shorten", "demo", "bag"]
    while True:
        kind = r.choice(makers)
        stdin, extra = b"", None
        if kind == "plan":
            argv, extra = plan_case(r, f)
        elif kind == "pip":
            argv = pip_case(r, f)
        elif kind == "complex":
            argv = complex_case(r, f)
        elif kind == "geodesic":
            argv, extra = geodesic_case(r, f)
        elif kind == "shorten":
            argv, stdin, opts, steps = shorten_case(r, f)
            extra = None if opts is None else (opts, steps)
        elif kind == "demo":
            argv = demo_case(r, f)
        else:
            argv, ros = bag_case(r, bags)
            if ros:
                continue
        yield kind, argv, stdin, extra


@pytest.fixture(scope="module")
def runner(tmp_path_factory):
    import robot_pip_planner.cli as cli  # everything loaded once, before the forks
    import robot_pip_planner.draw.render
    import robot_pip_planner.planning.geodesic  # noqa: F401

    for name in cli.SUBCOMMANDS:
        __import__(f"robot_pip_planner.cli.cmd_{name}")
    return ForkedCLI(scratch("cli_fuzz_"))


def test_fuzz_every_subcommand(runner, tmp_path):
    r = random.Random(SEED)
    files, bags = Files(tmp_path), Bags(tmp_path, r)
    failures, kinds = [], {}
    for i, (kind, argv, stdin, extra) in zip(range(CASES), _cases(r, files, bags), strict=False):  # _cases is endless
        run = runner.run(argv, stdin=stdin, cwd=tmp_path)
        kinds[kind] = kinds.get(kind, 0) + 1
        why = contract_violation(run)
        if why is None:
            try:
                _verify(kind, extra, run)
            except AssertionError as exc:
                why = f"wrong answer: {exc}"
        if why is not None:
            failures.append(f"case {i} {[a[:80] for a in argv]}: {why}")
    assert set(kinds) == {"plan", "pip", "complex", "geodesic", "shorten", "demo", "bag"}
    assert not failures, f"{len(failures)} of {CASES} cases (seed {SEED}) break the contract:\n" + "\n".join(failures[:40])
    # nothing was left behind by the commands that write
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], list(tmp_path.iterdir())
    assert Path(files.target).read_text() == "someone else's file"
