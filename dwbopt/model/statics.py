"""The statics of a corner at one state: the force in every member and joint under a load on
the wheel, as CasADi expressions (one linear solve).

A mechanism lays out its **load path** (:meth:`dwbopt.model.mechanisms.Mechanism.load_path`):
the bodies that carry load (the upright always; an arm only when a part rides on it; the
rocker) and the connections between them and the body (the chassis, ``"body"``; the rack
counts as the body too: its housing and the pinion hold it):

* :class:`Link`, a two-force member (a wishbone leg, a link, the tie rod, the pushrod, the
  spring): one unknown, its axial force T, tension positive.  It pulls each end towards the
  other: T·(b − a)/|b − a| on the body at ``a``.
* :class:`Joint`, a ball joint: three unknowns, the force its ``outer`` body exerts on its
  ``inner`` one.  ``slide``: the joint slides freely along that axis (a strut through its top
  mount), so its force has no component along it.
* :class:`Pivot`, a body's bearing on the body about an axis (the rocker's): a force and a
  moment with no component along the axis.
* :class:`SplitEqually`: the convention that fixes an arm's pivot forces, which statics leaves
  open in one respect: an arm on two ball-jointed pivots may be squeezed between them along
  their axis without any other force changing.  The two pivots take equal shares of the force
  along that axis, which is the smallest pair of pivot forces (the least-squares solution).

Each body's force and moment balance (moments about its first joint, in units of
:data:`LENGTH_UNIT` so that every row is of the order of a force), with the load acting on the
upright and the rows of the joints and conventions, make a square linear system
:func:`solve` returns the solution of, by name.  The load is ``force`` at ``contact`` and
``centre_force`` at the wheel centre, plus the couple ``moment`` (N, N·mm; what the road and the
drive line exert on the wheel, all carried by the upright).

Which part is the spring: a separate spring when the corner has one (a damper carries no force
at rest); otherwise the damper unit (a coil-over, a MacPherson strut).

The anti-roll bar's **drop link** is a two-force member whose force is *given*, not solved for:
the force the bar's twist puts on it (:func:`drop_link_force`; zero when both wheels are at the
same stroke, the bar turned without twisting).  The corner's stroke is then held by the spring
and the bar together, and statics alone cannot split the load between two springs; the bar's
share follows from its twist and rate, the spring takes the rest.  The bar and its bearings
count as the body: the drop link's pull on the bar's lever is reported as a pickup force at
``arb_lever``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from .kinematics import hardpoint

Expr = ca.SX | ca.MX

#: The chassis (and the rack, held in its housing).
BODY = "body"
#: Moments enter the balance in N·(this many mm), so that their rows are of a force's order.
LENGTH_UNIT = 100.0


@dataclass(frozen=True)
class Link:
    """A two-force member from ``a`` on ``a_body`` to ``b`` on ``b_body`` (``ends``: their
    points' names); ``pickup``: the name of its end's point on the body (when one end is on
    the body), ``joint``: the name of the joint its other end shares with other links (a
    wishbone leg's ball joint), if any."""

    name: str
    a: Expr
    a_body: str
    b: Expr
    b_body: str
    ends: tuple[str, str]
    pickup: str = ""
    joint: str = ""
    #: Its axial force is given (``solve``'s ``given``), not an unknown of the balance.
    given: bool = False


@dataclass(frozen=True)
class Joint:
    """A ball joint at ``at`` between ``inner`` and ``outer``; its force is the one ``outer``
    exerts on ``inner``.  ``slide``: an axis along which the joint carries nothing."""

    name: str
    at: Expr
    inner: str
    outer: str
    slide: Expr | None = None


@dataclass(frozen=True)
class Pivot:
    """``body`` turning about ``axis`` through ``at`` on the body: a force and a moment (about
    ``at``) with none along the axis."""

    name: str
    at: Expr
    axis: Expr
    body: str


@dataclass(frozen=True)
class SplitEqually:
    """Joints ``first`` and ``second`` (named) take equal shares of the force along ``axis``."""

    first: str
    second: str
    axis: Expr


Connection = Link | Joint | Pivot | SplitEqually


@dataclass
class Statics:
    """The solution at one state, as expressions: each link's axial force (N, tension
    positive), each joint's force (N, the outer body's on the inner one), and each pickup's
    force and moment on the body (N, N·mm about the pickup)."""

    axial: dict[str, Expr] = field(default_factory=dict)
    ends: dict[str, tuple[str, str]] = field(default_factory=dict)
    lengths: dict[str, Expr] = field(default_factory=dict)
    joints: dict[str, Expr] = field(default_factory=dict)
    pickups: dict[str, Expr] = field(default_factory=dict)
    pickup_moments: dict[str, Expr] = field(default_factory=dict)
    pickup_points: dict[str, Expr] = field(default_factory=dict)
    #: The spring's axial force per N of vertical force at the contact patch (alone): by
    #: virtual work (dZ_R/ds)/(dL/ds), what the spring's share of any load is measured by.
    spring_per_vertical_load: Expr | None = None
    #: The spring's axial force per N of each given link's force (alone), by virtual work
    #: −(dℓ/ds)/(dL/ds), ℓ the given link's length with its far end held.
    spring_per_given: dict[str, Expr] = field(default_factory=dict)


def _unit(v: Expr) -> Expr:
    return v / ca.norm_2(v)


def _bodies(path: tuple[Connection, ...]) -> list[str]:
    out: list[str] = []
    for c in path:
        for b in ((c.a_body, c.b_body) if isinstance(c, Link) else (c.inner, c.outer)
                  if isinstance(c, Joint) else (c.body,) if isinstance(c, Pivot) else ()):
            if b != BODY and b not in out:
                out.append(b)
    return out


@dataclass
class _Axis:
    """A body that turns about an axis on the body: its pivot (a :class:`Pivot`) or its two
    pivots (ball :class:`Joint` s with a :class:`SplitEqually`), whose reactions follow from
    the others' loads on the body once they are known."""

    at: Expr
    axis: Expr
    pivot: Pivot | None = None
    pair: tuple[Joint, Joint] | None = None


def _axes(path: tuple[Connection, ...], bodies: list[str]) -> dict[str, _Axis]:
    """The bodies (not the upright) held to the body by one pivot, or by two pivots that split
    their axis' force equally, and by nothing else but two-force members."""
    out = {}
    for b in bodies:
        if b == "upright":
            continue
        held = [c for c in path if (isinstance(c, Pivot) and c.body == b)
                or (isinstance(c, Joint) and {c.inner, c.outer} == {b, BODY})]
        if len(held) == 1 and isinstance(held[0], Pivot):
            out[b] = _Axis(held[0].at, held[0].axis, pivot=held[0])
        elif len(held) == 2 and all(isinstance(c, Joint) and c.slide is None for c in held):
            names = {held[0].name, held[1].name}
            if any(isinstance(c, SplitEqually) and {c.first, c.second} == names for c in path):
                out[b] = _Axis(held[0].at, held[1].at - held[0].at, pair=(held[0], held[1]))
    return out


def solve(path: tuple[Connection, ...], contact: Expr, wheel_centre: Expr, force: Expr,
          centre_force: Expr, moment: Expr, condense: bool = True,
          given: dict[str, Expr] | None = None) -> Statics:
    """Every member's and joint's force of the load path ``path`` under the load (see the
    module's text).

    A body on a pivot axis (:func:`_axes`: an arm on its two pivots, the rocker) enters the
    linear system with one row, its balance of moments about that axis, in which its pivots'
    reactions do not appear; they follow afterwards from its balance of forces and of moments
    about its (first) pivot — the two pivots' shares along their axis equal.  So the system's
    unknowns are those of the upright's connections and of the members between bodies (7 for
    the paper's corner, not 13), and its solve is several times cheaper.  ``condense=False``:
    every body's six rows with its pivots' unknowns (the reference system, and what a body held
    in any other way gets).  ``given``: the axial force of each link marked ``given``, by
    name."""
    given = given or {}
    missing = [c.name for c in path if isinstance(c, Link) and c.given and c.name not in given]
    if missing:
        raise ValueError(f"the load path's {missing[0]} needs its force given")
    bodies = _bodies(path)
    if "upright" not in bodies:
        raise ValueError("a load path needs the upright")
    axes = _axes(path, bodies) if condense else {}
    held = {id(a.pivot) for a in axes.values() if a.pivot} | {
        id(j) for a in axes.values() if a.pair for j in a.pair}
    n_unknowns = sum(1 if isinstance(c, Link) and not c.given else 3 if isinstance(c, Joint)
                     else 6 if isinstance(c, Pivot) else 0 for c in path if id(c) not in held)
    x = ca.SX.sym("x", n_unknowns)
    # A given link's force as a symbol while the system is built: its column of the right-hand
    # side gives the spring's share of it; its value goes in at the end.
    g = {c.name: ca.SX.sym(c.name) for c in path if isinstance(c, Link) and c.given}
    # Each body's applied forces as (point, force) and couples, in terms of x.
    loads: dict[str, list[tuple[Expr, Expr]]] = {b: [] for b in bodies}
    couples: dict[str, list[Expr]] = {b: [] for b in bodies}
    extra_rows: list[Expr] = []
    out = Statics()
    joint_force: dict[str, Expr] = {}
    shared: dict[str, Expr] = {}
    k = 0

    def push(body: str, point: Expr, f: Expr) -> None:
        if body != BODY:
            loads[body].append((point, f))

    def pickup(name: str, at: Expr, f: Expr, m: Expr | None = None) -> None:
        out.pickup_points[name] = at
        out.pickups[name] = out.pickups.get(name, 0) + f
        if m is not None:
            out.pickup_moments[name] = out.pickup_moments.get(name, 0) + m

    for c in path:
        if id(c) in held:
            continue
        if isinstance(c, Link):
            if c.given:
                t = g[c.name]
            else:
                t = x[k]
                k += 1
            u = _unit(c.b - c.a)
            push(c.a_body, c.a, t * u)
            push(c.b_body, c.b, -t * u)
            out.axial[c.name] = t
            out.ends[c.name] = c.ends
            out.lengths[c.name] = ca.norm_2(c.b - c.a)
            if c.pickup:
                pickup(c.pickup, c.a if c.a_body == BODY else c.b, t * u if c.a_body == BODY else -t * u)
            if c.joint:   # the force the outer end's body exerts on the link, summed per joint
                shared[c.joint] = shared.get(c.joint, 0) + (
                    -t * u if c.a_body != BODY else t * u)
        elif isinstance(c, Joint):
            f = x[k:k + 3]
            k += 3
            push(c.inner, c.at, f)
            push(c.outer, c.at, -f)
            joint_force[c.name] = f
            if c.slide is not None:
                extra_rows.append(ca.dot(f, _unit(c.slide)))
            if BODY in (c.inner, c.outer):
                pickup(c.name, c.at, f if c.inner == BODY else -f)
            else:
                out.joints[c.name] = f
        elif isinstance(c, Pivot):
            f, m = x[k:k + 3], LENGTH_UNIT * x[k + 3:k + 6]
            k += 6
            # The body's bearing acts on the rocker with -f, -m (f, m act on the body).
            push(c.body, c.at, -f)
            couples[c.body].append(-m)
            extra_rows.append(ca.dot(x[k - 3:k], _unit(c.axis)))
            pickup(c.name, c.at, f, m)
    for c in path:
        if isinstance(c, SplitEqually) and c.first in joint_force:
            a = _unit(c.axis)
            extra_rows.append(ca.dot(joint_force[c.first] - joint_force[c.second], a))

    rows = []
    unit_rows = []   # the same rows' load terms under a unit vertical force at the contact patch
    others: dict[str, tuple[Expr, Expr]] = {}
    for b in bodies:
        applied_f = 0
        applied_m = 0
        ref = axes[b].at if b in axes else loads[b][0][0] if loads[b] else wheel_centre
        unit = ca.SX.zeros(1 if b in axes else 6)
        if b == "upright":
            ref = wheel_centre
            applied_f = force + centre_force
            applied_m = ca.cross(contact - ref, force) + moment
            e_z = ca.SX([0.0, 0.0, 1.0])
            unit = ca.vertcat(e_z, ca.cross(contact - ref, e_z) / LENGTH_UNIT)
        unit_rows.append(unit)
        total_f = sum((f for _, f in loads[b]), ca.SX.zeros(3)) + applied_f
        total_m = (sum((ca.cross(pt - ref, f) for pt, f in loads[b]), ca.SX.zeros(3))
                   + sum(couples[b], ca.SX.zeros(3)) + applied_m)
        if b in axes:    # the loads other than its pivots', about its first pivot
            others[b] = (total_f, total_m)
            rows.append(ca.dot(total_m, _unit(axes[b].axis)) / LENGTH_UNIT)
        else:
            rows += [total_f, total_m / LENGTH_UNIT]
    rows += extra_rows
    unit_rows.append(ca.SX.zeros(len(extra_rows)))
    residual = ca.vertcat(*rows)
    if residual.numel() != n_unknowns:
        raise ValueError(f"the load path is not statically determinate: {residual.numel()} "
                         f"balance rows for {n_unknowns} unknowns")
    # The balance is linear in x: residual = A x + r0.
    a_matrix = ca.jacobian(residual, x)
    r0 = ca.substitute(residual, x, ca.SX.zeros(n_unknowns))
    g_names = list(g)
    g_sym = ca.vertcat(*g.values()) if g else ca.SX.zeros(0)
    g_columns = [ca.jacobian(r0, g[n]) for n in g_names]
    # One factorisation for the load, the unit vertical force and each given link's unit force.
    every = ca.solve(a_matrix, -ca.horzcat(r0, ca.vertcat(*unit_rows), *g_columns))
    g_values = ca.vertcat(*(given[n] for n in g_names)) if g else ca.SX.zeros(0)
    solution = ca.substitute(every[:, 0], g_sym, g_values)

    def value(e: Expr) -> Expr:
        return ca.substitute(ca.substitute(e, x, solution), g_sym, g_values)

    for b, ax in axes.items():
        f_o, m_o = (value(v) for v in others[b])
        if ax.pivot:    # the body's bearing balances the rest: f = F_o, m = M_o on the body
            pickup(ax.pivot.name, ax.at, f_o, m_o)
            continue
        # j_f + j_r = F_o, d × j_r = M_o (d = b − a, M_o ⟂ d), equal shares along d.
        first, second = ax.pair
        d = ax.axis
        j_r = (ca.cross(m_o, d) + 0.5 * ca.dot(f_o, d) * d) / ca.dot(d, d)
        for joint, j in ((first, f_o - j_r), (second, j_r)):
            pickup(joint.name, joint.at, j if joint.inner == BODY else -j)
    if "spring" in out.axial:
        out.spring_per_vertical_load = ca.substitute(out.axial["spring"], x, every[:, 1])
        out.spring_per_given = {n: ca.substitute(out.axial["spring"], x, every[:, 2 + i])
                                for i, n in enumerate(g_names)}
    out.axial = {n: value(v) for n, v in out.axial.items()}
    out.lengths = {n: value(v) for n, v in out.lengths.items()}
    out.joints = {n: value(v) for n, v in out.joints.items()}
    out.joints.update({n: value(v) for n, v in shared.items()})
    out.pickups = {n: value(v) for n, v in out.pickups.items()}
    out.pickup_moments = {n: value(v) for n, v in out.pickup_moments.items()}
    return out


@dataclass(frozen=True)
class Carriers:
    """Which members the parts ride on (plain data, from the layout's actuation): the spring's
    (a separate spring's when ``separate_spring``, else the damper unit's) and, with a rocker,
    the rod's; ``rod``: the rod's name (``pushrod`` or ``pullrod``), '' for none;
    ``droplink_member``: the anti-roll bar's drop link's, '' without a bar."""

    spring_member: str
    separate_spring: bool = False
    rod: str = ""
    rod_member: str = ""
    droplink_member: str = ""

    @property
    def loaded_arms(self) -> frozenset[str]:
        """The arms a part rides on: bodies of the load path, not pairs of two-force legs."""
        members = ({self.spring_member} | ({self.rod_member} if self.rod else set())
                   | ({self.droplink_member} if self.droplink_member else set()))
        return frozenset(m for m in members if m.endswith("_arm"))


def tie_rod(state) -> Link:
    """The tie rod (a rear corner's toe link), from the upright to the rack."""
    return Link("tie_rod", state.tie_rod_outer, "upright", state.tie_rod_inner, BODY,
                ("tie_rod_outer", "tie_rod_inner"), "tie_rod_inner")


def wishbone(state, arm: str, ball_joint: Expr, loaded: frozenset[str]) -> tuple[Connection, ...]:
    """An A-arm (``arm``: ``lower`` or ``upper``) from its two body pivots to ``ball_joint`` on
    the upright: two two-force legs, or, when a part rides on it, a body on two pivots (their
    shares along the pivot axis split equally)."""
    front, rear = f"{arm}_front_pivot", f"{arm}_rear_pivot"
    pf, pr = hardpoint(state.p, front), hardpoint(state.p, rear)
    joint = f"{arm}_ball_joint"
    body = f"{arm}_arm"
    if body in loaded:
        return (Joint(joint, ball_joint, body, "upright"), Joint(front, pf, BODY, body),
                Joint(rear, pr, BODY, body), SplitEqually(front, rear, pr - pf))
    return (Link(f"{arm}_front_leg", ball_joint, "upright", pf, BODY, (joint, front), front, joint),
            Link(f"{arm}_rear_leg", ball_joint, "upright", pr, BODY, (joint, rear), rear, joint))


def drop_link_force(state, bar_torque: Expr) -> Expr:
    """The drop link's axial force (N, tension positive) when the bar resists its twist with
    ``bar_torque`` (N·mm; its rate times its twist, positive when this side's lever has turned
    right-handed about ``arb_axis_a`` → ``arb_axis_b`` past the other side's).

    The lever's balance about the bar's axis â: the link pulls the lever's end ``arb_lever``
    towards ``droplink_end`` (unit u), T·((arb_lever − arb_axis_a) × u)·â, against the bar's
    −bar_torque."""
    p = state.p
    a = hardpoint(p, "arb_axis_a")
    axis = _unit(hardpoint(p, "arb_axis_b") - a)
    u = _unit(state.droplink_end - state.arb_lever)
    return bar_torque / ca.dot(ca.cross(state.arb_lever - a, u), axis)


def parts(state, carriers: Carriers) -> tuple[Connection, ...]:
    """The actuation's members: the spring (see the module's text), with a rocker the rod and
    the rocker's pivot (at ``rocker_axis_a``, about the rocker's axis), and with an anti-roll bar
    its drop link (its force given: :func:`drop_link_force`)."""
    p = state.p
    out: tuple[Connection, ...] = ()
    if carriers.rod:
        a, b = hardpoint(p, "rocker_axis_a"), hardpoint(p, "rocker_axis_b")
        out += (Link(carriers.rod, state.rod_outboard, carriers.rod_member, state.rod_inboard,
                     "rocker", ("rod_outboard", "rod_inboard")),
                Pivot("rocker_pivot", a, b - a, "rocker"))
    if carriers.separate_spring:
        out += (Link("spring", state.spring_arm, carriers.spring_member,
                     hardpoint(p, "spring_body"), BODY, ("spring_arm", "spring_body"),
                     "spring_body"),)
    else:
        out += (Link("spring", state.damper_arm, carriers.spring_member, state.damper_body,
                     BODY, (state.damper_arm_name, state.damper_body_name),
                     state.damper_body_name),)
    if carriers.droplink_member:
        out += (Link("drop_link", state.droplink_end, carriers.droplink_member, state.arb_lever,
                     BODY, ("droplink_end", "arb_lever"), "arb_lever", given=True),)
    return out
