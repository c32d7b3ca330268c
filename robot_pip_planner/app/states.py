"""Reading a state from a user: bounded by the model's own limit, then parsed by it.

Every front end reads states (a plan's start and goal, a PIP's root, a node's initial
state, an action goal, a command's expected state) with :func:`read_state`: the text
is refused before anything reads it when it is longer than the model's
:attr:`~robot_pip_planner.models.base.Model.max_state_chars` (an arm's limit grows with
its links, a PIP file's with its names, a system's with its vertices and labels), and
then parsed by :meth:`~robot_pip_planner.models.base.Model.parse_state`.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("strip", 9)
>>> read_state(arm, "{1,4,7,9}")
'NEESEENES'
>>> read_state(arm, "E" * 200, what="goal")
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidStateError: goal of 200 characters is too long: at most 104 for 9 links
"""
from __future__ import annotations

from ..errors import InvalidStateError
from ..models.base import AnyModel

__all__ = ["read_state", "check_state_text", "is_blank"]


def check_state_text(model: AnyModel, text: object, *, what: str = "state") -> str:
    """``text`` if it is a string of at most ``model.max_state_chars`` characters, else an
    :class:`InvalidStateError` naming ``what`` (nothing of the text is read)."""
    if not isinstance(text, str):
        raise InvalidStateError(f"{what} must be a string, got {type(text).__name__}")
    limit = model.max_state_chars
    if len(text) > limit:
        raise InvalidStateError(f"{what} of {len(text)} characters is too long: at most {limit} "
                                f"for {model.size} {model.size_unit}")
    return text


def read_state(model: AnyModel, text: object, *, what: str = "state") -> str:
    """The state ``text`` names, as ``model``'s word (see the module docstring)."""
    return model.parse_state(check_state_text(model, text, what=what))


def is_blank(model: AnyModel, text: object, *, what: str = "start") -> bool:
    """Whether a request's optional state is left out (``None``, or only spaces), after
    the same bound as every state.

    >>> from robot_pip_planner.models.arms import make_arm
    >>> is_blank(make_arm("strip", 3), "  "), is_blank(make_arm("strip", 3), "home")
    (True, False)
    """
    return text is None or not check_state_text(model, text, what=what).strip()
