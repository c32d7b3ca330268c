"""Posets with inconsistent pairs (PIPs), held as a Hasse diagram plus the
minimal inconsistent pairs.

A PIP (section ``sec:combo`` of the paper) is a poset ``P`` with a set of
*inconsistent pairs* such that (1) an inconsistent pair has no common upper bound
and (2) inconsistency is inherited upward.  By Theorem ``th:poset`` (Ardila, Owen,
Sullivant) rooted CAT(0) cube complexes are exactly the complexes ``X(P)`` of PIPs.

Only the *cover relations* and the *minimal* inconsistent pairs are stored (as
compressed adjacency arrays), never the whole order or all inconsistent pairs:
both can be quadratically larger.  Elements are the integers ``0 .. len(P)-1``;
each has a hashable *name* for people (``pip.name(i)``).

Examples
--------
Four elements: ``a < b``, ``a < c``, ``d`` alone; ``b`` and ``c`` are inconsistent,
and so (inherited upward) is nothing else.

>>> P = PIP.from_relations("abcd", [("a", "b"), ("a", "c")], [("b", "c")])
>>> len(P), P.covers(), P.minimal_inconsistent_pairs_names()
(4, [(0, 1), (0, 2)], [('b', 'c')])
>>> P.is_inconsistent(P.index("b"), P.index("c")), P.is_inconsistent(P.index("b"), P.index("d"))
(True, False)
"""
from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from typing import Any, Protocol

import numpy as np

from ..errors import PIPAxiomError
from .axioms import FULL_VALIDATION_LIMIT, check_axioms, reduce_relations
from .order import kahn_rounds

__all__ = ["FULL_VALIDATION_LIMIT", "PIP", "PIPView"]



class PIPView(Protocol):
    """What a model's PIP offers element by element: both :class:`PIP` and the lazy
    :class:`~robot_pip_planner.models.tunnel.CoralPIP` (too large to hold) satisfy it.
    Whole-PIP work (covers, rerooting, drawing) goes through :meth:`materialize`."""

    @property
    def size(self) -> int:
        """The exact number of elements (may exceed any machine integer)."""
        ...

    @property
    def has_inconsistent_pairs(self) -> bool:
        """Whether any pair is inconsistent."""
        ...

    def name(self, i: int) -> Hashable:
        """The name of element ``i``."""
        ...

    def index(self, name: Hashable) -> int:
        """The element with this name."""
        ...

    def lower_covers(self, i: int) -> list[int]:
        """Elements covered by ``i``."""
        ...

    def upper_covers(self, i: int) -> list[int]:
        """Elements covering ``i``."""
        ...

    def inconsistent_partners(self, i: int) -> list[int]:
        """Elements forming a minimal inconsistent pair with ``i``."""
        ...

    def materialize(self) -> PIP:
        """The whole PIP, same element ids (an :class:`InvalidInputError` if too large)."""
        ...


