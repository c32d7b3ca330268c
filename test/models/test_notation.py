"""The state grammar: what is accepted, what is refused, bounded inputs and messages."""
from __future__ import annotations

import random
import re

import pytest

from robot_pip_planner.errors import InvalidStateError
from robot_pip_planner.models.arms import ARM_NAMES, MAX_LINKS, make_arm
from robot_pip_planner.models.notation import (
    MAX_POSITION_DIGITS,
    MAX_STATE_CHARS_PER_LINK,
    MAX_STATE_SLACK_CHARS,
    format_vertical,
    max_state_chars,
    read_vertical,
    read_state,
)
from robot_pip_planner.systems.library import repellent_particles
from robot_pip_planner.text import EXCERPT_CHARS, excerpt
from robot_pip_planner.systems.system_model import SystemModel


@pytest.mark.parametrize(
    "text, expected",
    [
        ("", ()),
        ("   ", ()),
        ("home", ()),
        (" HoMe ", ()),
        ("{}", ()),
        ("{ }", ()),
        ("{1,4,7,9}", (1, 4, 7, 9)),
        ("1,4,7,9", (1, 4, 7, 9)),
        ("{ 1 , 4 }", (1, 4)),
        ("\t1,\t4 ", (1, 4)),
        ("7", (7,)),
        ("{7}", (7,)),
        ("NEES", "NEES"),
        ("rrud", "rrud"),
    ],
)
def test_accepted_forms(text, expected):
    assert read_state(text, links=9) == expected


@pytest.mark.parametrize(
    "text, why",
    [
        ("{,}", "expected a link number at character 2"),
        ("{ , }", "expected a link number at character 3"),
        (",", "expected a link number at character 1"),
        ("{1,4", "the vertical set has no closing '}'"),
        ("1,4}", "'}' at character 4 closes no '{'"),
        ("}", "expected a link number at character 1"),
        ("{1,4,}", "expected a link number at character 6"),
        ("1,4,", "expected a link number at character 5"),
        ("{4,1}", "vertical positions must increase, but 1 follows 4"),
        ("{1,1}", r"the vertical set repeats a position \(1\)"),
        ("{1 4}", r"unexpected '4' at character 4 \(expected ',' or '}'\)"),
        ("{1,4}}", r"unexpected '}' at character 6 \(expected the end of the vertical set\)"),
        ("{{1}", "expected a link number at character 2"),
        ("1,-4", "expected a link number at character 3"),
        ("{1,٣}", "expected a link number at character 4"),  # only ASCII digits
        ("{" + "9" * (MAX_POSITION_DIGITS + 1) + "}", f"more than {MAX_POSITION_DIGITS} digits"),
        ("9" * 90, f"more than {MAX_POSITION_DIGITS} digits"),
    ],
)
def test_rejected_forms_say_why(text, why):
    with pytest.raises(InvalidStateError, match=why):
        read_state(text, links=9)


def test_every_arm_refuses_the_malformed_vertical_sets():
    for name in ARM_NAMES:
        arm = make_arm(name, 9)
        for text in ("{,}", "{ , }", ",", "{1,4", "1,4}", "{1,4,}", "{4,1}", "{1,1}", "{" + "1" * 4300 + "}"):
            with pytest.raises(InvalidStateError):
                arm.parse_state(text)


def test_positions_are_bounded_before_int():
    """A number of thousands of digits is refused by the grammar, not by int()'s limit."""
    arm = make_arm("quadrant", MAX_LINKS)
    with pytest.raises(InvalidStateError, match="more than 6 digits") as info:
        arm.parse_state("{" + "7" * 4300 + "}")
    assert "int" not in str(info.value)
    assert len(str(MAX_LINKS)) <= MAX_POSITION_DIGITS  # every real position fits


def test_length_is_bounded_per_link():
    assert max_state_chars(9) == MAX_STATE_CHARS_PER_LINK * 9 + MAX_STATE_SLACK_CHARS
    arm = make_arm("strip", 9)
    longest = " " * (max_state_chars(9) - 4) + "home"
    assert arm.parse_state(longest) == arm.home
    with pytest.raises(InvalidStateError, match=r"state of 105 characters is too long: at most 104 for 9 links"):
        arm.parse_state(longest + " ")
    # the longest real vertical set of the largest quadrant arm fits easily
    big = make_arm("quadrant", MAX_LINKS)
    every = ", ".join(map(str, range(1, MAX_LINKS + 1)))
    assert big.parse_state("{ " + every + " }") == "N" * MAX_LINKS


@pytest.mark.parametrize(
    "body",
    [
        "{" + "1," * 50_000,
        "1" + " ," * 50_000,
        "{" + " " * 100_000,
        "9" * 100_000,
        "{1" + ",1" * 50_000 + "}",
        "N" * 100_000,
        "\x00" * 100_000,
    ],
)
def test_adversarial_100_kB_is_refused_by_its_length(body):
    for name in ARM_NAMES:
        with pytest.raises(InvalidStateError, match=f"state of {len(body)} characters is too long") as info:
            make_arm(name, 9).parse_state(body)
        assert len(str(info.value)) < 200
    with pytest.raises(InvalidStateError, match="too long"):
        SystemModel(repellent_particles(5)).parse_state(body)


