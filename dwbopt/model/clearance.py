"""Packaging over the motion: each member's clearance to the wheel, the chassis and the other
members, its rod ends' misalignment and the driveshaft's plunge and joint angles, at one
corner state, as CasADi expressions (:mod:`dwbopt.model.distances`).

The members are the two-force members of the mechanism's load path (its wishbone legs, links,
tie rod, pushrod, drop link) and the damper (a MacPherson's strut), each a capsule of the
diameter its layout's envelopes give.  Envelopes carried by the upright (the rim, the caliper)
move with it: a point X0 given at the design position is at W + R·(X0 − W0) at a state of
wheel centre W and upright rotation R.

The quantities (the problem files' names):

* ``clearance.A.B``: the clearance of pair A–B (mm; surface to surface, negative: they
  interfere), A a member, B a member or an envelope (``rim``, ``caliper``, ``driveshaft``, a
  chassis keep-out's name); ``clearance.min``: the least of every pair's;
* ``misalignment.MEMBER.POINT``: the angle (deg) between a member's axis at the state and at the
  design position, seen from the body its end ``POINT`` is mounted on (the body, the rack, the
  upright, an arm, the rocker, the bar's lever: :meth:`UprightState.body_rotation`): how far
  the rod end there swings; ``misalignment.lower_arm.lower_ball_joint`` (and the upper): an
  arm's ball joint, the stud's axis (the design kingpin's direction, in the upright) seen from
  the arm;
* ``driveshaft.plunge``: its length less its design length (mm, positive: it extends);
  ``driveshaft.inner_angle``: the angle of the shaft to its inboard joint's axis;
  ``driveshaft.outer_angle``: to the spindle axis (deg).

Pairs: every member with every envelope and with every other member, less those attached to
each other (sharing a joint; a part riding on the arm a wishbone leg belongs to; or with an end
within their radii and :data:`ATTACHED` mm of the other at the design position) and those the
envelopes' ``ignore`` names.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from .actuation import Actuation
from .distances import segment_box, segment_in_barrel, segment_plane, segment_segment
from .envelopes import (
    CALIPER,
    DRIVESHAFT,
    DRIVESHAFT_QUANTITIES,
    RIM,
    Box,
    Envelopes,
    Plane,
    Tube,
    clearance_name,
    is_packaging_name,
)
from .kinematics import design_wheel_centre, hardpoint
from .layout import Layout
from .mechanisms import Mechanism
from .statics import Carriers, Link

Expr = ca.SX | ca.MX
#: An end this close to another shape (mm, beyond both radii) at design is mounted on it.
ATTACHED = 1.0
DEG = 180.0 / np.pi


@dataclass(frozen=True)
class Member:
    """A member's capsule: its name, its ends' point names and the body each is mounted on."""

    name: str
    ends: tuple[str, str]
    bodies: tuple[str, str]
    diameter: float
    arm: str = ""      # a wishbone leg's arm (``lower_arm``): a part riding on it is attached


def _geometry_carriers(layout: Layout) -> Carriers:
    """Carriers that lay every arm out as two legs: the parts ride on a member named
    ``member`` (which member it is matters to the loads, not to the geometry)."""
    act = layout.actuation
    return Carriers("member", layout.has("spring"), act.type if act.rocker else "",
                    "member" if act.rocker else "",
                    "member" if layout.has("anti_roll_bar") else "")


def _point_to_segment(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    t = float(np.clip((x - a) @ d / max(float(d @ d), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(x - a - t * d))


@dataclass(frozen=True)
class Packaging:
    """A corner's members, envelopes and pairs (from its layout, :func:`packaging`); a
    hashable value, so that functions built from it are cached by it."""

    envelopes: Envelopes
    carriers: Carriers
    members: tuple[Member, ...]
    pairs: tuple[tuple[str, str], ...]
    joints: tuple[tuple[str, str], ...]      # (member, end point) with a misalignment

    @cached_property
    def quantities(self) -> tuple[str, ...]:
        """Every packaging quantity of the corner, in report order."""
        out = [clearance_name(a, b) for a, b in self.pairs]
        if self.pairs:
            out.append("clearance.min")
        out += [f"misalignment.{m}.{p}" for m, p in self.joints]
        if self.envelopes.driveshaft is not None:
            out += DRIVESHAFT_QUANTITIES
        return tuple(out)

    def pair_of(self, name: str) -> tuple[str, str] | None:
        """The pair ``clearance.A.B`` names (either order), or None."""
        parts = name.split(".")
        if len(parts) != 3 or parts[0] != "clearance":
            return None
        for pair in ((parts[1], parts[2]), (parts[2], parts[1])):
            if pair in self.pairs:
                return pair
        return None

    def canonical(self, name: str) -> str:
        """``name`` with a pair in the order the corner lists it."""
        pair = self.pair_of(name)
        return clearance_name(*pair) if pair else name

    # -- at a state --------------------------------------------------------------------

    def segments(self, mechanism: Mechanism, p: Expr, q: Expr, rack: Expr
                 ) -> tuple[object, dict[str, tuple[Expr, Expr, float]]]:
        """(the state, each member's and envelope's (end, end, radius) at it; the rim's entry
        is (centre, axis, radius of its barrel), a plane's (point, normal, 0), a box's
        (lower, upper, 0))."""
        state = mechanism.state(p, q, rack)
        links = {c.name: c for c in mechanism.load_path(state, self.carriers) if isinstance(c, Link)}
        out: dict[str, tuple[Expr, Expr, float]] = {}
        for m in self.members:
            if m.name in ("damper", "strut") and self.carriers.separate_spring:
                a, b = state.damper_arm, state.damper_body
            else:
                link = links[_link_name(m.name, self.carriers)]
                a, b = link.a, link.b
            out[m.name] = (a, b, m.diameter / 2)
        env = self.envelopes
        w, rot = state.wheel_centre, state.rotation
        w0 = design_wheel_centre(p)

        def carried(x) -> Expr:
            return w + rot @ (ca.DM(x) - w0)

        if env.rim is not None:
            out[RIM] = (w + env.rim.offset * state.spindle, state.spindle, env.rim.inner_diameter / 2)
        if env.caliper is not None:
            out[CALIPER] = (carried(env.caliper.a), carried(env.caliper.b), env.caliper.diameter / 2)
        if env.driveshaft is not None:
            out[DRIVESHAFT] = (ca.DM(env.driveshaft.inner), w, env.driveshaft.diameter / 2)
        for s in env.chassis:
            if isinstance(s, Tube):
                out[s.name] = (ca.DM(s.a), ca.DM(s.b), s.diameter / 2)
            elif isinstance(s, Plane):
                out[s.name] = (ca.DM(s.point), ca.DM(s.normal), 0.0)
            else:
                out[s.name] = (ca.DM(s.lower), ca.DM(s.upper), 0.0)
        return state, out

    def pair_clearance(self, shapes: dict, a: str, b: str) -> tuple[Expr, Expr, Expr]:
        """(clearance of pair a–b, the nearest point on a, the nearest point on b)."""
        a0, a1, ra = shapes[a]
        kind = self.kind(b)
        if kind == "rim":
            centre, axis, radius = shapes[b]
            value, at = segment_in_barrel(a0, a1, centre, axis, radius, self.envelopes.rim.width)
            v = at - centre
            foot = centre + ca.dot(v, axis) * axis
            radial = v - ca.dot(v, axis) * axis
            wall = foot + radius * radial / ca.sqrt(ca.dot(radial, radial) + 1e-24)
            return value - ra, at, wall
        if kind == "plane":
            point, normal, _ = shapes[b]
            value, at = segment_plane(a0, a1, point, normal)
            return value - ra, at, at - ca.dot(at - point, normal) * normal
        if kind == "box":
            lower, upper, _ = shapes[b]
            value, at = segment_box(a0, a1, lower, upper)
            return value - ra, at, ca.fmin(ca.fmax(at, lower), upper)
        b0, b1, rb = shapes[b]
        value, pa, pb = segment_segment(a0, a1, b0, b1)
        return value - ra - rb, pa, pb

    def kind(self, name: str) -> str:
        """What a member or envelope is: ``rim``, a keep-out's kind (``tube``, ``plane``,
        ``box``), or ``segment`` (a member, the caliper, the driveshaft)."""
        if name == RIM:
            return "rim"
        shape = next((s for s in self.envelopes.chassis if s.name == name), None)
        return shape.kind if shape is not None else "segment"

    def exprs(self, mechanism: Mechanism, p: Expr, q: Expr, rack: Expr,
              names: set[str] | tuple[str, ...]) -> dict[str, Expr]:
        """Each packaging quantity of ``names`` at the state (p, q, rack) of ``mechanism``."""
        names = [n for n in names if is_packaging_name(n)]
        if not names:
            return {}
        state, shapes = self.segments(mechanism, p, q, rack)
        out: dict[str, Expr] = {}
        wanted = {self.pair_of(n) for n in names if self.pair_of(n)}
        if "clearance.min" in names:
            wanted |= set(self.pairs)
        values = {pair: self.pair_clearance(shapes, *pair)[0] for pair in self.pairs if pair in wanted}
        for n in names:
            pair = self.pair_of(n)
            if pair is not None:
                out[n] = values[pair]
            elif n == "clearance.min":
                out[n] = ca.mmin(ca.vertcat(*values.values()))
            elif n.startswith("misalignment."):
                _, member, point = n.split(".")
                out[n] = self._misalignment(state, shapes, member, point, p)
            else:
                out[n] = self._driveshaft(state, shapes, n)
        return out

    def _misalignment(self, state, shapes: dict, member: str, point: str, p: Expr) -> Expr:
        """The angle between an axis now, seen from the body its joint is mounted on, and at
        design: a member's axis at its end ``point``; or, for an arm's ball joint
        (``member`` the arm), the stud's axis (the design kingpin's direction, fixed in the
        upright) seen from the arm that holds the joint's housing."""
        if member.endswith("_arm"):
            design = _unit(hardpoint(p, "upper_ball_joint") - hardpoint(p, "lower_ball_joint"))
            axis = state.body_rotation(member).T @ state.rotation @ design
        else:
            m = next(x for x in self.members if x.name == member)
            a, b, _ = shapes[member]
            axis = state.body_rotation(m.bodies[m.ends.index(point)]).T @ _unit(b - a)
            design = _unit(hardpoint(p, m.ends[1]) - hardpoint(p, m.ends[0]))
        gap = axis - design
        # 2·asin(|u − u0|/2), with a finite derivative where the two coincide (at design).
        return 2 * DEG * ca.asin(ca.sqrt(ca.dot(gap, gap) + 1e-24) / 2)

    def _driveshaft(self, state, shapes: dict, name: str) -> Expr:
        inner, outer, _ = shapes[DRIVESHAFT]
        shaft = outer - inner
        length = ca.norm_2(shaft)
        if name == "driveshaft.plunge":
            w0 = design_wheel_centre(state.p)
            return length - ca.norm_2(w0 - inner)
        u = shaft / length
        ref = (ca.DM(self.envelopes.driveshaft.inner_axis) if name == "driveshaft.inner_angle"
               else state.spindle)
        return DEG * ca.atan2(ca.norm_2(ca.cross(u, ref)) + 1e-300, ca.dot(u, ref))


