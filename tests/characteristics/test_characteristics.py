"""Each characteristic against an independent computation: finite differences of the solved
path, plain-numpy geometry, geometric identities and limiting cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dwbopt.analysis.analyze import upright_table
from dwbopt.model.layout import Layout

from ..helpers import assembled as at
from ..helpers import state_point as point

H = 1e-3  # mm, central-difference step along the wheel stroke


def central(a, key):
    return (a[key][2] - a[key][0]) / (2 * H)


CASES = [(-40.0, 0.0), (0.0, 0.0), (25.0, 30.0), (50.0, -20.0)]


@pytest.fixture(scope="module")
def layouts(offset, zero_offset, random_layouts):
    return [offset, zero_offset, *random_layouts[:2]]


def test_stroke_derivatives_match_central_differences(layouts):
    for layout in layouts:
        for s, r in CASES:
            a = at(layout, [s - H, s, s + H], [r, r, r])
            assert a["camber_gain"][1] == pytest.approx(central(a, "camber"), abs=1e-7)
            assert a["bump_steer"][1] == pytest.approx(central(a, "toe"), abs=1e-7)
            lever = 2 * H / (a["spring_length"][2] - a["spring_length"][0])
            assert a["lever_ratio"][1] == pytest.approx(lever, rel=1e-6)
            x_r = a["contact_point_x"][1]
            rc = x_r * (a["contact_point_x"][2] - a["contact_point_x"][0]) / (
                a["contact_point_z"][2] - a["contact_point_z"][0])
            assert a["roll_centre_height"][1] == pytest.approx(rc, abs=1e-4)


def test_contact_point_is_the_lowest_point_of_the_wheel(layouts):
    for layout in layouts:
        for s, r in CASES:
            a = at(layout, [s], [r])
            w = point(a, "wheel_centre")
            spindle = (w - point(a, "spindle_point")) / layout.spindle_length
            contact = np.array([a["contact_point_x"][0], a["contact_point_y"][0],
                                a["contact_point_z"][0]])
            down = np.array([0.0, 0.0, -1.0])
            lowest = down - (down @ spindle) * spindle
            expected = w + layout.tire_radius * lowest / np.linalg.norm(lowest)
            np.testing.assert_allclose(contact, expected, atol=1e-9)
            assert a["track"][0] == pytest.approx(2 * contact[0], abs=1e-9)


def test_toe_and_camber_from_the_wheel_heading(layouts):
    for layout in layouts:
        for s, r in CASES:
            a = at(layout, [s], [r])
            spindle = point(a, "wheel_centre") - point(a, "spindle_point")
            spindle /= np.linalg.norm(spindle)
            heading = np.cross(spindle, [0.0, 0.0, 1.0])  # wheel plane ∩ ground plane, forward
            toe = math.degrees(math.atan2(-heading[0], -heading[1]))
            assert a["toe"][0] == pytest.approx(toe, abs=1e-9)
            assert a["camber"][0] == pytest.approx(math.degrees(math.asin(-spindle[2])), abs=1e-9)
            assert a["steer_angle"][0] == pytest.approx(toe - layout.static_toe, abs=1e-9)


def test_caster_kpi_trail_and_scrub_from_the_kingpin_ground_point(layouts):
    for layout in layouts:
        for s, r in CASES:
            a = at(layout, [s], [r])
            b_l, b_u = point(a, "lower_ball_joint"), point(a, "upper_ball_joint")
            kp = b_u - b_l
            assert a["caster"][0] == pytest.approx(math.degrees(math.atan2(kp[1], kp[2])), abs=1e-9)
            assert a["kpi"][0] == pytest.approx(math.degrees(math.atan2(-kp[0], kp[2])), abs=1e-9)
            z_r = a["contact_point_z"][0]
            ground = b_l + (z_r - b_l[2]) / kp[2] * kp
            assert a["caster_trail"][0] == pytest.approx(a["contact_point_y"][0] - ground[1], abs=1e-9)
            assert a["scrub_radius"][0] == pytest.approx(a["contact_point_x"][0] - ground[0], abs=1e-9)


def _foot(p, a0, a1):
    axis = (a1 - a0) / np.linalg.norm(a1 - a0)
    return a0 + ((p - a0) @ axis) * axis


def _intersect(p1, d1, p2, d2):
    t = np.linalg.solve(np.column_stack([d1, -d2]), p2 - p1)
    return p1 + t[0] * d1


def test_paper_roll_centre_and_side_view_centre_by_plain_line_intersection(layouts):
    for layout in layouts:
        hp = layout.hardpoints
        foot_l = _foot(hp["lower_ball_joint"], hp["lower_front_pivot"], hp["lower_rear_pivot"])
        foot_u = _foot(hp["upper_ball_joint"], hp["upper_front_pivot"], hp["upper_rear_pivot"])
        for s, r in CASES:
            a = at(layout, [s], [r])
            b_l, b_u = point(a, "lower_ball_joint"), point(a, "upper_ball_joint")
            fv = [0, 2]
            ip = _intersect(b_l[fv], b_l[fv] - foot_l[fv], b_u[fv], b_u[fv] - foot_u[fv])
            contact = np.array([a["contact_point_x"][0], a["contact_point_z"][0]])
            rc = _intersect(contact, ip - contact, np.zeros(2), np.array([0.0, 1.0]))
            assert a["roll_centre_height_arm_lines"][0] == pytest.approx(rc[1] - contact[1], abs=1e-7)
            sv = [1, 2]
            ic = _intersect(b_l[sv], (hp["lower_rear_pivot"] - hp["lower_front_pivot"])[sv],
                            b_u[sv], (hp["upper_rear_pivot"] - hp["upper_front_pivot"])[sv])
            assert a["side_view_ic_y"][0] == pytest.approx(ic[0], rel=1e-9)
            assert a["side_view_ic_z"][0] == pytest.approx(ic[1], rel=1e-9)
            rise = ic[1] - a["contact_point_z"][0]
            run = ic[0] - a["contact_point_y"][0]
            assert a["side_view_swing_arm_angle"][0] == pytest.approx(
                math.degrees(math.atan(rise / run)), abs=1e-9)


def planar_layout(upper_ball_z: float) -> Layout:
    """Arm axes parallel to Y, ball joints and spindle in the plane Y = 0: a planar linkage in
    front view, where the paper's roll centre and the kinematic one must coincide."""
    hp = {
        "lower_rear_pivot": [325, 190, -90], "lower_front_pivot": [325, -210, -90],
        "lower_ball_joint": [700, 0, -100],
        "upper_rear_pivot": [410, 205, 305], "upper_front_pivot": [410, -25, 305],
        "upper_ball_joint": [635, 0, upper_ball_z],
        "tie_rod_outer": [685, 100, -25], "tie_rod_inner": [365, 125, -25],
        "spindle_point": [670, 0, -1.745], "damper_body": [525, 60, 520],
        "damper_arm": [650, -10, -75],
    }
    return Layout("planar", {k: np.array(v, float) for k, v in hp.items()}, 100, 0, -1, 285)


