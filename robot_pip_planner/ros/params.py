"""The model parameters both nodes declare, with descriptors, ranges and validation; the
model itself is built by the application layer
(:func:`~robot_pip_planner.app.model_options.build_model`), as for the command line.

``arm``            quadrant | strip | tunnel | snake (read-only)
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

The planner's ``durations`` (:func:`declare_durations`) is the duration model of the
``time`` metric, in the text form of the command line's ``--durations``, read by the
application layer (:func:`~robot_pip_planner.app.requests.read_durations`).
"""
from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType
from rclpy.exceptions import ParameterException
from rclpy.node import Node

from ..app.model_options import ARM_KINDS, ModelOptions, OptionError, build_model
from ..app.requests import read_durations
from ..app.states import read_state
from ..errors import InvalidInputError, PipPlannerError
from ..models.arms import MAX_LINKS
from ..models.base import AnyModel
from ..planning.durations import Durations
from ..text import excerpt

__all__ = [
    "PARAMETER_SPELLING",
    "ParameterError",
    "declare_durations",
    "declare_float",
    "declare_int",
    "declare_model",
    "declare_string",
    "durations_parameter",
    "parameter_error",
]


class ParameterError(InvalidInputError):
    """A node's parameters are invalid; the message names the parameter and the value."""


def _declare(node: Node, name: str, default: Any, descriptor: ParameterDescriptor) -> Any:
    try:
        node.declare_parameter(name, default, descriptor)
    except ParameterException as exc:
        raise ParameterError(f"parameter '{name}': {exc}") from None
    return node.get_parameter(name).value


#: How the nodes spell the model's options (:class:`~robot_pip_planner.app.model_options.ModelOptions`).
PARAMETER_SPELLING: dict[str, str] = {"arm": "arm", "links": "links", "width": "width", "columns": "columns",
                                      "system": "system_file", "pip": "pip_file"}


def parameter_error(options: tuple[str, ...], reason: str) -> ParameterError:
    """``parameter 'x': reason``, or ``parameters 'x'/'y': reason``, in the nodes' spelling.

    >>> str(parameter_error(("system", "pip"), "give one"))
    "parameters 'system_file'/'pip_file': give one"
    """
    names = "/".join(f"'{PARAMETER_SPELLING.get(o, o)}'" for o in options)
    return ParameterError(f"parameter{'s' if len(options) > 1 else ''} {names}: {reason}")


def _declare_model_parameters(node: Node, default_arm: str, default_links: int) -> tuple[ModelOptions, Any]:
    """Declare the model's parameters; their options and the raw ``initial_state``."""
    name = _declare(node, "arm", default_arm, ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, read_only=True,
        description="Arm model", additional_constraints=" | ".join(ARM_KINDS)))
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
    options = ModelOptions(arm=name, links=links, width=width or None,
                           system=system_file.strip() or None, pip=pip_file.strip() or None)
    return options, initial


def declare_model(node: Node, *, default_arm: str = "strip", default_links: int = 9) -> tuple[AnyModel, str]:
    """Declare ``arm``, ``links``, ``width``, ``system_file``, ``pip_file`` and
    ``initial_state``; build the model (:func:`~robot_pip_planner.app.model_options.build_model`;
    a system's PIP is extracted here, so that a non-CAT(0) system fails at start-up).

    Returns the model and the initial state's word.  Raises :class:`ParameterError`
    with a message naming the offending parameter.
    """
    options, initial = _declare_model_parameters(node, default_arm, default_links)
    try:
        model = build_model(options, PARAMETER_SPELLING)
        model.pip  # noqa: B018 - explore, decide CAT(0), extract the PIP
    except OptionError as exc:
        raise parameter_error(exc.options, exc.reason) from None
    except PipPlannerError as exc:
        raise parameter_error(("system",) if options.system else ("arm",), str(exc)) from None
    if isinstance(initial, int) and not isinstance(initial, bool):
        initial = str(initial)  # e.g. -p initial_state:=1479 arrives as an integer
    if not isinstance(initial, str):
        raise ParameterError(f"parameter 'initial_state' must be a string, got {excerpt(initial)}")
    try:
        word = read_state(model, initial, what="initial state")
    except PipPlannerError as exc:
        raise ParameterError(f"parameter 'initial_state': {exc}") from None
    return model, word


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


def durations_parameter(value: object) -> Durations | None:
    """The ``durations`` parameter's model (``None``: blank); a :class:`ParameterError`
    naming the parameter for a bad text."""
    try:
        return read_durations(value)
    except PipPlannerError as exc:
        raise ParameterError(f"parameter 'durations': {exc}") from None


def declare_durations(node: Node) -> Durations | None:
    """Declare the planner's ``durations`` (default empty: every move ``move_duration``)."""
    return durations_parameter(declare_string(
        node, "durations", "", "Duration model of the time metric, as the command line's --durations "
                               "(e.g. linear:2..1*kind:corner=1,flip=0.5); empty: move_duration per move"))


def declare_string(node: Node, name: str, default: str, description: str) -> str:
    """Declare a string parameter."""
    return str(_declare(node, name, default, ParameterDescriptor(
        type=ParameterType.PARAMETER_STRING, description=description)))
