"""The five-link corner: the upright a rigid body located by five two-force links.

Links, each from a body pivot to a ball joint on the upright, kept at its design length:

* ``upper_front_link``: ``upper_front_pivot`` → ``upper_front_outer``
* ``upper_rear_link``: ``upper_rear_pivot`` → ``upper_rear_outer``
* ``lower_front_link``: ``lower_front_pivot`` → ``lower_front_outer``
* ``lower_rear_link``: ``lower_rear_pivot`` → ``lower_rear_outer``
* ``tie_rod_loop``: ``tie_rod_inner`` (on the rack, moving with it as in the double wishbone;
  a rear corner's toe link is the same link with the rack held) → ``tie_rod_outer``

States: the upright's pose from design, ``[Δz, Δx, Δy, φ, θ, ψ]`` — the wheel centre's
displacement (in units of :data:`POSE_UNIT`, 100 mm, so that every state is of order one as the
angles are: IPOPT scales the NLP's rows, not its variables; Δz, the heave, is the driving
coordinate) and the upright's roll, pitch and yaw (rad, R = R_z(ψ) R_y(θ) R_x(φ), about the wheel
centre).  A point fixed in the upright is at W0 + 100 mm·Δ + R (x0 − W0).  Five closures,
(|x_outer − x_pivot|² − ℓ²)/(2ℓ) each, leave one degree of
freedom at a given rack: the stroke.  There is no closed form; analysis solves the closures by
Newton's method (:mod:`dwbopt.analysis.newton`).

When the two upper links meet at one outer point and the two lower ones at another, the corner
is a double wishbone with those points as its ball joints, and every characteristic equals the
double wishbone's.  The geometry the characteristics ask of it:

* **Virtual ball joints** V_U, V_L: the midpoints of the common perpendicular of each link
  pair's lines at the state (the ball joints themselves when the links meet).  They are the
  corner's ``upper_ball_joint`` and ``lower_ball_joint`` in reports and views.
* **Steering axis** (the virtual kingpin): the upright's instantaneous screw axis under rack
  motion.  The upright's possible twists at a state, t = (ω, v_W), form a plane spanned by the
  stroke twist t_s (rack held, unit heave) and the rack twist t_r (unit rack, heave held), each
  found from the links' reciprocity u_i·v(x_i) = 0 (six linear equations, the heave row the
  sixth).  The steering axis is the member of that plane t_r + a·t_s of zero pitch, ω·v = 0,
  that is nearest the rack twist (the root of A a² + B a + C = 0, A = ω_s·v_s,
  B = ω_s·v_r + ω_r·v_s, C = ω_r·v_r, of least |a|): a pure rotation, about the line through
  W + ω×v_W/|ω|² along ω.  In the double-wishbone case the rotation about B_L B_U is in the plane
  and has zero pitch, so the axis is the kingpin.  Caster, KPI, caster trail and scrub radius
  are then the double wishbone's formulas (eqs. 61-64) on this axis: its side- and front-view
  inclinations, and where it meets the ground plane.
* **Front- and side-view lines**: each pair's virtual arm, the line from its virtual joint to
  that point's foot on the line of the pair's two body pivots (front view), and the line
  through the virtual joint along the pivots' line (side view) — the double wishbone's arm
  lines when the links meet.
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass

import casadi as ca

from ..geometry import point_on_circle
from ..kinematics import (
    contact_offset,
    design_spindle,
    design_wheel_centre,
    hardpoint,
    length_residual,
    rack_point,
    rocker_circle,
    rod_length,
    setting,
    tire_radius,
)
from ..points import FIVE_LINK_LINKS, FIVE_LINK_POINTS
from ..statics import BODY, Carriers, Connection, Link, parts, tie_rod
from . import Closure, Mechanism
from .screw import link_row, zero_pitch_axis
from .state import ROD_LOOP, UprightState

Expr = ca.SX | ca.MX

#: The unit of the pose's displacement states (mm): 100 mm, so that every state is of order one
#: (IPOPT scales the NLP's rows, not its variables).
POSE_UNIT = 100.0

STATES = ("upright_z", "upright_x", "upright_y", "upright_roll", "upright_pitch", "upright_yaw")


def _link_name(outer: str) -> str:
    return outer.replace("_outer", "_link")


LINK_CLOSURES = tuple(
    Closure(_link_name(outer), _link_name(outer).replace("_", " "), f"{_link_name(outer)}_closure",
            f"the {_link_name(outer).replace('_', ' ')} cannot reach the upright "
            f"(|{outer} − {pivot}| = link length)")
    for pivot, outer in FIVE_LINK_LINKS)
TIE_ROD_LOOP = Closure("tie_rod_loop", "tie-rod loop", "tie_rod_closure",
                       "the tie rod cannot reach the rack end (tie-rod loop |K − S_B| = l_T)")


def pose_rotation(roll: Expr, pitch: Expr, yaw: Expr) -> Expr:
    """R = R_z(ψ) R_y(θ) R_x(φ)."""
    cr, sr, cp, sp, cy, sy = (ca.cos(roll), ca.sin(roll), ca.cos(pitch), ca.sin(pitch),
                              ca.cos(yaw), ca.sin(yaw))
    return ca.vertcat(
        ca.horzcat(cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        ca.horzcat(sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        ca.horzcat(-sp, cp * sr, cp * cr))


def nearest_point(pivot_a: Expr, outer_a: Expr, pivot_b: Expr, outer_b: Expr) -> Expr:
    """The midpoint of the common perpendicular of two links' lines (their meeting point when
    they meet; for parallel links, the midpoint of their outer ends)."""
    da, db, w = outer_a - pivot_a, outer_b - pivot_b, outer_a - outer_b
    a, b, c = ca.dot(da, da), ca.dot(da, db), ca.dot(db, db)
    d, e = ca.dot(da, w), ca.dot(db, w)
    den = a * c - b * b
    parallel = den < 1e-12 * a * c
    safe = ca.if_else(parallel, 1, den)
    s, t = (b * e - c * d) / safe, (a * e - b * d) / safe
    meet = (outer_a + s * da + outer_b + t * db) / 2
    return ca.if_else(parallel, (outer_a + outer_b) / 2, meet)


@dataclass
class FiveLinkState(UprightState):
    """The five-link's state (:class:`UprightState`): the upright's pose and the links' outer
    joints.  Every part's point rides on the upright (or the damper's on the rocker)."""

    _: KW_ONLY
    outer: dict[str, Expr]        # each link's outer joint, by point name

    @property
    def upper_front_outer(self) -> Expr:
        return self.outer["upper_front_outer"]

    @property
    def upper_rear_outer(self) -> Expr:
        return self.outer["upper_rear_outer"]

    @property
    def lower_front_outer(self) -> Expr:
        return self.outer["lower_front_outer"]

    @property
    def lower_rear_outer(self) -> Expr:
        return self.outer["lower_rear_outer"]

    def carried(self, design_point: Expr) -> Expr:
        """A point fixed in the upright, from its design position."""
        w0 = design_wheel_centre(self.p)
        return self.wheel_centre + self.rotation @ (design_point - w0)

    def on_member(self, name: str, prefix: str, rocker: Expr | None = None) -> Expr:
        p = self.p
        point = self.carried(hardpoint(p, name))
        if rocker is None:
            return point
        on_rocker = setting(p, f"{prefix}_on_rocker")
        return (1 - on_rocker) * point + on_rocker * point_on_circle(*rocker_circle(p, name), rocker)


def _pair(p: Expr, outer: dict[str, Expr], arm: str) -> tuple[Expr, Expr, Expr, Expr]:
    return (hardpoint(p, f"{arm}_front_pivot"), outer[f"{arm}_front_outer"],
            hardpoint(p, f"{arm}_rear_pivot"), outer[f"{arm}_rear_outer"])


def upright_pose(p: Expr, q: Expr) -> tuple[Expr, Expr, Expr]:
    """(W, R, W0): the wheel centre and the upright's rotation at the pose ``q[:6]`` (see the
    module's text), and the design wheel centre they are taken about."""
    w0 = design_wheel_centre(p)
    return w0 + POSE_UNIT * ca.vertcat(q[1], q[2], q[0]), pose_rotation(q[3], q[4], q[5]), w0


