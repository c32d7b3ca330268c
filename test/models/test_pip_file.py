"""PIP files: random PIPs against a brute force written here from the definitions, plans
from arrays against the element-by-element construction, round trips of the arms' PIPs,
``complex --pip`` against the enumerated X(P), and every axiom violation and bad state
as one error."""
from __future__ import annotations

import itertools
import json
import random
import subprocess
import sys

import numpy as np
import pytest
import yaml
from oracles.search import bfs, reachable

from robot_pip_planner.errors import IllegalMoveError, InvalidInputError, InvalidStateError, PIPAxiomError
from robot_pip_planner.inputs import MAX_INPUT_BYTES
from robot_pip_planner.models import pip_file as pf
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.base import rooted_pip
from robot_pip_planner.planning.course import ListCourse
from robot_pip_planner.planning.planner import METRICS, plan
from robot_pip_planner.poset import generate
from robot_pip_planner.poset.cube_complex import cube_complex
from robot_pip_planner.poset.generate import NAMES_QUOTE_LIMIT
from robot_pip_planner.poset.intervals import normal_cube_path

#: Random PIPs checked on all pairs of their states.
RANDOM_PIPS = 220
#: Only PIPs with at most this many states are drawn (all pairs of states are planned).
MAX_RANDOM_STATES = 20


# ------------------------------------------------------------ brute force
class Brute:
    """A PIP from its definition: the order is the transitive closure of ``less``, a pair
    is inconsistent when it lies above a listed pair; states are the consistent order
    ideals, found by trying every subset."""

    def __init__(self, n: int, less: list[tuple[int, int]], inconsistent: list[tuple[int, int]]) -> None:
        leq = [[i == j for j in range(n)] for i in range(n)]
        for a, b in less:
            leq[a][b] = True
        for k, i, j in itertools.product(range(n), repeat=3):  # Floyd-Warshall, k outermost
            if leq[i][k] and leq[k][j]:
                leq[i][j] = True
        self.n, self.leq = n, leq
        self.bad = {(x, y) for p, q in inconsistent for x in range(n) for y in range(n)
                    if (leq[p][x] and leq[q][y]) or (leq[q][x] and leq[p][y])}
        self.states = [s for s in range(1 << n) if self.is_state(s)]

    def is_state(self, s: int) -> bool:
        members = [x for x in range(self.n) if s >> x & 1]
        down = all(s >> y & 1 for x in members for y in range(self.n) if self.leq[y][x])
        return down and not any((x, y) in self.bad for x in members for y in members)

    def maximal(self, s: int) -> list[int]:
        return [x for x in range(self.n) if s >> x & 1
                and not any(y != x and s >> y & 1 and self.leq[x][y] for y in range(self.n))]

    def toggle_graph(self) -> dict[int, set[int]]:
        states = set(self.states)
        return {s: {s ^ (1 << x) for x in range(self.n) if s ^ (1 << x) in states} for s in self.states}

    def cube_graph(self) -> dict[int, set[int]]:
        """Two states are one step apart when they are vertices of one cube C(I, M):
        ``I`` a consistent ideal, ``M`` a set of its maximal elements, vertices ``I - S``."""
        graph: dict[int, set[int]] = {s: set() for s in self.states}
        for top in self.states:
            for k in range(len(self.maximal(top)) + 1):
                for m in itertools.combinations(self.maximal(top), k):
                    verts = [top & ~sum(1 << x for x in sub) for r in range(k + 1)
                             for sub in itertools.combinations(m, r)]
                    for u, v in itertools.combinations(verts, 2):
                        graph[u].add(v)
                        graph[v].add(u)
        return graph

    def covers(self) -> set[tuple[int, int]]:
        return {(a, b) for a in range(self.n) for b in range(self.n) if a != b and self.leq[a][b]
                and not any(c not in (a, b) and self.leq[a][c] and self.leq[c][b] for c in range(self.n))}


