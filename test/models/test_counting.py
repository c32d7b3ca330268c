"""Exact counts of the arms' state complexes against enumeration and the paper."""
from __future__ import annotations

import json
import random
import subprocess
import sys
from math import comb, prod

import numpy as np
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
from robot_pip_planner.models.counting.blas import one_blas_thread, openblas_threads
from robot_pip_planner.models.counting.crt import (
    EXACT_BELOW,
    MAX_BOUND_BITS,
    MAX_DOT_TERMS,
    PRIME_BITS,
    RESIDUE_BOUND,
    balanced_mod,
    crt_primes,
    pieces,
    product_sum,
    reconstruct,
)
from robot_pip_planner.models.counting.exact import exact_tunnel_f_vector
from robot_pip_planner.models.counting.limbs import LIMB_BITS, carry, limbs_for, steps_between_carries, to_ints
from robot_pip_planner.models.counting.transfer import BACKWARD_TERMS, FORWARD_TERMS
from robot_pip_planner.models.counting.tunnel import ARRAYS_FROM, meet_in_the_middle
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
        assert f == enumerated("tunnel", n, w) == meet_in_the_middle(n, w) == exact_tunnel_f_vector(n, w), n
        if n <= 7:  # X(P): d-cubes are (ideal, d of its maximal elements)
            assert f == cube_complex(TunnelArm(n, w).pip).f_vector, n


def test_widest_tunnel_equals_enumeration():
    for n in (1, 4, 7):
        f = count_complex("tunnel", n, width=MAX_COUNT_WIDTH).f_vector
        assert f == enumerated("tunnel", n, MAX_COUNT_WIDTH) == meet_in_the_middle(n, MAX_COUNT_WIDTH)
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
    for n in (1, 2, 3, 57, 200, 1001):
        assert meet_in_the_middle(n, 1) == count_complex("strip", n).f_vector, n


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
        for f in (count_complex("tunnel", n, width=w).f_vector, meet_in_the_middle(n, w)):
            assert f[0] == legal_words(n, w), n
            assert sum(x if d % 2 == 0 else -x for d, x in enumerate(f)) == 1, n
            assert len(f) - 1 <= n // 2 + 1  # every move moves its own vertical link


# ------------------------------------------- the arrays against Python integers
def test_arrays_equal_python_integers_at_random_sizes():
    rng = random.Random(22)
    sizes = [(rng.randint(1, 60), 64) for _ in range(6)]  # the widest tunnel, small
    sizes += [(rng.randint(1, 250), rng.randint(1, 64)) for _ in range(8)]
    sizes += [(rng.randint(290, 310), w) for w in (1, 2, 3, 7, 16, 40, 64)]  # n about 300
    for n, w in sizes:
        assert meet_in_the_middle(n, w) == exact_tunnel_f_vector(n, w), (n, w)


def test_tiles_of_any_size_count_the_same():
    for n, w in ((1, 3), (40, 5), (257, 9)):
        expected = exact_tunnel_f_vector(n, w)
        for elements in (1, 97, 10**6):  # a degree per tile, a few, all in one
            assert meet_in_the_middle(n, w, tile_elements=elements) == expected, (n, w, elements)


def test_either_side_of_the_switch_to_arrays():
    for w in (1, 4, 64):
        small = max(n for n in range(1, MAX_LINKS) if n * (min(w, n) + 1) < ARRAYS_FROM)
        for n in (small, small + 1):
            assert tunnel_f_vector(n, w) == exact_tunnel_f_vector(n, w) == meet_in_the_middle(n, w), (n, w)


# ----------------------------------------------------------------------- limbs
def test_limbs_round_trip_and_carry():
    rng = random.Random(5)
    numbers = [0, 1, 2**48 - 1, 2**48, 2**96 + 7] + [rng.getrandbits(rng.randint(1, 480)) for _ in range(50)]
    width = max(limbs_for(x) for x in numbers)
    rows = np.array([[(x >> (LIMB_BITS * i)) & (2**LIMB_BITS - 1) for i in range(width)] for x in numbers],
                    dtype=np.uint64)
    assert to_ints(rows) == numbers
    redundant = rows.copy()  # move 2^48 of each limb into the limb below: the same numbers
    redundant[:, 1:] -= (redundant[:, 1:] > 0).astype(np.uint64)
    redundant[:, :-1] += (rows[:, 1:] > 0).astype(np.uint64) << np.uint64(LIMB_BITS)
    assert to_ints(redundant) == numbers
    flat = redundant.reshape(-1).copy()
    carry(flat)
    assert flat.max() < 2**48 + 2**16 and to_ints(flat.reshape(redundant.shape)) == numbers
    assert limbs_for(2**(48 * 3) - 1) == 3 and limbs_for(2**(48 * 3)) == 4


