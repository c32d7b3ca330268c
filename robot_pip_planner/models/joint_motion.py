"""The chain's values and rates while the arm moves.

During a set of moves (a step, or the moves in progress at a point of the state complex,
one fraction each) only the joints between a moving link and a link that does not move
with it change (:func:`moved_joints`).  Their values are the closed-form inverse of the
chain (:func:`~robot_pip_planner.models.kinematics.joint_inverse`) at the pose of the
motion model (:mod:`robot_pip_planner.models.motion`), on the branch nearest to the rest
values moved by every move's change times its fraction.  That reference is exact for the
joints about the diagonals (they move linearly) and within ``pi/2`` of the last joint's
roll, so the values are continuous in the fractions and, at fraction 1, the rest values
of the state the moves lead to.  Their time derivatives come from the links' angular
velocities (:func:`~robot_pip_planner.models.kinematics.joint_rate_inverse`).

:class:`MovingChain` prepares one set of moves for many fractions (a trajectory, the
simulated arm's ``joint_states``): its cost per fraction grows with the number of moves,
not with the length of the arm.

Examples
--------
>>> from robot_pip_planner.models.base import Move
>>> chain = MovingChain("EEN", [Move((2, 3), "EN", "NE")])
>>> chain.joints
[1]
>>> (np.round(chain.values(0.5) / math.pi, 12) + 0.0).tolist()
[0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.5]
>>> bool(np.allclose(chain.values(1.0), rest_joint_values("ENE"), rtol=0, atol=1e-12))
True
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InvalidInputError
from .geometry import HEIGHT, MoveLike, move_fractions
from .kinematics import diagonal_rest, joint_inverse, joint_rate_inverse, joint_rest, joint_slots, rest_joint_values
from .motion import MoveMotion, move_motions, rest_frames

__all__ = ["MovingChain", "joint_rates", "joint_values", "moved_joints"]


def moved_joints(motions: Sequence[MoveMotion], links: int) -> list[int]:
    """The 0-based joints whose values the moves change: those between a moving link and
    a link that does not move with it (a corner's two links turn together)."""
    moving = {i: k for k, m in enumerate(motions) for i in m.links}
    near = sorted({j for i in moving for j in (i, i + 1) if j < links})
    return [j for j in near if moving.get(j - 1) != moving.get(j, -1)]


class MovingChain:
    """The chain's values and rates of the state ``word`` with ``moves`` in progress
    (legal in ``word``, on disjoint links, spanning a cube), for many fractions at once."""

    def __init__(self, word: str, moves: Sequence[MoveLike]) -> None:
        self.word, self.moves, n = word, list(moves), len(word)
        self.rest = rest_joint_values(word)
        self.motions = move_motions(word, self.moves)
        #: The 0-based joints the moves turn: the diagonal ones, then the last if it turns.
        self.joints = moved_joints(self.motions, n)
        mover = {i: k for k, m in enumerate(self.motions) for i in m.links}
        none = len(self.motions)  # the index of "no motion": the identity turn
        self._parent = np.array([mover.get(j - 1, none) for j in self.joints], dtype=int)
        self._child = np.array([mover.get(j, none) for j in self.joints], dtype=int)
        frames = np.concatenate([np.eye(3)[None], rest_frames(word)])  # index 0: the base
        self._rest_parent = frames[np.array(self.joints, dtype=int)]
        self._rest_child = frames[np.array(self.joints, dtype=int) + 1]
        self._last = bool(self.joints) and self.joints[-1] == n - 1
        inner = self.joints[:-1] if self._last else self.joints
        self._inner = np.array([s for j in inner for s in joint_slots(j, n)], dtype=int).reshape(-1, 2)
        self._tail = np.array(joint_slots(n - 1, n) if self._last else [], dtype=int)
        change = self._changes()  # moves x values, zero but at the moved joints: keep their columns
        self._change_inner = change[:, self._inner.ravel()]
        self._change_tail = change[:, self._tail]
        self._angles = np.array([m.angle for m in self.motions])
        self._axes = np.array([m.axis for m in self.motions]).reshape(-1, 3)
        x, y, z = self._axes.T
        zero = np.zeros_like(x)
        self._cross = np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1),
                                np.stack([-y, x, zero], -1)], -2)  # M x 3 x 3: v -> axis x v
        self._cross2 = self._cross @ self._cross

    def _changes(self) -> np.ndarray:
        """Every move's change of the rest values (rows: moves): at the joints just
        before and after its links, the only ones it turns."""
        n, word = len(self.word), self.word
        height = sum(HEIGHT[d] for d in word[: max(0, n - 2)])
        out = np.zeros((len(self.moves), len(self.rest)))
        for k, m in enumerate(self.moves):
            new = {i - 1: d for i, d in zip(m.links, m.to_dirs, strict=True)}
            for j in (m.links[0] - 1, m.links[-1]):  # the joints just before and after its links
                if j >= n:
                    continue
                s = joint_slots(j, n)
                if j < n - 1:
                    here = diagonal_rest(new.get(j - 1, word[j - 1]) if j else "E", new.get(j, word[j]))
                else:
                    after = [new.get(i, d) for i, d in enumerate(word)]
                    here = joint_rest(after, j, height + sum(HEIGHT[after[i]] - HEIGHT[word[i]] for i in new if i < n - 2))
                out[k, s] = np.array(here) - self.rest[s]
        return out

    def _fractions(self, fractions: np.ndarray | Sequence[float] | float) -> np.ndarray:
        """``S x M`` fractions: one row per sample (a number or a row alone: one sample)."""
        f = np.asarray(fractions, dtype=float)
        if f.ndim < 2:
            f = np.array([move_fractions(self.moves, f.tolist() if f.ndim else float(f))]).reshape(1, len(self.moves))
        if f.shape[1:] != (len(self.moves),) or not np.all((f >= 0.0) & (f <= 1.0)):
            raise InvalidInputError(f"fractions must be samples x {len(self.moves)} moves, each in [0, 1]")
        return f

    def _frames(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The frames of the links before and after every moved joint, ``S x J x 3 x 3``."""
        angles = f * self._angles  # S x M
        turns = np.empty((len(f), len(self.motions) + 1, 3, 3))
        turns[:, -1] = np.eye(3)
        turns[:, :-1] = (np.eye(3) + np.sin(angles)[..., None, None] * self._cross
                         + (1.0 - np.cos(angles))[..., None, None] * self._cross2)
        return turns[:, self._parent] @ self._rest_parent, turns[:, self._child] @ self._rest_child

    def _values(self, f: np.ndarray, before: np.ndarray, after: np.ndarray) -> np.ndarray:
        out = np.tile(self.rest, (len(f), 1))
        rel = np.swapaxes(before, -1, -2) @ after
        k = len(self._inner)
        if k:
            ref = self.rest[self._inner] + (f @ self._change_inner).reshape(len(f), k, 2)
            raw = joint_inverse(rel[:, :k], last=False)
            out[:, self._inner] = raw + 2.0 * math.pi * np.round((ref - raw) / (2.0 * math.pi))
        if self._last:
            ref = self.rest[self._tail] + f @ self._change_tail
            raw = joint_inverse(rel[:, k], last=True)
            turns = np.array([True, False, True])  # the atan2 values; the pitch is an asin
            raw[:, turns] += 2.0 * math.pi * np.round((ref[:, turns] - raw[:, turns]) / (2.0 * math.pi))
            out[:, self._tail] = raw
        return out

    def values_at(self, fractions: np.ndarray | Sequence[float] | float) -> np.ndarray:
        """The chain's ``2n + 1`` values for every sample of ``fractions`` (``S x M``, or
        one number or one row for a single sample): ``S x (2n + 1)``."""
        f = self._fractions(fractions)
        if not self.joints:
            return np.tile(self.rest, (len(f), 1))
        return self._values(f, *self._frames(f))

    def rates_at(self, fractions: np.ndarray | Sequence[float] | float, rates: float | Sequence[float]) -> np.ndarray:
        """The time derivatives of :meth:`values_at` when every move's fraction grows at
        its rate (per second; one number for all, or one per move): ``S x (2n + 1)``."""
        f = self._fractions(fractions)
        per = np.asarray(rates, dtype=float)
        per = np.full(len(self.moves), float(per)) if per.ndim == 0 else per
        if per.shape != (len(self.moves),):
            raise InvalidInputError(f"{per.size} rates for {len(self.moves)} moves")
        out = np.zeros((len(f), len(self.rest)))
        if not self.joints:
            return out
        spin = np.zeros((len(self.motions) + 1, 3))  # every motion's angular velocity; the last: none
        spin[:-1] = (per * self._angles)[:, None] * self._axes
        before, after = self._frames(f)
        omega = np.einsum("sjki,jk->sji", before, spin[self._child] - spin[self._parent])
        values, k = self._values(f, before, after), len(self._inner)
        if k:
            out[:, self._inner] = joint_rate_inverse(omega[:, :k], values[:, self._inner], last=False)
        if self._last:
            out[:, self._tail] = joint_rate_inverse(omega[:, k], values[:, self._tail], last=True)
        return out

    def values(self, fraction: float | Sequence[float]) -> np.ndarray:
        """The chain's ``2n + 1`` values with the moves done to ``fraction`` (one number,
        or one per move)."""
        one: np.ndarray = self.values_at(fraction)[0]
        return one

    def rates(self, fraction: float | Sequence[float], rates: float | Sequence[float]) -> np.ndarray:
        """The time derivatives of :meth:`values` (see :meth:`rates_at`)."""
        one: np.ndarray = self.rates_at(fraction, rates)[0]
        return one


def joint_values(word: str, moves: Sequence[MoveLike] = (), fraction: float | Sequence[float] = 0.0) -> np.ndarray:
    """The chain's ``2n + 1`` values at ``word`` with ``moves`` done to ``fraction`` (one
    number, or one per move; see :class:`MovingChain`).

    >>> from robot_pip_planner.models.base import Move
    >>> q = joint_values("EE", [Move((2,), "E", "N")], 0.5)
    >>> bool(np.allclose(q, [0.0, 0.0, 0.0, 0.0, math.pi / 4]))
    True
    """
    return MovingChain(word, moves).values(fraction)


def joint_rates(word: str, moves: Sequence[MoveLike], fraction: float | Sequence[float],
                rates: float | Sequence[float]) -> np.ndarray:
    """The time derivatives of :func:`joint_values` when every move's fraction grows at
    its rate (per second; one number for all, or one per move).

    >>> from robot_pip_planner.models.base import Move
    >>> bool(np.allclose(joint_rates("EE", [Move((2,), "E", "N")], 0.3, 2.0), [0, 0, 0, 0, math.pi]))
    True
    """
    return MovingChain(word, moves).rates(fraction, rates)
