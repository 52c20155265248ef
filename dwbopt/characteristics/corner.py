"""Every kinematic characteristic of one corner state (paper, ch. 3.5-3.6), in CasADi.

A characteristic is an expression in the hardpoint parameters ``p``, the mechanism's states
``q`` (:mod:`dwbopt.model.mechanisms`; for the double wishbone ``[θ_L, θ_U, θ_P]``, with the
rocker's φ_R as a fourth in the design NLP of a rocker layout) and the rack stroke.  Those that
are derivatives along the wheel stroke (camber gain, bump steer, kinematic roll centre, lever
ratio) are exact: the state's tangent dq/dθ along the driving coordinate θ (θ_L) comes from
implicit differentiation of the mechanism's closures g(p, q, x_rs) = 0,

    ∂g/∂θ + ∂g/∂q_rest · dq_rest/dθ = 0,

so the same expressions serve the closed-form analysis (where ``q`` is solved) and the design
NLP (where ``q`` are decision variables bound by the closures).  d/ds = (d/dθ)/(dZ_W/dθ).
Where geometry differs between mechanisms (the steering axis, the front- and side-view lines)
the characteristics ask the mechanism's hooks.

The expressions shared by several quantities live in one :class:`StateContext`; each group
function (named in the catalogue's ``group``) computes a few quantities from it.

Units: angles in degrees, lengths in mm, gains in deg/mm.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

import casadi as ca

from ..model import kinematics as km
from ..model.mechanisms import Mechanism
from .catalogue import BY_NAME, QUANTITY_NAMES, STATE_POINTS

DEG = 180.0 / ca.pi


def _homogeneous_line(point: ca.SX, other: ca.SX) -> ca.SX:
    """Line through two homogeneous 2-D points (their cross product)."""
    return ca.cross(point, other)


def wheel_angles(spindle: ca.SX, sign: ca.SX = 1) -> tuple[ca.SX, ca.SX]:
    """(toe δ, camber γ) from the unit spindle vector s = (σ cos γ cos δ, −cos γ sin δ, −sin γ)."""
    toe = ca.atan2(-spindle[1], sign * spindle[0])
    camber = ca.atan2(-spindle[2], ca.sqrt(spindle[0] ** 2 + spindle[1] ** 2))
    return toe, camber


def front_view_camber(spindle: ca.SX, sign: ca.SX = 1) -> ca.SX:
    """Camber of the wheel plane's trace in the front view: tan γ_fv = tan γ / cos δ (Lotus)."""
    return ca.atan2(-spindle[2], sign * spindle[0])


def state_tangent(mechanism: Mechanism, p: ca.SX, q: ca.SX, rack: ca.SX) -> ca.SX:
    """dq/dθ on the closure manifold along the driving coordinate θ, by implicit
    differentiation of the mechanism's closures (those of its parts too)."""
    jac = ca.jacobian(mechanism.residual_vector(p, q, rack), q)
    drive = mechanism.driving_index
    rest = [i for i in range(mechanism.n_states) if i != drive]
    solved = -ca.solve(jac[:, rest], jac[:, drive])
    tangent = [ca.SX(1)] * mechanism.n_states
    for k, i in enumerate(rest):
        tangent[i] = solved[k]
    return ca.vertcat(*tangent)


def rack_tangent(mechanism: Mechanism, p: ca.SX, q: ca.SX, rack: ca.SX) -> ca.SX:
    """dq/dx_rs with the wheel stroke held: implicit differentiation of closures and stroke."""
    state = ca.vertcat(mechanism.residual_vector(p, q, rack),
                       km.stroke_of(p, mechanism.state(p, q, rack)))
    return -ca.solve(ca.jacobian(state, q), ca.jacobian(state, rack))


def _angular_rate(rotation: ca.SX, q: ca.SX, tangent: ca.SX) -> ca.SX:
    """ω with dR/dθ = [ω]× R: the upright's angular velocity per unit θ_L."""
    rate = ca.reshape(ca.jtimes(ca.vec(rotation), q, tangent), 3, 3)
    omega = rate @ rotation.T
    return ca.vertcat(omega[2, 1], omega[0, 2], omega[1, 0])


