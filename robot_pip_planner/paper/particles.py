"""The hopping-particle views of the arms (sections ``sec:Qparticles``, ``sec:Sparticles``).

A board of ``n`` slots holds indistinguishable particles.  A particle hops to an
empty neighbouring slot; particles enter and leave the board through slot ``n``.
*Repellent* particles (the strip) must stay at distance at least 2.  Particle slots
are the arm's vertical links: switching a corner hops a particle, flipping the end
makes one enter or leave.

Examples
--------
>>> from robot_pip_planner.models.arms import make_arm
>>> arm = make_arm("quadrant", 9)
>>> sorted(to_particles(arm, "EENENNENE"))
[3, 5, 6, 8]
>>> board = board_of(arm)
>>> ParticleMove(8, 9) in board.moves_at(frozenset({3, 5, 6, 8}))
True
>>> particle_move(arm, "EENENNENE", arm.moves_at("EENENNENE")[-1])
ParticleMove(src=None, dst=9)
"""
from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

from ..models.particle_arm import ParticleArm
from ..errors import IllegalMoveError
from ..models.base import Move
from ..models.geometry import particle_hop

__all__ = ["ParticleMove", "ParticleBoard", "board_of", "to_particles", "from_particles", "particle_move"]


class ParticleMove(NamedTuple):
    """A particle going from slot ``src`` to slot ``dst``; ``None`` is off the board."""

    src: int | None
    dst: int | None


class ParticleBoard:
    """``slots`` slots in a line, entry and exit at the last slot."""

    def __init__(self, slots: int, *, repellent: bool = False) -> None:
        self.slots = slots
        self.repellent = repellent

    def _free(self, state: frozenset[int], slot: int, leaving: int | None) -> bool:
        """Whether a particle (leaving ``leaving``) may land on ``slot``."""
        if slot in state:
            return False
        if self.repellent:
            return all(nb == leaving or nb not in state for nb in (slot - 1, slot + 1))
        return True

    def moves_at(self, state: frozenset[int]) -> list[ParticleMove]:
        """Every legal particle move."""
        n = self.slots
        out = []
        for p in sorted(state):
            for q in (p - 1, p + 1):
                if 1 <= q <= n and self._free(state, q, p):
                    out.append(ParticleMove(p, q))
        if n in state:
            out.append(ParticleMove(n, None))
        elif self._free(state, n, None):
            out.append(ParticleMove(None, n))
        return out

    def apply(self, state: frozenset[int], move: ParticleMove) -> frozenset[int]:
        """The board after ``move``."""
        if move not in self.moves_at(state):
            raise IllegalMoveError(f"{move} is not a legal particle move on {sorted(state)}")
        s = set(state)
        if move.src is not None:
            s.remove(move.src)
        if move.dst is not None:
            s.add(move.dst)
        return frozenset(s)


def board_of(arm: ParticleArm) -> ParticleBoard:
    """The particle board equivalent to ``arm`` (repellent when its particles keep a gap
    of 2, as the strip's do)."""
    return ParticleBoard(arm.links, repellent=arm.particle_gap == 2)


def to_particles(arm: ParticleArm, word: str) -> frozenset[int]:
    """Occupied slots of the state ``word``: its vertical links."""
    return frozenset(arm.vertical(word))


def from_particles(arm: ParticleArm, slots: Iterable[int]) -> str:
    """The arm state whose vertical links are at ``slots``."""
    return arm.from_vertical(sorted(slots))


def particle_move(arm: ParticleArm, word: str, move: Move) -> ParticleMove:
    """What the arm move ``move`` does on the particle board (``None``: off the board)."""
    n = arm.links
    src, dst = particle_hop(move, n)
    return ParticleMove(None if src == n + 1 else src, None if dst == n + 1 else dst)
