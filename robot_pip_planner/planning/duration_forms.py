"""The text and JSON forms of a duration model (:class:`~robot_pip_planner.planning.durations.Durations`).

The text form is one line, for a command-line option or a ROS string parameter::

    durations := term ("*" term)*  |  named
    term      := NUMBER                              every move: NUMBER seconds
               | "links:" NUMBER ("," NUMBER)*       link i's seconds, base to tip, one per link
               | "linear:" NUMBER ".." NUMBER        link 1's and link n's seconds, linear between
               | "kind:corner=" NUMBER ",flip=" NUMBER   (either order)
    named     := ("element" | "generator") ":" entry ("," entry)*
    entry     := NAME "=" NUMBER                     the moves of that element / generator
               | NUMBER                              every move not named (at most once)
    NUMBER    := 2, 0.5, .5, 1e-3 ...                decimal, at most MAX_NUMBER_CHARS characters

The terms of a product multiply (``linear:2..1*kind:corner=1,flip=0.5``: a corner switch
of links 1, 2 takes 2 s, the end flip 0.5 s).  Spaces around the pieces are ignored;
keywords are case-insensitive.  A NAME is everything before the last ``=`` of its entry
(stripped); entries are split at commas outside parentheses, as a PIP file's states
are, so ``(1,2)=3`` names the element ``(1,2)``.  Every number, and the product's range,
must lie in ``MIN_MOVE_SECONDS .. MAX_MOVE_SECONDS``; the text has at most
:data:`MAX_DURATIONS_CHARS` characters and :data:`MAX_DURATION_ENTRIES` numbers.  Every
mistake is one :class:`~robot_pip_planner.errors.InvalidInputError` quoting at most 60
characters of the input.

The JSON (or YAML) form is a number, that text, or an object with the keys of a product
(``seconds``, ``links``, ``linear``, ``kind``) or of a named table (``element`` or
``generator``, and ``default``)::

    {"linear": [2, 1], "kind": {"corner": 1, "flip": 0.5}}
    {"element": {"a": 2, "b": 0.5}, "default": 1}

Examples
--------
>>> d = parse_durations("linear: 2..1 * kind:flip=0.5,corner=1")
>>> str(d), durations_from_json(d.to_json()) == d
('linear:2..1*kind:corner=1,flip=0.5', True)
>>> str(parse_durations("element:(1,2)=3, a=1, 0.5"))
'element:(1,2)=3,a=1,0.5'
>>> parse_durations("linear:2..0")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidInputError: durations 'linear:2..0': 0 s is out of range: every number must be in ... s
"""
from __future__ import annotations

import math
import os
import re
from collections.abc import Callable
from typing import Literal, TypeVar

from ..errors import InvalidInputError
from ..inputs import load_json, load_yaml, read_text, show_path
from ..models.pip_notation import split_names
from ..text import excerpt
from .durations import (
    MAX_MOVE_SECONDS,
    MIN_MOVE_SECONDS,
    NAME_KEYS,
    ByKind,
    ByName,
    Durations,
    Linear,
    PerLink,
    Seconds,
    Term,
)

__all__ = [
    "MAX_DURATIONS_CHARS",
    "MAX_DURATION_ENTRIES",
    "MAX_NUMBER_CHARS",
    "durations_from_json",
    "load_durations",
    "parse_durations",
]

#: Longest text form of a duration model, in characters.
MAX_DURATIONS_CHARS = 100_000
#: Most numbers (list items, table entries) in a duration model.
MAX_DURATION_ENTRIES = 10_000
#: Longest number in the text form, in characters.
MAX_NUMBER_CHARS = 32

