"""The catalogue of quantities: the one place that names a characteristic, its unit and what
it means.  CSV columns, problem files' ``quantity`` names and report units derive from it."""

from __future__ import annotations

from dataclasses import dataclass

from ..model.envelopes import is_packaging_name


@dataclass(frozen=True)
class Quantity:
    name: str
    unit: str
    description: str
    group: str              # the function of :mod:`dwbopt.characteristics.corner` computing it
    typical: float = 1.0    # a deviation that matters to an engineer, in ``unit``
    scope: str = "corner"   # "corner": of one wheel state; "axle": of both wheels at once
    needs: tuple[str, ...] = ()   # "damper", "rocker", "anti_roll_bar", "vehicle.<key>",
    #                               "actuation.spring_rate", "axle.front" / "axle.rear"

    @property
    def column(self) -> str:
        suffix = {"deg": "_deg", "mm": "_mm", "deg/mm": "_deg_per_mm", "-": "", "%": "_pct",
                  "deg/deg": "_deg_per_deg", "1/mm": "_per_mm", "N/mm": "_N_per_mm", "N": "_N",
                  "N·mm": "_Nmm", "mm/kN": "_mm_per_kN", "deg/kN": "_deg_per_kN",
                  "deg/(N·m)": "_deg_per_Nm", "Hz": "_Hz", "N·m/deg": "_Nm_per_deg",
                  "deg/g": "_deg_per_g", "N/g": "_N_per_g"}[self.unit]
        return self.name + suffix

    @property
    def unit_text(self) -> str:
        """The unit for a table or an axis ("" for a ratio)."""
        return "" if self.unit == "-" else self.unit