def _finite_or_infinite(num: ca.SX, den: ca.SX) -> ca.SX:
    """num/den, or ±inf (never NaN) where den = 0: the centre at infinity in that direction."""
    return ca.if_else(den == 0, ca.if_else(num >= 0, ca.inf, -ca.inf), num / ca.if_else(den == 0, 1, den))


@dataclass
class StateContext:
    """The expressions of one state that several characteristics share, built once."""

    mechanism: Mechanism
    p: ca.SX
    q: ca.SX
    rack: ca.SX

    @cached_property
    def sign(self) -> ca.SX:
        return km.side(self.p)

    @cached_property
    def state(self):
        """The moving points (the mechanism's :class:`CornerState`)."""
        return self.mechanism.state(self.p, self.q, self.rack)

    @cached_property
    def angles(self) -> tuple[ca.SX, ca.SX]:
        """(toe, camber) as reported: camber of the wheel plane or of its front-view trace."""
        toe, camber = wheel_angles(self.state.spindle, self.sign)
        front = km.setting(self.p, "camber_front_view")
        return toe, (1 - front) * camber + front * front_view_camber(self.state.spindle, self.sign)

    @cached_property
    def contact(self) -> ca.SX:
        """Contact point R (eq. 60)."""
        return self.state.contact_point

    @cached_property
    def steering_axis(self) -> tuple[ca.SX, ca.SX]:
        """(a point on the steering axis, its direction upwards): the mechanism's hook."""
        return self.mechanism.steering_axis(self.state)

    @cached_property
    def kingpin(self) -> ca.SX:
        return self.steering_axis[1]

    @cached_property
    def stroke(self) -> ca.SX:
        return km.stroke_of(self.p, self.state)

    @cached_property
    def damper(self) -> ca.SX:
        return ca.norm_2(self.state.damper_body - self.state.damper_arm)

    @cached_property
    def spring(self) -> ca.SX:
        """The spring's length: the separate spring's, else the damper's."""
        separate = km.setting(self.p, "separate_spring")
        own = ca.norm_2(km.hardpoint(self.p, "spring_body") - self.state.spring_arm)
        return separate * own + (1 - separate) * self.damper

    @cached_property
    def caster_kpi(self) -> tuple[ca.SX, ca.SX]:
        """Caster ξ and KPI η (eqs. 61-62), KPI positive with the top inboard on either side."""
        kp = self.kingpin
        return ca.atan(kp[1] / kp[2]), ca.atan(-self.sign * kp[0] / kp[2])

    @cached_property
    def tangent(self) -> ca.SX:
        return state_tangent(self.mechanism, self.p, self.q, self.rack)

    @cached_property
    def rates(self) -> dict[str, ca.SX]:
        """d/dθ_L of everything that has a stroke derivative, in one forward sweep along the
        tangent."""
        toe, camber = self.angles
        caster, kpi = self.caster_kpi
        w, r = self.state.wheel_centre, self.contact
        named = {"stroke": self.stroke, "wheel_centre_y": w[1], "wheel_centre_z": w[2],
                 "contact_x": r[0], "contact_y": r[1], "contact_z": r[2], "camber": camber,
                 "toe": toe, "caster": caster, "kpi": kpi}
        rates = ca.jtimes(ca.vertcat(*named.values()), self.q, self.tangent)
        return {k: rates[i] for i, k in enumerate(named)}

    @cached_property
    def drive_rates(self) -> dict[str, ca.SX]:
        """d/dθ_L of the damper's and the spring's lengths and the bar lever's angle: apart,
        so that the other quantities do not build the rocker and the bar."""
        named = {"spring": self.spring, "damper": self.damper, "lever_angle": self.state.lever_angle}
        rates = ca.jtimes(ca.vertcat(*named.values()), self.q, self.tangent)
        return {k: rates[i] for i, k in enumerate(named)}

    @cached_property
    def roll(self) -> tuple[ca.SX, ca.SX]:
        """(ψ, dψ/dθ_L): the body roll towards this wheel that puts the contact point on the
        ground line through the design ground point on the centre plane, and its rate."""
        x_r, z_r = self.contact[0], self.contact[2]
        lateral = self.sign * x_r
        rise = z_r - km.design_contact_point(self.p)[2]
        rt = self.rates
        rate = (rt["contact_z"] * lateral - rise * self.sign * rt["contact_x"]) / (lateral**2 + rise**2)
        return ca.atan(rise / lateral), rate

    @cached_property
    def motion(self) -> tuple[ca.SX, ca.SX]:
        """The upright's instantaneous motion along the stroke: (ω, velocity of the wheel
        centre), per unit θ_L."""
        st = self.state
        omega = _angular_rate(st.rotation, self.q, self.tangent)
        return omega, ca.jtimes(st.wheel_centre, self.q, self.tangent)