def _csr(n: int, src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Compressed adjacency: ``dst[ptr[v]:ptr[v+1]]`` are the targets of ``v``."""
    order = np.argsort(src, kind="stable")
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=ptr[1:])
    return ptr, dst[order].astype(np.int64)


class PIP:
    """A finite poset with inconsistent pairs.

    Parameters
    ----------
    num_elements : int
        The elements are ``0 .. num_elements - 1``.
    covers : array-like of (lower, upper)
        The cover relations (Hasse diagram edges).
    inconsistent : array-like of (p, q)
        The *minimal* inconsistent pairs.
    names : sequence, optional
        A hashable name per element (default: the integers themselves).
    validate : bool
        Check the PIP axioms (acyclic, covers irredundant, no common upper bound
        of an inconsistent pair, listed pairs minimal).  Inconsistency is generated
        upward from the listed pairs, so axiom 2 holds by construction; use
        :meth:`from_relations` to check a full, upward-closed list.

    Examples
    --------
    >>> P = PIP(3, [(0, 1), (0, 2)], [(1, 2)], names="abc")
    >>> P.name(1), P.upper_covers(0), P.inconsistent_partners(2)
    ('b', [1, 2], [1])
    >>> PIP(2, [(0, 1)], [(0, 1)])
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.PIPAxiomError: elements 0 and 1 are inconsistent but have the common upper bound 1
    """

    def __init__(
        self,
        num_elements: int,
        covers: Iterable[tuple[int, int]] | np.ndarray = (),
        inconsistent: Iterable[tuple[int, int]] | np.ndarray = (),
        *,
        names: Sequence[Hashable] | None = None,
        validate: bool = True,
    ) -> None:
        n = int(num_elements)
        if n < 0:
            raise PIPAxiomError(f"a PIP needs a non-negative number of elements, got {n}")
        cov = np.asarray(list(covers) if not isinstance(covers, np.ndarray) else covers, dtype=np.int64)
        inc = np.asarray(
            list(inconsistent) if not isinstance(inconsistent, np.ndarray) else inconsistent,
            dtype=np.int64,
        )
        cov = cov.reshape(-1, 2)
        inc = np.sort(inc.reshape(-1, 2), axis=1)
        for name, arr in (("cover", cov), ("inconsistent pair", inc)):
            bad = (arr < 0) | (arr >= n)
            if bad.any():
                row = arr[np.nonzero(bad.any(axis=1))[0][0]].tolist()
                raise PIPAxiomError(f"{name} {tuple(row)} names an element outside 0..{n - 1}")
        if names is not None and len(names) != n:
            raise PIPAxiomError(f"{len(names)} names given for {n} elements")
        self._n = n
        self._cov = cov
        self._inc = inc
        self._names = names
        self._index: dict[Hashable, int] | None = None
        self._down_ptr, self._down = _csr(n, cov[:, 1], cov[:, 0])
        self._up_ptr, self._up = _csr(n, cov[:, 0], cov[:, 1])
        both = np.concatenate([inc, inc[:, ::-1]])
        self._incp_ptr, self._incp = _csr(n, both[:, 0], both[:, 1])
        self._topo: np.ndarray | None = None
        if validate:
            self._validate()

    # ------------------------------------------------------------------ basics
    def __len__(self) -> int:
        return self._n

    @property
    def size(self) -> int:
        """The number of elements (``len``)."""
        return self._n

    def materialize(self) -> PIP:
        """This PIP itself (see :class:`PIPView`)."""
        return self

    def __repr__(self) -> str:
        return f"PIP({self._n} elements, {len(self._cov)} covers, {len(self._inc)} minimal inconsistent pairs)"

    def name(self, i: int) -> Hashable:
        """The name of element ``i``."""
        return i if self._names is None else self._names[i]

    @property
    def names(self) -> Sequence[Hashable]:
        """All names, in element order."""
        return range(self._n) if self._names is None else self._names

    def index(self, name: Hashable) -> int:
        """The element with this name (a :class:`KeyError` if there is none)."""
        if self._index is None:
            self._index = {nm: i for i, nm in enumerate(self.names)}
        return self._index[name]

    def adjacency(self, relation: str) -> tuple[np.ndarray, np.ndarray]:
        """The compressed arrays ``(ptr, adj)`` of ``relation`` (``"lower"`` covers,
        ``"upper"`` covers or inconsistent ``"partners"``): element ``i``'s are
        ``adj[ptr[i]:ptr[i + 1]]`` (the PIP's own arrays: do not modify them; see
        :mod:`robot_pip_planner.poset.csr`).

        >>> ptr, adj = PIP(3, [(0, 1), (0, 2)]).adjacency("upper")
        >>> adj[ptr[0]:ptr[1]].tolist()
        [1, 2]
        """
        arrays = {"lower": (self._down_ptr, self._down), "upper": (self._up_ptr, self._up),
                  "partners": (self._incp_ptr, self._incp)}
        ptr, adj = arrays[relation]
        return ptr, adj

    def lower_covers(self, i: int) -> list[int]:
        """Elements covered by ``i``."""
        out: list[int] = self._down[self._down_ptr[i] : self._down_ptr[i + 1]].tolist()
        return out

    def upper_covers(self, i: int) -> list[int]:
        """Elements covering ``i``."""
        out: list[int] = self._up[self._up_ptr[i] : self._up_ptr[i + 1]].tolist()
        return out

    def inconsistent_partners(self, i: int) -> list[int]:
        """Elements forming a *minimal* inconsistent pair with ``i``."""
        out: list[int] = self._incp[self._incp_ptr[i] : self._incp_ptr[i + 1]].tolist()
        return out

    def covers(self) -> list[tuple[int, int]]:
        """All cover relations ``(lower, upper)``."""
        return [(a, b) for a, b in self._cov.tolist()]

    def cover_array(self) -> np.ndarray:
        """The cover relations as an ``(m, 2)`` integer array (a copy)."""
        return self._cov.copy()

    def minimal_inconsistent_pairs(self) -> list[tuple[int, int]]:
        """The minimal inconsistent pairs ``(p, q)`` with ``p < q`` as integers."""
        return [tuple(r) for r in self._inc.tolist()]

    def inconsistent_array(self) -> np.ndarray:
        """The minimal inconsistent pairs as an ``(m, 2)`` integer array (a copy)."""
        return self._inc.copy()

    def minimal_inconsistent_pairs_names(self) -> list[tuple[Hashable, Hashable]]:
        """The minimal inconsistent pairs as pairs of names."""
        return [(self.name(p), self.name(q)) for p, q in self.minimal_inconsistent_pairs()]

    @property
    def has_inconsistent_pairs(self) -> bool:
        """Whether any pair is inconsistent (then ``X(P)`` is not a distributive lattice)."""
        return len(self._inc) > 0

    def minimal_elements(self) -> list[int]:
        """Elements with no lower cover."""
        return np.nonzero(np.diff(self._down_ptr) == 0)[0].tolist()

    def topological_order(self) -> np.ndarray:
        """A linear extension of ``P`` (every element after its lower covers)."""
        if self._topo is None:
            rounds = kahn_rounds(self._down_ptr, self._down)
            order = np.concatenate(rounds) if rounds else np.zeros(0, dtype=np.int64)
            if len(order) < self._n:
                raise PIPAxiomError(self._cycle_message(order))
            self._topo = order
        return self._topo

    # ----------------------------------------------------------- order queries
    def down_set(self, i: int) -> set[int]:
        """All elements ``<= i``."""
        return self._closure([i], self._down, self._down_ptr)

    def up_set(self, i: int) -> set[int]:
        """All elements ``>= i``."""
        return self._closure([i], self._up, self._up_ptr)

    def leq(self, a: int, b: int) -> bool:
        """Whether ``a <= b``."""
        return b in self.up_set(a) if a != b else True

    def is_inconsistent(self, p: int, q: int) -> bool:
        """Whether ``p`` and ``q`` are inconsistent (some minimal pair lies below them)."""
        if not len(self._inc):
            return False
        dq = self.down_set(q)
        return any(
            int(b) in dq for a in self.down_set(p) for b in self.inconsistent_partners(a)
        )

    @staticmethod
    def _closure(start: Iterable[int], adj: np.ndarray, ptr: np.ndarray) -> set[int]:
        seen = {int(s) for s in start}
        stack = list(seen)
        while stack:
            v = stack.pop()
            for w in adj[ptr[v] : ptr[v + 1]].tolist():
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        return seen

    # -------------------------------------------------------------- conversion
    def to_networkx(self) -> Any:
        """The Hasse diagram as a :class:`networkx.DiGraph` (edges lower -> upper)
        with node attribute ``name`` and graph attribute ``inconsistent``."""
        import networkx as nx

        g = nx.DiGraph(inconsistent=self.minimal_inconsistent_pairs())
        g.add_nodes_from((i, {"name": self.name(i)}) for i in range(self._n))
        g.add_edges_from(self.covers())
        return g

    @classmethod
    def from_relations(
        cls,
        elements: Sequence[Hashable],
        relations: Iterable[tuple[Hashable, Hashable]],
        inconsistent: Iterable[tuple[Hashable, Hashable]] = (),
    ) -> PIP:
        """Build a PIP from any generating set of order relations ``a < b`` and from
        *all* inconsistent pairs, checking both PIP axioms.

        The order is reduced to its Hasse diagram and the inconsistent pairs to the
        minimal ones.  Raises :class:`~robot_pip_planner.errors.PIPAxiomError` naming
        the offending elements (unknown element, cycle, inconsistency not inherited
        upward, common upper bound).

        >>> PIP.from_relations("abc", [("a", "b"), ("a", "c")], [("b", "c")]).minimal_inconsistent_pairs_names()
        [('b', 'c')]
        >>> PIP.from_relations("abc", [("a", "b")], [("a", "c")])
        Traceback (most recent call last):
        ...
        robot_pip_planner.errors.PIPAxiomError: inconsistency is not inherited upward: a and c are inconsistent but b > a and c are not
        """
        names, covers, minimal = reduce_relations(elements, relations, inconsistent)
        return cls(len(names), covers, minimal, names=names)

    # -------------------------------------------------------------- validation
    def _cycle_message(self, order: np.ndarray) -> str:
        import networkx as nx

        rest = set(range(self._n)) - set(order.tolist())
        g = nx.DiGraph((a, b) for a, b in self.covers() if a in rest and b in rest)
        cyc = [self.name(u) for u, _ in nx.find_cycle(g)]
        return f"the covers contain a cycle through elements {cyc}"

    def _validate(self) -> None:
        check_axioms(self, self._cov, self._inc)
