"""The moving points of one corner state, whatever mechanism carries the upright.

A mechanism builds the upright (its rotation from design, the ball joints or virtual joints of
its kingpin, the tie-rod joint and the wheel) and says where a part's point rides
(:meth:`UprightState.on_member`); the parts attached to it — the rocker, the damper and a
separate spring, the anti-roll bar's lever — follow from there, the same for every mechanism.
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass
from functools import cached_property
from typing import ClassVar

import casadi as ca

from ..geometry import axis_rotation, point_on_circle, unit
from ..kinematics import (
    PART_FAILURES,
    droplink_length,
    hardpoint,
    lever_circle,
    lever_turn,
    rocker_circle,
    rod_length,
)
from . import Closure

Expr = ca.SX | ca.MX

#: The rocker part's closure, when the design NLP carries its angle as a state.
ROD_LOOP = Closure("rod_loop", "rod loop", "", PART_FAILURES["rocker"], part="rocker")


@dataclass
class UprightState:
    """Every moving point of the corner at one state, as CasADi expressions (mm).

    The upright and the wheel are built with the state; the actuation's points, the rocker's
    and the anti-roll bar lever's angles (rad, from design) and their loops' cosine arguments
    (magnitude above 1: that loop cannot close) only when asked for, so that the loop closures
    and the quantities that do not need them cost nothing more.  ``lower_ball_joint`` and
    ``upper_ball_joint`` are the ends of the kingpin the mechanism reports (a five-link's
    virtual joints)."""

    p: Expr
    lower_ball_joint: Expr
    upper_ball_joint: Expr
    tie_rod_outer: Expr
    tie_rod_inner: Expr
    spindle_point: Expr
    wheel_centre: Expr
    spindle: Expr
    contact_point: Expr
    rotation: Expr         # the upright's, from design
    _: KW_ONLY
    rocker_state: Expr | None = None   # φ_R when the state carries it (else the closed form)
    #: The name of the damper's body mount (a MacPherson's is its strut's top mount).
    damper_body_name: ClassVar[str] = "damper_body"
    damper_arm_name: ClassVar[str] = "damper_arm"

    def on_member(self, name: str, prefix: str, rocker: Expr | None = None) -> Expr:
        """Where ``name`` is when it rides on the member that the ``prefix_on_*`` flags name
        (``rocker``: the rocker's angle, where it may ride on it)."""
        raise NotImplementedError

    def body_rotation(self, body: str) -> Expr | None:
        """The rotation from design of ``body`` (a name of :data:`dwbopt.model.points.BODIES`)
        at this state: the body and the rack do not turn, the upright turns by
        :attr:`rotation`, the rocker and the bar's lever about their axes; a mechanism with
        arms adds theirs; None for a body it does not know."""
        p = self.p
        if body in ("body", "rack"):
            return ca.DM.eye(3)
        if body == "upright":
            return self.rotation
        if body in ("rocker", "bar"):
            a, b = (("rocker_axis_a", "rocker_axis_b") if body == "rocker"
                    else ("arb_axis_a", "arb_axis_b"))
            axis = unit(hardpoint(p, b) - hardpoint(p, a))
            return axis_rotation(axis, self.rocker_angle if body == "rocker" else self.lever_angle)
        return None

    # The five-link's link joints: for the other mechanisms, their ball joints (a double
    # wishbone is the five-link whose link pairs meet there).
    @property
    def upper_front_outer(self) -> Expr:
        return self.upper_ball_joint

    @property
    def upper_rear_outer(self) -> Expr:
        return self.upper_ball_joint

    @property
    def lower_front_outer(self) -> Expr:
        return self.lower_ball_joint

    @property
    def lower_rear_outer(self) -> Expr:
        return self.lower_ball_joint

    @property
    def strut_lower(self) -> Expr:
        """A MacPherson's strut point: for the other mechanisms, their lower ball joint."""
        return self.lower_ball_joint

    @cached_property
    def rod_outboard(self) -> Expr:
        return self.on_member("rod_outboard", "rod")

    @cached_property
    def _rocker(self) -> tuple[Expr, Expr]:
        """The rocker's angle: the state's φ_R (its closure is the mechanism's ``rod_loop``, so
        its reach is not asked), or turned until the rod from its member keeps its length
        (closed form)."""
        if self.rocker_state is not None:
            return self.rocker_state, 0 * self.rocker_state
        return lever_turn(self.p, rocker_circle(self.p, "rod_inboard"), self.rod_outboard,
                          hardpoint(self.p, "rod_outboard"), rod_length(self.p))

    @property
    def rocker_angle(self) -> Expr:
        return self._rocker[0]

    @property
    def rocker_reach(self) -> Expr:
        return self._rocker[1]

    @cached_property
    def rod_inboard(self) -> Expr:
        return point_on_circle(*rocker_circle(self.p, "rod_inboard"), self.rocker_angle)

    @property
    def damper_body(self) -> Expr:
        """The damper's body mount."""
        return hardpoint(self.p, "damper_body")

    @cached_property
    def damper_arm(self) -> Expr:
        """The damper's moving end (eqs. 68-69 on the lower arm; or its member)."""
        return self.on_member("damper_arm", "damper", self.rocker_angle)

    @cached_property
    def spring_arm(self) -> Expr:
        return self.on_member("spring_arm", "damper", self.rocker_angle)

    @cached_property
    def droplink_end(self) -> Expr:
        return self.on_member("droplink_end", "droplink", self.rocker_angle)

    @cached_property
    def _lever(self) -> tuple[Expr, Expr]:
        """The bar's lever turned until the drop link keeps its length (closed form)."""
        return lever_turn(self.p, lever_circle(self.p), self.droplink_end,
                          hardpoint(self.p, "droplink_end"), droplink_length(self.p))

    @property
    def lever_angle(self) -> Expr:
        return self._lever[0]

    @property
    def droplink_reach(self) -> Expr:
        return self._lever[1]

    @cached_property
    def arb_lever(self) -> Expr:
        return point_on_circle(*lever_circle(self.p), self.lever_angle)