def _unit(v: Expr) -> Expr:
    return v / ca.norm_2(v)


def _link_name(member: str, carriers: Carriers) -> str:
    """The load path's name of a member (its damper unit is the spring's link there)."""
    if member in ("damper", "strut") and not carriers.separate_spring:
        return "spring"
    return member


def packaging(layout: Layout) -> Packaging | None:
    """The packaging of ``layout``'s corner, None when it gives no envelopes."""
    env = layout.envelopes
    if env is None:
        return None
    carriers = _geometry_carriers(layout)
    members, joints = _structure(layout.mechanism, carriers, layout.actuation,
                                 layout.has("damper"), layout.corner_type, env,
                                 frozenset(layout.hardpoints))
    return Packaging(env, carriers, members, _pairs(layout, members, env), joints)


@lru_cache(maxsize=32)
def _structure(mech: Mechanism, carriers: Carriers, act: Actuation, has_damper: bool,
               corner_type: str, env: Envelopes, hardpoints: frozenset[str]
               ) -> tuple[tuple[Member, ...], tuple[tuple[str, str], ...]]:
    """(the members, the joints with a misalignment) of a corner: what the mechanism's load
    path says, built once per kind of corner (the pairs follow from its numbers)."""
    state = mech.state(*mech.symbols())
    bodies = {pt.name: pt.body for pt in mech.points}
    members: list[Member] = []
    for c in mech.load_path(state, carriers):
        if not isinstance(c, Link):
            continue
        name = c.name
        if name == "spring" and not carriers.separate_spring:
            if not has_damper:
                continue            # a stand-in: the layout has no damper
            name = "strut" if corner_type == "macpherson" else "damper"
        ends = c.ends
        arm = bodies.get(c.joint, "") if c.joint else ""
        members.append(Member(name, ends, tuple(_body(bodies.get(e, "body"), e, act)
                                                for e in ends), env.diameter(name), arm))
    if carriers.separate_spring:
        ends = (state.damper_arm_name, state.damper_body_name)
        name = "strut" if corner_type == "macpherson" else "damper"
        members.append(Member(name, ends, tuple(_body(bodies.get(e, "body"), e, act)
                                                for e in ends), env.diameter(name)))
    names = [m.name for m in members]
    for key, _ in env.members:
        if key not in names:
            raise ValueError(f"envelopes.members.{key}: this corner has no such member (its "
                             f"members: {', '.join(names)})")
    for pair in env.ignore:
        for name in pair:
            if name not in set(names) | set(env.shapes):
                raise ValueError(f"envelopes.ignore: '{name}' is no member or envelope of this "
                                 "corner")
    turning = {body for body in ("body", "rack", "upright", "lower_arm", "upper_arm", "rocker",
                                 "bar") if state.body_rotation(body) is not None}
    # A wishbone leg's ends are the arm's (its ball joint and a bushed pivot), not rod ends.
    # A MacPherson's strut is the upright's own: its lower end is no joint.
    joints = tuple((m.name, e) for m in members if not m.arm
                   for e, body in zip(m.ends, m.bodies, strict=True) if body in turning
                   and not (m.name == "strut" and e == state.damper_arm_name))
    # Each arm's ball joint, its housing in the arm and its stud in the upright.
    joints += tuple((pt.body, pt.name) for pt in mech.points if pt.name.endswith("_ball_joint")
                    and pt.body.endswith("_arm") and pt.name in hardpoints
                    and state.body_rotation(pt.body) is not None)
    return tuple(members), joints


