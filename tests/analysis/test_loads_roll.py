"""Loads in body roll: the anti-roll bar's drop link carries the force its twist gives, the
spring the rest.  Checked by virtual work on the kinematics' own motion (the bar's lever turn
per mm of stroke, the spring's length rate: finite differences of the analysis), by the whole
corner's equilibrium with the bar's lever as a pickup, and by the bar's twist from the axle
analysis."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze_points
from dwbopt.analysis.axle import analyze_with_axle, bar_twist_in_roll
from dwbopt.analysis.loads import carriers, load_function, loads
from dwbopt.io.layout_file import read_layout
from dwbopt.problem.grid import Grid
from dwbopt.problem.load_cases import LoadCase

from .test_loads import PUSHROD, STRUT, column, rate, wheel_rates

RATE = 8000.0     # N·mm per degree of twist


def with_bar_rate(path: str, bar_rate: float | None = RATE):
    lay = read_layout(path)
    return lay.replace(actuation=replace(lay.actuation, bar_rate=bar_rate))


def at_state(layout, stroke: float, case: LoadCase, bar_torque: float) -> dict:
    """(member, quantity) → value at one stroke, rack 0, the bar resisting with ``bar_torque``."""
    names, _, f = load_function(layout.mechanism, carriers(layout))
    a = analyze_points(layout, np.array([0.0]), strokes=np.array([stroke]))
    values = np.asarray(f(layout.params(), a.q[:, 0], 0.0, *case.vectors(), bar_torque)).ravel()
    return {(m, q): float(v) for (m, q, _), v in zip(names, values, strict=True)}


@pytest.mark.parametrize("path", [PUSHROD, STRUT])
def test_spring_and_bar_by_virtual_work(path):
    """With the bar resisting with τ (N·mm), T·dL/ds = F·v_R − τ·dψ/ds (ψ the lever's turn in
    radians, this wheel moving, the other held): the drop link's force, whatever its lever arm,
    does the bar's work."""
    layout = with_bar_rate(path)
    force = np.array([-1200.0, 300.0, 2500.0])
    for stroke, torque in ((-15.0, 6.0e4), (20.0, -4.0e4)):
        t = at_state(layout, stroke, LoadCase("any", force=tuple(force)), torque)[
            ("spring", "axial_force")]
        v_r, _ = wheel_rates(layout, stroke)
        d_length = rate(lambda s: column(layout, "spring_length", s), stroke)
        d_lever = math.radians(rate(lambda s: column(layout, "arb_lever_angle", s), stroke))
        assert t == pytest.approx((force @ v_r - torque * d_lever) / d_length, rel=1e-7)


@pytest.mark.parametrize("path", [PUSHROD, STRUT])
def test_drop_link_force_turns_the_lever(path):
    """The drop link's force T balances the bar's torque τ on the lever: turning the lever by
    dψ about the bar's axis (the drop link's far end held) lengthens the link by dℓ, and
    T·dℓ/dψ = −τ (Rodrigues' rotation of the lever's end, by finite differences)."""
    layout = with_bar_rate(path)
    torque = 5.0e4
    v = at_state(layout, 10.0, LoadCase("none"), torque)
    a = analyze_points(layout, np.array([0.0]), strokes=np.array([10.0]))
    lever = np.array([a[f"arb_lever_{c}"][0] for c in "xyz"])
    end = np.array([a[f"droplink_end_{c}"][0] for c in "xyz"])
    axis_a = layout.hardpoints["arb_axis_a"]
    k = layout.hardpoints["arb_axis_b"] - axis_a
    k = k / np.linalg.norm(k)

    def length(psi: float) -> float:
        r = lever - axis_a
        turned = (r * np.cos(psi) + np.cross(k, r) * np.sin(psi)
                  + k * (k @ r) * (1 - np.cos(psi)))
        return float(np.linalg.norm(end - axis_a - turned))

    d_length = rate(length, 0.0, 1e-4)
    assert v[("drop_link", "axial_force")] * d_length == pytest.approx(-torque, rel=1e-8)


