"""Order ideals of a PIP: tests, generation, extremal elements, depth.

An *order ideal* ``I`` of ``P`` is a down-closed subset; it is *consistent* if it
contains no inconsistent pair (Definition ``def:cubePIP``).  Consistent order
ideals are the vertices of the cube complex ``X(P)``.  Subsets are passed as any
iterable of element indices; results are frozensets or lists of indices.

Examples
--------
>>> from robot_pip_planner.poset.pip import PIP
>>> P = PIP(4, [(0, 1), (0, 2), (1, 3)], [(2, 3)])
>>> sorted(ideal_generated_by(P, [3]))
[0, 1, 3]
>>> is_consistent_ideal(P, {0, 1, 2}), is_consistent_ideal(P, {0, 1, 2, 3})
(True, False)
>>> maximal_elements(P, {0, 1, 2}), depth(P, {0, 1, 3})
([1, 2], 3)
"""
from __future__ import annotations

from collections.abc import Iterable

from ..errors import InvalidInputError
from .order import longest_chain_layers
from .pip import PIPView

__all__ = [
    "check_consistent_ideal",
    "consistent_ideal_problem",
    "depth",
    "ideal_generated_by",
    "is_consistent_ideal",
    "is_order_ideal",
    "layers",
    "longest_chain_layers",
    "maximal_elements",
    "minimal_elements",
]


def _as_set(pip: PIPView, subset: Iterable[int]) -> frozenset[int]:
    s = frozenset(int(x) for x in subset)
    bad = [x for x in s if not 0 <= x < pip.size]
    if bad:
        raise InvalidInputError(f"element {bad[0]} is not an element of the PIP (0..{pip.size - 1})")
    return s


def _ideal_violation(pip: PIPView, s: frozenset[int]) -> str | None:
    for x in s:
        for y in pip.lower_covers(x):
            if y not in s:
                return f"not an order ideal: it contains {pip.name(x)!r} but not {pip.name(y)!r} below it"
    for x in s:
        for y in pip.inconsistent_partners(x):
            if y in s:
                return f"not consistent: it contains the inconsistent pair {pip.name(x)!r}, {pip.name(y)!r}"
    return None


def is_order_ideal(pip: PIPView, subset: Iterable[int]) -> bool:
    """Whether ``subset`` is down-closed."""
    s = _as_set(pip, subset)
    return all(y in s for x in s for y in pip.lower_covers(x))


def is_consistent_ideal(pip: PIPView, subset: Iterable[int]) -> bool:
    """Whether ``subset`` is a consistent order ideal (a vertex of ``X(P)``).

    An order ideal holding an inconsistent pair holds a minimal one, so checking
    the minimal pairs suffices.
    """
    return _ideal_violation(pip, _as_set(pip, subset)) is None


def consistent_ideal_problem(pip: PIPView, subset: Iterable[int]) -> str | None:
    """Why ``subset`` is not a consistent order ideal (``None`` if it is one).

    >>> from robot_pip_planner.poset.pip import PIP
    >>> consistent_ideal_problem(PIP(2, [(0, 1)], names="ab"), [1])
    "not an order ideal: it contains 'b' but not 'a' below it"
    """
    return _ideal_violation(pip, _as_set(pip, subset))


def check_consistent_ideal(pip: PIPView, subset: Iterable[int]) -> frozenset[int]:
    """Return ``subset`` as a frozenset, or raise :class:`InvalidInputError` saying why
    it is not a consistent order ideal."""
    s = _as_set(pip, subset)
    why = _ideal_violation(pip, s)
    if why:
        raise InvalidInputError(f"the set is {why}")
    return s


def ideal_generated_by(pip: PIPView, subset: Iterable[int]) -> frozenset[int]:
    """The smallest order ideal containing ``subset`` (its down-closure)."""
    seen = set(_as_set(pip, subset))
    stack = list(seen)
    while stack:
        for y in pip.lower_covers(stack.pop()):
            if y not in seen:
                seen.add(y)
                stack.append(y)
    return frozenset(seen)


def maximal_elements(pip: PIPView, ideal: Iterable[int]) -> list[int]:
    """Maximal elements of an order ideal (those with no upper cover inside it)."""
    s = _as_set(pip, ideal)
    return sorted(x for x in s if not any(y in s for y in pip.upper_covers(x)))


def minimal_elements(pip: PIPView, subset: Iterable[int]) -> list[int]:
    """Minimal elements of a convex subset (those with no lower cover inside it)."""
    s = _as_set(pip, subset)
    return sorted(x for x in s if not any(y in s for y in pip.lower_covers(x)))


def layers(pip: PIPView, subset: Iterable[int]) -> list[list[int]]:
    """Split a convex subset by the length of the longest chain ending at each element:
    layer ``k`` holds the elements whose longest chain inside the subset from a minimal
    element has ``k + 1`` elements.  Every layer is an antichain.  For an ideal ``B``
    these layers are the steps of the normal cube path (Definition ``def:normal``)."""
    s = _as_set(pip, subset)
    return longest_chain_layers(s, lambda x: [y for y in pip.lower_covers(x) if y in s])


def depth(pip: PIPView, subset: Iterable[int]) -> int:
    """Size of a longest chain in a convex subset: the paper's ``d(B)``."""
    return len(layers(pip, subset))
