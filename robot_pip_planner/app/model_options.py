"""Building a model from options: the one place where command-line flags and node
parameters become what the planner plans on.

:class:`ModelOptions` holds what every front end can choose — an arm kind with its links
and width (and a snake's columns), a reconfigurable system from YAML, or a PIP file —
and :func:`build_model` builds the model: a registered arm
(:data:`~robot_pip_planner.models.arms.ARMS`), a
:class:`~robot_pip_planner.systems.system_model.SystemModel` for a system or a
system-only arm kind (:data:`SYSTEM_ONLY_ARMS`, the snake), or a PIP file's model.
A bad option is an :class:`OptionError` naming the options at fault by their keys, which
each front end spells its own way (:data:`CLI_SPELLING`, the nodes' parameter names).

Examples
--------
>>> build_model(ModelOptions(arm="quadrant", links=4)).title
'quadrant arm, 4 links'
>>> build_model(ModelOptions(arm="hexapod"))
Traceback (most recent call last):
...
robot_pip_planner.app.model_options.OptionError: unknown arm 'hexapod' (choose from: quadrant, strip, tunnel, snake)
>>> build_model(ModelOptions(system="hexagonal_robot")).size_unit
'vertices'
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeVar

from ..errors import InvalidInputError, PipPlannerError
from ..models.arms import ARMS, make_arm
from ..models.base import AnyModel
from ..systems.complex import DEFAULT_MAX_STATES
from ..text import excerpt

if TYPE_CHECKING:
    from ..systems.library import ArmSystem
    from ..systems.model import ReconfigurableSystem

__all__ = [
    "ARM_KINDS",
    "CLI_SPELLING",
    "SYSTEM_ONLY_ARMS",
    "ModelOptions",
    "OptionError",
    "build_arm_system",
    "build_model",
    "build_system",
]

_T = TypeVar("_T")

#: Arm kinds that exist only as reconfigurable systems (no closed-form PIP, maybe not CAT(0)).
SYSTEM_ONLY_ARMS: tuple[str, ...] = ("snake",)

#: Every arm kind an ``arm`` option may name.
ARM_KINDS: tuple[str, ...] = tuple(ARMS) + SYSTEM_ONLY_ARMS

#: How the command line spells each option in its messages.
CLI_SPELLING: Mapping[str, str] = {"arm": "--arm", "links": "--links", "width": "--width",
                                   "columns": "--columns", "system": "--system", "pip": "--pip"}


class OptionError(InvalidInputError):
    """Options that do not make a model: ``options`` are the keys of the options at fault
    (fields of :class:`ModelOptions`), ``reason`` says why."""

    def __init__(self, options: tuple[str, ...], reason: str) -> None:
        super().__init__(reason)
        self.options = options
        self.reason = reason


@dataclass(frozen=True)
class ModelOptions:
    """What a front end chose (see the module docstring); ``width`` ``None`` is the arm's
    own, ``columns`` ``None`` a snake's links."""

    arm: str = "strip"
    links: int = 9
    width: int | None = None
    columns: int | None = None
    system: str | None = None
    pip: str | None = None
    max_states: int = DEFAULT_MAX_STATES


def build_model(options: ModelOptions, spelling: Mapping[str, str] = CLI_SPELLING) -> AnyModel:
    """The model ``options`` name (see the module docstring); :class:`OptionError` if
    they name none."""
    if options.pip and options.system:
        raise OptionError(("system", "pip"), f"give {spelling['pip']} or {spelling['system']}, not both")
    if options.pip:
        from ..models.pip_file import load_pip_file

        return _option("pip", lambda: load_pip_file(str(options.pip)))
    if options.system or options.arm in SYSTEM_ONLY_ARMS:
        from ..systems.system_model import SystemModel

        system = build_system(options)
        return SystemModel(system, max_states=options.max_states)
    return _arm_option(options, make_arm)


def build_system(options: ModelOptions) -> ReconfigurableSystem:
    """The reconfigurable system ``options`` name: a system file (or shipped system), the
    snake, or an arm as a system (:func:`build_arm_system`)."""
    if options.system:
        from ..systems.system_model import load_system_model

        return _option("system", lambda: load_system_model(str(options.system)).system)
    if options.arm == "snake":
        from ..systems.library import snake

        return _option("arm", lambda: snake(options.links, options.width or 1, options.columns or options.links))
    return build_arm_system(options)


def build_arm_system(options: ModelOptions) -> ArmSystem:
    """The arm ``options.arm`` names (a registered arm) as a reconfigurable system."""
    from ..systems.library import arm_system

    return _arm_option(options, arm_system)


def _arm_option(options: ModelOptions, build: Callable[[str, int, int | None], _T]) -> _T:
    """``build(arm, links, width)`` for a registered arm kind; errors as :class:`OptionError`."""
    if options.arm not in ARMS:
        raise OptionError(("arm",), f"unknown arm {excerpt(options.arm)} (choose from: {', '.join(ARM_KINDS)})")
    try:
        return build(options.arm, options.links, options.width)
    except PipPlannerError as exc:
        raise OptionError(("arm", "links", "width"), str(exc)) from None


def _option(key: str, build: Callable[[], _T]) -> _T:
    """``build()``, its library errors as an :class:`OptionError` of the option ``key``."""
    try:
        return build()
    except OptionError:
        raise
    except PipPlannerError as exc:
        raise OptionError((key,), str(exc)) from None
