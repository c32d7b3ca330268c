"""Exact counts of the arms' state complexes against enumeration and the paper."""
from __future__ import annotations

import json
import subprocess
import sys
from math import comb

import pytest
from oracles.generating import QUADRANT, STRIP, f_vector, fib, series

from robot_pip_planner.cli import main
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import MAX_LINKS
from robot_pip_planner.models.counting import (
    MAX_COUNT_WIDTH,
    QUADRANT_GF,
    STRIP_GF,
    count_complex,
    gf_coefficient,
    tunnel_f_vector,
)
from robot_pip_planner.models.counting.exact import exact_tunnel_f_vector
from robot_pip_planner.models.tunnel import TunnelArm
from robot_pip_planner.poset.cube_complex import cube_complex
from robot_pip_planner.systems.complex import explore
from robot_pip_planner.systems.library import arm_system


@pytest.fixture(scope="module")
def largest() -> dict:
    """The quadrant and strip arms at the largest size, counted once."""
    return {arm: count_complex(arm, MAX_LINKS) for arm in ("quadrant", "strip")}


def enumerated(arm: str, n: int, w: int | None = None) -> tuple[int, ...]:
    """The f-vector of the explicit state complex (BFS over states, cliques of commuting moves)."""
    return explore(arm_system(arm, n, w)).f_vector


@pytest.mark.parametrize("arm", ["quadrant", "strip"])
def test_quadrant_and_strip_equal_enumeration(arm):
    for n in range(1, 15):
        assert count_complex(arm, n).f_vector == enumerated(arm, n), n


@pytest.mark.parametrize("w", [1, 2, 3, 4])
def test_tunnel_equals_enumeration_and_the_coral_pip(w):
    for n in range(1, 11):
        f = count_complex("tunnel", n, width=w).f_vector
        assert f == enumerated("tunnel", n, w), n
        if n <= 7:  # X(P): d-cubes are (ideal, d of its maximal elements)
            assert f == cube_complex(TunnelArm(n, w).pip).f_vector, n


def test_widest_tunnel_equals_enumeration():
    for n in (1, 4, 7):
        assert count_complex("tunnel", n, width=MAX_COUNT_WIDTH).f_vector == enumerated("tunnel", n, MAX_COUNT_WIDTH)
        assert tunnel_f_vector(n, MAX_COUNT_WIDTH) == tunnel_f_vector(n, n)  # no height above n is reached


def test_generating_functions_by_series_division():
    for arm, paper, ours in (("quadrant", QUADRANT, QUADRANT_GF), ("strip", STRIP, STRIP_GF)):
        expected = series(*paper, 80)
        for n in range(1, 81):
            assert gf_coefficient(ours, n) == count_complex(arm, n).f_vector == f_vector(expected, n), (arm, n)


def test_quadrant_closed_form_at_the_largest_size(largest):
    # [x^m y^j] 1/(1 - 2x - x^2 y) = C(m-j, j) 2^(m-2j); the numerator 1 + xy adds a shifted copy
    def a(m: int, j: int) -> int:
        return comb(m - j, j) << (m - 2 * j) if 0 <= 2 * j <= m else 0

    n = MAX_LINKS
    f = largest["quadrant"].f_vector
    assert f == tuple(a(n, d) + (a(n - 1, d - 1) if d else 0) for d in range(len(f)))
    assert f[0] == 2 ** n and a(n, len(f)) + a(n - 1, len(f) - 1) == 0


def test_strip_states_are_fibonacci_numbers(largest):
    for n in (1, 2, 3, 10, 999):
        assert count_complex("strip", n).states == fib(n + 2)
    assert largest["strip"].states == fib(MAX_LINKS + 2)


def test_strip_is_the_tunnel_of_width_one():
    for n in list(range(1, 120)) + [500]:
        assert count_complex("tunnel", n, width=1).f_vector == count_complex("strip", n).f_vector, n


def test_chunks_of_degrees_hand_over_exactly():
    expected = {(n, w): exact_tunnel_f_vector(n, w) for n in (1, 2, 5, 9, 64, 240) for w in (1, 2, 6)}
    for chunk in (1, 97):  # one degree, or a few, per chunk
        for (n, w), f in expected.items():
            assert exact_tunnel_f_vector(n, w, chunk_bytes=chunk) == f == tunnel_f_vector(n, w), (chunk, n, w)


def legal_words(n: int, w: int) -> int:
    """Direction words with heights in 0..w and no N next to S, counted link by link."""
    ways = {(0, "E"): 1}
    for _ in range(n):
        nxt: dict = {}
        for (h, last), k in ways.items():
            for d, dh in (("E", 0), ("N", 1), ("S", -1)):
                if 0 <= h + dh <= w and {last, d} != {"N", "S"}:
                    nxt[h + dh, d] = nxt.get((h + dh, d), 0) + k
        ways = nxt
    return sum(ways.values())