def test_roll_centre_definitions_coincide_for_a_planar_linkage():
    for z in (325.0, 299.0):  # converging arms, and parallel ones (z = 299)
        a = at(planar_layout(z), [0.0], [0.0])
        assert a["roll_centre_height"][0] == pytest.approx(a["roll_centre_height_arm_lines"][0], abs=1e-8)


def test_flat_arms_put_the_side_view_centre_at_infinity_never_nan():
    # Both arm axes parallel to Y: horizontal, parallel lines in side view.
    a = at(planar_layout(299.0), [-20.0, 0.0, 20.0], [0.0, 0.0, 0.0])
    assert np.isneginf(a["side_view_ic_y"]).all() and np.isposinf(a["side_view_swing_arm_length"]).all()
    heights = (a["lower_ball_joint_z"] + a["upper_ball_joint_z"]) / 2
    np.testing.assert_allclose(a["side_view_ic_z"], heights, atol=1e-9)
    np.testing.assert_allclose(a["side_view_swing_arm_angle"], 0.0, atol=1e-12)


def test_swing_arm_length_is_the_distance_to_the_side_view_centre(layouts):
    for layout in layouts:
        a = at(layout, [0.0, 30.0], [0.0, 20.0])
        length = np.hypot(a["side_view_ic_y"] - a["contact_point_y"],
                          a["side_view_ic_z"] - a["contact_point_z"])
        np.testing.assert_allclose(a["side_view_swing_arm_length"], length, rtol=1e-12)


def test_parallel_arm_lines_give_the_limit_not_a_division_by_zero():
    # Front-view lines B_L-B'_L and B_U-B'_U both have slope -10/375 here (eq. 65-2).
    a = at(planar_layout(299.0), [0.0], [0.0])
    slope = -10.0 / 375.0
    expected = -slope * a["contact_point_x"][0]
    assert np.isfinite(a["roll_centre_height_arm_lines"][0])
    assert a["roll_centre_height_arm_lines"][0] == pytest.approx(expected, abs=1e-9)


def test_ground_camber_adds_the_body_roll(layouts):
    for layout in layouts:
        half_track = at(layout, [0.0], [0.0])["half_track"][0]
        a = at(layout, [-30.0, 45.0], [0.0, 30.0])
        roll = np.degrees(np.arctan(a["wheel_stroke"] / half_track))
        np.testing.assert_allclose(a["ground_camber"], a["camber"] + roll, atol=1e-10)


def test_upright_dimensions_in_the_spindle_frame(layouts):
    for layout in layouts:
        up = upright_table(layout)
        hp = layout.hardpoints
        assert up["wheel_centre_x"] == pytest.approx(layout.spindle_length, abs=1e-9)
        assert abs(up["wheel_centre_y"]) < 1e-9 and abs(up["wheel_centre_z"]) < 1e-9
        assert abs(up["upper_ball_joint_y"]) < 1e-9 and up["upper_ball_joint_z"] > 0
        bu = np.array([up[f"upper_ball_joint_{x}"] for x in "xyz"])
        assert np.linalg.norm(bu) == pytest.approx(up["l_S"], abs=1e-9)
        assert up["l_S"] == pytest.approx(np.linalg.norm(hp["upper_ball_joint"] - hp["spindle_point"]))
        for name in ("lower_ball_joint", "tie_rod_outer"):
            local = np.array([up[f"{name}_{x}"] for x in "xyz"])
            assert np.linalg.norm(local - bu) == pytest.approx(
                np.linalg.norm(hp[name] - hp["upper_ball_joint"]), abs=1e-9)
        assert up["psi_deg"] == pytest.approx(up["phi_deg"] - 90.0)
