"""Reading untrusted input files: bounded in size, nesting and number length.

Every file the package reads from a user (poset and moves files in JSON, systems in
YAML, states written as YAML mappings) goes through here, so that no input can make
it read without end, recurse past Python's stack, convert a number of thousands of
digits, or expand YAML aliases.  Every refusal is an
:class:`~robot_pip_planner.errors.InvalidInputError` naming the limit.

``read_text(path, what)``
    the file as text: at most :data:`MAX_INPUT_BYTES` bytes, UTF-8 (a UTF-16 file or
    other bytes are refused with the offset of the first bad byte); ``path`` must be a
    path (:func:`check_path`: no newline, no NUL).
``load_json(text, where)``
    JSON nested at most :data:`MAX_NESTING` deep (checked before parsing), numbers of
    at most :data:`MAX_NUMBER_DIGITS` digits, no ``NaN``/``Infinity``/``1e400``.
``load_yaml(text, where)``
    YAML with the same bounds, at most :data:`MAX_YAML_NODES` nodes and no aliases.
``show_path(path)``
    a file name quoted for an error message (:func:`~robot_pip_planner.text.excerpt`,
    at most :data:`PATH_EXCERPT_CHARS` characters).

Examples
--------
>>> load_json('{"links": [9], "from": "E"}', "moves")
{'links': [9], 'from': 'E'}
>>> load_json("[" * 100 + "]" * 100, "moves")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidInputError: moves: nested deeper than MAX_NESTING = 64 levels
>>> load_yaml("a: &x [1, 2]\\nb: *x", "system.yaml")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidInputError: system.yaml: YAML aliases (*x) are not allowed (line 2, column 4)
>>> show_path("/tmp/" + "x" * 300)[-20:]
'... (305 characters)'
"""
from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Callable
from typing import Any

import numpy as np

from .errors import InvalidInputError
from .text import EXCERPT_CHARS, excerpt

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_NESTING",
    "MAX_NUMBER_DIGITS",
    "MAX_YAML_NODES",
    "PATH_EXCERPT_CHARS",
    "check_path",
    "read_text",
    "read_stream",
    "load_json",
    "load_yaml",
    "show_path",
]

#: Largest input file read, in bytes (8 MiB).
MAX_INPUT_BYTES = 8 * 1024 * 1024
#: Deepest nesting of lists and mappings in a JSON or YAML input.
MAX_NESTING = 64
#: Most digits of a number in a JSON or YAML input.
MAX_NUMBER_DIGITS = 100
#: Most nodes (scalars, lists, mappings) of a YAML input.
MAX_YAML_NODES = 1_000_000
#: Longest file name quoted in an error message.
PATH_EXCERPT_CHARS = 200

_STRINGS = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_BRACKETS = re.compile(r"[^\[\]{}]+")
_YAML_NUMBER = re.compile(r"[-+]?(?:0x[0-9a-fA-F_]+|0b[01_]+|[0-9][0-9_:.]*(?:[eE][-+]?[0-9]+)?)")
def show_path(path: str) -> str:
    """A file name for a message: quoted, at most :data:`PATH_EXCERPT_CHARS` characters."""
    return excerpt(path, PATH_EXCERPT_CHARS)


def _cut(text: str, limit: int = EXCERPT_CHARS) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def check_path(path: str | os.PathLike[str], what: str) -> str:
    """``path`` as a string, refused if it holds a newline or a NUL (a path is a path,
    never inline text)."""
    text = os.fspath(path)
    if not isinstance(text, str):
        text = os.fsdecode(text)
    if any(c in text for c in "\n\r\0"):
        bad = "a NUL" if "\0" in text else "a newline"
        raise InvalidInputError(f"{what} {show_path(text)}: a file name cannot contain {bad}")
    if not text:
        raise InvalidInputError(f"{what}: the file name is empty")
    return text


def read_text(path: str | os.PathLike[str], what: str, *, limit: int = MAX_INPUT_BYTES) -> str:
    """The text of the file at ``path`` (see the module docstring); ``what`` names it in
    error messages, e.g. ``"moves file"``."""
    name = check_path(path, what)
    where = f"{what} {show_path(name)}"
    try:
        with open(name, "rb") as fh:
            if os.path.isdir(name):
                raise InvalidInputError(f"{where}: is a directory")
            data = fh.read(limit + 1)
    except FileNotFoundError:
        raise InvalidInputError(f"{where} does not exist") from None
    except OSError as exc:
        raise InvalidInputError(f"cannot read {where}: {exc.strerror or type(exc).__name__}") from None
    return decode(data, where, limit=limit)


def read_stream(stream: Any, where: str, *, limit: int = MAX_INPUT_BYTES) -> str:
    """Like :func:`read_text` for an open binary stream (standard input)."""
    try:
        data = stream.read(limit + 1)
    except OSError as exc:
        raise InvalidInputError(f"cannot read {where}: {exc.strerror or type(exc).__name__}") from None
    return decode(data, where, limit=limit)


def decode(data: bytes, where: str, *, limit: int = MAX_INPUT_BYTES) -> str:
    """Bytes of an input file as text: at most ``limit`` bytes of UTF-8."""
    if len(data) > limit:
        raise InvalidInputError(f"{where}: larger than MAX_INPUT_BYTES = {limit} bytes")
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InvalidInputError(f"{where}: is UTF-16 text; save it as UTF-8")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InvalidInputError(
            f"{where}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})") from None
    return text[1:] if text.startswith("\ufeff") else text


