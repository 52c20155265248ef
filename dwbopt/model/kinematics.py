"""The symbolic kinematic model of the corner (paper, ch. 3.2-3.4), written once in CasADi.

State of the corner: ``q = [θ_L, θ_U, θ_P]`` and the rack stroke ``x_rs``; with a rocker
(pushrod or pullrod) the design NLP carries its angle as a fourth state, ``q = [θ_L, θ_U, θ_P,
φ_R]``.

* θ_L: lower arm rotation about the axis C_L→A_L (the paper's θ_L of eq. 12), right-handed
  on a left corner and left-handed on a right one, so that on both sides positive θ_L moves the
  ball joint B_L down (rebound) when the arm's front pivot is ahead of its rear one.
* θ_U: upper arm rotation about C_U→A_U (right-handed), zero at design.
* θ_P: upright rotation about the kingpin B_L→B_U (right-handed), zero at design.  The
  upright is first carried by the smallest rotation that takes the design kingpin direction
  onto the current one, then turned by θ_P about it (same map as eqs. 23-31).

Loop closures (the equations the design NLP imposes at every grid point, two or with a rocker
three):

* upper: |B_U − B_L|² = L²    (kingpin length L, eq. 18-20)
* tie rod: |K − S_B|² = l_T²  (tie-rod length l_T, eqs. 32-34)
* rod (with the rocker's state φ_R): |rod_outboard − rod_inboard(φ_R)|² = l_R²

all written as (|d|² − ℓ²)/(2ℓ), which is in millimetres and equals |d| − ℓ to first order.
The rack moves S_B along the rack axis (X in eq. 35).  The wheel stroke is s = Z_W − Z_W0
(bump positive), or Z_R − Z_R0 at the contact point when the layout asks for it.

One expression serves both sides: the side sign σ (+1 left, −1 right) enters only where a
definition refers to "outboard" (the spindle's direction, the lower arm's sense of rotation);
everything else is geometry in the body frame.

For analysis the closures are solved in closed form (circle-sphere intersections) on the
branch continuous with the design position; the paper's Newton-Raphson (eqs. 21, 34) is kept
only as a benchmark baseline.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca

from .geometry import (
    aligning_rotation,
    axis_rotation,
    circle_about_axis,
    circle_sphere_angle,
    design_branch,
    point_on_circle,
    unit,
)
from .parameters import CORNER

Expr = ca.SX | ca.MX

#: The state's size with the rocker's angle φ_R in it, and without.
ROCKER_STATES, ARM_STATES = 4, 3


def state_size(rocker: bool) -> int:
    """How many state angles the design NLP carries per corner state (φ_R with a rocker)."""
    return ROCKER_STATES if rocker else ARM_STATES


def hardpoint(p: Expr, name: str) -> Expr:
    """The design-position coordinates of a named hardpoint from the parameter vector."""
    return CORNER.get(p, name)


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


def kingpin_length(p: Expr) -> Expr:
    """L = |B_U0 − B_L0|."""
    return ca.norm_2(hardpoint(p, "upper_ball_joint") - hardpoint(p, "lower_ball_joint"))


def tie_rod_length(p: Expr) -> Expr:
    """l_T = |K0 − S_B0| (eq. 32)."""
    return ca.norm_2(hardpoint(p, "tie_rod_outer") - hardpoint(p, "tie_rod_inner"))


def lower_arm_circle(p: Expr, point: str = "lower_ball_joint"):
    return circle_about_axis(hardpoint(p, point), hardpoint(p, "lower_front_pivot"),
                             hardpoint(p, "lower_rear_pivot"))


def upper_arm_circle(p: Expr, point: str = "upper_ball_joint"):
    return circle_about_axis(hardpoint(p, point), hardpoint(p, "upper_front_pivot"),
                             hardpoint(p, "upper_rear_pivot"))


def rack_point(p: Expr, rack: Expr) -> Expr:
    """S_B = S_B0 + x_rs·a_rs, a_rs the unit rack axis ([1, 0, 0] in eq. 35)."""
    return hardpoint(p, "tie_rod_inner") + rack * CORNER.get(p, "rack_axis")


def upright_rotation(p: Expr, lower_ball_joint: Expr, upper_ball_joint: Expr,
                     theta_p: Expr) -> Expr:
    """Rotation of the upright from design: align the kingpin, then turn θ_P about it."""
    k0 = unit(hardpoint(p, "upper_ball_joint") - hardpoint(p, "lower_ball_joint"))
    k = unit(upper_ball_joint - lower_ball_joint)
    return axis_rotation(k, theta_p) @ aligning_rotation(k0, k)


def upright_point(p: Expr, rotation: Expr, lower_ball_joint: Expr, design_point: Expr) -> Expr:
    """A point fixed in the upright, carried from design by the upright's rigid motion."""
    return lower_ball_joint + rotation @ (design_point - hardpoint(p, "lower_ball_joint"))