def five_link_state(p: Expr, q: Expr, rack: Expr, rocker_state: bool = False) -> FiveLinkState:
    """The upright at pose ``q`` (see the module's text) and the rack at ``rack``."""
    w, rotation, w0 = upright_pose(p, q)

    def carried(name: str) -> Expr:
        return w + rotation @ (hardpoint(p, name) - w0)

    outer = {o: carried(o) for _, o in FIVE_LINK_LINKS}
    spindle = rotation @ design_spindle(p)
    return FiveLinkState(
        p, nearest_point(*_pair(p, outer, "lower")), nearest_point(*_pair(p, outer, "upper")),
        carried("tie_rod_outer"), rack_point(p, rack), carried("spindle_point"), w, spindle,
        w + contact_offset(spindle, tire_radius(p)), rotation, outer=outer,
        rocker_state=q[6] if rocker_state else None)


def link_length(p: Expr, pivot: str, outer: str) -> Expr:
    return ca.norm_2(hardpoint(p, outer) - hardpoint(p, pivot))


def steering_screw(state: FiveLinkState) -> tuple[Expr, Expr]:
    """The upright's zero-pitch screw nearest the rack twist (:mod:`.screw`): the four links'
    rows and the tie rod's."""
    p, w = state.p, state.wheel_centre
    rows = [link_row(w, state.outer[outer], state.outer[outer] - hardpoint(p, pivot))
            for pivot, outer in FIVE_LINK_LINKS]
    u_t = state.tie_rod_outer - state.tie_rod_inner
    rows.append(link_row(w, state.tie_rod_outer, u_t))
    return zero_pitch_axis(rows, 4, ca.dot(u_t, setting(p, "rack_axis")), w)