#: The characteristics, in CSV column order.  ``name`` is the problem files' ``quantity``.
#: ``typical`` sets the scale of a target's weight: with ``normalise: mean``, a weight of
#: 1/typical² makes an RMS deviation of one ``typical`` add 1 to the objective.
QUANTITIES: tuple[Quantity, ...] = (
    Quantity("toe", "deg", "toe δ, toe-in positive (SAE ground-plane angle of the spindle)",
             "alignment", 0.1),
    Quantity("toe_change", "deg", "toe − static toe (bump steer at rack 0)", "alignment", 0.1),
    Quantity("steer_angle", "deg", "tyre actual steer angle δ − δ0 (ch. 4.2)", "alignment", 0.1),
    Quantity("heading_angle", "deg", "the wheel's steer from static toe, positive when its "
             "heading turns to the left (−σ·(δ − δ0): toe-out on a left wheel)", "alignment", 0.1),
    Quantity("heading_rate", "deg/mm", "d heading_angle / d rack stroke, wheel stroke held",
             "steering", 0.001),
    Quantity("camber", "deg", "camber γ to the body, negative = top inward (eq. 56)", "alignment", 0.1),
    Quantity("ground_camber", "deg", "camber to ground under body roll φ = atan(s/(t/2)): γ + φ",
             "alignment", 0.1),
    Quantity("caster", "deg", "caster ξ = atan((Y_BU − Y_BL)/(Z_BU − Z_BL)) (eq. 61)", "kingpin", 0.5),
    Quantity("kpi", "deg", "kingpin inclination η = atan((X_BL − X_BU)/(Z_BU − Z_BL)) (eq. 62)",
             "kingpin", 0.5),
    Quantity("caster_trail", "mm", "caster trail t_c in the ground plane Z = Z_R (eq. 63)", "kingpin", 1),
    Quantity("scrub_radius", "mm", "scrub radius r_sc in the ground plane Z = Z_R (eq. 64), "
             "positive with the kingpin's ground point inboard", "kingpin", 1),
    Quantity("kingpin_offset_at_wheel_centre", "mm", "kingpin offset at wheel-centre height: "
             "wheel centre outboard of the kingpin line, in the front view", "kingpin", 1),
    Quantity("mechanical_trail_normal", "mm", "trail normal to the kingpin in the side view, "
             "t_c·cos ξ (Lotus' mechanical trail)", "kingpin", 1),
    Quantity("caster_gain", "deg/mm", "dξ/ds", "kingpin", 0.001),
    Quantity("kpi_gain", "deg/mm", "dη/ds", "kingpin", 0.001),
    Quantity("roll_centre_height", "mm",
             "kinematic roll centre above ground: X_R·(dX_R/ds)/(dZ_R/ds)", "roll_centre", 5),
    Quantity("roll_centre_height_arm_lines", "mm",
             "roll centre where the front-view lines through each arm's ball joint "
             "and its pivot axis meet (eqs. 65-1, 65-2)", "roll_centre", 5),
    Quantity("camber_gain", "deg/mm", "dγ/ds", "gains", 0.001),
    Quantity("bump_steer", "deg/mm", "dδ/ds", "gains", 0.001),
    Quantity("track", "mm", "track 2·σ·X_R (eq. 66), σ = +1 left, −1 right", "contact", 1),
    Quantity("half_track", "mm", "σ·X_R, tyre scuff reference (eq. 66)", "contact", 1),
    Quantity("half_track_change", "mm", "half track − its design value (scuff)", "contact", 1),
    Quantity("side_view_ic_y", "mm", "side-view instant centre Y (ch. 3.5.5); ±inf for parallel "
             "arm lines (the centre at infinity along them)", "side_view", 50),
    Quantity("side_view_ic_z", "mm", "side-view instant centre Z (ch. 3.5.5); for parallel arm "
             "lines ±inf along them, or their mean height when they are horizontal", "side_view", 50),
    Quantity("side_view_swing_arm_angle", "deg",
             "angle of the line contact point → side-view IC above the ground, "
             "positive when the IC is behind and above the contact point (anti-dive)", "side_view", 0.5),
    Quantity("side_view_swing_arm_length", "mm",
             "distance contact point → side-view IC; +inf for parallel arm lines", "side_view", 50),
    Quantity("front_view_ic_x", "mm", "front-view instant centre of the upright's motion, X "
             "(in the plane Y = Y_R); ±inf for a pure translation in that view", "instant_centres", 50),
    Quantity("front_view_ic_z", "mm", "front-view instant centre, Z", "instant_centres", 50),
    Quantity("roll_centre_height_ic", "mm", "roll centre above ground on the line contact point → "
             "front-view instant centre (the upright's point at the contact patch, not the "
             "contact point's path: the force-based construction)", "instant_centres", 5),
    Quantity("front_view_swing_arm_length", "mm", "distance contact point → front-view instant "
             "centre; +inf for a pure translation", "instant_centres", 50),
    Quantity("side_view_motion_ic_y", "mm", "side-view instant centre of the upright's motion, "
             "Y (in the plane X = X_R); ±inf for a pure translation", "instant_centres", 50),
    Quantity("side_view_motion_ic_z", "mm", "side-view instant centre of the upright's motion, Z",
             "instant_centres", 50),
    Quantity("side_view_motion_swing_arm_length", "mm", "distance contact point → side-view "
             "instant centre of the motion; +inf for a pure translation", "instant_centres", 50),
    Quantity("anti_dive", "%", "front axle braking: 100·f_b·(WB/h)·tan θ, tan θ = −(dY/ds)/(dZ/ds) "
             "of the contact point (outboard brakes; the upright's point there) or wheel centre "
             "(inboard), h the CG height above the ground at the state", "anti_features", 1,
             needs=("vehicle.wheelbase", "vehicle.cg_height", "vehicle.front_brake_fraction", "axle.front")),
    Quantity("anti_lift", "%", "front axle driving: 100·f_d·(WB/h)·tan θ of the wheel centre; "
             "rear axle braking: 100·(1 − f_b)·(WB/h)·(dY/ds)/(dZ/ds) of the contact point",
             "anti_features", 1, needs=("vehicle.wheelbase", "vehicle.cg_height",
                                         "vehicle.front_brake_fraction", "vehicle.front_drive_fraction")),
    Quantity("anti_squat", "%", "rear axle driving: 100·(1 − f_d)·(WB/h)·(dY/ds)/(dZ/ds) of the "
             "wheel centre", "anti_features", 1,
             needs=("vehicle.wheelbase", "vehicle.cg_height", "vehicle.front_drive_fraction", "axle.rear")),
    Quantity("roll_angle", "deg", "body roll towards this wheel that puts its contact point on "
             "the ground line through the design ground point on the centre plane", "roll", 0.1),
    Quantity("roll_ground_camber", "deg", "camber to that rolled ground, γ + roll_angle", "roll", 0.1),
    Quantity("roll_camber", "deg/deg", "d roll_ground_camber / d roll_angle, the contact point "
             "held on the ground line: the outer wheel's roll camber", "roll", 0.02),
    Quantity("roll_steer", "deg/deg", "d toe / d roll_angle, the contact point on the ground "
             "line: the outer wheel's roll steer (toe-in positive = steer into the turn)", "roll", 0.02),
    Quantity("spring_length", "mm", "spring installed length |E_U − E_L| (eq. 70; the damper's "
             "when there is no separate spring)", "spring", 1, needs=("damper",)),
    Quantity("lever_ratio", "-", "ρ = dZ_W/dL_SB (eq. 71, instantaneous, L_SB the damper's "
             "length); negative when the damper shortens in bump", "spring", 0.01, needs=("damper",)),
    Quantity("damper_length", "mm", "damper installed length |damper_body − damper_arm|",
             "actuation", 1, needs=("damper",)),
    Quantity("motion_ratio", "-", "damper travel per wheel travel, −d damper_length/ds "
             "(positive when the damper shortens in bump)", "actuation", 0.01, needs=("damper",)),
    Quantity("motion_ratio_gradient", "1/mm", "d motion_ratio/ds: the progression (positive: "
             "rising rate)", "actuation", 1e-4, needs=("damper",)),
    Quantity("spring_motion_ratio", "-", "spring travel per wheel travel, −d spring_length/ds",
             "actuation", 0.01, needs=("damper",)),
    Quantity("wheel_rate", "N/mm", "spring rate × spring_motion_ratio² (the spring alone)",
             "actuation", 1, needs=("damper", "actuation.spring_rate")),
    Quantity("rocker_angle", "deg", "rocker rotation from design, right-handed about "
             "rocker_axis_a → rocker_axis_b", "actuation", 0.5, needs=("rocker",)),
    Quantity("pushrod_length_change", "mm", "rod travel taken up by the rocker: "
             "|rod_outboard − rod_inboard at design| − rod length (positive: the rod's ends "
             "part)", "actuation", 1, needs=("rocker",)),
    Quantity("arb_lever_angle", "deg", "anti-roll bar lever rotation from design on this side, "
             "right-handed about arb_axis_a → arb_axis_b", "actuation", 0.1,
             needs=("anti_roll_bar",)),
    Quantity("arb_ratio", "deg/mm", "bar twist per mm of this wheel's travel, the other wheel "
             "held: d arb_lever_angle/ds", "actuation", 0.005, needs=("anti_roll_bar",)),
    Quantity("contact_point_x", "mm", "contact point R, X", "contact", 1),
    Quantity("contact_point_y", "mm", "contact point R, Y", "contact", 1),
    Quantity("contact_point_z", "mm", "contact point R, Z (the ground plane)", "contact", 1),
)
#: Quantities of the axle (both wheels at one rack stroke), :mod:`dwbopt.characteristics.axle`.
AXLE_QUANTITIES: tuple[Quantity, ...] = (
    Quantity("steer_angle_left", "deg", "left wheel's steer from static toe, positive when its "
             "heading turns to the left", "axle", 0.1, "axle"),
    Quantity("steer_angle_right", "deg", "right wheel's steer from static toe, positive to the "
             "left", "axle", 0.1, "axle"),
    Quantity("steer_angle_mean", "deg", "(δ_left + δ_right)/2", "axle", 0.1, "axle"),
    Quantity("ackermann", "%", "100·(δ_in − δ_out)/(δ_in − δ_out,ideal), δ_out,ideal = "
             "atan(WB/(WB/tan δ_in + T)); undefined where |δ_mean| < 0.5°", "axle", 1, "axle",
             needs=("vehicle.wheelbase",)),
    Quantity("turning_radius", "mm", "WB / sin δ_out; undefined where |δ_mean| < 0.5°", "axle",
             100, "axle", needs=("vehicle.wheelbase",)),
    Quantity("steering_wheel_angle", "deg", "360°·x_rs / rack_travel_per_revolution", "axle", 1,
             "axle", needs=("vehicle.rack_travel_per_revolution",)),
    Quantity("steering_ratio", "-", "|d steering_wheel_angle / d δ_mean|", "axle", 0.1, "axle",
             needs=("vehicle.rack_travel_per_revolution",)),
    Quantity("arb_twist", "deg", "anti-roll bar twist in body roll: the left lever's turn less "
             "the right's about the bar's axis (at roll points only)", "axle", 0.1, "axle",
             needs=("anti_roll_bar",)),
    Quantity("axle_roll_centre_x", "mm", "the axle's kinematic roll centre, X in the body frame "
             "(left positive): where both wheels' front-view lines through their contact points "
             "normal to their paths meet; 0 in heave, it moves sideways in roll", "axle", 5, "axle"),
    Quantity("axle_roll_centre_height", "mm", "the axle's kinematic roll centre above the "
             "rolled ground line", "axle", 5, "axle"),
    Quantity("wheel_stroke_left", "mm", "the left wheel's stroke", "axle", 1, "axle"),
    Quantity("wheel_stroke_right", "mm", "the right wheel's stroke", "axle", 1, "axle"),
    Quantity("ground_camber_left", "deg", "the left wheel's camber to the rolled ground",
             "axle", 0.1, "axle"),
    Quantity("ground_camber_right", "deg", "the right wheel's camber to the rolled ground",
             "axle", 0.1, "axle"),
)
#: The wheel's compliance at a state (:mod:`dwbopt.model.compliance`; the layout's
#: ``compliance:`` block): ``compliance.csv`` of ``dwbopt analyze --cases`` and ``dwbopt loads``.
#: Lateral forces point inboard (the cornering force on the outer wheel), longitudinal ones
#: rearward (braking), at the contact patch unless said; toe-in and camber top-out positive.
COMPLIANCE_QUANTITIES: tuple[Quantity, ...] = (
    Quantity("lateral_compliance", "mm/kN", "the contact patch's inboard travel per kN of inboard "
             "force there", "compliance", 0.1),
    Quantity("lateral_compliance_steer", "deg/kN", "toe change per kN of inboard force at the "
             "contact patch (positive: toe-in, towards understeer on the outer wheel)",
             "compliance", 0.01),
    Quantity("lateral_compliance_camber", "deg/kN", "camber change per kN of inboard force at the "
             "contact patch", "compliance", 0.01),
    Quantity("longitudinal_compliance", "mm/kN", "the contact patch's rearward travel per kN of "
             "rearward (braking) force there", "compliance", 0.1),
    Quantity("braking_compliance_steer", "deg/kN", "toe change per kN of rearward force at the "
             "contact patch", "compliance", 0.01),
    Quantity("braking_compliance_camber", "deg/kN", "camber change per kN of rearward force at "
             "the contact patch", "compliance", 0.01),
    Quantity("centre_lateral_compliance_steer", "deg/kN", "toe change per kN of inboard force "
             "at the wheel centre", "compliance", 0.01),
    Quantity("centre_lateral_compliance_camber", "deg/kN", "camber change per kN of inboard "
             "force at the wheel centre", "compliance", 0.01),
    Quantity("centre_longitudinal_compliance_steer", "deg/kN", "toe change per kN of rearward "
             "force at the wheel centre (inboard brakes, or a drive force reversed)",
             "compliance", 0.01),
    Quantity("centre_longitudinal_compliance_camber", "deg/kN", "camber change per kN of "
             "rearward force at the wheel centre", "compliance", 0.01),
    Quantity("aligning_compliance_steer", "deg/(N·m)", "toe change per N·m of moment about +Z "
             "(up) on the wheel", "compliance", 0.001),
    Quantity("wheel_centre_recession", "mm/kN", "the wheel centre's rearward travel per kN of "
             "rearward force at the wheel centre", "compliance", 0.1),
)
COMPLIANCE_NAMES: tuple[str, ...] = tuple(q.name for q in COMPLIANCE_QUANTITIES)