def test_the_whole_scan_is_linear_up_to_the_limit():
    """Near-limit inputs of the biggest arm are read (or refused) by their content."""
    n = MAX_LINKS
    limit = max_state_chars(n)
    for text in ("{" + "1," * ((limit - 2) // 2), "{1" + " " * (limit - 4) + ",}", "1," * (limit // 2)):
        assert len(text) <= limit
        with pytest.raises(InvalidStateError, match="expected a link number|repeats|increase|closing"):
            make_arm("quadrant", n).parse_state(text)


def test_excerpt_quotes_at_most_its_limit():
    assert excerpt("{1,4}") == "'{1,4}'"
    long = "x" * 1000
    shown = excerpt(long)
    assert shown == repr("x" * EXCERPT_CHARS) + "... (1000 characters)"


def _longest_input_run(message: str, text: str) -> int:
    """Length of the longest piece of ``text`` that ``message`` repeats."""
    best = 0
    for k in range(1, len(text) + 1):
        if text[:k] in message or any(text[i : i + k] in message for i in range(0, len(text) - k + 1, max(k, 1))):
            best = k
        else:
            break
    return best


@pytest.mark.parametrize(
    "name, text",
    [
        ("strip", "E" * 70 + "X" + "E" * 20),
        ("strip", "N" * 100),
        ("quadrant", "{" + ",".join(map(str, range(1, 60))) + ",}"),
        ("quadrant", "{" + ",".join(map(str, range(1, 60))) + ",3}"),
        ("strip", "{" + ",".join(map(str, range(1, 120, 2))) + ",121}"),
    ],
)
def test_errors_quote_at_most_60_characters(name, text):
    arm = make_arm(name, 100)
    with pytest.raises(InvalidStateError) as info:
        arm.parse_state(text)
    message = str(info.value)
    assert _longest_input_run(message, text) <= EXCERPT_CHARS
    assert len(message) < 300


def test_existing_messages_are_kept_for_short_input():
    arm = make_arm("strip", 5)
    with pytest.raises(InvalidStateError, match=re.escape("state 'EEXEE': 'X' at link 3 is not a direction of the strip arm")):
        arm.parse_state("EEXEE")
    with pytest.raises(InvalidStateError, match=re.escape("state 'ENNEE': link 3 leaves the grid")):
        arm.parse_state("ENNEE")


def _random_text(rng: random.Random) -> str:
    alphabet = rng.choice(["{}, 0123456789", "{},0123", "ENSenrud {}1,", "{}, \t0123456789ENShome"])
    return "".join(rng.choice(alphabet) for _ in range(rng.randrange(0, 16)))


def _is_vertical_set(text: str) -> bool:
    """An independent recogniser: the grammar written as a token check."""
    s = text.strip()
    if s.startswith("{") or s.endswith("}"):
        if not (s.startswith("{") and s.endswith("}")):
            return False
        s = s[1:-1].strip()
        if not s:
            return True
    parts = [p.strip(" \t") for p in s.split(",")]
    if not all(p and p.isascii() and p.isdigit() and len(p) <= MAX_POSITION_DIGITS for p in parts):
        return False
    nums = [int(p) for p in parts]
    return all(a < b for a, b in zip(nums, nums[1:]))


def test_fuzz_parse_agrees_with_an_independent_recogniser_and_round_trips():
    rng = random.Random(20261216)
    accepted = 0
    for _ in range(20_000):
        text = _random_text(rng)
        s = text.strip()
        if not s or s.lower() == "home" or s[0] not in "{},0123456789":
            continue
        try:
            got = read_vertical(s)
        except InvalidStateError as exc:
            assert not _is_vertical_set(text), text
            assert len(str(exc)) < 200
            continue
        assert _is_vertical_set(text), text
        accepted += 1
        assert list(got) == sorted(set(got))
        assert read_vertical(format_vertical(got)) == got  # parse . format . parse = parse
        assert format_vertical(read_vertical(format_vertical(got))) == format_vertical(got)
    assert accepted > 500


def test_fuzz_format_then_parse_is_the_identity():
    rng = random.Random(7)
    for _ in range(2_000):
        n = rng.randrange(1, 40)
        pos = tuple(sorted(rng.sample(range(1, n + 1), rng.randrange(0, n + 1))))
        text = format_vertical(pos)
        assert read_state(text, n) == pos
        spaced = "{ " + " , ".join(map(str, pos)) + " }"
        assert read_state(spaced, n) == pos
        if pos:
            assert read_state(text[1:-1], n) == pos


@pytest.mark.parametrize("name", ARM_NAMES)
def test_every_state_round_trips_through_its_vertical_set_and_word(name):
    rng = random.Random(3)
    arm = make_arm(name, 12)
    for _ in range(300):
        w = arm.random_state(rng)
        assert arm.parse_state(w) == w
        assert arm.parse_state(w.lower()) == w
        if arm.width == 1 or name == "quadrant":
            assert arm.parse_state(format_vertical(arm.vertical(w))) == w
