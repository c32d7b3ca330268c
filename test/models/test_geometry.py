"""Geometry of the arm against hand-computed coordinates (the paper's figures
``fig:Qarm``, state 3568 of QR_9, and ``fig:SRparticles``, state 1479 of SR_9)."""
from __future__ import annotations

import itertools
import math

import pytest

from robot_pip_planner.systems.system_model import load_system_model

from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.geometry import (
    arm_points,
    grid_extent,
    interpolated_points,
    link_vectors,
    moving_links,
    particle_positions,
    particle_slots,
)
from robot_pip_planner.models.base import Move
from robot_pip_planner.planning.planner import plan

Q3568 = "EENENNENE"
S1479 = "NEESEENES"


def close(pts, expected, tol=1e-9):
    assert len(pts) == len(expected)
    for (x, y), (ex, ey) in zip(pts, expected):
        assert abs(x - ex) < tol and abs(y - ey) < tol, (pts, expected)


def test_paper_states_are_what_the_vertical_sets_say():
    assert make_arm("quadrant", 9).parse_state("{3,5,6,8}") == Q3568
    assert make_arm("strip", 9).parse_state("{1,4,7,9}") == S1479


def test_arm_points_quadrant_3568():
    assert arm_points(Q3568) == [(0, 0), (1, 0), (2, 0), (2, 1), (3, 1), (3, 2), (3, 3), (4, 3), (4, 4), (5, 4)]


def test_arm_points_strip_1479():
    assert arm_points(S1479) == [(0, 0), (0, 1), (1, 1), (2, 1), (2, 0), (3, 0), (4, 0), (4, 1), (5, 1), (5, 0)]


def test_arm_points_home_and_errors():
    assert arm_points("EEE") == [(0, 0), (1, 0), (2, 0), (3, 0)]
    assert arm_points("") == [(0, 0)]
    with pytest.raises(ValueError, match="not a direction"):
        arm_points("EW")


def test_particle_slots_are_the_vertical_sets():
    assert particle_slots(Q3568) == (3, 5, 6, 8)
    assert particle_slots(S1479) == (1, 4, 7, 9)
    assert [p.direction for p in particle_positions(S1479)] == ["N", "S", "N", "S"]
    assert [p.slot for p in particle_positions(Q3568)] == [3.0, 5.0, 6.0, 8.0]


def test_grid_extent():
    assert grid_extent(make_arm("quadrant", 9)) == (0, 9, 0, 9)
    assert grid_extent(make_arm("strip", 9)) == (0, 9, 0, 1)
    assert grid_extent(make_arm("tunnel", 7, 3)) == grid_extent(7, 3) == (0, 7, 0, 3)
    assert grid_extent(plan(make_arm("strip", 5), "home", "{1,4}")) == (0, 5, 0, 1)
    with pytest.raises(ValueError, match="needs a width"):
        grid_extent(7)
    with pytest.raises(ValueError, match="links"):
        grid_extent(0, 1)
    with pytest.raises(ValueError, match="has no grid"):
        grid_extent(load_system_model("hexagonal_robot"))


@pytest.mark.parametrize("name,n", [("quadrant", 4), ("strip", 6)])
def test_every_state_stays_in_its_grid(name, n):
    arm = make_arm(name, n)
    xmin, xmax, ymin, ymax = grid_extent(arm)
    count = 0
    for word in map("".join, itertools.product(arm.alphabet, repeat=n)):
        if arm.is_legal(word):
            count += 1
            for x, y in arm_points(word):
                assert xmin <= x <= xmax and ymin <= y <= ymax, word
    assert count == (2 ** n if name == "quadrant" else 21)  # F_8 = 21 Fibonacci paths


def test_corner_switch_crosses_the_unit_square():
    m = Move((3, 4), "NE", "EN")  # joint 3 goes from (2, 1) across the square to (3, 0)
    base = arm_points(Q3568)
    for f, joint in [(0.0, (2, 1)), (0.5, (2.5, 0.5)), (1.0, (3, 0))]:
        close(interpolated_points(Q3568, [m], f), base[:3] + [joint] + base[4:])
    # the plane shadow of a rigid flip: cos-paced along the diagonal of the square
    x, y = interpolated_points(Q3568, [m], 0.25)[3]
    c = math.cos(math.pi / 4)
    assert (x, y) == pytest.approx((2.5 - 0.5 * c, 0.5 + 0.5 * c))


