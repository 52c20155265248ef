"""Every kinematic characteristic of one corner state (paper, ch. 3.5-3.6), in CasADi.

A characteristic is an expression in the hardpoint parameters ``p``, the state angles
``q = [θ_L, θ_U, θ_P]`` and the rack stroke.  Those that are derivatives along the wheel
stroke (camber gain, bump steer, kinematic roll centre, lever ratio) are exact: the state's
tangent dq/dθ_L comes from implicit differentiation of the loop closures g(p, q, x_rs) = 0,

    ∂g/∂θ_L + ∂g/∂(θ_U, θ_P) · d(θ_U, θ_P)/dθ_L = 0,

so the same expressions serve the closed-form analysis (where ``q`` is solved) and the design
NLP (where ``q`` are decision variables bound by the closures).  d/ds = (d/dθ_L)/(dZ_W/dθ_L).

The expressions shared by several quantities live in one :class:`StateContext`; each group
function (named in the catalogue's ``group``) computes a few quantities from it.

Units: angles in degrees, lengths in mm, gains in deg/mm.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca

from ..model import kinematics as km
from .catalogue import QUANTITY_NAMES, STATE_POINTS

DEG = 180.0 / ca.pi


def _homogeneous_line(point: ca.SX, other: ca.SX) -> ca.SX:
    """Line through two homogeneous 2-D points (their cross product)."""
    return ca.cross(point, other)


def wheel_angles(spindle: ca.SX) -> tuple[ca.SX, ca.SX]:
    """(toe δ, camber γ) from the unit spindle vector s = (cos γ cos δ, −cos γ sin δ, −sin γ)."""
    toe = ca.atan2(-spindle[1], spindle[0])
    camber = ca.atan2(-spindle[2], ca.sqrt(spindle[0] ** 2 + spindle[1] ** 2))
    return toe, camber


def state_tangent(p: ca.SX, q: ca.SX, rack: ca.SX) -> ca.SX:
    """dq/dθ_L on the closure manifold, by implicit differentiation of the loop closures."""
    jac = ca.jacobian(km.loop_closures(p, q, rack), q)
    rest = -ca.solve(jac[:, 1:3], jac[:, 0])
    return ca.vertcat(1, rest)


@dataclass
class StateContext:
    """The expressions of one state that several characteristics share, built once."""

    p: ca.SX
    q: ca.SX
    rack: ca.SX

    @cached_property
    def state(self) -> km.CornerState:
        return km.corner_state(self.p, self.q, self.rack)

    @cached_property
    def angles(self) -> tuple[ca.SX, ca.SX]:
        return wheel_angles(self.state.spindle)

    @cached_property
    def contact(self) -> ca.SX:
        """Contact point R (eq. 60)."""
        toe, camber = self.angles
        return self.state.wheel_centre + km.contact_offset(toe, camber, km.tire_radius(self.p))

    @cached_property
    def kingpin(self) -> ca.SX:
        return self.state.upper_ball_joint - self.state.lower_ball_joint

    @cached_property
    def stroke(self) -> ca.SX:
        return self.state.wheel_centre[2] - km.design_wheel_centre(self.p)[2]

    @cached_property
    def spring(self) -> ca.SX:
        return ca.norm_2(km.hardpoint(self.p, "damper_body") - self.state.damper_arm)

    @cached_property
    def rates(self) -> dict[str, ca.SX]:
        """d/dθ_L of everything that has a stroke derivative, in one forward sweep along the
        tangent: wheel-centre Z, contact X and Z, camber, toe, spring length."""
        toe, camber = self.angles
        keys = ("wheel_centre_z", "contact_x", "contact_z", "camber", "toe", "spring")
        rates = ca.jtimes(ca.vertcat(self.state.wheel_centre[2], self.contact[0], self.contact[2],
                                     camber, toe, self.spring),
                          self.q, state_tangent(self.p, self.q, self.rack))
        return {k: rates[i] for i, k in enumerate(keys)}


def alignment(c: StateContext) -> dict[str, ca.SX]:
    """Toe, steer angle and camber to the body and to the ground (eqs. 56-58)."""
    toe, camber = c.angles
    half_track0 = km.design_contact_point(c.p)[0]
    toe_change = (toe - km.static_toe(c.p)) * DEG
    return {"toe": toe * DEG, "toe_change": toe_change, "steer_angle": toe_change,
            "camber": camber * DEG,
            "ground_camber": (camber + ca.atan(c.stroke / half_track0)) * DEG}


def kingpin(c: StateContext) -> dict[str, ca.SX]:
    """Caster, KPI (eqs. 61-62), caster trail and scrub radius where the kingpin line meets
    the ground plane Z = Z_R (eqs. 63-64)."""
    kp, b_u = c.kingpin, c.state.upper_ball_joint
    x_r, y_r, z_r = c.contact[0], c.contact[1], c.contact[2]
    return {"caster": ca.atan(kp[1] / kp[2]) * DEG, "kpi": ca.atan(-kp[0] / kp[2]) * DEG,
            "caster_trail": y_r - b_u[1] - kp[1] * (z_r - b_u[2]) / kp[2],
            "scrub_radius": x_r - b_u[0] - kp[0] * (z_r - b_u[2]) / kp[2]}


def roll_centre(c: StateContext) -> dict[str, ca.SX]:
    """Kinematic roll centre (normal to the contact point's path) and the paper's front-view
    construction (eqs. 65-1, 65-2), in homogeneous coordinates so that parallel arm lines give
    the limit H = −m·X_R without a division by zero."""
    x_r, z_r = c.contact[0], c.contact[2]

    def front(pt: ca.SX) -> ca.SX:
        return ca.vertcat(pt[0], pt[2], 1)

    line_l = _homogeneous_line(front(c.state.lower_ball_joint), front(km.lower_arm_circle(c.p)[0]))
    line_u = _homogeneous_line(front(c.state.upper_ball_joint), front(km.upper_arm_circle(c.p)[0]))
    instant = ca.cross(line_l, line_u)
    line_w = _homogeneous_line(front(c.contact), instant)
    rc = ca.cross(line_w, ca.vertcat(1, 0, 0))
    return {"roll_centre_height": x_r * c.rates["contact_x"] / c.rates["contact_z"],
            "roll_centre_height_paper": rc[1] / rc[2] - z_r}


def gains(c: StateContext) -> dict[str, ca.SX]:
    """Camber gain dγ/ds and bump steer dδ/ds."""
    dz_w = c.rates["wheel_centre_z"]
    return {"camber_gain": c.rates["camber"] * DEG / dz_w, "bump_steer": c.rates["toe"] * DEG / dz_w}


def contact(c: StateContext) -> dict[str, ca.SX]:
    """Track (eq. 66) and the contact point itself."""
    x_r = c.contact[0]
    return {"track": 2 * x_r, "half_track": x_r, "contact_point_x": x_r,
            "contact_point_y": c.contact[1], "contact_point_z": c.contact[2]}


def side_view(c: StateContext) -> dict[str, ca.SX]:
    """Side-view instant centre (ch. 3.5.5): lines through B_L and B_U with the side-view
    slopes of the arm axes; and the swing-arm angle from the contact point to it."""
    def side(pt: ca.SX, w) -> ca.SX:
        return ca.vertcat(pt[1], pt[2], w)

    axis_l = km.hardpoint(c.p, "lower_rear_pivot") - km.hardpoint(c.p, "lower_front_pivot")
    axis_u = km.hardpoint(c.p, "upper_rear_pivot") - km.hardpoint(c.p, "upper_front_pivot")
    side_l = _homogeneous_line(side(c.state.lower_ball_joint, 1), side(axis_l, 0))
    side_u = _homogeneous_line(side(c.state.upper_ball_joint, 1), side(axis_u, 0))
    ic = ca.cross(side_l, side_u)
    y_r, z_r = c.contact[1], c.contact[2]
    # Parallel lines (flat arms): the centre is at infinity along them, so Y (and Z, unless the
    # lines are horizontal) is ±inf; horizontal lines keep their mean height as Z.  Never NaN.
    parallel = ic[2] == 0
    mean_height = -(side_l[2] / side_l[1] + side_u[2] / side_u[1]) / 2
    ic_z = ca.if_else(parallel * (ic[1] == 0), mean_height, ic[1] / ic[2])
    ic_y = ic[0] / ic[2]
    length = ca.if_else(parallel, ca.inf, ca.sqrt((ic_y - y_r) ** 2 + (ic_z - z_r) ** 2))
    return {"side_view_ic_y": ic_y, "side_view_ic_z": ic_z,
            "side_view_swing_arm_angle": ca.atan((ic[1] - ic[2] * z_r) / (ic[0] - ic[2] * y_r)) * DEG,
            "side_view_swing_arm_length": length}


def spring(c: StateContext) -> dict[str, ca.SX]:
    """Installed length |E_U − E_L| (eq. 70) and lever ratio ρ = dZ_W/dL_SB (eq. 71)."""
    return {"spring_length": c.spring, "lever_ratio": c.rates["wheel_centre_z"] / c.rates["spring"]}


GROUPS = {"alignment": alignment, "kingpin": kingpin, "roll_centre": roll_centre, "gains": gains,
          "contact": contact, "side_view": side_view, "spring": spring}


def state_report(c: StateContext) -> dict[str, ca.SX]:
    """What is reported with every state beside the characteristics: the stroke, dZ_W/dθ_L,
    the closure residuals and the moving points."""
    closures = km.loop_closures(c.p, c.q, c.rack)
    out = {"wheel_stroke": c.stroke, "dstroke_dtheta": c.rates["wheel_centre_z"],
           "upper_closure": closures[0], "tie_rod_closure": closures[1]}
    for name in STATE_POINTS:
        pt = getattr(c.state, name)
        for i, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = pt[i]
    return out


def characteristic_exprs(p: ca.SX, q: ca.SX, rack: ca.SX) -> dict[str, ca.SX]:
    """All characteristics (catalogue order), then the state report, as expressions."""
    ctx = StateContext(p, q, rack)
    values: dict[str, ca.SX] = {}
    for group in GROUPS.values():
        values.update(group(ctx))
    return {name: values[name] for name in QUANTITY_NAMES} | state_report(ctx)


def upright_dimensions(p: ca.SX) -> dict[str, ca.SX]:
    """The upright in the spindle frame of ch. 3.4.3, for the upright designer.

    Origin W', x along the spindle W'→W, z in the plane of W', W and B_U towards B_U,
    y = z × x.  Also l_S = |W'B_U| (eq. 45), φ = ∠(W'W, W'B_U) and ψ = φ − 90°.
    """
    wp = km.hardpoint(p, "spindle_point")
    x_axis = km.spindle_direction(km.static_toe(p), km.static_camber(p))
    to_bu = km.hardpoint(p, "upper_ball_joint") - wp
    z_axis = to_bu - ca.dot(to_bu, x_axis) * x_axis
    z_axis = z_axis / ca.norm_2(z_axis)
    y_axis = ca.cross(z_axis, x_axis)
    frame = ca.horzcat(x_axis, y_axis, z_axis)
    out: dict[str, ca.SX] = {}
    named = {"lower_ball_joint": km.hardpoint(p, "lower_ball_joint"),
             "upper_ball_joint": km.hardpoint(p, "upper_ball_joint"),
             "tie_rod_outer": km.hardpoint(p, "tie_rod_outer"),
             "spindle_point": wp, "wheel_centre": km.design_wheel_centre(p)}
    for name, pt in named.items():
        local = frame.T @ (pt - wp)
        for i, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = local[i]
    l_s = ca.norm_2(to_bu)
    phi = ca.acos(ca.dot(x_axis, to_bu) / l_s)
    out["l_S"] = l_s
    out["phi_deg"] = phi * DEG
    out["psi_deg"] = (phi - ca.pi / 2) * DEG
    out["kingpin_length"] = km.kingpin_length(p)
    out["tie_rod_length"] = km.tie_rod_length(p)
    return out
