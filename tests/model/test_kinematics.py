"""The closed-form model against the paper's numbers and two independent formulations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze, analyze_points
from dwbopt.bench.baselines import PaperNewton, root_solve_state
from dwbopt.problem.grid import Grid

from ..helpers import state_point

POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "spindle_point", "wheel_centre",
          "damper_arm")


def steer_at_zero_arm_angle(layout, racks):
    a = analyze(layout, Grid.steering(racks, arm_angle=True))
    assert not a.failures
    return a["steer_angle"]


def test_offset_layout_steer_angles_match_the_paper(offset):
    # Chapter 4.2: 0, 17.53, 36.10 deg at rack 0, 25, 50 mm and θ_L = 0.
    steer = steer_at_zero_arm_angle(offset, [0, 25, 50])
    assert steer == pytest.approx([0.0, 17.53, 36.10], abs=0.005)


def test_zero_offset_steer_angles_match_the_independent_computation(zero_offset):
    # The printed 14.28/29.08 deg do not follow from the printed table (see README);
    # an independent computation of the chain gives 14.107/28.696 deg.
    steer = steer_at_zero_arm_angle(zero_offset, [0, 25, 50])
    assert steer == pytest.approx([0.0, 14.107, 28.696], abs=0.0005)


def test_static_caster_trail_and_roll_centres_match_the_brief(offset, zero_offset):
    for layout, trail, rc_kin, rc_paper in ((zero_offset, 29.6, 78.7, 94.8),
                                            (offset, 9.6, 64.6, 82.1)):
        a = analyze_points(layout, np.zeros(1), strokes=np.zeros(1))
        assert a["caster_trail"][0] == pytest.approx(trail, abs=0.05)
        assert a["roll_centre_height"][0] == pytest.approx(rc_kin, abs=0.05)
        assert a["roll_centre_height_arm_lines"][0] == pytest.approx(rc_paper, abs=0.05)


def test_design_position_is_the_input(offset):
    a = analyze_points(offset, np.zeros(1), strokes=np.zeros(1))
    np.testing.assert_allclose(a.q[:, 0], 0.0, atol=1e-12)
    for name in ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "spindle_point"):
        got = [a[f"{name}_{x}"][0] for x in "xyz"]
        np.testing.assert_allclose(got, offset.hardpoints[name], atol=1e-10)
    assert a["toe"][0] == pytest.approx(offset.static_toe, abs=1e-10)
    assert a["camber"][0] == pytest.approx(offset.static_camber, abs=1e-10)


def _points(a, i):
    return {n: state_point(a, n, i) for n in POINTS}


def test_closed_form_agrees_with_the_papers_newton_method(offset, zero_offset, random_layouts):
    # Second formulation: the paper's Euler-angle frames and Newton-Raphson, in numpy.
    arm = np.array([-8.0, -3.0, 0.0, 4.0, 9.0])
    racks = np.array([-30.0, 0.0, 40.0])
    for layout in [offset, zero_offset, *random_layouts]:
        grid = Grid(arm, racks, "lower_arm_angle")
        s, r = grid.point_strokes, grid.point_racks
        a = analyze(layout, grid)
        assert not a.failures
        newton = PaperNewton(layout)
        for i in range(a.n):
            ref, _, _ = newton.solve(math.radians(s[i]), r[i])
            got = _points(a, i)
            for name in POINTS:
                np.testing.assert_allclose(got[name], ref[name], atol=1e-9, rtol=0)


def test_closed_form_agrees_with_a_full_system_root_solve(offset, random_layouts):
    # Third formulation: 15 point coordinates, rigid-link distances, stroke as an equation.
    for layout in [offset, *random_layouts[:2]]:
        strokes = np.array([-45.0, 0.0, 35.0])
        racks = np.array([20.0, -15.0, 35.0])
        a = analyze_points(layout, racks, strokes=strokes)
        assert not a.failures
        for i in range(3):
            ref = root_solve_state(layout, strokes[i], racks[i])
            got = _points(a, i)
            for name in POINTS[:5]:
                np.testing.assert_allclose(got[name], ref[name], atol=1e-9, rtol=0)


def test_loop_closures_and_stroke_are_met(offset, random_layouts):
    for layout in [offset, *random_layouts]:
        grid = Grid(np.arange(-60, 61, 10.0), [-40.0, 0.0, 25.0, 50.0])
        s = grid.point_strokes
        a = analyze(layout, grid)
        assert not a.failures
        assert np.abs(a["upper_closure"]).max() <= 1e-9
        assert np.abs(a["tie_rod_closure"]).max() <= 1e-9
        assert np.abs(a["wheel_stroke"] - s).max() <= 1e-9


def test_rigid_bodies_keep_their_dimensions(random_layouts):
    layout = random_layouts[0]
    hp = layout.hardpoints
    a = analyze(layout, Grid([-50.0, 20.0, 55.0], [-40.0, 10.0]))
    for i in range(a.n):
        pts = _points(a, i)
        for moving, fixed in (("lower_ball_joint", "lower_rear_pivot"),
                              ("lower_ball_joint", "lower_front_pivot"),
                              ("upper_ball_joint", "upper_rear_pivot"),
                              ("upper_ball_joint", "upper_front_pivot"),
                              ("damper_arm", "lower_rear_pivot"),
                              ("damper_arm", "lower_front_pivot")):
            assert np.linalg.norm(pts[moving] - hp[fixed]) == pytest.approx(
                np.linalg.norm(hp[moving] - hp[fixed]), abs=1e-9)
        for p1, p2 in (("tie_rod_outer", "spindle_point"), ("lower_ball_joint", "spindle_point"),
                       ("upper_ball_joint", "tie_rod_outer")):
            assert np.linalg.norm(pts[p1] - pts[p2]) == pytest.approx(
                np.linalg.norm(hp[p1] - hp[p2]), abs=1e-9)
        assert np.linalg.norm(pts["wheel_centre"] - pts["spindle_point"]) == pytest.approx(
            layout.spindle_length, abs=1e-9)


def test_unreachable_states_are_named_not_nan(offset):
    a = analyze_points(offset, np.array([0.0, 400.0]), strokes=np.array([0.0, 0.0]))
    assert a.n == 1
    assert len(a.failures) == 1
    text = a.failures[0].describe()
    assert "rack 400 mm" in text and "tie rod" in text
    b = analyze_points(offset, np.array([0.0]), strokes=np.array([900.0]))
    assert b.n == 0 and "wheel stroke 900 mm" in b.failures[0].describe()
