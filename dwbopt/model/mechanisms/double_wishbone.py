"""The double-wishbone corner (paper, ch. 3.2-3.4): the first mechanism.

States ``[θ_L, θ_U, θ_P]`` (``lower_arm_angle``, ``upper_arm_angle``, ``upright_angle``); with
the rocker's angle carried by the design NLP, ``rocker_angle`` (φ_R) as a fourth.

* θ_L: lower arm rotation about the axis C_L→A_L (the paper's θ_L of eq. 12), right-handed
  on a left corner and left-handed on a right one, so that on both sides positive θ_L moves the
  ball joint B_L down (rebound) when the arm's front pivot is ahead of its rear one.  The
  driving coordinate.
* θ_U: upper arm rotation about C_U→A_U (right-handed), zero at design.
* θ_P: upright rotation about the kingpin B_L→B_U (right-handed), zero at design.  The
  upright is first carried by the smallest rotation that takes the design kingpin direction
  onto the current one, then turned by θ_P about it (same map as eqs. 23-31).

Closures, named (the design NLP's row blocks):

* ``kingpin_loop``: |B_U − B_L|² = L²    (kingpin length L, eqs. 18-20)
* ``tie_rod_loop``: |K − S_B|² = l_T²    (tie-rod length l_T, eqs. 32-34)
* ``rod_loop``, added by the rocker part when its angle is a state:
  |rod_outboard − rod_inboard(φ_R)|² = l_R²

For analysis the closures are solved in closed form (circle-sphere intersections) on the
branch continuous with the design position; the paper's Newton-Raphson (eqs. 21, 34) is kept
only as a benchmark baseline.  The steering axis is the kingpin B_L→B_U; the front- and
side-view lines are the arms' (through each ball joint and its arm's axis).
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass

import casadi as ca

from ..geometry import (
    aligning_rotation,
    axis_rotation,
    circle_about_axis,
    circle_sphere_angle,
    design_branch,
    point_on_circle,
    unit,
)
from ..kinematics import (
    arm_axis,
    contact_offset,
    design_spindle,
    design_wheel_centre,
    hardpoint,
    length_residual,
    rack_point,
    rocker_circle,
    rod_length,
    setting,
    side,
    tire_radius,
)
from ..points import DOUBLE_WISHBONE_POINTS
from ..statics import Carriers, Connection, parts, tie_rod, wishbone
from . import Closure, Mechanism
from .state import ROD_LOOP, UprightState

Expr = ca.SX | ca.MX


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
class CornerState(UprightState):
    """The double wishbone's state (:class:`UprightState`), with the arms' turns that carry
    the points riding on them."""

    _: KW_ONLY
    theta_l: Expr          # σ·θ_L, the lower arm's turn
    theta_u: Expr

    def body_rotation(self, body: str) -> Expr | None:
        """The arms turn by θ_L and θ_U about their pivot axes (right-handed, front → rear)."""
        if body in ("lower_arm", "upper_arm"):
            arm = body.removesuffix("_arm")
            return arm_rotation(self.p, arm, self.theta_l if arm == "lower" else self.theta_u)
        return super().body_rotation(body)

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


def corner_state(p: Expr, q: Expr, rack: Expr, rocker_state: bool = False) -> CornerState:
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
                       w + contact_offset(spindle, tire_radius(p)), rot, theta_l=theta_l,
                       theta_u=theta_u, rocker_state=q[3] if rocker_state else None)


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




def arm_rotation(p: Expr, arm: str, angle: Expr) -> Expr:
    """An arm's rotation from design when it has turned by ``angle`` about its pivot axis
    (right-handed, front → rear): what carries the points on it (``point_on_circle``)."""
    return axis_rotation(unit(arm_axis(p, arm)), angle)


KINGPIN_LOOP = Closure("kingpin_loop", "kingpin loop", "upper_closure",
                       "the upper arm cannot reach the lower ball joint (kingpin loop "
                       "|B_U − B_L| = L)")
TIE_ROD_LOOP = Closure("tie_rod_loop", "tie-rod loop", "tie_rod_closure",
                       "the tie rod cannot reach the rack end (tie-rod loop |K − S_B| = l_T)")


@dataclass(frozen=True)
class DoubleWishbone(Mechanism):
    """The paper's corner: two A-arms, the upright on two ball joints, the tie rod to the rack.
    ``rocker_state``: the rocker's angle φ_R is a fourth state, closed by the rod's loop (the
    design NLP's way), instead of solved in closed form."""

    rocker_state: bool = False
    type = "double_wishbone"
    points = DOUBLE_WISHBONE_POINTS
    driving_angle_column = "lower_arm_angle"

    @property
    def states(self) -> tuple[str, ...]:   # type: ignore[override]
        arms = ("lower_arm_angle", "upper_arm_angle", "upright_angle")
        return arms + (("rocker_angle",) if self.rocker_state else ())

    @property
    def closures(self) -> tuple[Closure, ...]:   # type: ignore[override]
        return (KINGPIN_LOOP, TIE_ROD_LOOP) + ((ROD_LOOP,) if self.rocker_state else ())

    def state(self, p: Expr, q: Expr, rack: Expr) -> CornerState:
        return corner_state(p, q, rack, self.rocker_state)

    def residuals(self, p: Expr, q: Expr, rack: Expr) -> dict[str, Expr]:
        st = self.state(p, q, rack)
        out = {KINGPIN_LOOP.name: length_residual(st.upper_ball_joint - st.lower_ball_joint,
                                                  kingpin_length(p)),
               TIE_ROD_LOOP.name: length_residual(st.tie_rod_outer - st.tie_rod_inner,
                                                  tie_rod_length(p))}
        if self.rocker_state:
            out[ROD_LOOP.name] = length_residual(st.rod_outboard - st.rod_inboard, rod_length(p))
        return out

    @property
    def has_closed_form(self) -> bool:
        return not self.rocker_state

    def closed_form(self, p: Expr, drive: Expr, rack: Expr) -> tuple[Expr, dict[str, Expr]]:
        q, reach = closed_form_angles(p, drive, rack)
        return q, {KINGPIN_LOOP.name: reach[0], TIE_ROD_LOOP.name: reach[1]}

    def steering_axis(self, state: CornerState) -> tuple[Expr, Expr]:
        """The kingpin: through B_U, along B_U − B_L."""
        return state.upper_ball_joint, state.upper_ball_joint - state.lower_ball_joint

    def load_path(self, state: CornerState, carriers: Carriers) -> tuple[Connection, ...]:
        """Each A-arm (two two-force legs, or a body when a part rides on it), the tie rod and
        the actuation's members."""
        return (wishbone(state, "lower", state.lower_ball_joint, carriers.loaded_arms)
                + wishbone(state, "upper", state.upper_ball_joint, carriers.loaded_arms)
                + (tie_rod(state),) + parts(state, carriers))

    def front_view_lines(self, state: CornerState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Each ball joint and its foot on its arm's axis (the arm's plane seen end on)."""
        p = state.p
        return ((state.lower_ball_joint, lower_arm_circle(p)[0]),
                (state.upper_ball_joint, upper_arm_circle(p)[0]))

    def side_view_lines(self, state: CornerState) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
        """Through each ball joint, along its arm's pivot axis."""
        p = state.p
        return ((state.lower_ball_joint, arm_axis(p, "lower")),
                (state.upper_ball_joint, arm_axis(p, "upper")))