#: Quantities of the whole car at its design attitude (:mod:`dwbopt.characteristics.car`, where
#: each formula is): ``dwbopt analyze CAR``'s car.md and the car problems' targets.


def _per_axle(name: str, unit: str, what: str, typical: float) -> tuple[Quantity, ...]:
    return tuple(Quantity(f"{a}_{name}", unit, f"{a} axle: {what}", "car", typical, "car")
                 for a in ("front", "rear"))


CAR_QUANTITIES: tuple[Quantity, ...] = (
    *_per_axle("roll_centre_height", "mm", "kinematic roll centre above the ground", 5),
    *_per_axle("wheel_rate", "N/mm", "spring rate × spring motion ratio²", 1),
    *_per_axle("ride_rate", "N/mm", "wheel rate and tyre rate in series", 1),
    *_per_axle("ride_frequency", "Hz", "√(ride rate / sprung mass on one corner)/(2π)", 0.05),
    *_per_axle("roll_stiffness_springs", "N·m/deg", "the springs' roll stiffness, "
               "(180/π)·2·k_w/r_φ²", 10),
    *_per_axle("roll_stiffness_bar", "N·m/deg", "the anti-roll bar's roll stiffness, "
               "k_b·(2·r_b/r_φ)²", 10),
    *_per_axle("roll_stiffness", "N·m/deg", "roll stiffness at the wheels, springs and bar", 10),
    *_per_axle("roll_stiffness_with_tyres", "N·m/deg", "the roll stiffness in series with the "
               "tyres' k_t·T²/2", 10),
    *_per_axle("load_transfer", "N/g", "lateral load transfer per g (elastic + geometric + "
               "unsprung)", 20),
    *_per_axle("load_transfer_elastic", "N/g", "through the springs and bar, "
               "K'·(dφ/dA_y)/T", 20),
    *_per_axle("load_transfer_geometric", "N/g", "through the links at the roll centre, "
               "m_s·g·(b/WB)·z_rc/T", 20),
    *_per_axle("load_transfer_unsprung", "N/g", "of the unsprung masses, 2·m_u·g·h_u/T", 20),
    *_per_axle("roll_steer", "deg/deg", "mean steer (to the left) per degree of roll (left up)",
               0.01),
    *_per_axle("roll_camber", "deg/deg", "the outer wheel's ground camber per degree of roll",
               0.05),
    Quantity("roll_axis_height_at_cg", "mm", "the roll axis (front to rear roll centre) under "
             "the sprung centre of gravity, z_f + (z_r − z_f)·a/WB", "car", 5, "car"),
    Quantity("roll_moment_arm", "mm", "h₁: the sprung centre of gravity above the roll axis",
             "car", 5, "car"),
    Quantity("roll_axis_inclination", "deg", "atan((z_r − z_f)/WB), positive with the rear roll "
             "centre higher", "car", 0.1, "car"),
    Quantity("roll_gradient", "deg/g", "body roll per g of lateral acceleration, "
             "m_s·g·h₁/(K'_f + K'_r − m_s·g·h₁·π/180)", "car", 0.05, "car"),
    Quantity("roll_stiffness_distribution", "%", "the front's share of the roll stiffness "
             "with tyres, 100·K'_f/(K'_f + K'_r)", "car", 1, "car"),
    Quantity("lltd_front", "%", "lateral load transfer distribution: the front's share of the "
             "lateral load transfer, 100·ΔW_f/(ΔW_f + ΔW_r)", "car", 1, "car"),
    Quantity("lltd_front_elastic", "%", "the front's elastic transfer as a share of the whole "
             "transfer", "car", 1, "car"),
    Quantity("lltd_front_geometric", "%", "the front's geometric transfer as a share of the "
             "whole transfer", "car", 1, "car"),
    Quantity("lltd_front_unsprung", "%", "the front's unsprung transfer as a share of the "
             "whole transfer", "car", 1, "car"),
    Quantity("understeer_roll_steer", "deg/g", "roll steer's part of the understeer gradient, "
             "(ε_r − ε_f)·dφ/dA_y", "car", 0.05, "car"),
    Quantity("understeer_compliance_steer", "deg/g", "lateral-force compliance steer's part of "
             "the understeer gradient, ε_cr − ε_cf (ε_c = c·W/2000)", "car", 0.05, "car",
             needs=("compliance",)),
    Quantity("understeer_tyres", "deg/g", "the tyres' part of the understeer gradient, "
             "W_f/C_αf − W_r/C_αr", "car", 0.05, "car", needs=("tyres",)),
    Quantity("understeer_roll_camber", "deg/g", "roll camber's part of the understeer gradient, "
             "(C_γf/C_αf·ε_γf − C_γr/C_αr·ε_γr)·dφ/dA_y", "car", 0.05, "car", needs=("tyres",)),
    Quantity("understeer_gradient", "deg/g", "the understeer gradient: tyres, roll camber, roll "
             "steer and compliance steer", "car", 0.05, "car", needs=("tyres",)),
    Quantity("front_anti_dive", "%", "front axle anti-dive under braking", "car", 5, "car"),
    Quantity("front_anti_lift", "%", "front axle anti-lift under drive (0 without front drive)",
             "car", 5, "car"),
    Quantity("rear_anti_squat", "%", "rear axle anti-squat under drive", "car", 5, "car"),
    Quantity("rear_anti_lift", "%", "rear axle anti-lift under braking", "car", 5, "car"),
    Quantity("pitch_centre_y", "mm", "pitch centre behind the front axle: where the side-view "
             "lines through the contact points normal to their paths meet", "car", 50, "car"),
    Quantity("pitch_centre_height", "mm", "pitch centre above the ground", "car", 20, "car"),
)
CAR_QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in CAR_QUANTITIES)
CAR_BY_NAME = {q.name: q for q in CAR_QUANTITIES}


