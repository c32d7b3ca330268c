"""The fields of a message a bag defines, read as this package's definition has them.

A bag carries its own message definitions, and a decoded message has whatever fields
the bag's definition of its type gives it: ``robot_pip_planner_interfaces/msg/MoveCommand``
may be registered as ``string data``, its ``sequence`` as ``float64`` or its links as
``int64[]``.  Reading a field here checks that it is there and holds what the package's
definition says (an unsigned integer of so many bits, a string, a float, a flag, an
array of unsigned integers), and raises :class:`FieldError` saying which field is not.
Strings must not hold a NUL character: ROS cannot send one (a string ends at it).

Works on ``rosbags`` messages (arrays are numpy arrays) and on rclpy messages alike.
No rclpy here.

Examples
--------
>>> from types import SimpleNamespace as Msg
>>> import numpy as np
>>> uint(Msg(sequence=7), "sequence", 64), text(Msg(word="NE"), "word")
(7, 'NE')
>>> uints(Msg(links=np.array([2, 3], dtype=np.uint32)), "links", 32)
(2, 3)
>>> uint(Msg(sequence=-1.5), "sequence", 64)
Traceback (most recent call last):
...
robot_pip_planner.rosbag.fields.FieldError: field 'sequence' is a float, not a uint64
>>> text(Msg(), "commander")
Traceback (most recent call last):
...
robot_pip_planner.rosbag.fields.FieldError: no field 'commander'
"""
from __future__ import annotations

import operator
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..text import excerpt

__all__ = ["FieldError", "flag", "optional_text", "optional_uint", "real", "text", "uint", "uints"]


class FieldError(InvalidInputError):
    """A field of a decoded message is missing or does not hold what this package's
    definition of the type says."""


_MISSING = object()


def _get(msg: Any, name: str) -> Any:
    value = getattr(msg, name, _MISSING)
    if value is _MISSING:
        raise FieldError(f"no field {name!r}")
    return value


def _kind(value: Any) -> str:
    """``a float``, ``an int``: what ``value`` is, for a message."""
    name = type(value).__name__
    return f"{'an' if name[0] in 'aeiou' else 'a'} {name}"


def _integer(value: Any, name: str, bits: int) -> int:
    """``value`` as an int in ``[0, 2**bits)``, or :class:`FieldError`."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise FieldError(f"field {name!r} is {_kind(value)}, not a uint{bits}")
    number = operator.index(value)
    if not 0 <= number < 1 << bits:
        raise FieldError(f"field {name!r} is {excerpt(number)}, not a uint{bits}")
    return number


def uint(msg: Any, name: str, bits: int) -> int:
    """Field ``name`` of ``msg``: an unsigned integer of ``bits`` bits."""
    return _integer(_get(msg, name), name, bits)


def optional_uint(msg: Any, name: str, bits: int, default: int = 0) -> int:
    """Like :func:`uint`, ``default`` if ``msg`` has no such field (an older definition)."""
    return default if getattr(msg, name, _MISSING) is _MISSING else uint(msg, name, bits)


def uints(msg: Any, name: str, bits: int) -> tuple[int, ...]:
    """Field ``name`` of ``msg``: an array of unsigned integers of ``bits`` bits."""
    value = _get(msg, name)
    if isinstance(value, np.ndarray):
        if value.ndim != 1 or value.dtype.kind not in "ui":
            raise FieldError(f"field {name!r} is an array of {value.dtype}, not of uint{bits}")
        if value.dtype.kind == "u" and value.dtype.itemsize * 8 <= bits:
            return tuple(value.tolist())  # (every value fits)
        numbers = value.tolist()
    elif isinstance(value, (list, tuple)) or hasattr(value, "typecode"):  # array.array of rclpy
        numbers = list(value)
    else:
        raise FieldError(f"field {name!r} is {_kind(value)}, not an array of uint{bits}")
    return tuple(_integer(v, name, bits) for v in numbers)


def text(msg: Any, name: str) -> str:
    """Field ``name`` of ``msg``: a string (without NUL)."""
    value = _get(msg, name)
    if not isinstance(value, str):
        raise FieldError(f"field {name!r} is {_kind(value)}, not a string")
    if "\0" in value:
        raise FieldError(f"field {name!r} holds a NUL character, which ROS cannot send: "
                         f"{excerpt(value)}")
    return value


def optional_text(msg: Any, name: str, default: str = "") -> str:
    """Like :func:`text`, ``default`` if ``msg`` has no such field (an older definition)."""
    return default if getattr(msg, name, _MISSING) is _MISSING else text(msg, name)


def real(msg: Any, name: str) -> float:
    """Field ``name`` of ``msg``: a float (any value, inf and nan included)."""
    value = _get(msg, name)
    if not isinstance(value, (float, np.floating)):
        raise FieldError(f"field {name!r} is {_kind(value)}, not a float64")
    return float(value)


def flag(msg: Any, name: str) -> bool:
    """Field ``name`` of ``msg``: a bool."""
    value = _get(msg, name)
    if not isinstance(value, (bool, np.bool_)):
        raise FieldError(f"field {name!r} is {_kind(value)}, not a bool")
    return bool(value)