@dataclass
class CornerState:
    """Every moving point of the corner at one state, as CasADi expressions (mm).

    The arms, the upright and the wheel are built with the state; the actuation's points, the
    rocker's and the anti-roll bar lever's angles (rad, from design) and their loops' cosine
    arguments (magnitude above 1: that loop cannot close) only when asked for, so that the
    loop closures and the quantities that do not need them cost nothing more."""

    p: Expr
    lower_ball_joint: Expr
    upper_ball_joint: Expr
    tie_rod_outer: Expr
    tie_rod_inner: Expr
    spindle_point: Expr
    wheel_centre: Expr
    spindle: Expr
    contact_point: Expr
    theta_l: Expr          # σ·θ_L, the lower arm's turn
    theta_u: Expr
    rotation: Expr         # the upright's, from design
    rocker_state: Expr | None = None   # φ_R when the state carries it (else the closed form)

    def on_member(self, name: str, prefix: str, rocker: Expr | None = None) -> Expr:
        """Where ``name`` is when it rides on the member that the ``prefix_on_*`` flags name
        (none set: the lower arm; ``rocker``: the rocker's angle, where it may ride on it)."""
        p = self.p
        upper, upright = setting(p, f"{prefix}_on_upper_arm"), setting(p, f"{prefix}_on_upright")
        on_rocker = setting(p, f"{prefix}_on_rocker") if rocker is not None else 0
        out = ((1 - upper - upright - on_rocker)
               * point_on_circle(*lower_arm_circle(p, name), self.theta_l)
               + upper * point_on_circle(*upper_arm_circle(p, name), self.theta_u)
               + upright * upright_point(p, self.rotation, self.lower_ball_joint,
                                         hardpoint(p, name)))
        if rocker is not None:
            out += on_rocker * point_on_circle(*rocker_circle(p, name), rocker)
        return out

    @cached_property
    def rod_outboard(self) -> Expr:
        return self.on_member("rod_outboard", "rod")

    @cached_property
    def _rocker(self) -> tuple[Expr, Expr]:
        """The rocker's angle: the state's φ_R (its closure is :func:`loop_closures`' rod row,
        so its reach is not asked), or turned until the rod from its member keeps its length
        (closed form)."""
        if self.rocker_state is not None:
            return self.rocker_state, 0 * self.rocker_state
        return _lever_angle(self.p, rocker_circle(self.p, "rod_inboard"), self.rod_outboard,
                            hardpoint(self.p, "rod_outboard"), rod_length(self.p))

    @property
    def rocker_angle(self) -> Expr:
        return self._rocker[0]

    @property
    def rocker_reach(self) -> Expr:
        return self._rocker[1]

    @cached_property
    def rod_inboard(self) -> Expr:
        return point_on_circle(*rocker_circle(self.p, "rod_inboard"), self.rocker_angle)

    @cached_property
    def damper_arm(self) -> Expr:
        """The damper's moving end (eqs. 68-69 on the lower arm; or its member)."""
        return self.on_member("damper_arm", "damper", self.rocker_angle)

    @cached_property
    def spring_arm(self) -> Expr:
        return self.on_member("spring_arm", "damper", self.rocker_angle)

    @cached_property
    def droplink_end(self) -> Expr:
        return self.on_member("droplink_end", "droplink", self.rocker_angle)

    @cached_property
    def _lever(self) -> tuple[Expr, Expr]:
        """The bar's lever turned until the drop link keeps its length (closed form)."""
        return _lever_angle(self.p, lever_circle(self.p), self.droplink_end,
                            hardpoint(self.p, "droplink_end"), droplink_length(self.p))

    @property
    def lever_angle(self) -> Expr:
        return self._lever[0]

    @property
    def droplink_reach(self) -> Expr:
        return self._lever[1]

    @cached_property
    def arb_lever(self) -> Expr:
        return point_on_circle(*lever_circle(self.p), self.lever_angle)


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


def _lever_angle(p: Expr, circle, end: Expr, design_end: Expr, length: Expr):
    """A lever's angle on a body axis (closed form, design branch) that keeps the link from
    ``end`` at ``length``; and the loop's cosine argument."""
    branch = design_branch(*circle, design_end, length)
    return circle_sphere_angle(*circle, end, length, branch)