def car_unavailable(quantity: str, car: object) -> str | None:
    """Why the car quantity cannot be computed for ``car`` (a
    :class:`~dwbopt.model.car.Car`), or None when it can."""
    for need in CAR_BY_NAME[quantity].needs:
        if need == "tyres" and not car.has_tyres:
            return ("the car file gives no tyre stiffnesses ('tyres:' with cornering_stiffness "
                    "and camber_stiffness)")
        if need == "compliance" and car.front.compliance is None and car.rear.compliance is None:
            return "neither axle's layout has a compliance block (its bushings)"
    return None

#: The corner quantities: one wheel's state; CSV columns of ``characteristics.csv``.
QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in QUANTITIES)
AXLE_QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in AXLE_QUANTITIES)
#: The axle quantities of body roll, asked for at roll points (the others at stroke × rack).
ROLL_AXLE_QUANTITIES: tuple[str, ...] = ("arb_twist",)
#: The axle quantities of both kinds of state: in heave and steering, and in body roll.
EVERY_STATE_AXLE_QUANTITIES: tuple[str, ...] = (
    "axle_roll_centre_x", "axle_roll_centre_height", "wheel_stroke_left", "wheel_stroke_right",
    "ground_camber_left", "ground_camber_right")
BY_NAME = {q.name: q for q in QUANTITIES + AXLE_QUANTITIES}
COMPLIANCE_BY_NAME = {q.name: q for q in COMPLIANCE_QUANTITIES}

