"""The arm parameters both nodes declare, with descriptors, ranges and validation.

``arm``            quadrant | strip | tunnel (read-only)
``links``          number of links, 1..MAX_LINKS (read-only)
``width``          grid height; 0 = the arm's own (read-only)
``system_file``    a reconfigurable system instead of the arm: a YAML file, or the name
                   of a shipped one such as ``hexagonal_robot``; empty (the default): use
                   ``arm``/``links``/``width``, which are ignored otherwise (read-only).
                   The state complex is explored (at most
                   :data:`~robot_pip_planner.systems.DEFAULT_MAX_STATES` states) and its
                   PIP extracted at start-up; a malformed or non-CAT(0) system stops the
                   node with ``error: parameter 'system_file': ...``
``pip_file``       any PIP instead of the arm: a JSON or YAML PIP file
                   (:mod:`robot_pip_planner.models.pip_file`); states are sets of element
                   names such as ``{a,b}`` (``root``: the empty ideal).  A malformed file
                   stops the node with ``error: parameter 'pip_file': ...`` (read-only).
``initial_state``  the state until the arm reports (planner) / the start state (sim arm);
                   a word, a vertical set such as ``{1,4,7,9}`` or ``home`` (read-only).  A
                   system's state of digits must be quoted as a string
                   (``initial_state:="'0011'"``), or it arrives as a number.
"""
from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType)
from rclpy.exceptions import ParameterException
from rclpy.node import Node

from ..models.arms import ARM_NAMES, MAX_LINKS, make_arm
from ..models.base import AnyModel
from ..errors import InvalidInputError, PipPlannerError

__all__ = ["ParameterError", "declare_arm", "declare_float", "declare_int", "declare_string"]


class ParameterError(InvalidInputError):
    """A node's parameters are invalid; the message names the parameter and the value."""


def _declare(node: Node, name: str, default: Any, descriptor: ParameterDescriptor) -> Any:
    try:
        node.declare_parameter(name, default, descriptor)
    except ParameterException as exc:
        raise ParameterError(f"parameter '{name}': {exc}") from None
    return node.get_parameter(name).value


def declare_arm(node: Node, *, default_arm: str = "strip", default_links: int = 9) -> tuple[AnyModel, str]:
    """Declare ``arm``, ``links``, ``width``, ``system_file``, ``pip_file`` and ``initial_state``;
    build the arm (a :class:`~robot_pip_planner.systems.SystemArm`, with its PIP
    built, if ``system_file`` is set).

    Returns the arm and the canonical initial state.  Raises :class:`ParameterError`
    with a message naming the offending parameter.
    """
    name = _declare(node, "arm", default_arm, ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, read_only=True,
        description="Arm model", additional_constraints=" | ".join(ARM_NAMES)))
    links = _declare(node, "links", default_links, ParameterDescriptor(
        type=ParameterType.PARAMETER_INTEGER, read_only=True, description="Number of links",
        integer_range=[IntegerRange(from_value=1, to_value=MAX_LINKS, step=1)]))
    width = _declare(node, "width", 0, ParameterDescriptor(
        type=ParameterType.PARAMETER_INTEGER, read_only=True,
        description="Height of the grid; 0: the arm's own (links for quadrant, 1 for strip)",
        integer_range=[IntegerRange(from_value=0, to_value=MAX_LINKS, step=1)]))
    system_file = _declare(node, "system_file", "", ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, read_only=True,
        description="A reconfigurable system (YAML file or shipped name, e.g. hexagonal_robot) "
                    "instead of arm/links/width; empty: the arm"))
    initial = _declare(node, "initial_state", "home", ParameterDescriptor(
        dynamic_typing=True, read_only=True,
        description="Initial state: a direction word (E/N/S per link), a vertical set like "
                    "'{1,4,7,9}', or 'home'"))
    pip_file = _declare(node, "pip_file", "", ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, read_only=True,
        description="Any PIP from a JSON or YAML file instead of arm/links/width; empty: the arm"))
    if system_file.strip() and pip_file.strip():
        raise ParameterError("parameters 'system_file' and 'pip_file': give one of them, not both")
    if pip_file.strip():
        arm = _pip_model(pip_file.strip())
    elif system_file.strip():
        arm = _system_arm(system_file.strip())
    elif name not in ARM_NAMES:
        raise ParameterError(f"parameter 'arm': unknown arm {name!r} (choose from: {', '.join(ARM_NAMES)})")
    else:
        try:
            arm = make_arm(name, links, width or None)
        except PipPlannerError as exc:
            raise ParameterError(f"parameters 'arm'/'links'/'width': {exc}") from None
    if isinstance(initial, int) and not isinstance(initial, bool):
        initial = str(initial)  # e.g. -p initial_state:=1479 arrives as an integer
    if not isinstance(initial, str):
        raise ParameterError(f"parameter 'initial_state' must be a string, got {initial!r}")
    try:
        word = arm.parse_state(initial)
    except PipPlannerError as exc:
        raise ParameterError(f"parameter 'initial_state': {exc}") from None
    return arm, word


def _pip_model(path: str) -> AnyModel:
    """The model of the PIP in ``pip_file``."""
    from ..models.pip_file import load_pip_file

    try:
        return load_pip_file(path)
    except PipPlannerError as exc:
        raise ParameterError(f"parameter 'pip_file': {exc}") from None


def _system_arm(path: str) -> AnyModel:
    """The system of ``system_file`` with its PIP built (so that a non-CAT(0) system
    fails here, at start-up)."""
    from ..models.system import load_system_arm

    try:
        arm = load_system_arm(path)
        arm.pip  # noqa: B018 - explore, decide CAT(0), extract the PIP
    except PipPlannerError as exc:
        raise ParameterError(f"parameter 'system_file': {exc}") from None
    return arm


def declare_float(node: Node, name: str, default: float, description: str, *,
                  low: float, high: float) -> float:
    """Declare a double parameter with a closed range."""
    return float(_declare(node, name, float(default), ParameterDescriptor(
        type=ParameterType.PARAMETER_DOUBLE, description=description,
        floating_point_range=[FloatingPointRange(from_value=float(low), to_value=float(high))])))


def declare_int(node: Node, name: str, default: int, description: str, *, low: int, high: int) -> int:
    """Declare an integer parameter with a closed range."""
    return int(_declare(node, name, int(default), ParameterDescriptor(
        type=ParameterType.PARAMETER_INTEGER, description=description,
        integer_range=[IntegerRange(from_value=int(low), to_value=int(high), step=1)])))


def declare_string(node: Node, name: str, default: str, description: str) -> str:
    """Declare a string parameter."""
    return str(_declare(node, name, default, ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, description=description)))