def alignment(c: StateContext) -> dict[str, ca.SX]:
    """Toe, steer angle and camber to the body and to the ground (eqs. 56-58)."""
    toe, camber = c.angles
    half_track0 = c.sign * km.design_contact_point(c.p)[0]
    toe_change = (toe - km.static_toe(c.p)) * DEG
    return {"toe": toe * DEG, "toe_change": toe_change, "steer_angle": toe_change,
            "heading_angle": -c.sign * toe_change,
            "camber": camber * DEG,
            "ground_camber": (camber + ca.atan(c.stroke / half_track0)) * DEG}


def steering(c: StateContext) -> dict[str, ca.SX]:
    """The heading's rate per mm of rack, wheel stroke held (by implicit differentiation)."""
    toe, _ = wheel_angles(c.state.spindle, c.sign)
    rate = ca.jtimes(toe, c.q, rack_tangent(c.mechanism, c.p, c.q, c.rack)) + ca.jacobian(toe, c.rack)
    return {"heading_rate": -c.sign * rate * DEG}


def kingpin(c: StateContext) -> dict[str, ca.SX]:
    """Caster, KPI (eqs. 61-62), caster trail and scrub radius where the steering axis (the
    kingpin line) meets the ground plane Z = Z_R (eqs. 63-64); the kingpin offset at
    wheel-centre height and the trail normal to the kingpin in the side view (Lotus' mechanical
    trail).  ``b_u`` is the axis' point from the mechanism (the double wishbone's B_U)."""
    (b_u, kp), w = c.steering_axis, c.state.wheel_centre
    x_r, y_r, z_r = c.contact[0], c.contact[1], c.contact[2]
    caster, kpi = c.caster_kpi
    trail = y_r - b_u[1] - kp[1] * (z_r - b_u[2]) / kp[2]
    dz = c.rates["stroke"]
    return {"caster": caster * DEG, "kpi": kpi * DEG, "caster_trail": trail,
            "scrub_radius": c.sign * (x_r - b_u[0] - kp[0] * (z_r - b_u[2]) / kp[2]),
            "kingpin_offset_at_wheel_centre":
                c.sign * (w[0] - b_u[0] - kp[0] * (w[2] - b_u[2]) / kp[2]),
            "mechanical_trail_normal": trail * ca.cos(caster),
            "caster_gain": c.rates["caster"] * DEG / dz, "kpi_gain": c.rates["kpi"] * DEG / dz}


def roll_centre(c: StateContext) -> dict[str, ca.SX]:
    """Kinematic roll centre (normal to the contact point's path) and the paper's front-view
    construction (eqs. 65-1, 65-2), in homogeneous coordinates so that parallel arm lines give
    the limit H = −m·X_R without a division by zero."""
    x_r, z_r = c.contact[0], c.contact[2]

    def front(pt: ca.SX) -> ca.SX:
        return ca.vertcat(pt[0], pt[2], 1)

    (lower_a, lower_b), (upper_a, upper_b) = c.mechanism.front_view_lines(c.state)
    line_l = _homogeneous_line(front(lower_a), front(lower_b))
    line_u = _homogeneous_line(front(upper_a), front(upper_b))
    instant = ca.cross(line_l, line_u)
    line_w = _homogeneous_line(front(c.contact), instant)
    rc = ca.cross(line_w, ca.vertcat(1, 0, 0))
    return {"roll_centre_height": x_r * c.rates["contact_x"] / c.rates["contact_z"],
            "roll_centre_height_arm_lines": rc[1] / rc[2] - z_r}