def test_end_flip_rotates_the_last_link():
    up = Move((9,), "E", "N")
    pts = interpolated_points(Q3568, [up], 1 / 3)
    close(pts[:9], arm_points(Q3568)[:9])
    assert pts[9] == pytest.approx((4 + math.cos(math.pi / 6), 4 + math.sin(math.pi / 6)))
    down = Move((9,), "S", "E")  # SR_9 1479: the end swings from S up to E
    pts = interpolated_points(S1479, [down], 0.5)
    assert pts[9] == pytest.approx((5 + math.sqrt(0.5), 1 - math.sqrt(0.5)))
    for f in (0.1, 0.5, 0.9):  # the flipped link keeps its length
        v = link_vectors(S1479, [down], f)[8]
        assert math.hypot(*v) == pytest.approx(1.0)


def test_simultaneous_moves_of_a_step():
    step = [Move((4, 5), "SE", "ES"), Move((9,), "S", "E")]
    assert moving_links(step) == {4, 5, 9}
    mid = interpolated_points(S1479, step, 0.5)
    assert mid[4] == pytest.approx((2.5, 0.5))  # joint 4 at the square's centre
    assert mid[9] == pytest.approx((5 + math.sqrt(0.5), 1 - math.sqrt(0.5)))
    close(interpolated_points(S1479, step, 1.0), arm_points("NEEESENEE"))
    slots = particle_positions(S1479, step, 0.5)
    assert [p.slot for p in slots] == [1.0, 4.5, 7.0, 9.5]


def test_one_fraction_per_move():
    step = [Move((4, 5), "SE", "ES"), Move((9,), "S", "E")]
    pts = interpolated_points(S1479, step, [1.0, 0.0])
    close(pts, arm_points("NEEESENES"))  # the corner switched, the end not yet flipped
    mid = interpolated_points(S1479, step, [0.5, 1.0])
    assert mid[4] == pytest.approx((2.5, 0.5)) and mid[9] == pytest.approx((6, 1))
    assert [p.slot for p in particle_positions(S1479, step, [0.25, 0.5])] == [1.0, 4.25, 7.0, 9.5]
    with pytest.raises(ValueError, match="2 moves"):
        interpolated_points(S1479, step, [0.5])


def test_bad_moves_and_fractions():
    with pytest.raises(ValueError, match="does not fit"):
        interpolated_points(Q3568, [Move((1, 2), "NE", "EN")], 0.5)
    with pytest.raises(ValueError, match="fraction"):
        interpolated_points(Q3568, [], 1.5)
    with pytest.raises(ValueError, match="fraction"):
        particle_positions(Q3568, [], -0.1)


@pytest.mark.parametrize("name,goal", [("quadrant", "{3,5,6,8}"), ("strip", "{1,4,7,9}")])
@pytest.mark.parametrize("start", ["home", "{2,5}"])
def test_plans_interpolate_from_state_to_state(name, goal, start):
    arm = make_arm(name, 9)
    p = plan(arm, start, goal, "time")
    for k, step in enumerate(p.steps):
        close(interpolated_points(p.states[k], step, 0.0), arm_points(p.states[k]))
        close(interpolated_points(p.states[k], step, 1.0), arm_points(p.states[k + 1]))
        ends = sorted(q.slot for q in particle_positions(p.states[k], step, 1.0) if q.slot <= arm.links)
        assert ends == list(particle_slots(p.states[k + 1]))
        for f in (0.3, 0.7):  # partial moves never leave the grid
            xmin, xmax, ymin, ymax = grid_extent(arm)
            for x, y in interpolated_points(p.states[k], step, f):
                assert xmin - 1e-9 <= x <= xmax + 1e-9 and ymin - 1e-9 <= y <= ymax + 1e-9
