"""Shortening edge paths without a PIP, by local rewrites (Abrams--Ghrist).

Cited at the end of section ``sec:optimization`` (``[AG, Algorithm 8.1]``).  A path
is a list of *steps*, each a set of moves spanning a cube at the current state.  Two
rewrites are applied until neither applies:

* **cancel** -- a move in step ``k`` whose inverse is in step ``k + 1`` is removed
  from both (the path crossed a hyperplane and came straight back);
* **slide** -- a move of step ``k + 1`` that together with step ``k`` spans a cube at
  the state before step ``k`` joins step ``k``.

Empty steps disappear.  Slides move moves earlier and cancels remove them, so this
terminates.  On a CAT(0) complex the result is the *normal cube path*: if a
hyperplane were crossed twice, the second crossing could slide back (every move in
between crosses that hyperplane's moves, and crossing hyperplanes span squares
wherever their edges meet) and cancel; and once every move of step ``k + 1`` is
blocked by a move of step ``k``, step ``k`` is exactly layer ``k`` of the poset ``B``
of section ``sec:optimization``, so there are ``d(B)`` steps, the fewest possible.

:func:`shorten` works on any :class:`~robot_pip_planner.models.base.Model`: its
``apply`` validates a set of simultaneous moves (raising on an illegal one), its
``advance`` applies them, and moves have ``inverse()``.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> from robot_pip_planner.models.base import Move
>>> arm = make_arm("quadrant", 3)
>>> walk = [[Move((3,), "E", "N")], [Move((2, 3), "EN", "NE")], [Move((1, 2), "EN", "NE")],
...         [Move((3,), "E", "N")], [Move((3,), "N", "E")], [Move((3,), "E", "N")]]
>>> r = shorten(arm, "EEE", walk)
>>> r.input_moves, r.num_moves, r.num_steps, r.states
(6, 4, 3, ('EEE', 'EEN', 'ENE', 'NEN'))
>>> [str(m) for m in r.steps[-1]]
['links 1,2 EN->NE', 'links 3 E->N']
"""
from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from ..errors import IllegalMoveError, InvalidInputError
from ..models.base import M, Model, ModelMove
from .complex import StateComplex

__all__ = [
    "MAX_SHORTEN_MOVES",
    "MAX_SHORTEN_WORK",
    "ShortenResult",
    "complex_loop_rewrites_to_nothing",
    "rewrite",
    "shorten",
]

#: Most moves :func:`shorten` takes.
MAX_SHORTEN_MOVES = 10_000
#: Most moves times letters of a state (links of an arm) :func:`shorten` takes: a few
#: seconds of cube checks.
MAX_SHORTEN_WORK = 200_000

#: A state and a move of :func:`rewrite`.
S = TypeVar("S", bound=Hashable)
T = TypeVar("T")


@dataclass(frozen=True)
class ShortenResult:
    """The rewritten path: its steps and the states before and after each."""

    start: str
    steps: tuple[tuple[ModelMove, ...], ...]
    states: tuple[str, ...]
    input_moves: int
    input_steps: int

    @property
    def num_moves(self) -> int:
        return sum(len(s) for s in self.steps)

    @property
    def num_steps(self) -> int:
        return len(self.steps)

    @property
    def goal(self) -> str:
        return self.states[-1]

    def to_json(self) -> dict[str, Any]:
        return {
            "start": self.start,
            "goal": self.goal,
            "input_moves": self.input_moves,
            "input_steps": self.input_steps,
            "num_moves": self.num_moves,
            "num_steps": self.num_steps,
            "steps": [[m.to_json() for m in s] for s in self.steps],
            "states": list(self.states),
        }