def gains(c: StateContext) -> dict[str, ca.SX]:
    """Camber gain dγ/ds and bump steer dδ/ds."""
    dz = c.rates["stroke"]
    return {"camber_gain": c.rates["camber"] * DEG / dz, "bump_steer": c.rates["toe"] * DEG / dz}


def contact(c: StateContext) -> dict[str, ca.SX]:
    """Track (eq. 66), its change, and the contact point itself (body frame)."""
    x_r = c.contact[0]
    half = c.sign * x_r
    return {"track": 2 * half, "half_track": half,
            "half_track_change": half - c.sign * km.design_contact_point(c.p)[0],
            "contact_point_x": x_r, "contact_point_y": c.contact[1], "contact_point_z": c.contact[2]}


def side_view(c: StateContext) -> dict[str, ca.SX]:
    """Side-view instant centre (ch. 3.5.5): the mechanism's side-view lines (the double
    wishbone's through B_L and B_U with the side-view slopes of the arm axes); and the
    swing-arm angle from the contact point to it."""
    def side(pt: ca.SX, w) -> ca.SX:
        return ca.vertcat(pt[1], pt[2], w)

    (point_l, axis_l), (point_u, axis_u) = c.mechanism.side_view_lines(c.state)
    side_l = _homogeneous_line(side(point_l, 1), side(axis_l, 0))
    side_u = _homogeneous_line(side(point_u, 1), side(axis_u, 0))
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


def instant_centres(c: StateContext) -> dict[str, ca.SX]:
    """Front- and side-view instant centres of the upright's instantaneous motion.

    The upright's velocity field v(x) = v_W + ω × (x − W) projected on the front view (the
    plane Y = Y_R through the contact point) is a plane rotation at rate ω_Y about one point,
    and on the side view (X = X_R) one at rate ω_X; where that rate is zero the motion is a
    pure translation in the view and the centre is at infinity (±inf, never NaN)."""
    omega, v_w = c.motion
    w, r = c.state.wheel_centre, c.contact
    dy, dx = r[1] - w[1], r[0] - w[0]
    # Front view: v_X = v_WX + ω_Y (z − W_Z) − ω_Z dy = 0, v_Z = v_WZ + ω_X dy − ω_Y (x − W_X) = 0.
    fx_num, fz_num, fw = v_w[2] + omega[0] * dy, -(v_w[0] - omega[2] * dy), omega[1]
    # Side view: v_Y = v_WY + ω_Z dx − ω_X (z − W_Z) = 0, v_Z = v_WZ − ω_Y dx + ω_X (y − W_Y) = 0.
    sy_num, sz_num, sw = -(v_w[2] - omega[1] * dx), v_w[1] + omega[2] * dx, omega[0]
    fv_x = w[0] + _finite_or_infinite(fx_num, fw)
    fv_z = w[2] + _finite_or_infinite(fz_num, fw)
    sv_y = w[1] + _finite_or_infinite(sy_num, sw)
    sv_z = w[2] + _finite_or_infinite(sz_num, sw)

    def length(a_num: ca.SX, b_num: ca.SX, den: ca.SX, a_off: ca.SX, b_off: ca.SX) -> ca.SX:
        # |centre − R| = |(num − den·offset)| / |den|, inf for a translation.
        return ca.if_else(den == 0, ca.inf, ca.sqrt((a_num - den * a_off) ** 2
                                                    + (b_num - den * b_off) ** 2)
                          / ca.fabs(ca.if_else(den == 0, 1, den)))

    # The centre plane X = 0 on the line contact point → front-view centre (homogeneous, so a
    # translation in the view gives the line along the translation's normal).
    rc = r[2] + (0 - r[0]) * (fz_num - fw * (r[2] - w[2])) / (fx_num - fw * (r[0] - w[0]))
    return {"front_view_ic_x": fv_x, "front_view_ic_z": fv_z,
            "roll_centre_height_ic": rc - r[2],
            "front_view_swing_arm_length": length(fx_num, fz_num, fw, r[0] - w[0], r[2] - w[2]),
            "side_view_motion_ic_y": sv_y, "side_view_motion_ic_z": sv_z,
            "side_view_motion_swing_arm_length": length(sy_num, sz_num, sw, r[1] - w[1], r[2] - w[2])}