def _body(declared: str, end: str, act) -> str:
    """The body a member's end is mounted on: a part's point rides on its actuation member."""
    if declared != "member":
        return declared
    if end.startswith("rod_"):
        return act.rod_on
    if end.startswith("droplink"):
        return act.droplink_on
    return act.damper_member


def _pairs(layout: Layout, members: list[Member], env: Envelopes) -> tuple[tuple[str, str], ...]:
    """Every member with every envelope and every later member, less the attached and the
    ignored (see the module's text)."""
    point = layout.point
    seg = {m.name: (point(m.ends[0]), point(m.ends[1]), m.diameter / 2) for m in members}
    out: list[tuple[str, str]] = []

    def ignored(a: str, b: str) -> bool:
        return frozenset((a, b)) in env.ignore

    def touches(m: Member, a: np.ndarray, b: np.ndarray, radius: float) -> bool:
        a0, a1, ra = seg[m.name]
        ends_near = min(_point_to_segment(a0, a, b), _point_to_segment(a1, a, b),
                        _point_to_segment(a, a0, a1), _point_to_segment(b, a0, a1))
        return ends_near <= ra + radius + ATTACHED

    for i, m in enumerate(members):
        if env.rim is not None and not ignored(m.name, RIM):
            out.append((m.name, RIM))
        if env.caliper is not None and not ignored(m.name, CALIPER) and not touches(
                m, np.array(env.caliper.a), np.array(env.caliper.b), env.caliper.diameter / 2):
            out.append((m.name, CALIPER))
        if env.driveshaft is not None and not ignored(m.name, DRIVESHAFT) and not touches(
                m, np.array(env.driveshaft.inner), layout.wheel_centre, env.driveshaft.diameter / 2):
            out.append((m.name, DRIVESHAFT))
        for s in env.chassis:
            if ignored(m.name, s.name):
                continue
            if isinstance(s, Tube) and touches(m, np.array(s.a), np.array(s.b), s.diameter / 2):
                continue
            if isinstance(s, Box):
                lo, hi = np.array(s.lower) - ATTACHED, np.array(s.upper) + ATTACHED
                a0, a1, _ = seg[m.name]
                if any(np.all((x >= lo) & (x <= hi)) for x in (a0, a1)):
                    continue
            out.append((m.name, s.name))
        for other in members[i + 1:]:
            if set(m.ends) & set(other.ends) or ignored(m.name, other.name):
                continue
            if (m.arm and m.arm in other.bodies) or (other.arm and other.arm in m.bodies):
                continue        # a part riding on the arm this leg makes
            if touches(m, *seg[other.name]):
                continue
            out.append((m.name, other.name))
    for shape in (CALIPER, DRIVESHAFT):      # what the upright carries against the chassis
        if shape not in env.shapes:
            continue
        for s in env.chassis:
            if not ignored(shape, s.name):
                out.append((shape, s.name))
    return tuple(out)
