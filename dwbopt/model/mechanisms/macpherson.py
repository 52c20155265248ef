"""The MacPherson strut corner: a lower A-arm, the tie rod, and a strut fixed in the upright
that slides through its top mount on the body.

Points: the lower arm as in the double wishbone (``lower_front_pivot``, ``lower_rear_pivot``,
``lower_ball_joint`` B_L), the top mount T (``strut_top``, on the body) and a second point of
the strut's axis S (``strut_lower``, on the upright): the strut's axis is the line S→T at
design, fixed in the upright.

States: ``[θ_L, φ, θ, ψ]`` — the lower arm's turn (the double wishbone's θ_L, the driving
coordinate) and the upright's roll, pitch and yaw about the lower ball joint from design
(R = R_z(ψ) R_y(θ) R_x(φ)); a point fixed in the upright is at B_L + R (x0 − B_L0).

Closures, named:

* ``strut_line_u``, ``strut_line_v``: the top mount lies on the strut's axis — its offsets from
  the axis along two directions fixed in the upright and normal to the axis (u = d0 × e_X
  normalised, v = d0 × u, both carried by R), in mm;
* ``tie_rod_loop``: |K − S_B|² = l_T² as in the double wishbone.

The strut's length |T − S| is the damper's (``damper_length``, its motion ratio).  The steering
axis is the line from the lower ball joint to the top mount (the top mount a ball joint on the
strut's axis; an offset of the mount's pivot from that axis is not modelled).  The front- and
side-view lines are the lower arm's (as the double wishbone's) and, for the top, the line through
T normal to the strut's axis in that view (the classical strut construction).  There is no
closed form; analysis solves the closures by Newton's method (:mod:`dwbopt.analysis.newton`).
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass
from functools import cached_property

import casadi as ca

from ..geometry import point_on_circle, unit
from ..kinematics import (
    contact_offset,
    design_spindle,
    design_wheel_centre,
    hardpoint,
    length_residual,
    rack_point,
    setting,
    side,
    tire_radius,
)
from ..points import MACPHERSON_POINTS
from . import Closure, Mechanism
from .double_wishbone import TIE_ROD_LOOP, lower_arm_circle, tie_rod_length
from .five_link import pose_rotation
from .state import UprightState

Expr = ca.SX | ca.MX

STATES = ("lower_arm_angle", "upright_roll", "upright_pitch", "upright_yaw")
STRUT_U = Closure("strut_line_u", "strut line (u)", "strut_line_u_closure",
                  "the strut cannot pass through its top mount (strut_top off the strut's axis)")
STRUT_V = Closure("strut_line_v", "strut line (v)", "strut_line_v_closure",
                  "the strut cannot pass through its top mount (strut_top off the strut's axis)")


def strut_normals(p: Expr) -> tuple[Expr, Expr, Expr]:
    """(d0, u0, v0): the strut's design axis S→T and two unit normals to it."""
    d0 = unit(hardpoint(p, "strut_top") - hardpoint(p, "strut_lower"))
    u0 = unit(ca.cross(d0, ca.DM([1.0, 0.0, 0.0])))
    return d0, u0, ca.cross(d0, u0)


@dataclass
class StrutState(UprightState):
    """The MacPherson's state (:class:`UprightState`): the lower arm's turn carries the
    points on it; the upright carries the strut, whose lower end is the damper's moving end."""

    _: KW_ONLY
    theta_l: Expr
    strut_end: Expr        # the strut's lower point, carried by the upright

    @property
    def strut_lower(self) -> Expr:
        return self.strut_end

    def carried(self, design_point: Expr) -> Expr:
        """A point fixed in the upright, from its design position."""
        return self.lower_ball_joint + self.rotation @ (
            design_point - hardpoint(self.p, "lower_ball_joint"))

    def on_member(self, name: str, prefix: str, rocker: Expr | None = None) -> Expr:
        """On the lower arm (no flag set) or the upright."""
        p = self.p
        upright = setting(p, f"{prefix}_on_upright")
        return ((1 - upright) * point_on_circle(*lower_arm_circle(p, name), self.theta_l)
                + upright * self.carried(hardpoint(p, name)))

    @property
    def damper_body(self) -> Expr:
        """The top mount: the damper is the strut."""
        return hardpoint(self.p, "strut_top")

    @cached_property
    def damper_arm(self) -> Expr:
        """The strut's lower point."""
        return self.strut_lower

    @cached_property
    def spring_arm(self) -> Expr:
        """A separate spring's seat rides on the strut."""
        return self.carried(hardpoint(self.p, "spring_arm"))

    @cached_property
    def _rocker(self) -> tuple[Expr, Expr]:
        """No rocker: its (unreported) angle and reach are zero."""
        return 0 * self.theta_l, 0 * self.theta_l