@pytest.mark.parametrize("terms", [FORWARD_TERMS, BACKWARD_TERMS, 2, 7])
def test_steps_between_carries_keep_limbs_below_2_64(terms):
    steps = steps_between_carries(terms)
    after_carry = 2**48 + 2**16
    assert after_carry * terms**steps < 2**64 <= after_carry * terms**(steps + 1)


# ---------------------------------------------- residues and the remainder theorem
def poly_product_sum(a: list[list[int]], b: list[list[int]]) -> list[int]:
    out = [0] * (len(a[0]) + len(b[0]) - 1)
    for x, y in zip(a, b, strict=True):
        for i, u in enumerate(x):
            for j, v in enumerate(y):
                out[i + j] += u * v
    return out


def as_limbs(polys: list[list[int]], width: int) -> np.ndarray:
    return np.array([[[(c >> (LIMB_BITS * i)) & (2**LIMB_BITS - 1) for i in range(width)] for c in poly]
                     for poly in polys], dtype=np.uint64)


@pytest.mark.parametrize("pairs, da, db, bits, options", [
    (3, 5, 7, 300, {}),
    (MAX_DOT_TERMS + 9, 3, 2, 96, {}),                              # more pairs than one exact dot product adds
    (4, 70, 45, 200, {"karatsuba": 8}),                             # Karatsuba's halves, unequal degrees
    (6, 33, 33, 400, {"karatsuba": 4, "batch": 3, "group": 5}),     # primes in batches and groups
])
def test_product_sum_equals_python_integers(pairs, da, db, bits, options):
    rng = random.Random(pairs * da)
    top = 2**bits - 1
    a = [[rng.choice((0, top, rng.getrandbits(bits))) for _ in range(da)] for _ in range(pairs)]
    b = [[rng.choice((0, top, rng.getrandbits(bits))) for _ in range(db)] for _ in range(pairs)]
    expected = poly_product_sum(a, b)
    primes = crt_primes(max(expected))
    width = limbs_for(top)
    got = product_sum(pieces(as_limbs(a, width)), pieces(as_limbs(b, width)), primes, **options)
    assert reconstruct(got, primes) == expected


def test_crt_primes_are_the_fewest_largest_primes():
    for bound in (0, 10, 2**23, 2**1000, 3**4000):
        primes = crt_primes(bound)
        assert all(p < 2**PRIME_BITS and all(p % d for d in range(2, int(p**0.5) + 1)) for p in primes)
        assert prod(primes) > bound and (not primes or prod(primes[:-1]) <= bound)
        assert list(primes) == sorted(primes, reverse=True) and len(set(primes)) == len(primes)
    assert min(crt_primes(2**MAX_BOUND_BITS - 1)) > 2**(PRIME_BITS - 1)  # where the residues stay exact
    with pytest.raises(InvalidInputError, match=f"at most {MAX_BOUND_BITS} bits, not {MAX_BOUND_BITS + 1}"):
        crt_primes(2**MAX_BOUND_BITS)
    first = crt_primes(2**200)
    assert all(all(q % d for d in range(2, int(q**0.5) + 1)) == (q in first)
               for q in range(first[-1], 2**PRIME_BITS))  # no prime skipped


def test_balanced_residues_are_exact_at_the_bounds():
    primes = crt_primes(2**2000)
    rng = random.Random(9)
    xs = [EXACT_BELOW - 1, -(EXACT_BELOW - 1), 0, 1, 2**52] + [rng.randrange(-EXACT_BELOW + 1, EXACT_BELOW) for _ in range(200)]
    for p in (primes[0], primes[-1]):
        r = balanced_mod(np.array(xs, dtype=np.float64), np.float64(p))
        assert all(int(v) % p == x % p and abs(v) <= RESIDUE_BOUND for v, x in zip(r, xs, strict=True))
    # the bounds the module docstring proves: a dot product of residues added to a residue stays exact
    assert MAX_DOT_TERMS * RESIDUE_BOUND**2 + RESIDUE_BOUND < EXACT_BELOW and MAX_DOT_TERMS >= 5 * (MAX_COUNT_WIDTH + 1)


def test_one_blas_thread_and_back():
    before = openblas_threads()
    with one_blas_thread():
        assert all(n == 1 for n in openblas_threads())
        with one_blas_thread():  # nested, as from another thread: still one, and back only at the end
            pass
        assert all(n == 1 for n in openblas_threads())
    assert openblas_threads() == before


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