def random_pip(rng: random.Random) -> tuple[list[str], list[tuple[int, int]], list[tuple[int, int]]]:
    """Random generators of a valid PIP: relations along a random order, inconsistent
    pairs among the pairs with no common upper bound."""
    while True:
        n = rng.randint(1, 12)
        perm = list(range(n))
        rng.shuffle(perm)
        p = rng.uniform(0.15, 0.8)
        less = [(perm[i], perm[j]) for i, j in itertools.combinations(range(n), 2) if rng.random() < p]
        brute = Brute(n, less, [])
        free = [(a, b) for a, b in itertools.combinations(range(n), 2)
                if not any(brute.leq[a][c] and brute.leq[b][c] for c in range(n))]
        pairs = rng.sample(free, min(len(free), rng.randint(0, 4)))
        names = [f"e{i}" if rng.random() < 0.7 else f"(x,{i})" for i in range(n)]
        if len(Brute(n, less, pairs).states) <= MAX_RANDOM_STATES:
            return names, less, pairs


def model_of(names, less, pairs, tmp_path, fmt: str) -> pf.PipModel:
    data = {"elements": names, "less": [[names[a], names[b]] for a, b in less],
            "inconsistent": [[names[a], names[b]] for a, b in pairs]}
    path = tmp_path / f"p.{fmt}"
    path.write_text(json.dumps(data) if fmt == "json" else yaml.safe_dump(data))
    return pf.load_pip_file(path)


def as_mask(model: pf.PipModel, word: str) -> int:
    return sum(1 << model.names.index(x) for x in model.state_json(word))


def as_state(names: list[str], mask: int) -> str:
    return "{" + ",".join(names[i] for i in range(len(names)) if mask >> i & 1) + "}"


def test_random_pips_against_brute_force(tmp_path):
    rng = random.Random(20261216)
    pairs_checked = 0
    for k in range(RANDOM_PIPS):
        names, less, pairs = random_pip(rng)
        model = model_of(names, less, pairs, tmp_path, "yaml" if k % 3 == 0 else "json")
        brute = Brute(len(names), less, pairs)
        got = {(names[a], names[b]) for a, b in model.pip.covers()}
        assert got == {(names[a], names[b]) for a, b in brute.covers()}
        states = {as_mask(model, model.state(ideal)) for ideal in _all_ideals(model)}
        assert states == set(brute.states)
        toggles, cubes = brute.toggle_graph(), brute.cube_graph()
        for a in brute.states:
            moves_dist, steps_dist = bfs(toggles, a), bfs(cubes, a)
            assert {as_mask(model, model.advance(as_state(names, a), [m])) for m in
                    model.moves_at(as_state(names, a))} == toggles[a]
            for b in brute.states:
                p = plan(model, as_state(names, a), as_state(names, b), "steps")
                assert (p.num_moves, p.num_steps) == (moves_dist[b], steps_dist[b])
                masks = [as_mask(model, w) for w in p.states]
                assert masks[0] == a and masks[-1] == b
                assert all(v in cubes[u] for u, v in itertools.pairwise(masks))
                state = p.states[0]
                for step in p.steps:  # each step is legal as simultaneous moves
                    state = model.apply(state, list(step))
                assert state == p.states[-1]
                pairs_checked += 1
                if pairs_checked % 7 == 0:
                    q = plan(model, as_state(names, a), as_state(names, b), "moves")
                    q_masks = [as_mask(model, w) for w in q.states]
                    assert len(q.steps) == moves_dist[b] and all(v in toggles[u] for u, v in itertools.pairwise(q_masks))
    assert pairs_checked > 5000


def _all_ideals(model: pf.PipModel):
    """Every consistent ideal, found by the model's own moves (breadth-first from the root)."""
    seen = reachable(model.home, lambda w: [model.advance(w, [m]) for m in model.moves_at(w)])
    return [model.ideal(w) for w in seen]


# ------------------------------------------------ plans from arrays
#: Random PIPs (of :func:`generate.random_pip`) whose plans are checked per metric.
ARRAY_PIPS = 12
#: Pairs of states planned on each.
ARRAY_PAIRS = 4


def random_walk(model: pf.PipModel, rng: random.Random, steps: int) -> str:
    """The state after ``steps`` random toggles from the root."""
    w = model.home
    for _ in range(steps):
        w = model.advance(w, [rng.choice(model.moves_at(w))])
    return w


