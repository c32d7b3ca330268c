"""The robotic arms of the paper, their states, moves and closed-form PIPs.

A state is a *direction word*: link ``i`` (1-based, from the base) faces ``E``,
``N`` or ``S``.  Two arms are built in (both rooted at the horizontal arm
``EE...E``, the ``home`` state):

``quadrant``  ``QR_n`` (section ``subsec:quadrant``): links face ``N`` or ``E`` in an
    ``n x n`` grid; moves switch an ``NE``/``EN`` corner or flip the end ``E``/``N``.
    Its PIP ``QP_n`` is a triangle of ``n(n+1)/2`` elements.
``strip``  ``SR_n`` (section ``subsec:strip``): links face ``E``, ``N`` or ``S`` in a
    ``1 x n`` strip, never folding back; moves switch ``NE``/``EN`` or ``SE``/``ES``
    corners or flip the end by 90 degrees.  Its PIP ``SP_n`` is a stack of chains of
    lengths ``n, n-2, n-4, ...`` (``floor((n+1)^2/4)`` elements).

Both PIPs come from the hopping-particle views (sections ``sec:Qparticles`` and
``sec:Sparticles``): the ``k``-th vertical link is particle ``k``, which enters at
slot ``n`` and hops left.  PIP element ``(k, t)`` is *particle k's t-th move*:
``t = 1`` flips link ``n`` from ``E`` to vertical, ``t > 1`` switches links
``n+1-t, n+2-t`` from ``E V`` to ``V E``.  Within a particle the moves form a chain;
particle ``k+1`` can make its ``t``-th move only after particle ``k`` made its
``(t+1)``-th (quadrant) or ``(t+2)``-th (strip, the particles repel).  The paper's
coordinates for ``QP_n`` are ``(x, y) = (t + k - 2, k - 1)``.  (Its triangle
``y <= 2x`` for ``SP_n`` has ``n^2`` points, not the ``floor((n+1)^2/4)`` of the
stack of chains it describes; the chain stack is the right poset, and the tests
check it against the state complex.)

Examples
--------
>>> arm = make_arm("strip", links=9)
>>> w = arm.parse_state("{1,4,7,9}")
>>> w, arm.vertical(w), len(arm.ideal(w))
('NEESEENES', (1, 4, 7, 9), 19)
>>> arm.state(arm.ideal(w)) == w
True
>>> arm.describe_element(arm.pip.index((2, 1)))
Move(links=(9,), from_dirs='E', to_dirs='S')
"""
from __future__ import annotations

import random

import numpy as np

from ..errors import InvalidInputError
from .grid import ALIASES, Arm, alternating_word
from .particle_arm import ParticleArm
from .tunnel import TunnelArm

__all__ = ["Arm", "QuadrantArm", "StripArm", "ARMS", "ARM_NAMES", "make_arm", "MAX_LINKS", "ALIASES",
           "alternating_word"]

#: Largest number of links accepted (QP_2000 already has two million elements).
MAX_LINKS = 2000


class QuadrantArm(ParticleArm):
    """``QR_n``: the positive arm in an ``n x n`` grid (links face N or E)."""

    name = "quadrant"
    alphabet = "EN"
    paper_symbol = "QR"

    @classmethod
    def own_width(cls, links: int) -> int:
        """The quadrant's grid is ``links`` high."""
        return links

    @property
    def chain_lengths(self) -> list[int]:
        return [self.links + 1 - k for k in range(1, self.links + 1)]

    def _word_from_vertical(self, pos: list[int]) -> str:
        w = ["E"] * self.links
        for p in pos:
            w[p - 1] = "N"
        return "".join(w)

    def random_state(self, rng: random.Random) -> str:
        """A uniformly random NE-path."""
        return "".join(rng.choice("EN") for _ in range(self.links))

    def paper_coordinates(self, i: int) -> tuple[int, int]:
        """Element ``i`` as the lattice point ``(x, y)`` of ``QP_n`` (``0 <= y <= x <= n-1``)."""
        k, t = self.element_coordinates(i)
        return (t + k - 2, k - 1)


class StripArm(ParticleArm):
    """``SR_n``: the arm in a ``1 x n`` strip (links face E, N or S)."""

    name = "strip"
    alphabet = "ENS"
    paper_symbol = "SR"
    particle_gap = 2

    @classmethod
    def own_width(cls, links: int) -> int:
        """The strip is 1 high."""
        return 1

    @property
    def chain_lengths(self) -> list[int]:
        return [self.links + 2 - 2 * k for k in range(1, (self.links + 1) // 2 + 1)]

    def vertical_direction(self, k: int) -> str:
        return "N" if k % 2 else "S"

    def _vertical_codes(self, k: np.ndarray) -> np.ndarray:
        return np.where(k % 2 == 1, ord("N"), ord("S")).astype(np.uint8)

    def random_state(self, rng: random.Random) -> str:
        """A random spread-out vertical set: each free slot is vertical with probability 0.3."""
        pos, i = [], 1
        while i <= self.links:
            if rng.random() < 0.3:
                pos.append(i)
                i += 2
            else:
                i += 1
        return self._word_from_vertical(pos)

    def _word_from_vertical(self, pos: list[int]) -> str:
        return alternating_word(self.links, pos)


#: The registry of arms, by name (every test can run over all of them).
ARMS: dict[str, type[Arm]] = {"quadrant": QuadrantArm, "strip": StripArm, "tunnel": TunnelArm}

#: Names of every registered arm.
ARM_NAMES: tuple[str, ...] = tuple(ARMS)


def make_arm(name: str, links: int, width: int | None = None) -> Arm:
    """Build a registered arm.  ``width`` must be omitted or equal the arm's own
    (``links`` for the quadrant, 1 for the strip).

    >>> make_arm("quadrant", 4)
    QuadrantArm(links=4, width=4)
    >>> make_arm("hexapod", 4)
    Traceback (most recent call last):
    ...
    robot_pip_planner.errors.InvalidInputError: unknown arm 'hexapod' (choose from: quadrant, strip, tunnel)
    """
    cls = ARMS.get(name)
    if cls is None:
        raise InvalidInputError(f"unknown arm {name!r} (choose from: {', '.join(ARMS)})")
    if isinstance(links, bool) or not isinstance(links, (int, np.integer)):
        raise InvalidInputError(f"links must be an integer, got {links!r}")
    if not 1 <= links <= MAX_LINKS:
        raise InvalidInputError(f"links must be between 1 and {MAX_LINKS}, got {links}")
    return cls.from_options(int(links), width)