def strut_state(p: Expr, q: Expr, rack: Expr) -> StrutState:
    """The corner at ``q = [θ_L, φ, θ, ψ]`` and rack ``rack`` (see the module's text)."""
    theta_l = side(p) * q[0]
    b_l = point_on_circle(*lower_arm_circle(p), theta_l)
    rotation = pose_rotation(q[1], q[2], q[3])
    b_l0 = hardpoint(p, "lower_ball_joint")

    def carried(point: Expr) -> Expr:
        return b_l + rotation @ (point - b_l0)

    w = carried(design_wheel_centre(p))
    spindle = rotation @ design_spindle(p)
    return StrutState(
        p, b_l, hardpoint(p, "strut_top"), carried(hardpoint(p, "tie_rod_outer")),
        rack_point(p, rack), carried(hardpoint(p, "spindle_point")), w, spindle,
        w + contact_offset(spindle, tire_radius(p)), rotation, theta_l=theta_l,
        strut_end=carried(hardpoint(p, "strut_lower")))


def _normal_in_view(axis: Expr, view: str) -> Expr:
    """A direction in the front (X-Z) or side (Y-Z) view's plane normal to ``axis`` seen in
    that view."""
    if view == "front":
        return ca.vertcat(axis[2], 0, -axis[0])
    return ca.vertcat(0, axis[2], -axis[1])


@dataclass(frozen=True)
class MacPherson(Mechanism):
    """A lower A-arm and a strut through its top mount (see the module's text).  The rocker's
    angle is never a state: a strut has no rocker."""

    rocker_state: bool = False
    type = "macpherson"
    points = MACPHERSON_POINTS
    states = STATES
    closures = (STRUT_U, STRUT_V, TIE_ROD_LOOP)
    driving_angle_column = "lower_arm_angle"

    def state(self, p: Expr, q: Expr, rack: Expr) -> StrutState:
        return strut_state(p, q, rack)

    def residuals(self, p: Expr, q: Expr, rack: Expr) -> dict[str, Expr]:
        st = self.state(p, q, rack)
        _, u0, v0 = strut_normals(p)
        to_top = hardpoint(p, "strut_top") - st.strut_lower
        return {STRUT_U.name: ca.dot(st.rotation @ u0, to_top),
                STRUT_V.name: ca.dot(st.rotation @ v0, to_top),
                TIE_ROD_LOOP.name: length_residual(st.tie_rod_outer - st.tie_rod_inner,
                                                   tie_rod_length(p))}

    def steering_axis(self, state: StrutState) -> tuple[Expr, Expr]:
        """From the lower ball joint to the top mount: through T, along T − B_L."""
        return state.upper_ball_joint, state.upper_ball_joint - state.lower_ball_joint

    def front_view_lines(self, state: StrutState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """The lower arm's (B_L and its foot on the arm's axis), and through T normal to the
        strut's axis in the front view."""
        axis = state.rotation @ strut_normals(state.p)[0]
        top = state.upper_ball_joint
        return ((state.lower_ball_joint, lower_arm_circle(state.p)[0]),
                (top, top + _normal_in_view(axis, "front")))

    def side_view_lines(self, state: StrutState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Through B_L along the lower arm's axis, and through T normal to the strut's axis in
        the side view."""
        p = state.p
        axis = state.rotation @ strut_normals(p)[0]
        return ((state.lower_ball_joint,
                 hardpoint(p, "lower_rear_pivot") - hardpoint(p, "lower_front_pivot")),
                (state.upper_ball_joint, _normal_in_view(axis, "side")))