@pytest.mark.parametrize("w", [1, 2, 3, 5, 9])
def test_tunnel_states_and_euler_characteristic(w):
    for n in list(range(1, 40)) + [150]:
        c = count_complex("tunnel", n, width=w)
        assert c.states == legal_words(n, w), n
        assert c.euler_characteristic == 1, n
        assert len(c.f_vector) - 1 <= n // 2 + 1  # every move moves its own vertical link


def test_euler_characteristic_of_the_paper_arms(largest):
    for arm in ("quadrant", "strip"):
        for n in range(1, 50):
            assert count_complex(arm, n).euler_characteristic == 1, (arm, n)
        assert largest[arm].euler_characteristic == 1


@pytest.mark.parametrize("args, match", [
    (("tunnel", MAX_LINKS + 1), f"links must be an integer between 1 and {MAX_LINKS}, got {MAX_LINKS + 1}"),
    (("strip", 0), "between 1 and"),
    (("strip", True), "got True"),
    (("quadrant", 3.0), "got 3.0"),
    (("tunnel", 5, MAX_COUNT_WIDTH + 1), f"width must be an integer in 1..{MAX_COUNT_WIDTH}, got {MAX_COUNT_WIDTH + 1}"),
    (("tunnel", 5, 0), "got 0"),
    (("tunnel", 5, "2"), "got '2'"),
    (("quadrant", 5, 4), "quadrant arm with 5 links has width 5, not 4"),
    (("strip", 5, 2), "strip arm with 5 links has width 1, not 2"),
    (("snake", 5), "counts exist only for the arms quadrant, strip, tunnel, not 'snake'"),
])
def test_bad_input(args, match):
    with pytest.raises(InvalidInputError, match=match):
        count_complex(*args)


def test_limits_accepted(largest):
    assert count_complex("tunnel", 3, width=MAX_COUNT_WIDTH).width == MAX_COUNT_WIDTH
    assert largest["strip"].links == MAX_LINKS and largest["quadrant"].width == MAX_LINKS
    assert count_complex("quadrant", 4, width=4) == count_complex("quadrant", 4)
    assert count_complex("tunnel", 4).width == 2  # the tunnel arm's default width


# ----------------------------------------------------------------------- CLI
def run_cli(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["complex", "--count", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_json_equals_enumerating_complex(capsys):
    code, out, _ = run_cli(capsys, "--arm", "tunnel", "--links", "6", "--width", "3", "--json")
    counted = json.loads(out)
    assert code == 0
    assert set(counted) == {"arm", "links", "width", "states", "f_vector", "euler_characteristic"}
    assert main(["complex", "--arm", "tunnel", "--links", "6", "--width", "3", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert {k: listed[k] for k in counted} == counted
    assert counted["arm"] == "tunnel" and counted["width"] == 3 and counted["euler_characteristic"] == 1


def test_cli_text(capsys):
    code, out, _ = run_cli(capsys, "--arm", "strip", "--links", "9")
    assert code == 0
    assert out.splitlines() == [
        "strip arm, 9 links: 89 states (counted, not enumerated)",
        "f-vector (d-cubes for d = 0, 1, ...): 89 164 89 13",
        "Euler characteristic: 1",
    ]
    assert run_cli(capsys, "--arm", "tunnel", "--links", "5", "--width", "2")[1].startswith(
        "tunnel arm, 5 links, width 2: 28 states")


def test_json_keeps_the_largest_counts_exact(largest):
    obj = json.loads(json.dumps(largest["quadrant"].to_json()))
    assert obj["states"] == 2 ** MAX_LINKS and obj["f_vector"] == list(largest["quadrant"].f_vector)


def test_cli_in_a_real_process():
    done = subprocess.run([sys.executable, "-m", "robot_pip_planner", "complex", "--count", "--arm", "tunnel",
                           "--links", "120", "--width", "3", "--json"], capture_output=True, text=True, timeout=120)
    out = json.loads(done.stdout)
    assert done.returncode == 0 and out["states"] == legal_words(120, 3) and out["euler_characteristic"] == 1
    assert out["f_vector"] == list(tunnel_f_vector(120, 3)) and all(isinstance(f, int) for f in out["f_vector"])


@pytest.mark.parametrize("args, match", [
    (("--system", "hexagonal_robot"), "--count counts only the arms quadrant, strip, tunnel, not a --system file"),
    (("--pip", "any_pip.json"), "--count counts only the arms quadrant, strip, tunnel, not a --pip file"),
    (("--arm", "snake", "--links", "3"), "not the snake arm; leave out --count to enumerate"),
    (("--arm", "tunnel", "--width", str(MAX_COUNT_WIDTH + 1)), f"width must be an integer in 1..{MAX_COUNT_WIDTH}"),
    (("--arm", "strip", "--links", str(MAX_LINKS + 1)), f"between 1 and {MAX_LINKS}"),
])
def test_cli_errors(capsys, args, match):
    code, out, err = run_cli(capsys, *args)
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and match in err
