"""The package's exception tree.

Every error the core raises derives from :class:`PipPlannerError`; bad user input
raises :class:`InvalidInputError` (also a :class:`ValueError`), and a request that
is well formed but cannot be planned raises :class:`NoPlanError`.  The CLI and the
ROS nodes turn these into one-line messages at the edge.

Examples
--------
>>> from robot_pip_planner.errors import InvalidStateError, InvalidInputError
>>> issubclass(InvalidStateError, InvalidInputError)
True
"""
from __future__ import annotations

__all__ = [
    "IllegalMoveError",
    "InvalidInputError",
    "InvalidStateError",
    "NoPlanError",
    "PIPAxiomError",
    "PipPlannerError",
    "SystemDefinitionError",
]


class PipPlannerError(Exception):
    """Base class of every error raised by robot_pip_planner."""


class InvalidInputError(PipPlannerError, ValueError):
    """An argument is malformed or out of range."""


class InvalidStateError(InvalidInputError):
    """A state (direction word or vertical set) is not a state of the arm."""


class IllegalMoveError(InvalidInputError):
    """A move, or a set of simultaneous moves, cannot be applied to a state."""


class PIPAxiomError(InvalidInputError):
    """A poset with inconsistent pairs violates one of the PIP axioms."""


class NoPlanError(PipPlannerError):
    """The request is well formed but no plan can be produced."""


class SystemDefinitionError(InvalidInputError):
    """A reconfigurable system or one of its generators is ill-formed."""
