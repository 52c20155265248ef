"""The axle and vehicle quantities against independent computations: numpy re-implementations
of each definition on the solved points, and finite differences of the closed form."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.analysis.axle import roll_axle, steer_axle
from dwbopt.model.axle import axle_of
from dwbopt.model.vehicle import Vehicle
from dwbopt.problem.grid import Grid
from tests.helpers import assembled, state_point

CAR = Vehicle(wheelbase=2550.0, cg_height=480.0, front_brake_fraction=0.68,
              front_drive_fraction=0.4, rack_travel_per_revolution=52.0)
H = 1e-4


def _layouts(offset, random_layouts):
    return [offset.replace(vehicle=CAR)] + [r.replace(vehicle=CAR) for r in random_layouts[:3]]


def _rigid_velocity(a_minus, a_plus, at: np.ndarray, step: float) -> np.ndarray:
    """The upright's velocity at the point ``at`` from three of its points at two states
    (central differences): v_i = v_0 + ω × (x_i − x_0), solved for v_0 and ω."""
    names = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_centre")
    x = {n: (state_point(a_minus, n) + state_point(a_plus, n)) / 2 for n in names}
    v = {n: (state_point(a_plus, n) - state_point(a_minus, n)) / step for n in names}
    rows, rhs = [], []
    for n in names:
        r = x[n] - at
        # v_n = v_at + ω × r = v_at − [r]× ω
        rows.append(np.hstack([np.eye(3), -np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]],
                                                      [-r[1], r[0], 0]])]))
        rhs.append(v[n])
    sol = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]
    return sol[:3]


@pytest.mark.parametrize("stroke", [-40.0, 0.0, 35.0])
def test_anti_dive_and_anti_lift_are_the_upright_paths_in_the_side_view(offset, random_layouts, stroke):
    for layout in _layouts(offset, random_layouts):
        a = assembled(layout, [stroke], [0.0])
        lo, hi = assembled(layout, [stroke - H], [0.0]), assembled(layout, [stroke + H], [0.0])
        contact = np.array([a[f"contact_point_{c}"][0] for c in "xyz"])
        v_r = _rigid_velocity(lo, hi, contact, 2 * H)
        v_w = (state_point(hi, "wheel_centre") - state_point(lo, "wheel_centre")) / (2 * H)
        z0 = analyze(layout, Grid([0.0], [0.0]))["contact_point_z"][0]
        h = CAR.cg_height - (contact[2] - z0)
        lever = 100 * CAR.wheelbase / h
        assert a["anti_dive"][0] == pytest.approx(-lever * CAR.front_brake_fraction * v_r[1] / v_r[2],
                                                  rel=1e-6, abs=1e-6)
        assert a["anti_lift"][0] == pytest.approx(-lever * CAR.front_drive_fraction * v_w[1] / v_w[2],
                                                  rel=1e-6, abs=1e-6)
        inboard = analyze(layout.replace(vehicle=CAR.replace(brakes="inboard")), Grid([stroke], [0.0]))
        assert inboard["anti_dive"][0] == pytest.approx(
            -lever * CAR.front_brake_fraction * v_w[1] / v_w[2], rel=1e-6, abs=1e-6)
        rear = analyze(layout.replace(vehicle=CAR.replace(axle="rear")), Grid([stroke], [0.0]))
        assert rear["anti_squat"][0] == pytest.approx(
            lever * (1 - CAR.front_drive_fraction) * v_w[1] / v_w[2], rel=1e-6, abs=1e-6)
        assert rear["anti_lift"][0] == pytest.approx(
            lever * (1 - CAR.front_brake_fraction) * v_r[1] / v_r[2], rel=1e-6, abs=1e-6)
        assert "anti_dive" not in rear.quantities and "anti_squat" not in a.quantities


def test_ackermann_turning_radius_and_ratio_follow_their_definitions(offset, random_layouts):
    racks = np.array([-30.0, -12.0, -2.0, 0.0, 0.3, 5.0, 18.0, 33.0])
    for layout in _layouts(offset, random_layouts):
        axle = axle_of(layout)
        steer = steer_axle(axle, racks)
        assert not steer.failures
        # Each wheel analysed on its own: heading positive to the left.
        left = analyze(axle.left, Grid.steering(racks))
        right = analyze(axle.right, Grid.steering(racks))
        d_l, d_r = -(left["toe"] - layout.static_toe), right["toe"] - layout.static_toe
        np.testing.assert_allclose(steer.values["steer_angle_left"], d_l, atol=1e-9)
        np.testing.assert_allclose(steer.values["steer_angle_right"], d_r, atol=1e-9)
        track = 2 * analyze(layout, Grid([0.0], [0.0]))["half_track"][0]
        wb = CAR.wheelbase
        for i in range(len(racks)):
            mean = (d_l[i] + d_r[i]) / 2
            got_ack, got_r = steer.values["ackermann"][i], steer.values["turning_radius"][i]
            if abs(mean) < 0.5:
                assert np.isnan(got_ack) and np.isnan(got_r)
                continue
            inner, outer = (d_l[i], d_r[i]) if mean > 0 else (-d_r[i], -d_l[i])
            ideal = np.degrees(np.arctan(wb / (wb / np.tan(np.radians(inner)) + track)))
            assert got_ack == pytest.approx(100 * (inner - outer) / (inner - ideal), rel=1e-9)
            assert got_r == pytest.approx(wb / np.sin(np.radians(outer)), rel=1e-9)
        np.testing.assert_allclose(steer.values["steering_wheel_angle"], 360 * racks / 52.0)
        # The ratio against central differences of the steering-wheel angle over δ_mean.
        for r in (-20.0, 0.0, 15.0):
            lo, hi = steer_axle(axle, np.array([r - H, r + H])).values["steer_angle_mean"]
            ratio = abs(360 * 2 * H / 52.0 / (hi - lo))
            at = steer_axle(axle, np.array([r])).values["steering_ratio"][0]
            assert at == pytest.approx(ratio, rel=1e-6)


def test_heading_rate_caster_and_kpi_gains_are_exact_derivatives(offset, random_layouts):
    for layout in _layouts(offset, random_layouts):
        for stroke, rack in ((0.0, 0.0), (25.0, -15.0), (-30.0, 20.0)):
            a = assembled(layout, [stroke], [rack])
            dr = assembled(layout, [stroke, stroke], [rack - H, rack + H])
            ds = assembled(layout, [stroke - H, stroke + H], [rack, rack])
            assert a["heading_rate"][0] == pytest.approx(
                np.diff(dr["heading_angle"])[0] / (2 * H), rel=1e-6, abs=1e-8)
            assert a["caster_gain"][0] == pytest.approx(np.diff(ds["caster"])[0] / (2 * H),
                                                        rel=1e-6, abs=1e-8)
            assert a["kpi_gain"][0] == pytest.approx(np.diff(ds["kpi"])[0] / (2 * H),
                                                     rel=1e-6, abs=1e-8)
            assert a["half_track_change"][0] == pytest.approx(
                a["half_track"][0] - analyze(layout, Grid([0.0], [0.0]))["half_track"][0], abs=1e-9)


def test_instant_centres_are_where_the_upright_does_not_move_in_each_view(offset, random_layouts):
    for layout in _layouts(offset, random_layouts):
        for stroke in (-30.0, 0.0, 40.0):
            a = assembled(layout, [stroke], [0.0])
            lo, hi = assembled(layout, [stroke - H], [0.0]), assembled(layout, [stroke + H], [0.0])
            r = np.array([a[f"contact_point_{c}"][0] for c in "xyz"])
            front = np.array([a["front_view_ic_x"][0], r[1], a["front_view_ic_z"][0]])
            v = _rigid_velocity(lo, hi, front, 2 * H)
            scale = np.linalg.norm(_rigid_velocity(lo, hi, r, 2 * H))
            assert abs(v[0]) < 1e-5 * scale and abs(v[2]) < 1e-5 * scale
            side = np.array([r[0], a["side_view_motion_ic_y"][0], a["side_view_motion_ic_z"][0]])
            v = _rigid_velocity(lo, hi, side, 2 * H)
            assert abs(v[1]) < 1e-5 * scale and abs(v[2]) < 1e-5 * scale
            assert a["front_view_swing_arm_length"][0] == pytest.approx(
                np.hypot(front[0] - r[0], front[2] - r[2]), rel=1e-9)
            # The roll centre on the line contact point → front-view centre, at X = 0.
            slope = (front[2] - r[2]) / (front[0] - r[0])
            assert a["roll_centre_height_ic"][0] == pytest.approx(-r[0] * slope, rel=1e-9)


def test_roll_puts_both_contact_points_on_the_rolled_ground(offset, random_layouts):
    rolls = np.array([-2.5, -0.7, 0.0, 0.7, 2.5])
    for layout in _layouts(offset, random_layouts):
        axle = axle_of(layout)
        roll = roll_axle(axle, rolls)
        assert not roll.failures
        v = roll.values
        z_g = analyze(layout, Grid([0.0], [0.0]))["contact_point_z"][0]
        for side, key in (("left", "stroke_left"), ("right", "stroke_right")):
            a = assembled(axle.corner(side), v[key], np.zeros(len(rolls)))
            # Z = Z_g − X·tan φ, the identity that defines each wheel's stroke.
            np.testing.assert_allclose(a["contact_point_z"],
                                       z_g - a["contact_point_x"] * np.tan(np.radians(rolls)),
                                       atol=1e-8)
            sign = 1 if side == "right" else -1
            camber = a["camber"] + sign * rolls
            np.testing.assert_allclose(v[f"ground_camber_{side}"], camber, atol=1e-8)
        # Symmetric axle: the two wheels swap at −φ.
        np.testing.assert_allclose(v["stroke_left"], v["stroke_right"][::-1], atol=1e-8)


def test_roll_centre_and_roll_rates_against_finite_differences(offset, random_layouts):
    for layout in _layouts(offset, random_layouts)[:3]:
        axle = axle_of(layout)
        for phi in (-1.5, 0.0, 1.2):
            at = roll_axle(axle, np.array([phi])).values
            # The roll centre lies on both wheels' normals to their contact paths (the paths
            # by central differences of the closed form).
            centre = np.array([at["roll_centre_x"][0], 0.0])
            for side, key in (("left", "stroke_left"), ("right", "stroke_right")):
                s = at[key][0]
                c = assembled(axle.corner(side), [s - H, s, s + H], [0.0] * 3)
                path = np.array([c["contact_point_x"][2] - c["contact_point_x"][0],
                                 c["contact_point_z"][2] - c["contact_point_z"][0]])
                point = np.array([c["contact_point_x"][1], c["contact_point_z"][1]])
                z_g = analyze(layout, Grid([0.0], [0.0]))["contact_point_z"][0]
                t = np.radians(phi)
                # Back from (X, height above the rolled ground) to the body frame's Z.
                centre[1] = (at["roll_centre_height"][0] - centre[0] * np.sin(t)) / np.cos(t) + z_g
                assert abs(np.dot(centre - point, path / np.linalg.norm(path))) < 1e-5
            lo = roll_axle(axle, np.array([phi - H])).values
            hi = roll_axle(axle, np.array([phi + H])).values
            outer = "right" if phi >= 0 else "left"
            sign = 1 if outer == "right" else -1
            d_camber = (hi[f"ground_camber_{outer}"][0] - lo[f"ground_camber_{outer}"][0]) / (2 * H)
            assert at["roll_camber"][0] == pytest.approx(sign * d_camber, rel=1e-5, abs=1e-7)
            # Roll steer: the outer wheel's toe per degree of roll towards it.
            d_steer = (hi[f"steer_angle_{outer}"][0] - lo[f"steer_angle_{outer}"][0]) / (2 * H)
            assert at["roll_steer"][0] == pytest.approx(d_steer, rel=1e-5, abs=1e-7)
