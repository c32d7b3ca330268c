"""The chain's values: the closed-form rest values are those every single move reaches
continuously from the state before (so they depend on the state only), the diagonal
joints move linearly in time, the rates are the derivatives of the values, and bad
moves or fractions are refused."""
from __future__ import annotations

import math

import numpy as np
import pytest
from oracles.plan_moves import SMALL_ARMS, plan_segments, reference, small_arm

from robot_pip_planner.errors import IllegalMoveError, InvalidInputError
from robot_pip_planner.models.base import Move
from robot_pip_planner.models.joint_motion import joint_rates, joint_values
from robot_pip_planner.models.kinematics import chain_pose, joint_limits, rest_joint_values
from robot_pip_planner.models.motion import arm_pose, rest_pose, turned_over

FRACTIONS = np.linspace(0.0, 1.0, 41)


@pytest.mark.parametrize("name,links,width", SMALL_ARMS + [("quadrant", 5, None), ("tunnel", 6, 3)])
def test_every_move_reaches_the_rest_values_of_the_next_state_continuously(name, links, width):
    arm = small_arm(name, links, width)
    for word in reference(arm).states():
        rest = rest_joint_values(word)
        assert np.abs(chain_pose(rest).points - rest_pose(word).points).max() < 1e-12
        assert np.abs(chain_pose(rest).frames - rest_pose(word).frames).max() < 1e-12
        for move in arm.moves_at(word):
            values = np.array([joint_values(word, [move], f) for f in FRACTIONS])
            assert np.abs(values[0] - rest).max() == 0.0
            assert np.abs(values[-1] - rest_joint_values(arm.apply(word, [move]))).max() < 1e-12, (word, move)
            assert np.abs(np.diff(values, axis=0)).max() < 0.5, (word, move)  # no wrap: a full turn is 6.28
            # the joints about the diagonals (every joint but the last) move at a constant rate
            inner = values[:, :-3]
            assert np.abs(inner - (inner[0] + FRACTIONS[:, None] * (inner[-1] - inner[0]))).max() < 1e-12


@pytest.mark.parametrize("name,links,width", SMALL_ARMS)
def test_the_rates_are_the_derivatives_of_the_values(name, links, width):
    arm = small_arm(name, links, width)
    h = 1e-6
    for seg in plan_segments(arm, euclidean=True, pairs=[(arm.home, w) for w in reference(arm).states()]):
        rates = [b - a for a, b in zip(seg.begin, seg.end, strict=True)]
        for t in (0.13, 0.5, 0.87):
            f = seg.fractions(t)
            ahead = joint_values(seg.word, seg.moves, seg.fractions(t + h))
            behind = joint_values(seg.word, seg.moves, seg.fractions(t - h))
            assert joint_rates(seg.word, seg.moves, f, rates) == pytest.approx((ahead - behind) / (2 * h), abs=1e-6)


def test_the_values_of_a_state_follow_the_documented_formulas():
    word = "NNESSEEN"  # tunnel of width 2: N at links 1, 2, 8; S at 4, 5
    q = rest_joint_values(word).tolist()
    pi = math.pi
    assert q[:14] == [-pi, 0.0, -2 * pi, 0.0, -pi, 0.0, 0.0, -pi, 0.0, -2 * pi, 0.0, -pi, 0.0, 0.0]
    # the last joint: roll pi times the height of joint 6 (0); link 8 is not turned over (4 vertical links before it)
    assert turned_over(word)[-1] is False and q[14:] == [0.0, 0.0, pi / 2]
    assert turned_over("NNESEN")[-1] is True and rest_joint_values("NNESEN")[-1] == -pi / 2
    assert rest_joint_values("NNNEE")[-3] == pytest.approx(3 * pi)  # joint 3 is 3 high


def test_bad_moves_and_fractions_are_refused():
    with pytest.raises(IllegalMoveError, match="does not fit the state"):
        joint_values("EE", [Move((1, 2), "EN", "NE")], 0.5)
    with pytest.raises(IllegalMoveError, match="not a quarter turn of the last link"):
        arm_pose("EE", [Move((1,), "E", "N")], 0.5)
    with pytest.raises(InvalidInputError, match="fraction must be between 0 and 1"):
        joint_values("EN", [Move((1, 2), "EN", "NE")], 1.5)
    with pytest.raises(InvalidInputError, match="2 fractions for 1 moves"):
        joint_values("EN", [Move((1, 2), "EN", "NE")], [0.5, 0.5])


def test_the_limits_of_a_short_arm():
    from robot_pip_planner.models.geometry import ArmGeometry

    assert (joint_limits(ArmGeometry(1, 1)) / math.pi).tolist() == [[0.0, 0.0], [0.0, 0.0], [-0.5, 0.5]]