def corner_state(p: Expr, q: Expr, rack: Expr) -> CornerState:
    """Positions of the moving points for state angles ``q = [θ_L, θ_U, θ_P(, φ_R)]`` and rack
    ``rack``.

    Lower arm: B_L, E_L rotate by θ_L about C_L–A_L (eqs. 12-15, 68-69).
    Upper arm: B_U rotates by θ_U about C_U–A_U (eqs. 16-22).
    Upright: K, W', W carried by the upright rotation (eqs. 30-31, 39-43).
    Rocker: turned by the state's φ_R about its body axis, or without it until the rod from
    its member keeps its length (circle-sphere, closed form); the damper (and a separate
    spring) ride on their member.
    Anti-roll bar lever: turned about the bar's axis until the drop link keeps its length.
    """
    theta_l, theta_u, theta_p = side(p) * q[0], q[1], q[2]
    b_l = point_on_circle(*lower_arm_circle(p), theta_l)
    b_u = point_on_circle(*upper_arm_circle(p), theta_u)
    rot = upright_rotation(p, b_l, b_u, theta_p)
    k = upright_point(p, rot, b_l, hardpoint(p, "tie_rod_outer"))
    wp = upright_point(p, rot, b_l, hardpoint(p, "spindle_point"))
    w = upright_point(p, rot, b_l, design_wheel_centre(p))
    spindle = rot @ design_spindle(p)
    return CornerState(p, b_l, b_u, k, rack_point(p, rack), wp, w, spindle,
                       w + contact_offset(spindle, tire_radius(p)), theta_l, theta_u, rot,
                       q[3] if q.shape[0] == ROCKER_STATES else None)


def _closure(d: Expr, length: Expr) -> Expr:
    return (ca.dot(d, d) - length**2) / (2 * length)


def loop_closures(p: Expr, q: Expr, rack: Expr) -> Expr:
    """[upper, tie rod(, rod)] closure residuals in mm: (|d|² − ℓ²)/(2ℓ); the rod's when the
    state carries the rocker's angle."""
    st = corner_state(p, q, rack)
    rows = [_closure(st.upper_ball_joint - st.lower_ball_joint, kingpin_length(p)),
            _closure(st.tie_rod_outer - st.tie_rod_inner, tie_rod_length(p))]
    if st.rocker_state is not None:
        rows.append(_closure(st.rod_outboard - st.rod_inboard, rod_length(p)))
    return ca.vertcat(*rows)


def stroke_of(p: Expr, state: CornerState) -> Expr:
    """s = Z_W − Z_W0, or Z_R − Z_R0 with the contact-point stroke reference."""
    at_contact = setting(p, "stroke_at_contact")
    return ((1 - at_contact) * (state.wheel_centre[2] - design_wheel_centre(p)[2])
            + at_contact * (state.contact_point[2] - design_contact_point(p)[2]))


def wheel_stroke(p: Expr, q: Expr, rack: Expr) -> Expr:
    """The wheel stroke s of the state (:func:`stroke_of`)."""
    return stroke_of(p, corner_state(p, q, rack))


def closed_form_angles(p: Expr, theta_l: Expr, rack: Expr):
    """θ_U and θ_P for a given θ_L and rack, in closed form, on the design branch.

    Returns ``(q, reach)``: ``q = [θ_L, θ_U, θ_P]`` and the two cosine arguments; a
    magnitude above 1 means that loop (upper arm, tie rod) cannot close at this state.
    """
    b_l = point_on_circle(*lower_arm_circle(p), side(p) * theta_l)
    b_l0 = hardpoint(p, "lower_ball_joint")
    big_l = kingpin_length(p)
    up_circle = upper_arm_circle(p)
    sigma_u = design_branch(*up_circle, b_l0, big_l)
    theta_u, reach_u = circle_sphere_angle(*up_circle, b_l, big_l, sigma_u)
    b_u = point_on_circle(*up_circle, theta_u)

    # K circles the current kingpin; θ_P = 0 is K carried by the aligning rotation alone.
    k0 = hardpoint(p, "tie_rod_outer")
    k_dir = unit(b_u - b_l)
    k_carried = upright_point(p, upright_rotation(p, b_l, b_u, 0), b_l, k0)
    tie_circle = circle_about_axis(k_carried, b_l, b_l + k_dir)
    design_tie_circle = circle_about_axis(k0, b_l0, hardpoint(p, "upper_ball_joint"))
    l_t = tie_rod_length(p)
    sigma_p = design_branch(*design_tie_circle, hardpoint(p, "tie_rod_inner"), l_t)
    theta_p, reach_p = circle_sphere_angle(*tie_circle, rack_point(p, rack), l_t, sigma_p)
    return ca.vertcat(theta_l, theta_u, theta_p), ca.vertcat(reach_u, reach_p)


def symbols(n_states: int = ARM_STATES):
    """Fresh SX symbols (p, q, rack) for building model functions."""
    return ca.SX.sym("p", CORNER.size), ca.SX.sym("q", n_states), ca.SX.sym("rack")