def reference_steps(model: pf.PipModel, iv, metric: str) -> list[list[pf.PipMove]]:
    """The plan's steps element by element: the normal cube path of ``B`` (one move a
    step for ``moves``), each element's move undone if it leaves the start's ideal."""
    layers = normal_cube_path(iv)
    if metric == "moves":
        layers = [[x] for layer in layers for x in layer]
    return [[model.describe_element(x).inverse() if x in iv.undo else model.describe_element(x) for x in layer]
            for layer in layers]


def reference_states(start: list[str], steps: list[list[pf.PipMove]]) -> list[str]:
    """The states after each step, from sets of names (the notation written here)."""
    members, out = set(start), []
    for step in [[], *steps]:
        for m in step:
            (members.add if m.to_side == "in" else members.remove)(m.element)
        out.append("{" + ",".join(sorted(members)) + "}")
    return out


def check_plan_from_arrays(model: pf.PipModel, a: str, b: str, metric: str) -> None:
    """The plan equals the reference, step by step and state by state, replays with
    the checked ``apply``, and writes the same JSON as the old element-by-element course."""
    p = plan(model, a, b, metric)
    steps = reference_steps(model, model.interval_between(a, b), metric)
    states = reference_states(model.state_json(a), steps)
    assert [list(step) for step in p.steps] == steps
    assert list(p.states) == states and p.states[-1] == p.goal == model.parse_state(b)
    for k in random.Random(len(states)).sample(range(len(states)), min(len(states), 5)):
        assert p.state(k) == states[k]
    w = a
    for step, after in zip(p.steps, states[1:], strict=True):
        w = model.apply(w, list(step))
        assert w == after
    old = ListCourse(p.start, [m for step in steps for m in step], np.cumsum([0] + [len(s) for s in steps]),
                     model.advance)
    assert list(old.iter_states()) == states and list(old.iter_step_json()) == list(p.course.iter_step_json())
    assert "".join(p.iter_json()) == json.dumps(p.to_json())
    assert p.to_json()["states"] == [sorted(model.state_json(w)) for w in states]


@pytest.mark.parametrize("metric", METRICS)
def test_plans_from_arrays_equal_the_element_by_element_ones(tmp_path, metric):
    rng = random.Random(f"arrays {metric}")
    for k in range(ARRAY_PIPS):
        if k % 2:
            names, less, pairs = random_pip(rng)
            model = model_of(names, less, pairs, tmp_path, "json")
        else:
            n = rng.randint(20, 150)
            pip = generate.random_pip(rng, n, relations=rng.uniform(0.5, 2.0), window=rng.choice([0, 5, 30]),
                                      pairs=rng.randint(0, n // 5))
            model = pf.PipModel(pip, [str(x) for x in pip.names], "random.json")
        for _ in range(ARRAY_PAIRS):
            a, b = (random_walk(model, rng, rng.randrange(2 * model.size + 1)) for _ in range(2))
            check_plan_from_arrays(model, a, b, metric)
        far = model.state(generate.greedy_ideal(model.pip))
        check_plan_from_arrays(model, model.home, far, metric)


def test_a_long_chain_and_a_wide_antichain_plan_from_arrays():
    chain = pf.pip_model_from_data({"elements": [f"c{i:05d}" for i in range(5000)],
                                    "less": [[f"c{i:05d}", f"c{i + 1:05d}"] for i in range(4999)]})
    whole = "{" + ",".join(chain.names) + "}"
    p = plan(chain, "root", whole, "steps")
    assert (p.num_moves, p.num_steps, p.optimal_move_sequences) == (5000, 5000, None)
    for k in (4999, 17, 2500, 0, 5000):
        assert p.state(k) == "{" + ",".join(chain.names[:k]) + "}"
    back = plan(chain, whole, "{c00000}", "moves")
    assert [str(m) for m in back.steps[0]] == ["c04999 in->out"] and back.states[-1] == "{c00000}"
    anti = pf.pip_model_from_data({"elements": [f"a{i}" for i in range(3000)]})
    q = plan(anti, "root", "{" + ",".join(anti.names) + "}", "moves")
    assert q.num_steps == 1 and len(q.steps) == 3000 and [str(m) for m in q.steps[7]] == ["a7 out->in"]
    assert q.states[1500] == "{" + ",".join(sorted(anti.names[:1500])) + "}"


# ------------------------------------------------------------------ complex
def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "robot_pip_planner", *args], capture_output=True, text=True, timeout=120)