def _check_nesting(text: str, where: str, *, strings: re.Pattern[str] | None = _STRINGS) -> None:
    """Refuse JSON nested deeper than :data:`MAX_NESTING`, in linear time, before parsing."""
    brackets = _BRACKETS.sub("", strings.sub("", text) if strings else text)
    if not brackets:
        return
    steps = np.frombuffer(brackets.encode("ascii"), dtype=np.uint8)
    depth = np.cumsum(np.where((steps == ord("[")) | (steps == ord("{")), 1, -1))
    if int(depth.max()) > MAX_NESTING:
        raise InvalidInputError(f"{where}: nested deeper than MAX_NESTING = {MAX_NESTING} levels")


def _json_int(where: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        if len(text.lstrip("-")) > MAX_NUMBER_DIGITS:
            raise InvalidInputError(f"{where}: a number of {len(text)} digits; at most "
                                    f"MAX_NUMBER_DIGITS = {MAX_NUMBER_DIGITS}")
        return int(text)
    return parse


def _json_float(where: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        if len(text) > MAX_NUMBER_DIGITS:
            raise InvalidInputError(f"{where}: a number of {len(text)} characters; at most "
                                    f"MAX_NUMBER_DIGITS = {MAX_NUMBER_DIGITS}")
        x = float(text)
        if not math.isfinite(x):
            raise InvalidInputError(f"{where}: the number {excerpt(text)} is out of range")
        return x
    return parse


def _json_constant(where: str) -> Callable[[str], None]:
    def parse(text: str) -> None:
        raise InvalidInputError(f"{where}: {text} is not a JSON number")
    return parse


def _json_object(where: str) -> Callable[[list[tuple[str, Any]]], dict[str, Any]]:
    def build(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in pairs:
            if key in out:
                raise InvalidInputError(f"{where}: the key {excerpt(key)} appears twice in one object")
            out[key] = value
        return out
    return build


def load_json(text: str, where: str) -> Any:
    """Parse JSON text from an input (see the module docstring)."""
    _check_nesting(text, where)
    try:
        return json.loads(text, parse_int=_json_int(where), parse_float=_json_float(where),
                          parse_constant=_json_constant(where), object_pairs_hook=_json_object(where))
    except json.JSONDecodeError as exc:
        raise InvalidInputError(
            f"{where}: not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})") from None


def _yaml_error(exc: Exception, where: str) -> InvalidInputError:
    mark = getattr(exc, "problem_mark", None)
    at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    problem = str(getattr(exc, "problem", None) or (str(exc).splitlines() or [type(exc).__name__])[0])
    return InvalidInputError(f"{where}: not valid YAML{at}: {_cut(problem)}")


class _YamlKeys:
    """Follows the mappings of a YAML event stream and refuses a key that a mapping
    already has (PyYAML would keep the last one silently)."""

    def __init__(self, where: str) -> None:
        self.where = where
        #: per open collection: ``None`` for a sequence, else the keys seen and whether
        #: the next node is a key
        self.frames: list[tuple[set[str], list[bool]] | None] = []

    def see(self, event: Any) -> None:
        import yaml

        top = self.frames[-1] if self.frames else None
        is_node = isinstance(event, (yaml.ScalarEvent, yaml.MappingStartEvent, yaml.SequenceStartEvent,
                                     yaml.AliasEvent))
        if top is not None and is_node:
            seen, next_is_key = top
            if next_is_key[0] and isinstance(event, yaml.ScalarEvent):
                key = event.value
                if key in seen:
                    m = event.start_mark
                    raise InvalidInputError(f"{self.where}: the key {excerpt(event.value)} appears twice in one "
                                            f"mapping (line {m.line + 1}, column {m.column + 1})")
                seen.add(key)
            next_is_key[0] = not next_is_key[0]
        if isinstance(event, yaml.MappingStartEvent):
            self.frames.append((set(), [True]))
        elif isinstance(event, yaml.SequenceStartEvent):
            self.frames.append(None)
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            self.frames.pop()


def _check_yaml_events(text: str, where: str, loader: type) -> None:
    """Walk the YAML events (no recursion, nothing constructed): bound the nesting, the
    number of nodes and the length of numbers, refuse aliases and repeated keys."""
    import yaml

    depth = nodes = 0
    keys = _YamlKeys(where)
    for event in yaml.parse(text, Loader=loader):
        keys.see(event)
        if isinstance(event, yaml.AliasEvent):
            m = event.start_mark
            raise InvalidInputError(f"{where}: YAML aliases (*{_cut(event.anchor)}) are not allowed "
                                    f"(line {m.line + 1}, column {m.column + 1})")
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_NESTING:
                raise InvalidInputError(f"{where}: nested deeper than MAX_NESTING = {MAX_NESTING} levels")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1
        elif isinstance(event, yaml.ScalarEvent):
            value = event.value
            if event.implicit[0] and len(value) > MAX_NUMBER_DIGITS and _YAML_NUMBER.fullmatch(value):
                raise InvalidInputError(f"{where}: a number of {len(value)} characters; at most "
                                        f"MAX_NUMBER_DIGITS = {MAX_NUMBER_DIGITS}")
        else:
            continue
        nodes += 1
        if nodes > MAX_YAML_NODES:
            raise InvalidInputError(f"{where}: more than MAX_YAML_NODES = {MAX_YAML_NODES} YAML nodes")


def load_yaml(text: str, where: str) -> Any:
    """Parse YAML text from an input with PyYAML's safe loader (see the module docstring)."""
    import yaml

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        _check_yaml_events(text, where, loader)
        return yaml.load(text, Loader=loader)  # noqa: S506 - a safe loader
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, where) from None