#: The load quantities of a member, joint or pickup under a load case (``dwbopt loads``' rows,
#: :mod:`dwbopt.analysis.loads`), with their units and typical deviations.
LOAD_KINDS: dict[str, tuple[str, float]] = {
    "axial_force": ("N", 100.0), "force_x": ("N", 100.0), "force_y": ("N", 100.0),
    "force_z": ("N", 100.0), "force": ("N", 100.0), "moment_x": ("N·mm", 1.0e4),
    "moment_y": ("N·mm", 1.0e4), "moment_z": ("N·mm", 1.0e4), "moment": ("N·mm", 1.0e4),
    "rack_force": ("N", 100.0), "jacking_force": ("N", 100.0),
    "buckling_utilisation": ("-", 0.05), "yield_utilisation": ("-", 0.05),
    "rod_end_utilisation": ("-", 0.05)}


def load_name(member: str, kind: str, case: str) -> str:
    """A load quantity's name in a problem: ``MEMBER.KIND@CASE`` (``pushrod.axial_force@braking``;
    the rack's force is ``rack.rack_force@CASE``, the jacking force ``body.jacking_force@CASE``)."""
    return f"{member}.{kind}@{case}"


def parse_load_name(name: str) -> tuple[str, str, str] | None:
    """(member, kind, case) of a load quantity's name, or None when ``name`` is none."""
    head, at, case = name.partition("@")
    member, dot, kind = head.rpartition(".")
    if not (at and dot and member and case) or kind not in LOAD_KINDS:
        return None
    return member, kind, case


