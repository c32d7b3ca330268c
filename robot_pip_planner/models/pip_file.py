"""Any PIP, read from a file, as a model the planner, the CLI and the nodes plan on.

The file (JSON, or YAML with the same keys) lists the elements, any generating set of
the order and any generating set of the inconsistency::

    {"elements": ["a", "b", "c"], "less": [["a", "b"], ["a", "c"]], "inconsistent": [["b", "c"]]}

``less`` lists relations ``x < y`` (the order is their transitive closure; the covers
are computed), ``inconsistent`` lists pairs (inherited upward; the minimal pairs are
computed); both may be omitted.  Element names are strings of printable characters,
without ``{``, ``}`` or spaces at either end, with balanced parentheses and commas only
inside them (``(1,2)`` is a name), and not ``root`` or ``home``
(:mod:`~robot_pip_planner.models.pip_notation`).  Every axiom violation (a cycle, an
inconsistent pair with a common upper bound, an unknown or duplicate name) is one
:class:`~robot_pip_planner.errors.PIPAxiomError` naming the elements.

The model (:class:`~robot_pip_planner.models.pip_model.PipModel`): a state is a
consistent order ideal, written as its element names separated by commas, optionally in
braces; ``""``, ``{}``, ``root`` and ``home`` are the empty ideal.  States print as
``{a,b}`` (names sorted) and in JSON as the sorted list of names.  A move toggles one
element: :class:`~robot_pip_planner.models.pip_moves.PipMove` ``b out->in`` (JSON
``{"element": "b", "from": "out", "to": "in"}``).

Examples
--------
>>> from robot_pip_planner.planning.planner import plan
>>> model = pip_model_from_data({"elements": ["a", "b", "c"], "less": [["a", "b"], ["a", "c"]],
...                              "inconsistent": [["b", "c"]]})
>>> p = plan(model, "root", "{a,c}")
>>> list(p.states), [str(m) for step in p.steps for m in step]
(['{}', '{a}', '{a,c}'], ['a out->in', 'c out->in'])
>>> p.to_json()["states"], p.to_json()["steps"][1]
([[], ['a'], ['a', 'c']], [{'element': 'c', 'from': 'out', 'to': 'in'}])
>>> model.parse_state("{a,b")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: state '{a,b': unbalanced brace: the '{' at character 1 has no closing '}'
"""
from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError, PIPAxiomError
from ..poset.generate import pip_from_generators, quote_names
from .pip_model import PipModel
from .pip_moves import PipMove
from .pip_notation import EMPTY_IDEAL_NAMES, MAX_NAME_CHARS, name_problem

__all__ = [
    "EMPTY_IDEAL_NAMES", "MAX_NAME_CHARS", "MAX_FILE_ELEMENTS", "PipModel", "PipMove",
    "load_pip_file", "pip_file_data", "pip_model_from_data",
]

#: Directory of the shipped PIP files.
DATA_DIR = Path(__file__).with_name("data")
#: Most elements a PIP file may list.
MAX_FILE_ELEMENTS = 10_000
_KEYS = ("elements", "less", "inconsistent")


# ------------------------------------------------------------------- files
def _parse_file(path: str) -> Any:
    """The parsed contents of a PIP file, read within the bounds of
    :mod:`robot_pip_planner.inputs` (size, nesting, numbers, no YAML aliases)."""
    from ..inputs import load_json, load_yaml, read_text, show_path

    text = read_text(path, "PIP file")
    where = f"PIP file {show_path(path)}"
    return load_yaml(text, where) if path.lower().endswith((".yaml", ".yml")) else load_json(text, where)


def _pairs(data: dict[str, Any], key: str, index: dict[str, int]) -> list[tuple[int, int]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise PIPAxiomError(f"'{key}' must be a list of pairs of names")
    out = []
    for k, pair in enumerate(items):
        if not isinstance(pair, list) or len(pair) != 2:
            raise PIPAxiomError(f"{key} #{k} must be a pair of names, got {json.dumps(pair)[:60]}")
        for name in pair:
            if not isinstance(name, str) or name not in index:
                raise PIPAxiomError(f"{key} #{k}: unknown element {json.dumps(name)[:60]}")
        out.append((index[pair[0]], index[pair[1]]))
    return out


def _names(data: dict[str, Any]) -> list[str]:
    elements = data.get("elements")
    if not isinstance(elements, list):
        raise PIPAxiomError("'elements' must be a list of names")
    if len(elements) > MAX_FILE_ELEMENTS:
        raise PIPAxiomError(f"{len(elements)} elements; at most {MAX_FILE_ELEMENTS} are allowed")
    seen: set[str] = set()
    for k, name in enumerate(elements):
        why = name_problem(name)
        if why:
            raise PIPAxiomError(f"element #{k} {why}")
        if name in seen:
            raise PIPAxiomError(f"element {quote_names([name])!r} is listed twice")
        seen.add(name)
    return list(elements)


def pip_model_from_data(data: Any, source: str = "pip") -> PipModel:
    """The model of a parsed PIP file (a mapping with the keys of the module docstring)."""
    if not isinstance(data, dict):
        raise PIPAxiomError("a PIP file holds one mapping with the keys 'elements', 'less', 'inconsistent'")
    unknown = sorted(str(k) for k in data if k not in _KEYS)
    if unknown:
        raise PIPAxiomError(f"unknown key {quote_names(unknown[:1])!r} (the keys are {', '.join(_KEYS)})")
    names = _names(data)
    index = {name: i for i, name in enumerate(names)}
    pip = pip_from_generators(names, _pairs(data, "less", index), _pairs(data, "inconsistent", index))
    return PipModel(pip, names, source)


def load_pip_file(path: str | os.PathLike[str]) -> PipModel:
    """The model of the PIP in a JSON or YAML (``.yaml``, ``.yml``) file, or of a shipped
    one by name (``example_pip``: :data:`DATA_DIR` ``/example_pip.json``); every problem
    is an :class:`InvalidInputError` naming the file."""
    from ..inputs import show_path

    p = os.fspath(path)
    shipped = DATA_DIR / f"{p}.json"
    if not os.path.exists(p) and p.isidentifier() and shipped.exists():
        p = os.fspath(shipped)
    data = _parse_file(p)
    try:
        return pip_model_from_data(data, os.path.basename(p))
    except InvalidInputError as exc:
        raise type(exc)(f"PIP file {show_path(p)}: {exc}") from None


def pip_file_data(pip: Any, names: Sequence[str]) -> dict[str, Any]:
    """A PIP as the contents of a PIP file: its covers as ``less`` and its minimal
    inconsistent pairs as ``inconsistent`` (``pip`` may be a lazy PIP view)."""
    return {
        "elements": list(names),
        "less": [[names[a], names[b]] for a, b in pip.covers()],
        "inconsistent": [[names[a], names[b]] for a, b in pip.minimal_inconsistent_pairs()],
    }