def anti_features(c: StateContext) -> dict[str, ca.SX]:
    """Anti-dive, anti-lift and anti-squat (%) from the side-view path slope tan θ of the
    contact point (outboard brakes, or braking on a rear axle) or of the wheel centre (inboard
    brakes, driving): 100·f·(WB/h)·tan θ; NaN where the layout's vehicle data lack a key or
    the feature does not apply to its axle (anti-dive on a rear axle, anti-squat on a front).

    The contact point's path is that of the upright's material point at the contact patch
    (v_W + ω × (R − W)): an outboard brake locks the wheel to the upright, so its reaction
    moves with the upright, caster change included (as Lotus SHARK computes it).  h is the
    centre of gravity's height above the ground at this state: ``cg_height`` less the contact
    point's rise towards the body (the body sinks by it in bump)."""
    wb, h = km.setting(c.p, "wheelbase"), km.setting(c.p, "cg_height")
    f_b, f_d = km.setting(c.p, "front_brake_fraction"), km.setting(c.p, "front_drive_fraction")
    inboard, rear = km.setting(c.p, "brakes_inboard"), km.setting(c.p, "rear_axle")
    rt = c.rates
    omega, v_w = c.motion
    v_r = v_w + ca.cross(omega, c.contact - c.state.wheel_centre)
    contact_slope = v_r[1] / v_r[2]
    centre_slope = rt["wheel_centre_y"] / rt["wheel_centre_z"]
    lever = 100 * wb / (h - (c.contact[2] - km.design_contact_point(c.p)[2]))
    brake_slope = (1 - inboard) * contact_slope + inboard * centre_slope
    nan = ca.SX(float("nan"))
    return {"anti_dive": ca.if_else(rear == 0, -lever * f_b * brake_slope, nan),
            "anti_lift": ca.if_else(rear == 0, -lever * f_d * centre_slope,
                                    lever * (1 - f_b) * contact_slope),
            "anti_squat": ca.if_else(rear == 0, nan, lever * (1 - f_d) * centre_slope)}


def roll(c: StateContext) -> dict[str, ca.SX]:
    """The body roll ψ towards this wheel that puts this state's contact point on the ground
    line (through the design ground point on the centre plane, tilted by ψ), and the rates per
    degree of that roll of the ground camber γ + ψ and of the toe, holding the contact point on
    the line: what this wheel does as the outer wheel of a mirror-symmetric axle in a turn."""
    psi, dpsi = c.roll
    rt = c.rates
    _, camber = c.angles
    return {"roll_angle": psi * DEG, "roll_ground_camber": (camber + psi) * DEG,
            "roll_camber": 1 + rt["camber"] / dpsi, "roll_steer": rt["toe"] / dpsi}


def spring(c: StateContext) -> dict[str, ca.SX]:
    """Installed length |E_U − E_L| (eq. 70) and lever ratio ρ = dZ_W/dL_SB (eq. 71)."""
    return {"spring_length": c.spring,
            "lever_ratio": c.rates["wheel_centre_z"] / c.drive_rates["damper"]}


def actuation(c: StateContext) -> dict[str, ca.SX]:
    """The damper's length and motion ratio with its progression (the motion ratio's own stroke
    derivative, by differentiating it along the state's tangent again), the spring's motion
    ratio and wheel rate, the rocker's angle and the rod travel it takes up, and the anti-roll
    bar lever's angle and its twist per mm of this wheel's travel."""
    rt, drive = c.rates, c.drive_rates
    motion_ratio = -drive["damper"] / rt["stroke"]
    spring_ratio = -drive["spring"] / rt["stroke"]
    gradient = ca.jtimes(motion_ratio, c.q, c.tangent) / rt["stroke"]
    rod = c.state.rod_outboard - km.hardpoint(c.p, "rod_inboard")
    return {"damper_length": c.damper, "motion_ratio": motion_ratio,
            "motion_ratio_gradient": gradient, "spring_motion_ratio": spring_ratio,
            "wheel_rate": km.setting(c.p, "spring_rate") * spring_ratio**2,
            "rocker_angle": c.state.rocker_angle * DEG,
            "pushrod_length_change": ca.norm_2(rod) - km.rod_length(c.p),
            "arb_lever_angle": c.state.lever_angle * DEG,
            "arb_ratio": drive["lever_angle"] / rt["stroke"] * DEG}