def packaging_info(name: str) -> Quantity | None:
    """The entry of a packaging quantity (:mod:`dwbopt.model.clearance`), or None."""
    if not is_packaging_name(name):
        return None
    parts = name.split(".")
    if parts[0] == "clearance":
        what = ("the least clearance of any pair" if name == "clearance.min" else
                f"clearance of {parts[1]} to {parts[2]} (surface to surface, negative: they "
                "interfere)")
        return Quantity(name, "mm", what, "packaging", 1.0)
    if parts[0] == "misalignment":
        return Quantity(name, "deg", f"swing of {parts[1]}'s axis at {parts[2]} from design, "
                        "seen from the body it is mounted on", "packaging", 0.5)
    if name == "driveshaft.plunge":
        return Quantity(name, "mm", "driveshaft length less its design length", "packaging", 1.0)
    joint = "inboard joint's axis" if name.endswith("inner_angle") else "spindle axis"
    return Quantity(name, "deg", f"driveshaft angle to its {joint}", "packaging", 0.5)


def quantity_info(name: str) -> Quantity:
    """The catalogue's entry of ``name``, a packaging quantity's or a load quantity's."""
    if name in BY_NAME:
        return BY_NAME[name]
    if name in COMPLIANCE_BY_NAME:
        return COMPLIANCE_BY_NAME[name]
    if name in CAR_BY_NAME:
        return CAR_BY_NAME[name]
    packed = packaging_info(name)
    if packed is not None:
        return packed
    parsed = parse_load_name(name)
    if parsed is None:
        raise KeyError(name)
    member, kind, case = parsed
    unit, typical = LOAD_KINDS[kind]
    return Quantity(name, unit, f"{kind.replace('_', ' ')} of {member} under {case}", "loads",
                    typical)

