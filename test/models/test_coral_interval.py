"""The tunnel arm's interval B built run by run equals the one built element by element
on the lazy coral PIP (itself checked against the PIP extracted from the state complex)."""
from __future__ import annotations

import random

import pytest

from robot_pip_planner.models.coral_interval import coral_interval
from robot_pip_planner.models.tunnel import CoralPIP, TunnelArm
from robot_pip_planner.poset.intervals import interval


@pytest.mark.parametrize("w", [1, 2, 3, 4])
@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 13, 40])
def test_runs_equal_the_element_by_element_interval(n, w):
    arm = TunnelArm(n, w)
    lazy = CoralPIP(n, w)  # never materialized: covers and partners one element at a time
    rng = random.Random(n * 10 + w)
    for _ in range(25):
        a, b = arm.random_state(rng), arm.random_state(rng)
        iv = coral_interval(arm, a, b)
        ref = interval(lazy, arm.ideal(a), arm.ideal(b))
        assert iv.elements == ref.elements and iv.undo == ref.undo
        assert all(sorted(iv.lower[x]) == sorted(ref.lower[x]) for x in iv.elements)
        moves = arm.move_arrays(iv)
        assert [moves.move(j) for j in range(len(iv))] == [arm.describe_element(x) for x in iv.elements]


def test_huge_ids_are_kept_as_runs():
    arm = TunnelArm(300, 3)
    goal = "NEN" + "E" * 294 + "SEN"
    iv = coral_interval(arm, arm.home, goal)
    assert max(iv.elements) > 2**64 and iv.ids is None and len(iv.elements) == len(iv)
    assert set(iv.elements) == set(arm.ideal(goal)) and not iv.undo