_NUMBER = re.compile(r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")
_KINDS = ("corner", "flip")

#: ``fail(why)``: the error to raise, the input quoted.
Fail = Callable[[str], InvalidInputError]
_T = TypeVar("_T")


def _seconds(value: float, fail: Fail, shown: str | None = None) -> float:
    if not (math.isfinite(value) and MIN_MOVE_SECONDS <= value <= MAX_MOVE_SECONDS):
        raise fail(f"{shown or format(value, 'g')} s is out of range: every number must be in "
                   f"MIN_MOVE_SECONDS..MAX_MOVE_SECONDS = {MIN_MOVE_SECONDS:g}..{MAX_MOVE_SECONDS:g} s")
    return value


def _number(text: str, fail: Fail) -> float:
    s = text.strip()
    if not _NUMBER.fullmatch(s):
        raise fail(f"{excerpt(s, 30)} is not a number of seconds (write it like 2, 0.5 or 1e-3)")
    if len(s) > MAX_NUMBER_CHARS:
        raise fail(f"a number of {len(s)} characters; at most MAX_NUMBER_CHARS = {MAX_NUMBER_CHARS}")
    return _seconds(float(s), fail, s)


def _count(items: list[_T], fail: Fail) -> list[_T]:
    if len(items) > MAX_DURATION_ENTRIES:
        raise fail(f"{len(items)} numbers; at most MAX_DURATION_ENTRIES = {MAX_DURATION_ENTRIES}")
    return items


def _kind(args: str, fail: Fail) -> ByKind:
    seen: dict[str, float] = {}
    for entry in args.split(","):
        key, eq, value = entry.partition("=")
        key = key.strip().lower()
        if not eq or key not in _KINDS or key in seen:
            raise fail(f"kind: takes corner=SECONDS,flip=SECONDS, each once (not {excerpt(entry.strip(), 30)})")
        seen[key] = _number(value, fail)
    if len(seen) != len(_KINDS):
        raise fail("kind: needs both corner=SECONDS and flip=SECONDS")
    return ByKind(seen["corner"], seen["flip"])


def _term(part: str, fail: Fail) -> Term:
    head, colon, args = part.partition(":")
    if not colon:
        return Seconds(_number(part, fail))
    word = head.strip().lower()
    if word == "links":
        return PerLink(tuple(_number(x, fail) for x in _count(args.split(","), fail)))
    if word == "linear":
        ends = args.split("..")
        if len(ends) != 2:
            raise fail(f"linear: takes BASE..TIP, two numbers of seconds (not {excerpt(args.strip(), 30)})")
        return Linear(_number(ends[0], fail), _number(ends[1], fail))
    if word == "kind":
        return _kind(args, fail)
    if word in NAME_KEYS:
        raise fail(f"{word}: durations stand alone, not in a product with '*'")
    raise fail(f"unknown term {excerpt(head.strip(), 30)} (a number, or links:, linear:, kind:, element:, generator:)")


def _name_key(word: str) -> Literal["element", "generator"]:
    return "element" if word == "element" else "generator"


def _named(key: str, args: str, fail: Fail) -> ByName:
    table: dict[str, float] = {}
    default: float | None = None
    for entry in _count(split_names(args), fail):
        name, eq, value = entry.rpartition("=")
        name = name.strip()
        if not eq:
            if default is not None:
                raise fail("two bare numbers: at most one, for every move not named")
            default = _number(value, fail)
        elif not name or name in table:
            raise fail(f"{'an empty' if not name else 'a repeated'} {key} name in {excerpt(entry, 30)}")
        else:
            table[name] = _number(value, fail)
    return ByName.of(_name_key(key), table, default)


def _checked(d: Durations, fail: Fail) -> Durations:
    lo, hi = d.extremes()
    if lo < MIN_MOVE_SECONDS or hi > MAX_MOVE_SECONDS:
        raise fail(f"the product gives moves of {lo:g} to {hi:g} s; every move must take "
                   f"MIN_MOVE_SECONDS..MAX_MOVE_SECONDS = {MIN_MOVE_SECONDS:g}..{MAX_MOVE_SECONDS:g} s")
    return d


def parse_durations(text: str) -> Durations:
    """The duration model written ``text`` (the grammar of the module docstring)."""
    if not isinstance(text, str):
        raise InvalidInputError(f"durations must be text, got {excerpt(text)}")

    def fail(why: str) -> InvalidInputError:
        return InvalidInputError(f"durations {excerpt(text)}: {why}")

    if len(text) > MAX_DURATIONS_CHARS:
        raise fail(f"longer than MAX_DURATIONS_CHARS = {MAX_DURATIONS_CHARS} characters")
    if not text.strip():
        raise fail("empty: give a number of seconds, or a rule such as linear:2..1")
    head, colon, args = text.partition(":")
    if colon and head.strip().lower() in NAME_KEYS:
        return _checked(Durations((_named(head.strip().lower(), args, fail),)), fail)
    return _checked(Durations(tuple(_term(part, fail) for part in text.split("*"))), fail)


# ------------------------------------------------------------------ JSON
def _json_seconds(value: object, fail: Fail) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(f"{excerpt(value, 30)} is not a number of seconds")
    return _seconds(float(value), fail)


def _json_list(value: object, size: int | None, what: str, fail: Fail) -> list[float]:
    if not isinstance(value, list) or (size is not None and len(value) != size) or not value:
        raise fail(f"{what} takes a list of {size or 'one or more'} numbers")
    return [_json_seconds(x, fail) for x in _count(value, fail)]


def _json_table(value: object, fail: Fail) -> dict[str, float]:
    if not isinstance(value, dict) or not all(isinstance(k, str) and k for k in value):
        raise fail("a table of durations maps names (text) to numbers")
    _count(list(value), fail)
    return {k: _json_seconds(v, fail) for k, v in value.items()}


def _json_term(key: str, value: object, fail: Fail) -> Term:
    if key == "seconds":
        return Seconds(_json_seconds(value, fail))
    if key == "links":
        return PerLink(tuple(_json_list(value, None, "links", fail)))
    if key == "linear":
        return Linear(*_json_list(value, 2, "linear", fail))
    if key == "kind":
        table = _json_table(value, fail)
        if sorted(table) != sorted(_KINDS):
            raise fail("kind takes {\"corner\": SECONDS, \"flip\": SECONDS}")
        return ByKind(table["corner"], table["flip"])
    raise fail(f"unknown key {excerpt(key, 30)} (seconds, links, linear, kind; or element or generator, default)")


def durations_from_json(data: object, where: str = "durations") -> Durations:
    """The duration model of a JSON value (module docstring); ``where`` starts the errors."""
    def fail(why: str) -> InvalidInputError:
        return InvalidInputError(f"{where}: {why}")

    if isinstance(data, str):
        return parse_durations(data)
    if not isinstance(data, dict):
        return _checked(Durations((Seconds(_json_seconds(data, fail)),)), fail)
    if not data:
        raise fail("an empty object: give seconds, links, linear, kind, element or generator")
    named = [k for k in data if k in NAME_KEYS]
    if named:
        extra = sorted(set(data) - {named[0], "default"})
        if extra:
            raise fail(f"{named[0]} stands alone (with default), not with {excerpt(extra[0], 30)}")
        default = None if "default" not in data else _json_seconds(data["default"], fail)
        term = ByName.of(_name_key(named[0]), _json_table(data[named[0]], fail), default)
        return _checked(Durations((term,)), fail)
    return _checked(Durations(tuple(_json_term(k, v, fail) for k, v in data.items())), fail)


def load_durations(path: str | os.PathLike[str]) -> Durations:
    """The duration model in a JSON file (YAML for ``.yaml``, ``.yml``), read within the
    bounds of :mod:`robot_pip_planner.inputs`."""
    text = read_text(path, "durations file")
    name = os.fspath(path)
    where = f"durations file {show_path(str(name))}"
    data = load_yaml(text, where) if str(name).lower().endswith((".yaml", ".yml")) else load_json(text, where)
    return durations_from_json(data, where)
