"""Seeded random and adversarial request strings for the fuzz tests and the stress
benchmark: states of an arm written in every accepted notation and many malformed ones
(numbers of thousands of digits, unbalanced or repeated braces, wrong lengths, control
and non-ASCII characters, 100 kB strings).

>>> import random
>>> len({state_text(random.Random(k), ["EEE", "NEE"]) for k in range(50)}) > 10
True
"""
from __future__ import annotations

import random

__all__ = ["METRIC_WORDS", "adversarial", "metric_text", "state_text"]

METRIC_WORDS = ("", "moves", "steps", "time", "euclidean", "STEPS", " moves ")


def vertical_set(word: str, rng: random.Random) -> str:
    """The vertical set of ``word`` written some accepted way."""
    vertical = [str(i) for i, d in enumerate(word, 1) if d != "E"]
    sep = rng.choice([",", ", ", " , "])
    body = sep.join(vertical)
    return rng.choice([f"{{{body}}}", body, f" {{ {body} }} "]) if vertical else rng.choice(["{}", "home", ""])


def adversarial(rng: random.Random, states: list[str]) -> str:
    """A string that is rarely a state of an arm whose states are ``states``."""
    links = len(states[0])
    kind = rng.randrange(12)
    if kind == 0:
        return "".join(rng.choice("ENSrudenswx{},0123456789 -+.") for _ in range(rng.randrange(0, 40)))
    if kind == 1:
        return "9" * rng.choice([20, 400, 4301, 5000, 20_000])
    if kind == 2:
        return "{" + ",".join(str(rng.randrange(-5, 10**rng.randrange(1, 30))) for _ in range(rng.randrange(1, 12))) + "}"
    if kind == 3:
        return rng.choice(["{,}", "{ , }", ",", "{1,4", "1,4}", "{1,4,}", "{4,1}", "{1,1}", "{0}", "{-1}",
                           "{1.5}", "{1e3}", "nan", "inf", "{\u0661}", "{\U0001d7d9}", "HOME", "home home", "{}{}"])
    if kind == 4:
        return rng.choice(states) + rng.choice(["E", "", " ", "\x00", "N"])
    if kind == 5:
        return "".join(chr(rng.randrange(1, 0x2FFF)) for _ in range(rng.randrange(1, 30)))
    if kind == 6:
        return "E" * rng.choice([0, links - 1, links + 1, 100, 10_000, 100_000])
    if kind == 7:
        return "{" * rng.randrange(1, 3000) + "}" * rng.randrange(0, 3000)
    if kind == 8:
        return " " * rng.randrange(0, 200) + rng.choice(states)
    if kind == 9:
        return "".join(rng.choice("ENS") for _ in range(links))  # often folds or leaves
    if kind == 10:
        return ",".join(str(i) for i in sorted(rng.sample(range(1, links + 3), rng.randrange(1, 5))))
    return rng.choice(["", "home", rng.choice(states).lower()])


def state_text(rng: random.Random, states: list[str]) -> str:
    """A state of ``states`` as a word or a vertical set (45 %), else :func:`adversarial`."""
    if rng.random() < 0.45:
        word = rng.choice(states)
        return word if rng.random() < 0.5 else vertical_set(word, rng)
    return adversarial(rng, states)


def metric_text(rng: random.Random, states: list[str]) -> str:
    """A metric name (85 %), else :func:`adversarial`."""
    if rng.random() < 0.85:
        return rng.choice(METRIC_WORDS)
    return adversarial(rng, states)