#: Moving points reported with each state (CSV columns ``<point>_x_mm`` ...).
STATE_POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "tie_rod_inner",
                "spindle_point", "wheel_centre", "damper_arm", "spring_arm", "rod_outboard",
                "rod_inboard", "droplink_end", "arb_lever", "upper_front_outer",
                "upper_rear_outer", "lower_front_outer", "lower_rear_outer", "strut_lower")
#: The corner type a moving point belongs to: reported only for a layout that gives it (a
#: double wishbone's link joints are its ball joints; a MacPherson may have lower links).
STATE_POINT_TYPES = {"upper_front_outer": "five_link", "upper_rear_outer": "five_link",
                     "lower_front_outer": "five_link", "lower_rear_outer": "five_link",
                     "strut_lower": "macpherson"}
#: The optional point group a moving point belongs to: reported only where the layout has it.
STATE_POINT_GROUPS = {"damper_arm": "damper", "spring_arm": "spring", "rod_outboard": "rocker",
                      "rod_inboard": "rocker", "droplink_end": "anti_roll_bar",
                      "arb_lever": "anti_roll_bar"}

#: Reported with each state beside the characteristics: stroke, dZ_W/dθ_L, the contact
#: point's and the roll angle's rates per mm of stroke, closure residuals.
STATE_EXTRAS = ("wheel_stroke", "dstroke_dtheta", "contact_x_rate", "contact_y_rate",
                "contact_z_rate",
                "roll_rate", "upper_closure", "tie_rod_closure")
