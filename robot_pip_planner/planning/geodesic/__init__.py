r"""Exact CAT(0) geodesics in the interval complex ``K(B)`` of a finite poset.

The geodesic from vertex ``a`` to vertex ``b`` of a CAT(0) state complex stays in the
interval between them which, after rerooting at ``a``, is the cube complex of order
ideals of the poset ``B`` (the ideal of ``b`` in ``P_a``).  In ``R^B`` it is

    K(B) = { x in [0, 1]^B : for all e < f in B, x_f > 0 implies x_e = 1 },

a union of faces of the unit cube, whose piecewise-Euclidean length metric is the
length of paths in ``R^B``.  This module computes the geodesic from the empty ideal
``0`` to the full ideal ``1``: its length, a certified lower bound, and the path.

The program
-----------
*Monotone rearrangement.*  For a path ``x(t)`` in ``K(B)`` from 0 to 1, its running
maximum ``y_e(t) = max_{u <= t} x_e(u)`` is again in ``K(B)`` (``y_f(t) > 0`` means
``x_f(u) > 0`` for some ``u <= t``, so ``x_e(u) = 1`` and ``y_e(t) = 1`` for ``e < f``)
and is no longer (``|y_e'| <= |x_e'|`` almost everywhere).  So a shortest path may be
taken monotone: element ``e`` moves during an interval ``[s_e, s_e + w_e]`` of the
normalised parameter ``t in [0, 1]``, and ``K(B)`` forces ``s_e + w_e <= s_f`` for every
cover ``e <. f``, ``s_e >= 0``, ``s_e + w_e <= 1``.  By Cauchy-Schwarz a path with these
intervals has energy ``int |x'|^2 >= sum_e 1/w_e``, with equality when every element
moves linearly on its interval, which keeps the path in ``K(B)``; and the shortest
path at constant speed has energy ``L^2``.  Hence

    L^2 = min  sum_e 1/w_e   s.t.  s_e >= 0,  s_e + w_e <= 1,  s_e + w_e <= s_f (e <. f),

a smooth convex program with ``2|B|`` variables and one linear constraint per
minimal element, maximal element and cover.  At the optimum the speed is constant,
so the parameter ``t`` is the fraction of arc length; between consecutive event
times (the ``s_e`` and ``s_e + w_e``) the path is straight.

*Duality.*  Every maximal chain ``C`` has ``sum_{e in C} w_e <= 1``.  For a unit flow
``nu`` from the minimal to the maximal elements through the Hasse diagram (a
probability distribution on maximal chains, ``nu_e`` the mass through ``e``),
``sum_e nu_e w_e <= 1`` and Cauchy-Schwarz give ``L >= sum_e sqrt(nu_e)``; the bound is
tight at the optimal flow ``nu_e = (1/w_e^2) / L^2``, which is exactly the vector of
Lagrange multipliers of the program (they form a flow of value ``L^2``).

Method
------
0. *Levels.*  For a graded ``B`` (all maximal chains of one length) the levels of the
   normal cube path are tried first as the active set of step 2
   (:func:`~robot_pip_planner.planning.geodesic.solver.chain_guess`); if the
   certificate closes the gap, nothing else runs.
1. *Interior point* (:mod:`~robot_pip_planner.planning.geodesic.interior`):
   Mehrotra's predictor-corrector with Gondzio's centrality correctors on the
   event times ``(s, t = s + w)``, from a strictly feasible start built from chain
   lengths.  Each Newton system ``H + G^T diag(z/r) G`` is the grounded Laplacian of
   the split Hasse diagram; its ``s`` nodes are eliminated and the Schur complement is
   factorised by SuperLU in symmetric mode, the ordering computed once
   (:mod:`~robot_pip_planner.planning.geodesic.laplacian`; dense LAPACK Cholesky where
   the factor fills in).  The multipliers ``z`` are a flow on the Hasse diagram
   extended by a source and a sink.
2. *Active-set polish* (:mod:`~robot_pip_planner.planning.geodesic.polish`), tried
   at relative gaps from ``1e-3`` down: constraints whose multiplier exceeds their
   slack are taken as equalities.  They merge event times into groups pinned at 0, at
   1 or free; the objective is then a strictly convex function of the free group
   times, ``sum_e 1/(T_end(e) - T_start(e))``, minimised by damped Newton to machine
   precision (its Hessian is again a grounded Laplacian).  A Newton step stops at the
   first inactive constraint it reaches, which joins the active set.  Ties come out
   exactly equal, so a geodesic through a vertex of the complex (several elements
   starting as others end) is represented exactly.
3. *Certificate* (:mod:`~robot_pip_planner.planning.geodesic.certificate`): the
   multipliers projected onto the flow conservation constraints (least norm, a
   Laplacian solve; negative parts dropped and projected again); any nonnegative edge
   weights define a random walk from the source to the sink whose visiting
   probabilities are an exact unit flow, hence a valid lower bound
   ``sum_e sqrt(nu_e)``.  The reported length is that of the actual path given by the
   returned intervals; ``certified_gap`` is length minus lower bound (both evaluated
   in floating point, so each is exact up to rounding of order ``|B|`` ulps).

The work is bounded by :data:`MAX_SOLVE_SECONDS` and :data:`MAX_FACTOR_NONZEROS`
(:mod:`~robot_pip_planner.planning.geodesic.limits`).

Why this and not a generic solver: the program is highly structured, the solver
needs only numpy and scipy's linear algebra, and the polish gives machine-precision
answers with exactly tied event times that a conic solver's ``1e-8`` tolerances
would not; the dual certificate checks the whole result independently of how it was
found.  It does not enumerate corridors of cubes.

Example
-------
The poset ``{a < c, b}``: ``a`` then ``c`` in sequence while ``b`` moves throughout.

>>> g = geodesic(3, [(0, 2)])
>>> round(g.length ** 2, 12), g.certified_gap <= 1e-9 * g.length
(5.0, True)
>>> g.starts.round(12).tolist(), g.ends.round(12).tolist()
([0.0, 0.0, 0.5], [0.5, 1.0, 1.0])
>>> g.times.tolist()
[0.0, 0.5, 1.0]
>>> g.breakpoints.tolist()
[[0.0, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 1.0]]
>>> round(euclidean_length_of_steps([2, 1]), 6)    # normal cube path {a, b}, {c}
2.414214
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ...errors import InvalidInputError
from .certificate import flow_lower_bound, lower_bound
from .limits import MAX_FACTOR_NONZEROS, MAX_SOLVE_SECONDS, Budget, GeodesicLimitError
from .problem import Problem, hasse_covers, program_relations
from .solver import solve

__all__ = [
    "DEFAULT_RTOL",
    "MAX_FACTOR_NONZEROS",
    "MAX_SOLVE_SECONDS",
    "Geodesic",
    "GeodesicLimitError",
    "euclidean_length_of_steps",
    "flow_lower_bound",
    "geodesic",
    "hasse_covers",
]

#: Relative accuracy the solver certifies: ``certified_gap <= DEFAULT_RTOL * length``.
DEFAULT_RTOL = 1e-9



@dataclass(frozen=True, eq=False)
class Geodesic:
    """The CAT(0) geodesic from the empty ideal to the full poset in ``K(B)``.

    Attributes
    ----------
    length:
        Length of the returned path (an upper bound on the geodesic distance).
    lower_bound:
        Certified lower bound on the geodesic distance (dual flow bound).
    certified_gap:
        ``length - lower_bound`` (>= 0).
    starts, ends:
        Element ``e`` moves linearly from 0 to 1 during ``[starts[e], ends[e]]`` of the
        path parameter, which is the fraction of arc length.
    times:
        The event times (sorted, first 0, last 1) at which the path bends.
    breakpoints:
        ``breakpoints[k, e]`` is the progress in ``[0, 1]`` of element ``e`` at
        ``times[k]``; the first row is all zeros and the last all ones, and the path is
        straight between consecutive rows.  (Computed on first use: a dense
        ``len(times) x |B|`` array; :meth:`point_at` gives one row.)
    """

    length: float
    lower_bound: float
    certified_gap: float
    starts: np.ndarray
    ends: np.ndarray
    times: np.ndarray

    @cached_property
    def breakpoints(self) -> np.ndarray:
        s, e, t = self.starts, self.ends, self.times
        bp = np.clip((t[:, None] - s[None, :]) / (e - s)[None, :], 0.0, 1.0)
        return _frozen(bp)

    @property
    def num_elements(self) -> int:
        return int(self.starts.shape[0])

    @property
    def relative_gap(self) -> float:
        """``certified_gap / length`` (0 for the empty poset)."""
        return self.certified_gap / self.length if self.length > 0 else 0.0

    def point_at(self, t: float) -> np.ndarray:
        """Progress of every element at parameter ``t`` in ``[0, 1]``."""
        return _progress(self.starts, self.ends, float(t))



# ----------------------------------------------------------------------- results


def _progress(starts: np.ndarray, ends: np.ndarray, t: float) -> np.ndarray:
    out: np.ndarray = np.clip((t - starts) / (ends - starts), 0.0, 1.0)
    return out


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _result(x: np.ndarray, n: int, lower: float) -> Geodesic:
    s, t = x[:n].copy(), x[n:].copy()
    length = math.sqrt(float(np.sum(1.0 / (t - s))))
    lower = min(lower, length)
    times = np.unique(np.concatenate([[0.0, 1.0], s, t]))
    return Geodesic(
        length=length,
        lower_bound=lower,
        certified_gap=length - lower,
        starts=_frozen(s),
        ends=_frozen(t),
        times=_frozen(times),
    )


def geodesic(
    num_elements: int,
    covers: Iterable[Sequence[int]] | np.ndarray,
    *,
    names: Sequence[object] | None = None,
    rtol: float = DEFAULT_RTOL,
    max_seconds: float | None = None,
    max_fill: int | None = None,
) -> Geodesic:
    """The CAT(0) geodesic from the empty ideal to the whole poset in ``K(B)``.

    ``B`` has elements ``0 .. num_elements - 1`` and the order generated by
    ``covers``, pairs ``(lower, upper)`` (a list of pairs or a ``(k, 2)`` integer
    array; relations implied by transitivity are allowed and ignored).  ``names``, if
    given, are used in error messages.  The solver aims at machine precision (relative
    gap ``1e-12``, usually reached with gap 0 up to rounding) and certifies at least
    ``certified_gap <= rtol * length``; should it fall short of ``rtol``, the result
    still holds a valid path and bound and a :class:`RuntimeWarning` is issued.
    Work is bounded by ``max_seconds`` and ``max_fill`` (nonzeros of a sparse
    factorisation; defaults :data:`MAX_SOLVE_SECONDS`, :data:`MAX_FACTOR_NONZEROS`):
    beyond either, :class:`GeodesicLimitError`.

    >>> geodesic(3, [(0, 1), (1, 2)]).length          # a chain: L = k
    3.0
    >>> round(geodesic(4, []).length, 12)              # an antichain: L = sqrt(k)
    2.0
    >>> geodesic(0, []).length
    0.0
    """
    budget = Budget(seconds=max_seconds, fill=max_fill)
    n, pairs = program_relations(num_elements, covers, names)
    if n == 0:
        return Geodesic(0.0, 0.0, 0.0, _frozen(np.zeros(0)), _frozen(np.zeros(0)),
                        _frozen(np.zeros(1)))
    prob = Problem(n, pairs)
    if not len(pairs):  # antichain: every element moves throughout, L = sqrt(n)
        x = np.concatenate([np.zeros(n), np.ones(n)])
        return _result(x, n, lower_bound(prob, np.zeros(prob.m)))
    x, lower = solve(prob, budget)
    length = math.sqrt(prob.objective(x))
    if not length - lower <= rtol * length:
        warnings.warn(
            f"geodesic: certified relative gap {(length - lower) / length:.2e} exceeds {rtol:.0e}",
            RuntimeWarning,
            stacklevel=2,
        )
    return _result(x, n, lower)


def euclidean_length_of_steps(steps: Iterable[object]) -> float:
    """Euclidean length of a cube path given as its layers.

    Each step is either the number ``k`` of whole moves made simultaneously or a
    collection of them; a step of ``k`` moves crosses the diagonal of a ``k``-cube,
    of length ``sqrt(k)``.

    >>> euclidean_length_of_steps([1, 1, 1])           # three single moves
    3.0
    >>> round(euclidean_length_of_steps([[0, 1], [2]]), 6)
    2.414214
    """
    total = 0.0
    try:
        items = list(steps)
    except TypeError:
        raise InvalidInputError(f"steps must be a sequence of layers, got {steps!r}") from None
    for k, step in enumerate(items):
        if isinstance(step, (bool, np.bool_)):
            raise InvalidInputError(f"step #{k} must be a move count or a collection of moves, got {step!r}")
        if isinstance(step, (int, np.integer)):
            size = int(step)
        else:
            try:
                size = len(step)  # type: ignore[arg-type]
            except TypeError:
                raise InvalidInputError(
                    f"step #{k} must be a move count or a collection of moves, got {step!r}"
                ) from None
        if size < 0:
            raise InvalidInputError(f"step #{k} has a negative number of moves ({size})")
        total += math.sqrt(size)
    return total
