"""The YAML forms of a system's vertices, label lists and states, shared by the file
reader (:mod:`.yaml_io`) and the system's own state parser (:mod:`.model`).

A state is written as labels in vertex order (a list, or a word when every label is one
character) or as a mapping ``{default: L, where: {L2: [v, ...]}}``.

Examples
--------
>>> state_values({"default": 0, "where": {1: ["b"]}}, ["a", "b"], {"0": 0, "1": 1}, "home")
[0, 1]
>>> labels_list("01", 2, {"0": 0, "1": 1}, "from")
[0, 1]
"""
from __future__ import annotations

from collections.abc import Hashable, Sequence
from typing import Any

from ..errors import InvalidInputError, InvalidStateError, SystemDefinitionError
from ..inputs import load_yaml
from ..text import excerpt

__all__ = ["vertex", "labels_list", "state_values", "state_values_from_text", "MAX_NAME_CHARS",
           "MAX_STATE_SPEC_CHARS"]

#: Longest name, label or vertex name in a YAML system.
MAX_NAME_CHARS = 100
#: Longest state written as YAML text (``{default: 0, where: ...}``).
MAX_STATE_SPEC_CHARS = 100_000


def _err(where: str, msg: str) -> SystemDefinitionError:
    return SystemDefinitionError(f"{where}: {msg}")


def vertex(x: Any, where: str) -> Hashable:
    if isinstance(x, list):
        if not x or not all(isinstance(c, int) and not isinstance(c, bool) for c in x):
            raise _err(where, f"a point vertex must be a non-empty list of integers, got {excerpt(x)}")
        return tuple(x)
    if isinstance(x, str) and len(x) > MAX_NAME_CHARS:
        raise _err(where, f"a vertex name of {len(x)} characters; at most MAX_NAME_CHARS = {MAX_NAME_CHARS}")
    if isinstance(x, (str, int)) and not isinstance(x, bool):
        return x
    raise _err(where, f"a vertex must be a name, a number or a list of integers, got {excerpt(x)}")


def labels_list(x: Any, n: int, labels: dict[str, Hashable], where: str) -> list[Hashable]:
    if isinstance(x, list):
        if len(x) != n:
            raise _err(where, f"{len(x)} labels given for {n} vertices")
        vals: list[Any] = x
    elif isinstance(x, str) and len(x) == n and all(ch in labels for ch in x):
        vals = list(x)
    elif n == 1 and isinstance(x, (str, int)) and str(x) in labels:
        vals = [x]
    elif isinstance(x, str):
        raise _err(where, f"the word {excerpt(x)} does not give one label for each of the {n} vertices")
    else:
        raise _err(where, f"expected a list of {n} labels, got {excerpt(x)}")
    out = []
    for v in vals:
        key = str(v)
        if key not in labels:
            raise _err(where, f"{excerpt(v)} is not one of the labels {excerpt(list(labels.values()))}")
        out.append(labels[key])
    return out


def state_values_from_text(text: str, vertices: Sequence[Hashable], labels: dict[str, Hashable],
                           what: str = "state") -> list[Hashable]:
    """The labels, in vertex order, of a state written as YAML text (a mapping or a list);
    :class:`InvalidStateError` saying what is wrong."""
    if len(text) > MAX_STATE_SPEC_CHARS:
        raise InvalidStateError(f"{what}: a state mapping of {len(text)} characters; at most "
                                f"MAX_STATE_SPEC_CHARS = {MAX_STATE_SPEC_CHARS}")
    try:
        spec = load_yaml(text, what)
    except InvalidInputError as exc:
        raise InvalidStateError(str(exc)) from None
    try:
        return state_values(spec, vertices, labels, what)
    except SystemDefinitionError as exc:
        raise InvalidStateError(str(exc)) from None


def state_values(spec: Any, vertices: Sequence[Hashable], labels: dict[str, Hashable], where: str) -> list[Hashable]:
    if isinstance(spec, dict):
        extra = set(map(str, spec)) - {"default", "where"}
        if extra or "default" not in spec:
            raise _err(where, "a state mapping needs 'default' and optionally 'where' (label -> list of vertices)")
        default = spec["default"]
        if str(default) not in labels:
            raise _err(where, f"default label {excerpt(default)} is not one of {excerpt(list(labels.values()))}")
        vals = {v: labels[str(default)] for v in vertices}
        where_spec = spec.get("where") or {}
        if not isinstance(where_spec, dict):
            raise _err(where, "'where' must map labels to lists of vertices")
        for lab, vs in where_spec.items():
            if str(lab) not in labels:
                raise _err(where, f"{excerpt(lab)} is not one of the labels {excerpt(list(labels.values()))}")
            if not isinstance(vs, list):
                raise _err(where, f"'where: {lab}' must be a list of vertices")
            for x in vs:
                v = vertex(x, where)
                if v not in vals:
                    raise _err(where, f"{excerpt(x)} is not a vertex")
                vals[v] = labels[str(lab)]
        return [vals[v] for v in vertices]
    return labels_list(spec, len(vertices), labels, where)