#: The rocker's and the drop link's loop cosines (magnitude above 1: the loop cannot close),
#: checked by the analysis where the layout has them.
LOOP_REACHES = {"rocker": "rocker_reach", "anti_roll_bar": "droplink_reach"}


def wrong_states(quantity: str, at_rolls: bool) -> tuple[str, str] | None:
    """(the field to name, why) when an axle quantity is asked for at the wrong kind of state:
    one of roll away from roll points, one of steering at them; None when it is right."""
    if quantity in ROLL_AXLE_QUANTITIES and not at_rolls:
        return "quantity", f"{quantity} is a quantity of the axle in body roll: select roll points"
    if (quantity in AXLE_QUANTITY_NAMES and at_rolls
            and quantity not in ROLL_AXLE_QUANTITIES + EVERY_STATE_AXLE_QUANTITIES):
        return "roll", (f"{quantity} is a quantity of the axle in steering, at stroke and rack "
                        "points, not at roll points")
    return None


def unavailable(quantity: str, layout: object) -> str | None:
    """Why ``quantity`` cannot be computed for ``layout`` (a :class:`~dwbopt.model.layout.Layout`),
    naming the missing key, or None when it can."""
    for need in BY_NAME[quantity].needs:
        if need == "damper" and not layout.has_damper:
            return "the layout has no damper points (damper_body, damper_arm)"
        if need == "rocker" and not layout.has("rocker"):
            return "the layout has no rocker (actuation: {type: pushrod} with its points)"
        if need == "anti_roll_bar" and not layout.has("anti_roll_bar"):
            return "the layout has no anti-roll bar (arb_axis_a, arb_axis_b, arb_lever, droplink_end)"
        if need == "actuation.spring_rate" and layout.actuation.spring_rate is None:
            return "the layout has no 'actuation.spring_rate' (N/mm)"
        if need.startswith("vehicle.") and getattr(layout.vehicle, need[8:]) is None:
            return f"the layout has no '{need}' (a 'vehicle:' block with '{need[8:]}')"
        if need.startswith("axle.") and layout.vehicle.axle != need[5:]:
            return f"it applies to a {need[5:]} axle, and vehicle.axle is {layout.vehicle.axle}"
    return None


def available(layout: object) -> tuple[str, ...]:
    """The catalogue's quantities that ``layout`` can give, in catalogue order."""
    return tuple(q for q in QUANTITY_NAMES if unavailable(q, layout) is None)


def available_axle(layout: object) -> tuple[str, ...]:
    """The axle quantities that ``layout`` (and its opposite corner) can give."""
    return tuple(q for q in AXLE_QUANTITY_NAMES if unavailable(q, layout) is None)
