"""The catalogue of quantities: the one place that names a characteristic, its unit and what
it means.  CSV columns, problem files' ``quantity`` names and report units derive from it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Quantity:
    name: str
    unit: str
    description: str
    group: str              # the function of :mod:`dwbopt.characteristics.corner` computing it
    typical: float = 1.0    # a deviation that matters to an engineer, in ``unit``
    scope: str = "corner"   # "corner" now; "axle" quantities come with the axle

    @property
    def column(self) -> str:
        suffix = {"deg": "_deg", "mm": "_mm", "deg/mm": "_deg_per_mm", "-": ""}[self.unit]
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
    Quantity("camber", "deg", "camber γ to the body, negative = top inward (eq. 56)", "alignment", 0.1),
    Quantity("ground_camber", "deg", "camber to ground under body roll φ = atan(s/(t/2)): γ + φ",
             "alignment", 0.1),
    Quantity("caster", "deg", "caster ξ = atan((Y_BU − Y_BL)/(Z_BU − Z_BL)) (eq. 61)", "kingpin", 0.5),
    Quantity("kpi", "deg", "kingpin inclination η = atan((X_BL − X_BU)/(Z_BU − Z_BL)) (eq. 62)",
             "kingpin", 0.5),
    Quantity("caster_trail", "mm", "caster trail t_c in the ground plane Z = Z_R (eq. 63)", "kingpin", 1),
    Quantity("scrub_radius", "mm", "scrub radius r_sc in the ground plane Z = Z_R (eq. 64)", "kingpin", 1),
    Quantity("roll_centre_height", "mm",
             "kinematic roll centre above ground: X_R·(dX_R/ds)/(dZ_R/ds)", "roll_centre", 5),
    Quantity("roll_centre_height_paper", "mm",
             "roll centre of the paper's front-view construction (eqs. 65-1, 65-2)", "roll_centre", 5),
    Quantity("camber_gain", "deg/mm", "dγ/ds", "gains", 0.001),
    Quantity("bump_steer", "deg/mm", "dδ/ds", "gains", 0.001),
    Quantity("track", "mm", "track 2·X_R (eq. 66)", "contact", 1),
    Quantity("half_track", "mm", "X_R, tyre scuff reference (eq. 66)", "contact", 1),
    Quantity("side_view_ic_y", "mm", "side-view instant centre Y (ch. 3.5.5); ±inf for parallel "
             "arm lines (the centre at infinity along them)", "side_view", 50),
    Quantity("side_view_ic_z", "mm", "side-view instant centre Z (ch. 3.5.5); for parallel arm "
             "lines ±inf along them, or their mean height when they are horizontal", "side_view", 50),
    Quantity("side_view_swing_arm_angle", "deg",
             "angle of the line contact point → side-view IC above the ground, "
             "positive when the IC is behind and above the contact point (anti-dive)", "side_view", 0.5),
    Quantity("side_view_swing_arm_length", "mm",
             "distance contact point → side-view IC; +inf for parallel arm lines", "side_view", 50),
    Quantity("spring_length", "mm", "spring/damper installed length |E_U − E_L| (eq. 70)", "spring", 1),
    Quantity("lever_ratio", "-", "ρ = dZ_W/dL_SB (eq. 71, instantaneous); negative when the "
             "spring shortens in bump", "spring", 0.01),
    Quantity("contact_point_x", "mm", "contact point R, X", "contact", 1),
    Quantity("contact_point_y", "mm", "contact point R, Y", "contact", 1),
    Quantity("contact_point_z", "mm", "contact point R, Z (the ground plane)", "contact", 1),
)
QUANTITY_NAMES: tuple[str, ...] = tuple(q.name for q in QUANTITIES)
BY_NAME = {q.name: q for q in QUANTITIES}

#: Moving points reported with each state (CSV columns ``<point>_x_mm`` ...).
STATE_POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "tie_rod_inner",
                "spindle_point", "wheel_centre", "damper_arm")

#: Reported with each state beside the characteristics: stroke, dZ_W/dθ_L, closure residuals.
STATE_EXTRAS = ("wheel_stroke", "dstroke_dtheta", "upper_closure", "tie_rod_closure")