@dataclass(frozen=True)
class FiveLink(Mechanism):
    """Five links locate the upright (see the module's text). ``rocker_state``: the rocker's
    angle φ_R is a seventh state, closed by the rod's loop (the design NLP's way)."""

    rocker_state: bool = False
    type = "five_link"
    points = FIVE_LINK_POINTS

    @property
    def states(self) -> tuple[str, ...]:   # type: ignore[override]
        return STATES + (("rocker_angle",) if self.rocker_state else ())

    @property
    def closures(self) -> tuple[Closure, ...]:   # type: ignore[override]
        return LINK_CLOSURES + (TIE_ROD_LOOP,) + ((ROD_LOOP,) if self.rocker_state else ())

    def state(self, p: Expr, q: Expr, rack: Expr) -> FiveLinkState:
        return five_link_state(p, q, rack, self.rocker_state)

    def residuals(self, p: Expr, q: Expr, rack: Expr) -> dict[str, Expr]:
        st = self.state(p, q, rack)
        out = {c.name: length_residual(st.outer[outer] - hardpoint(p, pivot),
                                       link_length(p, pivot, outer))
               for c, (pivot, outer) in zip(LINK_CLOSURES, FIVE_LINK_LINKS, strict=True)}
        out[TIE_ROD_LOOP.name] = length_residual(st.tie_rod_outer - st.tie_rod_inner,
                                                 link_length(p, "tie_rod_inner", "tie_rod_outer"))
        if self.rocker_state:
            out[ROD_LOOP.name] = length_residual(st.rod_outboard - st.rod_inboard, rod_length(p))
        return out

    def steering_axis(self, state: FiveLinkState) -> tuple[Expr, Expr]:
        return steering_screw(state)

    def load_path(self, state: FiveLinkState, carriers: Carriers) -> tuple[Connection, ...]:
        """The four links, the tie rod and the actuation's members, every one two-force."""
        return tuple(Link(_link_name(outer), state.outer[outer], "upright",
                          hardpoint(state.p, pivot), BODY, (outer, pivot), pivot)
                     for pivot, outer in FIVE_LINK_LINKS) + (tie_rod(state),) + parts(state, carriers)

    def _virtual_arm(self, state: FiveLinkState, arm: str) -> tuple[Expr, Expr, Expr]:
        """(virtual joint, front pivot, pivot line direction)."""
        joint = state.lower_ball_joint if arm == "lower" else state.upper_ball_joint
        front = hardpoint(state.p, f"{arm}_front_pivot")
        return joint, front, hardpoint(state.p, f"{arm}_rear_pivot") - front

    def front_view_lines(self, state: FiveLinkState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Each virtual joint and its foot on its pair's pivot line."""
        out = []
        for arm in ("lower", "upper"):
            joint, front, axis = self._virtual_arm(state, arm)
            foot = front + ca.dot(joint - front, axis) / ca.dot(axis, axis) * axis
            out.append((joint, foot))
        return out[0], out[1]

    def side_view_lines(self, state: FiveLinkState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Through each virtual joint, along its pair's pivot line."""
        lines = [self._virtual_arm(state, arm) for arm in ("lower", "upper")]
        return (lines[0][0], lines[0][2]), (lines[1][0], lines[1][2])