def test_jacking_force_does_not_count_the_bar():
    """The bar is a spring like the spring: under a vertical force alone no jacking, whatever
    the bar's torque; under any force the jacking force is the same with the bar twisted or
    not."""
    layout = with_bar_rate(PUSHROD)
    bump = at_state(layout, 5.0, LoadCase("bump", force=(0.0, 0.0, 3000.0)), 7.0e4)
    assert abs(bump[("body", "jacking_force")]) < 1e-9 * 3000
    case = LoadCase("any", force=(-2500.0, 800.0, 3000.0), moment=(0.0, 0.0, 2.0e4))
    twisted = at_state(layout, 5.0, case, 7.0e4)[("body", "jacking_force")]
    assert twisted == pytest.approx(at_state(layout, 5.0, case, 0.0)[("body", "jacking_force")],
                                    rel=1e-9)


def test_roll_points_twist_the_bar_as_the_axle_analysis_does():
    """At roll points the loads' bar twist is the axle analysis' arb_twist (this corner is the
    left one), the drop link's force rate × twist over its lever arm, zero at zero roll and
    odd in roll at small roll; at the stroke × rack states the drop link carries nothing."""
    layout = with_bar_rate(PUSHROD)
    assert layout.side == "left"
    rolls = np.array([-2.0, 0.0, 1.5])
    grid = Grid(np.array([-10.0, 0.0, 10.0]), np.array([0.0]), rolls=rolls)
    axle = analyze_with_axle(layout, grid, axle=True)
    _, twist = bar_twist_in_roll(layout, rolls)
    np.testing.assert_allclose(twist, axle["arb_twist"][3:], atol=1e-9)
    r = loads(layout, grid, (LoadCase("bump", force=(0.0, 0.0, 2000.0)),))
    np.testing.assert_array_equal(np.isfinite(r.rolls), [False] * 3 + [True] * 3)
    drop = r.values["bump"][r.row("drop_link", "axial_force")]
    np.testing.assert_array_equal(drop[:3], 0.0)
    assert drop[4] == pytest.approx(0.0, abs=1e-9)
    assert np.sign(drop[3]) == -np.sign(drop[5]) != 0
    for k, roll in ((3, -2.0), (5, 1.5)):
        state = at_state(layout, float(r.analysis["wheel_stroke"][k]), LoadCase("none"),
                         RATE * float(twist[rolls == roll][0]))
        assert drop[k] == pytest.approx(state[("drop_link", "axial_force")], rel=1e-9)


def test_equilibrium_in_roll_with_the_bar_as_a_pickup():
    """At roll points the pickups' forces (the drop link's pull on the bar's lever among them)
    and moments add up to the load on the wheel."""
    layout = with_bar_rate(PUSHROD)
    case = LoadCase("combined", force=(-2500.0, 1800.0, 4000.0), moment=(1.0e4, -3.0e4, 6.0e4))
    r = loads(layout, Grid(np.array([0.0]), np.array([0.0]), rolls=np.array([-2.5, 2.5])), (case,))
    v = r.values[case.name]
    a = analyze_points(layout, r.analysis.rack, strokes=r.analysis.values["wheel_stroke"])
    pickups = [m for m, q, _ in r.names if q == "force_x" and not m.endswith("ball_joint")]
    assert "arb_lever" in pickups
    for k in (1, 2):
        total_f, total_m = np.zeros(3), np.zeros(3)
        for name in pickups:
            f = np.array([v[r.row(name, f"force_{c}"), k] for c in "xyz"])
            at = (layout.hardpoints["rocker_axis_a"] if name == "rocker_pivot"
                  else np.array([a[f"{name}_{c}"][k] for c in "xyz"]) if name == "arb_lever"
                  else layout.hardpoints[name])
            total_f += f
            total_m += np.cross(at, f)
            if name == "rocker_pivot":
                total_m += np.array([v[r.row(name, f"moment_{c}"), k] for c in "xyz"])
        contact = np.array([a[f"contact_point_{c}"][k] for c in "xyz"])
        f, _, m = case.vectors()
        assert abs(v[r.row("drop_link", "axial_force"), k]) > 100.0
        np.testing.assert_allclose(total_f, f, atol=1e-9 * np.linalg.norm(f))
        np.testing.assert_allclose(total_m, np.cross(contact, f) + m,
                                   atol=1e-9 * np.linalg.norm(f) * 1000)


def test_roll_needs_the_bar_rate():
    layout = with_bar_rate(PUSHROD, None)
    with pytest.raises(ValueError, match="anti_roll_bar.rate"):
        loads(layout, Grid(np.array([0.0]), np.array([0.0]), rolls=np.array([1.0])),
              (LoadCase("bump", force=(0.0, 0.0, 2000.0)),))