def test_complex_counts_x_of_p(tmp_path):
    rng = random.Random(5)
    for k in range(6):
        pip = generate.random_pip(rng, rng.randint(8, 16), relations=rng.uniform(0.5, 1.5), pairs=rng.randint(0, 4))
        path = tmp_path / f"r{k}.json"
        path.write_text(json.dumps(pf.pip_file_data(pip, [str(x) for x in pip.names])))
        r = cli("complex", "--pip", str(path), "--json")
        assert r.returncode == 0, r.stderr
        out, x = json.loads(r.stdout), cube_complex(pip)
        assert (out["states"], tuple(out["f_vector"]), out["euler_characteristic"]) == (len(x.ideals), x.f_vector, 1)
        refused = cli("complex", "--pip", str(path), "--max-states", str(len(x.ideals) - 1))
        assert refused.returncode == 2 and refused.stderr.startswith("error: ") and refused.stderr.count("\n") == 1
        assert f"more than {len(x.ideals) - 1} vertices" in refused.stderr


# ------------------------------------------------------------- round trips
ARMS = [("quadrant", 5, None), ("strip", 7, None), ("tunnel", 5, 2), ("tunnel", 4, 3)]


@pytest.mark.parametrize("name,links,width", ARMS)
@pytest.mark.parametrize("fmt", ["json", "yaml"])
def test_round_trip_of_the_arms_pips(tmp_path, name, links, width, fmt):
    arm = make_arm(name, links, width)
    names = [arm.element_name(i) for i in range(len(arm.pip))]
    data = pf.pip_file_data(arm.pip, names)
    path = tmp_path / f"arm.{fmt}"
    path.write_text(json.dumps(data) if fmt == "json" else yaml.safe_dump(data))
    model = pf.load_pip_file(path)
    assert model.names == names
    assert sorted(model.pip.covers()) == sorted(arm.pip.covers())
    assert sorted(model.pip.minimal_inconsistent_pairs()) == sorted(arm.pip.minimal_inconsistent_pairs())
    again = pf.pip_file_data(model.pip, model.names)
    assert {k: sorted(v) for k, v in again.items()} == {k: sorted(v) for k, v in data.items()}
    rng = random.Random(links)
    for _ in range(30):
        a, b = arm.random_state(rng), arm.random_state(rng)
        pa, pb = (model.state(arm.ideal(w)) for w in (a, b))
        arm_plan, pip_plan = plan(arm, a, b, "steps"), plan(model, pa, pb, "steps")
        assert (arm_plan.num_moves, arm_plan.num_steps) == (pip_plan.num_moves, pip_plan.num_steps)
        assert [model.ideal(w) for w in pip_plan.states] == [arm.ideal(w) for w in arm_plan.states]


def test_any_generating_set_gives_the_same_pip(tmp_path):
    """The whole order and every inconsistent pair (not just covers and minimal pairs),
    on the strip's PIP rerooted at {2,4} (which has inconsistent pairs)."""
    arm = make_arm("strip", 7)
    pip = rooted_pip(arm, arm.parse_state("{2,4}"))
    n = len(pip)
    names = [arm.element_name(i) for i in range(n)]
    brute = Brute(n, pip.covers(), pip.minimal_inconsistent_pairs())
    less = [[names[a], names[b]] for a in range(n) for b in range(n) if a != b and brute.leq[a][b]]
    bad = sorted({tuple(sorted(p)) for p in brute.bad})
    path = tmp_path / "closed.json"
    path.write_text(json.dumps({"elements": names, "less": less, "inconsistent": [[names[a], names[b]] for a, b in bad]}))
    model = pf.load_pip_file(path)
    assert sorted(model.pip.covers()) == sorted(pip.covers())
    assert sorted(model.pip.minimal_inconsistent_pairs()) == sorted(pip.minimal_inconsistent_pairs())
    assert len(bad) > len(pip.minimal_inconsistent_pairs()) > 0


