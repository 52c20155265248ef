"""Quantities of the axle at one rack stroke: both wheels at once, in CasADi.

Inputs are the two corners' characteristics at the same wheel stroke and rack (from
:mod:`dwbopt.characteristics.corner`), so the same expressions serve the axle analysis and
the design NLP.  Steer angles are positive when the wheel's heading turns to the left (a left
turn has both positive).

* ackermann = 100·(δ_in − δ_out)/(δ_in − δ_out,ideal) %, δ_in the inner wheel (the left one in
  a left turn), δ_out,ideal = atan(WB / (WB / tan δ_in + T)), T the design track at the
  contact points and WB the wheelbase; NaN (undefined) where |δ_mean| < 0.5°.  With the
  ``mean_steer`` convention (Lotus SHARK): 100·(δ_in − δ_out)/(δ_in,ideal − δ_out,ideal), the
  ideal pair turning about the centre at R = WB / tan δ_mean: atan(WB / (R ∓ T/2)).
* turning_radius = WB / sin δ_out (mm), the outer front wheel's path about the turning
  centre on the rear axle line; NaN where |δ_mean| < 0.5°.  With ``axle_centre`` (Lotus):
  (WB / tan δ_in + WB / tan δ_out)/2, the axle centre's distance to that line.
* steering_wheel_angle = 360°·x_rs / c_rs, c_rs the rack travel per steering-wheel turn;
  steering_ratio = |d steering_wheel_angle / d δ_mean|, δ_mean = (δ_left + δ_right)/2.
* arb_twist = ψ_left − (a_left·a_right)·ψ_right (deg), the anti-roll bar levers' angles about
  their axes a: the bar's twist.  At equal strokes (heave) it is zero; it is asked for at roll
  points, where the opposite wheel is at the opposite roll.
* axle_roll_centre_x, axle_roll_centre_height: the axle's kinematic roll centre P, where the two
  wheels' front-view lines through their contact points R normal to their paths meet
  (n_L·P = n_L·R_L, n_R·P = n_R·R_R, n = (dX_R/ds, dZ_R/ds)): its X in the body frame, and its
  height above the ground line through both contact points (in body roll, the rolled ground).
  In heave (equal strokes) it is the corner's kinematic roll centre on the centreline; in
  roll it moves sideways.
* wheel_stroke_left/right, ground_camber_left/right: each wheel's stroke and its camber to the
  rolled ground (the columns of ``dwbopt analyze --roll``'s table).
"""

from __future__ import annotations

import casadi as ca

DEG = 180.0 / ca.pi

#: Below this mean steer angle (deg) Ackermann and the turning radius are undefined.
STRAIGHT_AHEAD_DEG = 0.5

#: Each wheel's characteristics the axle quantities are made of (one state of both wheels).
AXLE_INPUTS = ("heading_angle", "heading_rate", "arb_lever_angle", "contact_point_x",
               "contact_point_z", "contact_x_rate", "contact_z_rate", "wheel_stroke",
               "roll_ground_camber")
AXLE_PARAMETERS = ("track", "wheelbase", "rack_travel_per_revolution", "ackermann_mean_steer",
                   "turning_radius_axle_centre", "bar_axes")


def axle_exprs(left: dict, right: dict, rack: ca.SX, parameters: dict) -> dict[str, ca.SX]:
    """The axle quantities (degrees, mm) from the two wheels' :data:`AXLE_INPUTS` (``left``,
    ``right``: name → value, heading angles in deg and their rates per mm of rack, the levers'
    angles in deg) and the :data:`AXLE_PARAMETERS`: ``ackermann_mean_steer`` and
    ``turning_radius_axle_centre`` (0/1) choose Lotus' definitions of Ackermann and the turning
    radius; ``bar_axes`` is the dot product of the two corners' bar axes (−1 for one bar
    described from each side as the mirror image of the other)."""
    heading_left, heading_right = left["heading_angle"], right["heading_angle"]
    rate_left, rate_right = left["heading_rate"], right["heading_rate"]
    wheelbase, track = parameters["wheelbase"], parameters["track"]
    travel = parameters["rack_travel_per_revolution"]
    mean_steer, axle_centre = parameters["ackermann_mean_steer"], parameters["turning_radius_axle_centre"]
    mean = (heading_left + heading_right) / 2
    left_turn = mean >= 0
    inner = ca.if_else(left_turn, heading_left, -heading_right) / DEG
    outer = ca.if_else(left_turn, heading_right, -heading_left) / DEG
    ideal = ca.atan(wheelbase / (wheelbase / ca.tan(inner) + track))
    by_inner = 100 * (inner - outer) / (inner - ideal)
    centre = wheelbase / ca.tan(ca.fabs(mean) / DEG)
    ideal_pair = ca.atan(wheelbase / (centre - track / 2)) - ca.atan(wheelbase / (centre + track / 2))
    by_mean = 100 * (inner - outer) / ideal_pair
    radius = ((1 - axle_centre) * wheelbase / ca.sin(outer)
              + axle_centre * (wheelbase / ca.tan(inner) + wheelbase / ca.tan(outer)) / 2)
    turning = ca.fabs(mean) >= STRAIGHT_AHEAD_DEG
    nan = float("nan")          # a plain number: the same expressions serve SX and MX
    ratio = 360.0 / travel / ca.fabs((rate_left + rate_right) / 2)
    return {"steer_angle_left": heading_left, "steer_angle_right": heading_right,
            "steer_angle_mean": mean,
            "ackermann": ca.if_else(turning, (1 - mean_steer) * by_inner + mean_steer * by_mean, nan),
            "turning_radius": ca.if_else(turning, radius, nan),
            "steering_wheel_angle": 360.0 * rack / travel, "steering_ratio": ratio,
            # The bar's twist: the left lever's turn less the right's, about the left's axis.
            "arb_twist": left["arb_lever_angle"] - parameters["bar_axes"] * right["arb_lever_angle"],
            **roll_centre(left, right),
            "wheel_stroke_left": left["wheel_stroke"], "wheel_stroke_right": right["wheel_stroke"],
            "ground_camber_left": left["roll_ground_camber"],
            "ground_camber_right": right["roll_ground_camber"]}


def roll_centre(left: dict, right: dict) -> dict[str, ca.SX]:
    """The axle's kinematic roll centre (see the module's text): the two lines by Cramer's
    rule, its height above the ground line through both contact points.  Of CasADi
    expressions or numpy arrays alike."""
    a, b = left["contact_x_rate"], left["contact_z_rate"]
    c, d = right["contact_x_rate"], right["contact_z_rate"]
    xl, zl = left["contact_point_x"], left["contact_point_z"]
    xr, zr = right["contact_point_x"], right["contact_point_z"]
    e, f = a * xl + b * zl, c * xr + d * zr
    det = a * d - b * c
    x, z = (e * d - b * f) / det, (a * f - e * c) / det
    span = ((xl - xr) ** 2 + (zl - zr) ** 2) ** 0.5       # the ground line, right to left
    return {"axle_roll_centre_x": x,
            "axle_roll_centre_height": ((xl - xr) * (z - zl) - (zl - zr) * (x - xl)) / span}
