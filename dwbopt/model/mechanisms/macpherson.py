"""The MacPherson strut corner: a lower A-arm, the tie rod, and a strut fixed in the upright
that slides through its top mount on the body.

Points: the lower arm as in the double wishbone (``lower_front_pivot``, ``lower_rear_pivot``,
``lower_ball_joint`` B_L), the top mount T (``strut_top``, on the body) and a second point of
the strut's axis S (``strut_lower``, on the upright): the strut's axis is the line S→T at
design, fixed in the upright.

States: ``[θ_L, φ, θ, ψ]`` — the lower arm's turn (the double wishbone's θ_L, the driving
coordinate) and the upright's roll, pitch and yaw about the lower ball joint from design
(R = R_z(ψ) R_y(θ) R_x(φ)); a point fixed in the upright is at B_L + R (x0 − B_L0).

On two lower links (``lower_front_outer`` and ``lower_rear_outer`` on the upright instead of
the A-arm's ball joint: ``lower_links``) the state is the five-link's pose about the wheel
centre, two length closures (``lower_front_link``, ``lower_rear_link``) come first, the links'
virtual joint is the corner's lower ball joint, and the steering axis is the upright's
zero-pitch screw of the rack (:mod:`.screw`) — the line from the ball joint to the top mount
when the links meet there, as a test checks.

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
from typing import ClassVar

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
from ..points import LOWER_LINKS, MACPHERSON_POINTS
from ..statics import BODY, Carriers, Connection, Joint, Link, parts, tie_rod, wishbone
from . import Closure, Mechanism
from .double_wishbone import TIE_ROD_LOOP, arm_rotation, lower_arm_circle, tie_rod_length
from .five_link import STATES as FIVE_LINK_STATES
from .five_link import link_length, nearest_point, pose_rotation, upright_pose
from .screw import link_row, zero_pitch_axis
from .state import UprightState

Expr = ca.SX | ca.MX

STATES = ("lower_arm_angle", "upright_roll", "upright_pitch", "upright_yaw")
#: On two lower links: the five-link's pose states.
POSE_STATES = FIVE_LINK_STATES
LOWER_LINK_CLOSURES = tuple(
    Closure(n.replace("_outer", "_link"), n.replace("_outer", " link").replace("_", " "),
            f"{n.replace('_outer', '_link')}_closure",
            f"the {n.replace('_outer', ' link').replace('_', ' ')} cannot reach the upright "
            f"(|{n} − {n.replace('_outer', '_pivot')}| = link length)")
    for n in ("lower_front_outer", "lower_rear_outer"))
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
    origin: Expr           # where the upright's reference point is (B_L, or W on two links)
    design_origin: Expr    # and where it was at design
    links: dict[str, Expr] | None = None   # two lower links' outer joints, by point name
    damper_body_name: ClassVar[str] = "strut_top"
    damper_arm_name: ClassVar[str] = "strut_lower"

    @property
    def strut_lower(self) -> Expr:
        return self.strut_end

    @property
    def lower_front_outer(self) -> Expr:
        return self.links["lower_front_outer"] if self.links else self.lower_ball_joint

    @property
    def lower_rear_outer(self) -> Expr:
        return self.links["lower_rear_outer"] if self.links else self.lower_ball_joint

    def body_rotation(self, body: str) -> Expr | None:
        """An A-arm turns by θ_L about its pivot axis (right-handed, front → rear)."""
        if body == "lower_arm" and not self.links:
            return arm_rotation(self.p, "lower", self.theta_l)
        return super().body_rotation(body)

    def carried(self, design_point: Expr) -> Expr:
        """A point fixed in the upright, from its design position."""
        return self.origin + self.rotation @ (design_point - self.design_origin)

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


def strut_state(p: Expr, q: Expr, rack: Expr, lower_links: bool = False) -> StrutState:
    """The corner at ``q = [θ_L, φ, θ, ψ]`` (on two lower links ``[Δz, Δx, Δy, φ, θ, ψ]``,
    the five-link's pose) and rack ``rack`` (see the module's text)."""
    if lower_links:
        theta_l = 0 * q[0]      # no arm: the parts ride on the upright
        origin, rotation, origin0 = upright_pose(p, q)
    else:
        theta_l = side(p) * q[0]
        origin = point_on_circle(*lower_arm_circle(p), theta_l)
        rotation = pose_rotation(q[1], q[2], q[3])
        origin0 = hardpoint(p, "lower_ball_joint")

    def carried(point: Expr) -> Expr:
        return origin + rotation @ (point - origin0)

    links = None
    b_l = origin
    if lower_links:
        links = {n: carried(hardpoint(p, n)) for n in LOWER_LINKS}
        b_l = nearest_point(hardpoint(p, "lower_front_pivot"), links["lower_front_outer"],
                            hardpoint(p, "lower_rear_pivot"), links["lower_rear_outer"])
    w = carried(design_wheel_centre(p))
    spindle = rotation @ design_spindle(p)
    return StrutState(
        p, b_l, hardpoint(p, "strut_top"), carried(hardpoint(p, "tie_rod_outer")),
        rack_point(p, rack), carried(hardpoint(p, "spindle_point")), w, spindle,
        w + contact_offset(spindle, tire_radius(p)), rotation, theta_l=theta_l,
        strut_end=carried(hardpoint(p, "strut_lower")), origin=origin, design_origin=origin0,
        links=links)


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
    #: Two lower links (``lower_front_outer``, ``lower_rear_outer``) instead of an A-arm.
    lower_links: bool = False
    type = "macpherson"
    points = MACPHERSON_POINTS

    @property
    def states(self) -> tuple[str, ...]:   # type: ignore[override]
        return POSE_STATES if self.lower_links else STATES

    @property
    def closures(self) -> tuple[Closure, ...]:   # type: ignore[override]
        return (LOWER_LINK_CLOSURES if self.lower_links else ()) + (STRUT_U, STRUT_V, TIE_ROD_LOOP)

    @property
    def driving_angle_column(self) -> str:   # type: ignore[override]
        return "" if self.lower_links else "lower_arm_angle"

    def state(self, p: Expr, q: Expr, rack: Expr) -> StrutState:
        return strut_state(p, q, rack, self.lower_links)

    def residuals(self, p: Expr, q: Expr, rack: Expr) -> dict[str, Expr]:
        st = self.state(p, q, rack)
        _, u0, v0 = strut_normals(p)
        to_top = hardpoint(p, "strut_top") - st.strut_lower
        out = {}
        if self.lower_links:
            for closure, outer in zip(LOWER_LINK_CLOSURES, LOWER_LINKS, strict=True):
                pivot = outer.replace("_outer", "_pivot")
                out[closure.name] = length_residual(st.links[outer] - hardpoint(p, pivot),
                                                    link_length(p, pivot, outer))
        return out | {STRUT_U.name: ca.dot(st.rotation @ u0, to_top),
                      STRUT_V.name: ca.dot(st.rotation @ v0, to_top),
                      TIE_ROD_LOOP.name: length_residual(st.tie_rod_outer - st.tie_rod_inner,
                                                         tie_rod_length(p))}

    def steering_axis(self, state: StrutState) -> tuple[Expr, Expr]:
        """From the lower ball joint to the top mount: through T, along T − B_L; on two lower
        links, the upright's zero-pitch screw of the rack (:mod:`.screw`), the two links, the
        strut through its mount and the tie rod its rows."""
        if not self.lower_links:
            return state.upper_ball_joint, state.upper_ball_joint - state.lower_ball_joint
        p, w, top = state.p, state.wheel_centre, state.upper_ball_joint
        _, u0, v0 = strut_normals(p)
        rows = [link_row(w, state.links[outer],
                         state.links[outer] - hardpoint(p, outer.replace("_outer", "_pivot")))
                for outer in LOWER_LINKS]
        rows += [link_row(w, top, state.rotation @ n) for n in (u0, v0)]
        u_t = state.tie_rod_outer - state.tie_rod_inner
        rows.append(link_row(w, state.tie_rod_outer, u_t))
        return zero_pitch_axis(rows, 4, ca.dot(u_t, setting(p, "rack_axis")), w)

    def load_path(self, state: StrutState, carriers: Carriers) -> tuple[Connection, ...]:
        """The lower arm (two legs, a body when a part rides on it, or two links), the tie rod,
        the top mount (a ball joint the strut slides through: it carries nothing along the
        strut's axis) and the spring (the strut's coil-over, from the top mount to
        ``strut_lower``, or a separate spring)."""
        p = state.p
        if self.lower_links:
            lower: tuple[Connection, ...] = tuple(
                Link(outer.replace("_outer", "_link"), state.links[outer], "upright",
                     hardpoint(p, outer.replace("_outer", "_pivot")), BODY,
                     (outer, outer.replace("_outer", "_pivot")), outer.replace("_outer", "_pivot"))
                for outer in LOWER_LINKS)
        else:
            lower = wishbone(state, "lower", state.lower_ball_joint, carriers.loaded_arms)
        top = Joint("strut_top", state.upper_ball_joint, BODY, "upright",
                    slide=state.rotation @ strut_normals(p)[0])
        return lower + (tie_rod(state), top) + parts(state, carriers)

    def _lower_foot(self, state: StrutState) -> Expr:
        """The lower joint's foot on the lower pivots' line (the A-arm's circle centre)."""
        p = state.p
        if not self.lower_links:
            return lower_arm_circle(p)[0]
        front = hardpoint(p, "lower_front_pivot")
        axis = hardpoint(p, "lower_rear_pivot") - front
        return front + ca.dot(state.lower_ball_joint - front, axis) / ca.dot(axis, axis) * axis

    def front_view_lines(self, state: StrutState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """The lower arm's (B_L, or the lower links' virtual joint, and its foot on the arm's
        axis), and through T normal to the strut's axis in the front view."""
        axis = state.rotation @ strut_normals(state.p)[0]
        top = state.upper_ball_joint
        return ((state.lower_ball_joint, self._lower_foot(state)),
                (top, top + _normal_in_view(axis, "front")))

    def side_view_lines(self, state: StrutState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Through B_L along the lower arm's axis, and through T normal to the strut's axis in
        the side view."""
        p = state.p
        axis = state.rotation @ strut_normals(p)[0]
        return ((state.lower_ball_joint,
                 hardpoint(p, "lower_rear_pivot") - hardpoint(p, "lower_front_pivot")),
                (state.upper_ball_joint, _normal_in_view(axis, "side")))