# ---------------------------------------------------------------- errors
def load(tmp_path, data, name="p.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return pf.load_pip_file(path)


@pytest.mark.parametrize("data,words", [
    ({"elements": ["a", "b", "c"], "less": [["a", "b"], ["b", "c"], ["c", "a"]]}, ["cycle", "a", "b", "c"]),
    ({"elements": ["a"], "less": [["a", "a"]]}, ["cycle", "a < a"]),
    ({"elements": ["a", "b", "c"], "less": [["a", "c"], ["b", "c"]], "inconsistent": [["a", "b"]]},
     ["a and b", "common upper bound c"]),
    ({"elements": ["a", "b"], "less": [["a", "b"]], "inconsistent": [["a", "b"]]}, ["a and b", "upper bound b"]),
    ({"elements": ["a"], "inconsistent": [["a", "a"]]}, ["a", "itself"]),
    ({"elements": ["a", "b"], "less": [["a", "zz"]]}, ["unknown element", "zz"]),
    ({"elements": ["a", "b"], "inconsistent": [["q", "b"]]}, ["unknown element", "q"]),
    ({"elements": ["a", "b", "a"]}, ["'a'", "twice"]),
    ({"elements": ["a,b"]}, ["comma"]),
    ({"elements": ["{a}"]}, ["braces"]),
    ({"elements": ["root"]}, ["root"]),
    ({"elements": [" a"]}, ["spaces"]),
    ({"elements": [1]}, ["string"]),
    ({"elements": ["a"], "covers": []}, ["unknown key", "covers"]),
    ({"less": []}, ["elements"]),
    ({"elements": ["a", "b"], "less": [["a"]]}, ["pair"]),
    ([1, 2], ["mapping"]),
])
def test_axiom_violations_are_one_error_naming_the_elements(tmp_path, data, words):
    with pytest.raises(PIPAxiomError) as exc:
        load(tmp_path, data)
    message = str(exc.value)
    assert "\n" not in message and message.startswith("PIP file ")
    assert all(w in message for w in words), message


def test_long_names_are_quoted_short(tmp_path):
    names = ["x" * 90 + str(i) for i in range(3)]
    with pytest.raises(PIPAxiomError) as exc:
        load(tmp_path, {"elements": names, "less": [[names[0], names[1]], [names[1], names[2]], [names[2], names[0]]]})
    names_part = str(exc.value).split("cycle: ")[1]
    assert len(names_part) <= NAMES_QUOTE_LIMIT and names_part.startswith("x" * 50)


def test_limits(tmp_path):
    with pytest.raises(PIPAxiomError, match=f"at most {pf.MAX_FILE_ELEMENTS}"):
        load(tmp_path, {"elements": [f"e{i}" for i in range(pf.MAX_FILE_ELEMENTS + 1)]})
    load(tmp_path, {"elements": [f"e{i}" for i in range(pf.MAX_FILE_ELEMENTS)]})
    with pytest.raises(PIPAxiomError, match=f"longer than {pf.MAX_NAME_CHARS}"):
        load(tmp_path, {"elements": ["x" * (pf.MAX_NAME_CHARS + 1)]})
    big = tmp_path / "big.json"
    big.write_text('{"elements": []}' + " " * MAX_INPUT_BYTES)
    with pytest.raises(InvalidInputError, match=f"larger than MAX_INPUT_BYTES = {MAX_INPUT_BYTES} bytes"):
        pf.load_pip_file(big)


@pytest.mark.parametrize("text,name,words", [
    ("{", "p.json", ["not valid JSON"]),
    ("[" * 100000 + "]" * 100000, "p.json", ["nested deeper than MAX_NESTING"]),
    ("a: &x [1]\nb: *x\n", "p.yaml", ["aliases"]),
    ("elements: [a, b\n", "p.yaml", ["not valid YAML"]),
])
def test_bad_files(tmp_path, text, name, words):
    with pytest.raises(InvalidInputError) as exc:
        load(tmp_path, text, name)
    assert all(w in str(exc.value) for w in words) and "\n" not in str(exc.value)


def test_unreadable_files(tmp_path):
    with pytest.raises(InvalidInputError, match="does not exist"):
        pf.load_pip_file(tmp_path / "missing.json")
    (tmp_path / "u16.json").write_bytes('{"elements": []}'.encode("utf-16"))
    with pytest.raises(InvalidInputError, match="UTF-16"):
        pf.load_pip_file(tmp_path / "u16.json")


EXAMPLE = {"elements": ["a", "b", "c", "(1,2)"], "less": [["a", "b"], ["a", "c"]],
           "inconsistent": [["b", "c"]]}


@pytest.mark.parametrize("text,state", [
    ("", "{}"), ("{}", "{}"), ("root", "{}"), (" { } ", "{}"), ("a", "{a}"), ("{c, a}", "{a,c}"),
    ("(1,2),a,b", "{(1,2),a,b}"), ("{ (1,2) }", "{(1,2)}"),
])
def test_states(tmp_path, text, state):
    assert load(tmp_path, EXAMPLE).parse_state(text) == state


@pytest.mark.parametrize("text,words", [
    ("b", ["not an order ideal", "'b'", "'a'"]),
    ("a,b,c", ["not consistent", "'b'", "'c'"]),
    ("a,zz", ["unknown element", "'zz'"]),
    ("a,a", ["'a'", "twice"]),
    ("a,,b", ["unknown element ''"]),
    ("x" * 500, ["longer than"]),
])
def test_bad_states(tmp_path, text, words):
    with pytest.raises(InvalidStateError) as exc:
        load(tmp_path, EXAMPLE).parse_state(text)
    assert all(w in str(exc.value) for w in words) and len(str(exc.value)) < 200


@pytest.mark.parametrize("goal,says", [
    ("{a,b", "state '{a,b': unbalanced brace: the '{' at character 1 has no closing '}'"),
    ("a,b}", "state 'a,b}': unbalanced brace: the '}' at character 4 closes no '{'"),
    ("  {a,b", "the '{' at character 3 has no closing '}'"),
    ("{a,{b}", "unbalanced brace: the '{' at character 4 is inside the state"),
    ("}", "the '}' at character 1 closes no '{'"),
])
def test_an_unbalanced_brace_is_one_error_line_saying_so(goal, says):
    r = cli("plan", "--pip", "example_pip", "--goal", goal)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("error: ") and says in r.stderr, r.stderr
    assert "unknown element" not in r.stderr


def test_moves_apply_and_json(tmp_path):
    model = load(tmp_path, EXAMPLE)
    assert sorted(map(str, model.moves_at("{}"))) == ["(1,2) out->in", "a out->in"]
    assert model.apply("{a}", [pf.PipMove("b", "out", "in"), pf.PipMove("(1,2)", "out", "in")]) == "{(1,2),a,b}"
    with pytest.raises(IllegalMoveError, match="do not commute"):
        model.apply("{a}", [pf.PipMove("b", "out", "in"), pf.PipMove("c", "out", "in")])
    with pytest.raises(IllegalMoveError, match="do not commute"):
        model.apply("{a}", [pf.PipMove("a", "in", "out"), pf.PipMove("b", "out", "in")])
    with pytest.raises(IllegalMoveError, match="not legal"):
        model.apply("{}", [pf.PipMove("b", "out", "in")])
    with pytest.raises(IllegalMoveError, match="not a move"):
        model.apply("{}", [pf.PipMove("zz", "out", "in")])
    m = pf.PipMove("b", "out", "in")
    assert pf.PipMove.from_json(m.to_json()) == m and m.to_json() == {"element": "b", "from": "out", "to": "in"}


def test_the_shipped_example_loads_by_name():
    model = pf.load_pip_file("example_pip")
    assert model.names == ["a", "b", "c", "d", "e"] and model.pip.minimal_inconsistent_pairs() == [(2, 3)]
    assert model.title == "PIP file example_pip.json (5 elements)"
