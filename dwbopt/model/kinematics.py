"""The wheel and its geometry, shared by every corner mechanism (paper, ch. 3.2-3.4), in CasADi.

What is the same whatever links carry the upright lives here: reading the parameter vector by
name, the spindle and the wheel (eqs. 42, 56, 60), the rack's end (eq. 35), the wheel stroke of
a state, the length closure every two-force link writes, and the body-axis levers the parts
turn (a rocker, the anti-roll bar's lever).  The mechanisms themselves — their states, their
closures and their closed forms — are in :mod:`dwbopt.model.mechanisms`.

Loop closures are written as (|d|² − ℓ²)/(2ℓ), which is in millimetres and equals |d| − ℓ to
first order.  The wheel stroke is s = Z_W − Z_W0 (bump positive), or Z_R − Z_R0 at the contact
point when the layout asks for it.

One expression serves both sides: the side sign σ (+1 left, −1 right) enters only where a
definition refers to "outboard" (the spindle's direction, an arm's sense of rotation);
everything else is geometry in the body frame.
"""

from __future__ import annotations

import casadi as ca

from .geometry import circle_about_axis, circle_sphere_angle, design_branch
from .parameters import CORNER

Expr = ca.SX | ca.MX

#: Why a state's part fails when its loop cannot close: the rocker's (the pushrod to the
#: rocker) and the anti-roll bar's (the drop link to the bar's lever).
PART_FAILURES = {
    "rocker": "the pushrod cannot reach the rocker (rocker loop |rod_outboard − rod_inboard| = "
              "rod length)",
    "anti_roll_bar": "the drop link cannot reach the anti-roll bar lever (drop-link loop "
                     "|droplink_end − arb_lever| = drop-link length)",
}


def hardpoint(p: Expr, name: str) -> Expr:
    """The design-position coordinates of a named hardpoint from the parameter vector."""
    return CORNER.get(p, name)


def arm_axis(p: Expr, arm: str) -> Expr:
    """An arm's (``lower`` or ``upper``) pivot axis, front pivot to rear pivot."""
    return hardpoint(p, f"{arm}_rear_pivot") - hardpoint(p, f"{arm}_front_pivot")


def spindle_length(p: Expr) -> Expr:
    """SW = |W − W'|."""
    return CORNER.get(p, "spindle_length")


def static_toe(p: Expr) -> Expr:
    """δ0 (rad)."""
    return CORNER.get(p, "static_toe")


def static_camber(p: Expr) -> Expr:
    """γ0 (rad)."""
    return CORNER.get(p, "static_camber")


def tire_radius(p: Expr) -> Expr:
    """R_T, the loaded (effective) radius."""
    return CORNER.get(p, "tire_radius")


def side(p: Expr) -> Expr:
    """σ: +1 for a left corner, −1 for a right one."""
    return CORNER.get(p, "side")


def setting(p: Expr, name: str) -> Expr:
    """A setting or vehicle datum (:data:`dwbopt.model.parameters.SETTINGS`)."""
    return CORNER.get(p, name)


def spindle_direction(toe: Expr, camber: Expr, sign: Expr = 1) -> Expr:
    """Unit spindle vector, outboard: s = (σ cos γ cos δ, −cos γ sin δ, −sin γ) (eqs. 42, 56)."""
    return ca.vertcat(sign * ca.cos(camber) * ca.cos(toe), -ca.cos(camber) * ca.sin(toe),
                      -ca.sin(camber))


def contact_offset(spindle: Expr, radius: Expr) -> Expr:
    """R − W: R_T along the wheel plane's steepest descent, −R_T·(e_z − s_z s)/|e_z − s_z s|.

    For s of :func:`spindle_direction` this is R_T·(−σ sin γ cos δ, sin γ sin δ, −cos γ)
    (eq. 60, with the printed typo fixed), on either side."""
    down = ca.vertcat(0, 0, 1) - spindle[2] * spindle
    return -radius * down / ca.norm_2(down)


def design_spindle(p: Expr) -> Expr:
    return spindle_direction(static_toe(p), static_camber(p), side(p))


def design_wheel_centre(p: Expr) -> Expr:
    """W0 = W'0 + SW·s(δ0, γ0) (eq. 42)."""
    return hardpoint(p, "spindle_point") + spindle_length(p) * design_spindle(p)


def design_contact_point(p: Expr) -> Expr:
    return design_wheel_centre(p) + contact_offset(design_spindle(p), tire_radius(p))


def rack_point(p: Expr, rack: Expr) -> Expr:
    """S_B = S_B0 + x_rs·a_rs, a_rs the unit rack axis ([1, 0, 0] in eq. 35)."""
    return hardpoint(p, "tie_rod_inner") + rack * CORNER.get(p, "rack_axis")


def rod_length(p: Expr) -> Expr:
    """The pushrod's length |rod_outboard − rod_inboard| at design."""
    return ca.norm_2(hardpoint(p, "rod_outboard") - hardpoint(p, "rod_inboard"))


def droplink_length(p: Expr) -> Expr:
    """The drop link's length |droplink_end − arb_lever| at design."""
    return ca.norm_2(hardpoint(p, "droplink_end") - hardpoint(p, "arb_lever"))


def rocker_circle(p: Expr, point: str):
    return circle_about_axis(hardpoint(p, point), hardpoint(p, "rocker_axis_a"),
                             hardpoint(p, "rocker_axis_b"))


def lever_circle(p: Expr):
    return circle_about_axis(hardpoint(p, "arb_lever"), hardpoint(p, "arb_axis_a"),
                             hardpoint(p, "arb_axis_b"))


def lever_turn(p: Expr, circle, end: Expr, design_end: Expr, length: Expr):
    """A lever's angle on a body axis (closed form, design branch) that keeps the link from
    ``end`` at ``length``; and the loop's cosine argument."""
    branch = design_branch(*circle, design_end, length)
    return circle_sphere_angle(*circle, end, length, branch)


def length_residual(d: Expr, length: Expr) -> Expr:
    """A link of ``length`` whose ends are ``d`` apart: (|d|² − ℓ²)/(2ℓ), in mm."""
    return (ca.dot(d, d) - length**2) / (2 * length)


def stroke_of(p: Expr, state) -> Expr:
    """s = Z_W − Z_W0, or Z_R − Z_R0 with the contact-point stroke reference."""
    at_contact = setting(p, "stroke_at_contact")
    return ((1 - at_contact) * (state.wheel_centre[2] - design_wheel_centre(p)[2])
            + at_contact * (state.contact_point[2] - design_contact_point(p)[2]))
