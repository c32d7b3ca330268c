"""The geodesic solver's work limits: time and the memory of its factorisations.

Every call of :func:`~robot_pip_planner.planning.geodesic.geodesic` runs under a
:class:`Budget`; the solver checks it between iterations and after every sparse
factorisation, and a request over a limit stops with a :class:`GeodesicLimitError`
naming it (and changes nothing).

Examples
--------
>>> b = Budget(seconds=60.0, fill=10)
>>> b.check_fill(10)
>>> b.check_fill(11)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robot_pip_planner.planning.geodesic.limits.GeodesicLimitError: the geodesic's sparse factorisation ...
"""
from __future__ import annotations

import time

from ...errors import InvalidInputError

__all__ = ["MAX_FACTOR_NONZEROS", "MAX_SOLVE_SECONDS", "Budget", "GeodesicLimitError"]

#: Most seconds of CPU-bound work one geodesic may take (checked between iterations).
MAX_SOLVE_SECONDS = 120.0
#: Most nonzeros of one sparse factorisation (about 12 bytes each: 60 million is
#: some 720 MB); a poset whose Hasse diagram fills in more is refused.
MAX_FACTOR_NONZEROS = 60_000_000


class GeodesicLimitError(InvalidInputError):
    """The geodesic of this poset needs more time or memory than its limits allow."""


class Budget:
    """A time and memory allowance: ``seconds`` from creation, ``fill`` nonzeros per
    factorisation (``None``: the module's limits)."""

    def __init__(self, *, seconds: float | None = None, fill: int | None = None) -> None:
        self.seconds = MAX_SOLVE_SECONDS if seconds is None else float(seconds)
        self.fill = MAX_FACTOR_NONZEROS if fill is None else int(fill)
        self.start = time.perf_counter()

    def check_time(self) -> None:
        """Raise if the time allowance is spent."""
        spent = time.perf_counter() - self.start
        if spent > self.seconds:
            raise GeodesicLimitError(f"the geodesic took more than MAX_SOLVE_SECONDS = {self.seconds:g} s "
                                     f"({spent:.3g} s so far)")

    def check_fill(self, nonzeros: int) -> None:
        """Raise if a factorisation with ``nonzeros`` nonzeros is over the memory allowance."""
        if nonzeros > self.fill:
            raise GeodesicLimitError(f"the geodesic's sparse factorisation has {nonzeros} nonzeros; "
                                     f"at most MAX_FACTOR_NONZEROS = {self.fill} (memory)")