GROUPS = {"alignment": alignment, "steering": steering, "kingpin": kingpin,
          "roll_centre": roll_centre, "gains": gains, "contact": contact, "side_view": side_view,
          "instant_centres": instant_centres, "anti_features": anti_features, "roll": roll,
          "spring": spring, "actuation": actuation}


def state_report(c: StateContext) -> dict[str, ca.SX]:
    """What is reported with every state beside the characteristics: the stroke, dZ_W/dθ_L,
    the contact point's and the roll angle's rates per mm of stroke, the closure residuals and
    the moving points."""
    closures = c.mechanism.residuals(c.p, c.q, c.rack)
    rt = c.rates
    out = {"wheel_stroke": c.stroke, "dstroke_dtheta": rt["stroke"],
           "contact_x_rate": rt["contact_x"] / rt["stroke"],
           "contact_y_rate": rt["contact_y"] / rt["stroke"],
           "contact_z_rate": rt["contact_z"] / rt["stroke"],
           "roll_rate": c.roll[1] * DEG / rt["stroke"]}
    out |= {closure.column: closures[closure.name] for closure in c.mechanism.closures
            if closure.column}
    out |= {"rocker_reach": c.state.rocker_reach, "droplink_reach": c.state.droplink_reach}
    for name in STATE_POINTS:
        pt = getattr(c.state, name)
        for i, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = pt[i]
    return out


def characteristic_exprs(mechanism: Mechanism, p: ca.SX, q: ca.SX, rack: ca.SX,
                         names: Iterable[str] | None = None) -> dict[str, ca.SX]:
    """All characteristics (catalogue order), then the state report, as expressions; with
    ``names``, only the groups that give those (and the wheel stroke), which is all a design
    NLP's point needs and much less to build."""
    ctx = StateContext(mechanism, p, q, rack)
    if names is not None:
        wanted = set(names)
        values: dict[str, ca.SX] = {"wheel_stroke": ctx.stroke}
        for group in {BY_NAME[n].group for n in wanted if n in QUANTITY_NAMES}:
            values.update(GROUPS[group](ctx))
        if wanted - set(values):
            values.update(state_report(ctx))
        return values
    values = {}
    for group in GROUPS.values():
        values.update(group(ctx))
    return {name: values[name] for name in QUANTITY_NAMES} | state_report(ctx)


def upright_dimensions(p: ca.SX) -> dict[str, ca.SX]:
    """The upright in the spindle frame of ch. 3.4.3, for the upright designer.

    Origin W', x along the spindle W'→W, z in the plane of W', W and B_U towards B_U,
    y = z × x.  Also l_S = |W'B_U| (eq. 45), φ = ∠(W'W, W'B_U) and ψ = φ − 90°.
    """
    wp = km.hardpoint(p, "spindle_point")
    x_axis = km.design_spindle(p)
    to_bu = km.hardpoint(p, "upper_ball_joint") - wp
    z_axis = to_bu - ca.dot(to_bu, x_axis) * x_axis
    z_axis = z_axis / ca.norm_2(z_axis)
    y_axis = km.side(p) * ca.cross(z_axis, x_axis)   # σ: the same upright table on both sides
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
    out["kingpin_length"] = ca.norm_2(km.hardpoint(p, "upper_ball_joint")
                                      - km.hardpoint(p, "lower_ball_joint"))
    out["tie_rod_length"] = ca.norm_2(km.hardpoint(p, "tie_rod_outer")
                                      - km.hardpoint(p, "tie_rod_inner"))
    return out