def rewrite(
    start: S,
    steps: Sequence[Sequence[T]],
    *,
    is_cube: Callable[[S, list[T]], bool],
    advance: Callable[[S, list[T]], S],
    is_inverse: Callable[[T, T], bool],
) -> list[list[T]]:
    """The rewriting itself, on abstract states and moves.

    ``is_cube(state, moves)`` says whether ``moves`` span a cube at ``state``;
    ``advance(state, moves)`` applies such a set; ``is_inverse(a, b)`` says whether
    ``b`` undoes ``a`` (taken in the next step).
    """
    path = [list(s) for s in steps if len(s)]
    states = [start]
    for s in path:
        states.append(advance(states[-1], s))
    k = 0
    while k < len(path) - 1:
        changed = False
        cur, nxt = path[k], path[k + 1]
        # cancel a move against its inverse in the next step
        for i, m in enumerate(cur):
            j = next((j for j, x in enumerate(nxt) if is_inverse(m, x)), None)
            if j is not None:
                del cur[i]
                del nxt[j]
                changed = True
                break
        if not changed:
            for j, m in enumerate(nxt):
                if is_cube(states[k], cur + [m]):
                    cur.append(m)
                    del nxt[j]
                    changed = True
                    break
        if changed:
            # the state after both steps is unchanged: recompute the one between them,
            # then drop the steps that became empty (they leave the state as it was)
            states[k + 1] = advance(states[k], cur) if cur else states[k]
            for i in (k + 1, k):
                if not path[i]:
                    del path[i]
                    del states[i + 1]
            k = max(k - 1, 0)
        else:
            k += 1
    return path


def shorten(arm: Model[M], start: str, steps: Sequence[Sequence[M]]) -> ShortenResult:
    """Shorten an edge or cube path of ``arm`` from ``start`` (any notation the arm
    parses).  Every step is validated first (:class:`IllegalMoveError` names the step).
    At most :data:`MAX_SHORTEN_MOVES` moves, and :data:`MAX_SHORTEN_WORK` moves times
    links (each rewrite checks a cube on the whole arm)."""
    moves = sum(len(step) for step in steps)
    if moves > MAX_SHORTEN_MOVES:
        raise InvalidInputError(f"{moves} moves to shorten; at most MAX_SHORTEN_MOVES = {MAX_SHORTEN_MOVES}")
    if moves * arm.size > MAX_SHORTEN_WORK:
        raise InvalidInputError(f"{moves} moves on states of {arm.size} letters to shorten; at most "
                                f"MAX_SHORTEN_WORK = {MAX_SHORTEN_WORK} moves x letters")
    a = arm.parse_state(start)
    word = a
    n_in = 0
    clean: list[list[M]] = []
    for k, given in enumerate(steps, 1):
        step = list(given)
        if not step:
            continue
        try:
            word = arm.apply(word, step)
        except IllegalMoveError as exc:
            raise IllegalMoveError(f"step {k} of the input path: {exc}") from None
        n_in += len(step)
        clean.append(step)

    def is_cube(state: str, moves: list[M]) -> bool:
        try:
            arm.apply(state, moves)
        except IllegalMoveError:
            return False
        return True

    path = rewrite(a, clean, is_cube=is_cube, advance=arm.advance, is_inverse=lambda m, x: m.inverse() == x)
    states = [a]
    for s in path:
        states.append(arm.advance(states[-1], s))
    if states[-1] != word:  # pragma: no cover - a rewrite never changes the end
        raise AssertionError("rewriting changed the end of the path")
    return ShortenResult(start=a, steps=tuple(tuple(s) for s in path), states=tuple(states),
                         input_moves=n_in, input_steps=len(clean))


def complex_loop_rewrites_to_nothing(cx: StateComplex, gens: Sequence[int]) -> bool:
    """Whether the closed edge path from home by generators ``gens`` (indices) of a state
    complex rewrites to the empty path (on a complex with flag links: whether it is
    null-homotopic)."""
    com = cx.commute

    def advance(state: int, moves: list[int]) -> int:
        for g in moves:
            state = cx.step(state, g)
        return state

    def is_cube(_state: int, moves: list[int]) -> bool:
        # the added generator is admissible where the step ends; commuting with the
        # step's generators keeps it admissible before the step
        new = moves[-1]
        return all(com[new, g] for g in moves[:-1])

    if not gens:
        return True
    path = rewrite(0, [[g] for g in gens], is_cube=is_cube, advance=advance, is_inverse=lambda a, b: a == b)
    return not path

