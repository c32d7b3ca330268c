"""The paper's generating functions of the face numbers, expanded by plain series division.

``QUADRANT`` and ``STRIP`` are ``(numerator, denominator)`` of
``sum q_{n,d} x^n y^d = (1 + xy) / (1 - 2x - x^2 y)`` and
``sum s_{n,d} x^n y^d = (1 + x + xy + x^2 y) / (1 - x - x^2 - x^3 y)``, as polynomials
``{(i, j): c}`` in ``x, y``, typed from the paper.
"""
from __future__ import annotations

QUADRANT = ({(0, 0): 1, (1, 1): 1}, {(0, 0): 1, (1, 0): -2, (2, 1): -1})
STRIP = ({(0, 0): 1, (1, 0): 1, (1, 1): 1, (2, 1): 1}, {(0, 0): 1, (1, 0): -1, (2, 0): -1, (3, 1): -1})


def fib(k: int) -> int:
    a, b = 0, 1
    for _ in range(k):
        a, b = b, a + b
    return a


def series(numer: dict, denom: dict, nmax: int) -> dict[tuple[int, int], int]:
    """Coefficients of numer/denom (polynomials in x, y as {(i, j): c}, denom(0,0) = 1)."""
    c: dict[tuple[int, int], int] = {}
    for n in range(nmax + 1):
        for d in range(n + 2):
            v = numer.get((n, d), 0)
            for (i, j), a in denom.items():
                if (i, j) != (0, 0):
                    v -= a * c.get((n - i, d - j), 0)
            if v:
                c[n, d] = v
    return c


def f_vector(coefficients: dict[tuple[int, int], int], n: int) -> tuple[int, ...]:
    """``(c_{n,0}, c_{n,1}, ...)`` without trailing zeros."""
    out = [coefficients.get((n, d), 0) for d in range(n + 2)]
    while len(out) > 1 and out[-1] == 0:
        out.pop()
    return tuple(out)
