"""Every kinematic characteristic of one corner state (paper, ch. 3.5-3.6), in CasADi.

A characteristic is an expression in the hardpoint parameters ``p``, the state angles
``q = [θ_L, θ_U, θ_P]`` and the rack stroke.  Those that are derivatives along the wheel
stroke (camber gain, bump steer, kinematic roll centre, lever ratio) are exact: the state's
tangent dq/dθ_L comes from implicit differentiation of the loop closures g(p, q, x_rs) = 0,

    ∂g/∂θ_L + ∂g/∂(θ_U, θ_P) · d(θ_U, θ_P)/dθ_L = 0,

so the same expressions serve the closed-form analysis (where ``q`` is solved) and the design
NLP (where ``q`` are decision variables bound by the closures).  d/ds = (d/dθ_L)/(dZ_W/dθ_L).

Units: angles in degrees, lengths in mm, gains in deg/mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from . import kinematics as km

DEG = 180.0 / ca.pi


@dataclass(frozen=True)
class Quantity:
    name: str
    unit: str
    description: str

    @property
    def column(self) -> str:
        suffix = {"deg": "_deg", "mm": "_mm", "deg/mm": "_deg_per_mm", "-": ""}[self.unit]
        return self.name + suffix


#: The characteristics, in CSV column order.  ``name`` is the problem files' ``quantity``.
QUANTITIES: tuple[Quantity, ...] = (
    Quantity("toe", "deg", "toe δ, toe-in positive (SAE ground-plane angle of the spindle)"),
    Quantity("toe_change", "deg", "toe − static toe (bump steer at rack 0)"),
    Quantity("steer_angle", "deg", "tyre actual steer angle δ − δ0 (ch. 4.2)"),
    Quantity("camber", "deg", "camber γ to the body, negative = top inward (eq. 56)"),
    Quantity("ground_camber", "deg", "camber to ground under body roll φ = atan(s/(t/2)): γ + φ"),
    Quantity("caster", "deg", "caster ξ = atan((Y_BU − Y_BL)/(Z_BU − Z_BL)) (eq. 61)"),
    Quantity("kpi", "deg", "kingpin inclination η = atan((X_BL − X_BU)/(Z_BU − Z_BL)) (eq. 62)"),
    Quantity("caster_trail", "mm", "caster trail t_c in the ground plane Z = Z_R (eq. 63)"),
    Quantity("scrub_radius", "mm", "scrub radius r_sc in the ground plane Z = Z_R (eq. 64)"),
    Quantity("roll_centre_height", "mm",
             "kinematic roll centre above ground: X_R·(dX_R/ds)/(dZ_R/ds)"),
    Quantity("roll_centre_height_paper", "mm",
             "roll centre of the paper's front-view construction (eqs. 65-1, 65-2)"),
    Quantity("camber_gain", "deg/mm", "dγ/ds"),
    Quantity("bump_steer", "deg/mm", "dδ/ds"),
    Quantity("track", "mm", "track 2·X_R (eq. 66)"),
    Quantity("half_track", "mm", "X_R, tyre scuff reference (eq. 66)"),
    Quantity("side_view_ic_y", "mm", "side-view instant centre Y (ch. 3.5.5)"),
    Quantity("side_view_ic_z", "mm", "side-view instant centre Z (ch. 3.5.5)"),
    Quantity("side_view_swing_arm_angle", "deg",
             "angle of the line contact point → side-view IC above the ground, "
             "positive when the IC is behind and above the contact point (anti-dive)"),
    Quantity("spring_length", "mm", "spring/damper installed length |E_U − E_L| (eq. 70)"),
    Quantity("lever_ratio", "-", "ρ = dZ_W/dL_SB (eq. 71, instantaneous); negative when the "
             "spring shortens in bump"),
    Quantity("contact_point_x", "mm", "contact point R, X"),
    Quantity("contact_point_y", "mm", "contact point R, Y"),
    Quantity("contact_point_z", "mm", "contact point R, Z (the ground plane)"),
)
QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in QUANTITIES)
BY_NAME = {q.name: q for q in QUANTITIES}

#: Moving points reported with each state (CSV columns ``<point>_x_mm`` ...).
STATE_POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "tie_rod_inner",
                "spindle_point", "wheel_centre", "damper_arm")


def _homogeneous_line(point: ca.SX, other: ca.SX) -> ca.SX:
    """Line through two homogeneous 2-D points (their cross product)."""
    return ca.cross(point, other)


def _toe_camber(spindle: ca.SX):
    toe = ca.atan2(-spindle[1], spindle[0])
    camber = ca.atan2(-spindle[2], ca.sqrt(spindle[0] ** 2 + spindle[1] ** 2))
    return toe, camber


def state_tangent(p: ca.SX, q: ca.SX, rack: ca.SX) -> ca.SX:
    """dq/dθ_L on the closure manifold, by implicit differentiation of the loop closures."""
    jac = ca.jacobian(km.loop_closures(p, q, rack), q)
    rest = -ca.solve(jac[:, 1:3], jac[:, 0])
    return ca.vertcat(1, rest)


def characteristic_exprs(p: ca.SX, q: ca.SX, rack: ca.SX) -> dict[str, ca.SX]:
    """All characteristics (see QUANTITIES) plus state points and closures, as expressions."""
    st = km.corner_state(p, q, rack)
    tangent = state_tangent(p, q, rack)

    toe, camber = _toe_camber(st.spindle)
    contact = st.wheel_centre + km.contact_offset(toe, camber, km.tire_radius(p))
    x_r, y_r, z_r = contact[0], contact[1], contact[2]
    b_l, b_u = st.lower_ball_joint, st.upper_ball_joint
    kp = b_u - b_l
    stroke = st.wheel_centre[2] - km.design_wheel_centre(p)[2]
    half_track0 = km.design_contact_point(p)[0]

    out: dict[str, ca.SX] = {}
    out["toe"] = toe * DEG
    out["toe_change"] = (toe - km.static_toe(p)) * DEG
    out["steer_angle"] = out["toe_change"]
    out["camber"] = camber * DEG
    out["ground_camber"] = (camber + ca.atan(stroke / half_track0)) * DEG
    out["caster"] = ca.atan(kp[1] / kp[2]) * DEG
    out["kpi"] = ca.atan(-kp[0] / kp[2]) * DEG
    # Eqs. 63-64: where the kingpin line meets the ground plane Z = Z_R.
    out["caster_trail"] = y_r - b_u[1] - kp[1] * (z_r - b_u[2]) / kp[2]
    out["scrub_radius"] = x_r - b_u[0] - kp[0] * (z_r - b_u[2]) / kp[2]

    spring = ca.norm_2(km.hardpoint(p, "damper_body") - st.damper_arm)
    # d/dθ_L of everything that has a stroke derivative, in one forward sweep along the tangent.
    rates = ca.jtimes(ca.vertcat(st.wheel_centre[2], x_r, z_r, camber, toe, spring), q, tangent)
    dz_w, dx_r, dz_r, dcamber, dtoe, dspring = (rates[i] for i in range(6))
    out["roll_centre_height"] = x_r * dx_r / dz_r

    # Paper's construction in the front view, in homogeneous coordinates so that parallel
    # arm lines give the limit H = −m·X_R (eq. 65-2) without a division by zero.
    foot_l = km.lower_arm_circle(p)[0]
    foot_u = km.upper_arm_circle(p)[0]

    def front(pt: ca.SX) -> ca.SX:
        return ca.vertcat(pt[0], pt[2], 1)

    line_l = _homogeneous_line(front(b_l), front(foot_l))
    line_u = _homogeneous_line(front(b_u), front(foot_u))
    instant = ca.cross(line_l, line_u)
    line_w = _homogeneous_line(front(contact), instant)
    rc = ca.cross(line_w, ca.vertcat(1, 0, 0))
    out["roll_centre_height_paper"] = rc[1] / rc[2] - z_r

    out["camber_gain"] = dcamber * DEG / dz_w
    out["bump_steer"] = dtoe * DEG / dz_w
    out["track"] = 2 * x_r
    out["half_track"] = x_r

    # Side view (ch. 3.5.5): lines through B_L and B_U with the slopes of the arm axes.
    def side(pt: ca.SX, w) -> ca.SX:
        return ca.vertcat(pt[1], pt[2], w)

    axis_l = km.hardpoint(p, "lower_rear_pivot") - km.hardpoint(p, "lower_front_pivot")
    axis_u = km.hardpoint(p, "upper_rear_pivot") - km.hardpoint(p, "upper_front_pivot")
    side_l = _homogeneous_line(side(b_l, 1), side(axis_l, 0))
    side_u = _homogeneous_line(side(b_u, 1), side(axis_u, 0))
    ic = ca.cross(side_l, side_u)
    out["side_view_ic_y"] = ic[0] / ic[2]
    out["side_view_ic_z"] = ic[1] / ic[2]
    out["side_view_swing_arm_angle"] = ca.atan(
        (ic[1] - ic[2] * z_r) / (ic[0] - ic[2] * y_r)) * DEG

    out["spring_length"] = spring
    out["lever_ratio"] = dz_w / dspring
    out["contact_point_x"], out["contact_point_y"], out["contact_point_z"] = x_r, y_r, z_r

    # Not characteristics, but reported with every state.
    out["wheel_stroke"] = stroke
    out["dstroke_dtheta"] = dz_w
    closures = km.loop_closures(p, q, rack)
    out["upper_closure"] = closures[0]
    out["tie_rod_closure"] = closures[1]
    points = {"lower_ball_joint": b_l, "upper_ball_joint": b_u, "tie_rod_outer": st.tie_rod_outer,
              "tie_rod_inner": st.tie_rod_inner, "spindle_point": st.spindle_point,
              "wheel_centre": st.wheel_centre, "damper_arm": st.damper_arm}
    for name in STATE_POINTS:
        for i, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = points[name][i]
    return out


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
