"""The wheel's compliance at one corner state: how far the upright moves and turns per unit of
load when the corner's bushings and compliant members give (:mod:`dwbopt.model.bushings`), as
CasADi expressions.

Linear and small-deflection, the links rigid but for their own axial rates.  The statics of the
load path (:mod:`dwbopt.model.statics`) give every pickup's force f_i and every member's axial
force T_m linear in the load L = (F, M) on the upright (a force F at the contact patch R and a
couple M).  The complementary energy of the elastic parts is

    U(L) = ½ Σ_i f_iᵀ C_i f_i + ½ Σ_m T_m² / k_m,

C_i a bushing's compliance (its stiffness' inverse) and k_m a member's rate.  By Castigliano's
theorem ∂U/∂L is the displacement work-conjugate to L: (δ_R, θ), the translation of the upright's
point at the contact patch and the upright's small rotation; so the wheel's compliance matrix
is the Hessian C_L = ∂²U/∂L² (6 × 6, symmetric: Maxwell–Betti).  An arm on two bushed pivots
is statically indeterminate along its pivot axis (the loads' convention splits that force
equally, :class:`~dwbopt.model.statics.SplitEqually`); here the split is the one that minimises
U (the compatible one, by the principle of least complementary energy).

A displacement of another point X of the upright is δ_R + θ × (X − R); a force F_W at the wheel
centre W is the load (F_W, (W − R) × F_W).  A toe or camber change follows from θ turning the
spindle s: ds = θ × s.
"""

from __future__ import annotations

import casadi as ca

from .bushings import Bushing, Compliance
from .geometry import unit
from .kinematics import arm_axis
from .mechanisms import Mechanism
from .parameters import CORNER, RATES, rate_name
from .statics import Carriers, Link, SplitEqually, solve

Expr = ca.SX | ca.MX
#: Pickups that take no bushing here: the rocker's bearing passes a moment, the bar's lever is
#: the bar's (it counts as the body).
NOT_BUSHED = ("rocker_pivot", "arb_lever")


def _arm_axis(mechanism: Mechanism, p: Expr, pickup: str) -> Expr | None:
    """An A-arm pivot's axis (front → rear), where the mechanism has that arm."""
    arms = {pt.body for pt in mechanism.points}
    for arm in ("lower", "upper"):
        if f"{arm}_arm" in arms and pickup in (f"{arm}_front_pivot", f"{arm}_rear_pivot"):
            return unit(arm_axis(p, arm))
    return None


def bushing_compliance(mechanism: Mechanism, p: Expr, pickup: str, bushing: Bushing) -> Expr:
    """The bushing's 3 × 3 compliance in the body frame (mm/N); its radial and axial rates are
    read from ``p`` (a design may free them)."""
    if bushing.stiffness is not None:
        return ca.inv(ca.DM(bushing.stiffness))
    radial, axial = (CORNER.get(p, rate_name(pickup, r)) for r in RATES)
    if bushing.axis is not None:
        a = ca.DM(bushing.axis) / ca.norm_2(ca.DM(bushing.axis))
    else:
        a = _arm_axis(mechanism, p, pickup)
        if a is None:
            raise ValueError(f"bushings.{pickup}.axis: this pickup is on no A-arm's pivot axis; "
                             "give the bushing's axis")
    along = a @ a.T
    return (ca.DM.eye(3) - along) / radial + along / axial


def pickup_names(mechanism: Mechanism, carriers: Carriers) -> tuple[str, ...]:
    """The body pickups a bushing may sit at."""
    p, q, rack = mechanism.symbols()
    st = mechanism.state(p, q, rack)
    zero = ca.SX.zeros(3)
    given = {"drop_link": ca.SX(0)} if carriers.droplink_member else {}
    statics = solve(mechanism.load_path(st, carriers), st.contact_point, st.wheel_centre, zero,
                    zero, zero, given=given)
    return tuple(n for n in statics.pickups if n not in NOT_BUSHED)


def check_compliance(mechanism: Mechanism, carriers: Carriers, compliance: Compliance) -> None:
    """Each bushing at a pickup of the load path, each member rate on one of its two-force
    members (a given one, the drop link, has no rate: its force is the bar's)."""
    pickups = pickup_names(mechanism, carriers)
    members = member_names(mechanism, carriers)
    p = mechanism.symbols()[0]
    for name, bushing in compliance.bushings:
        if name not in pickups:
            raise ValueError(f"bushings.{name}: not a body pickup of this corner's load path "
                             f"(its pickups: {', '.join(pickups)})")
        bushing_compliance(mechanism, p, name, bushing)
    for name, _ in compliance.members:
        if name not in members:
            raise ValueError(f"members.{name}: not a two-force member of this corner (its "
                             f"members: {', '.join(members)})")


def wheel_compliance(mechanism: Mechanism, carriers: Carriers, compliance: Compliance, p: Expr,
                     q: Expr, rack: Expr) -> Expr:
    """C_L, the 6 × 6 compliance of the upright at the contact patch (see the module's text):
    (δ_R in mm, θ in rad) per (F in N, M in N·mm)."""
    st = mechanism.state(p, q, rack)
    force, moment = ca.SX.sym("force", 3), ca.SX.sym("moment", 3)
    load = ca.vertcat(force, moment)
    path = mechanism.load_path(st, carriers)
    given = {"drop_link": ca.SX(0)} if carriers.droplink_member else {}
    statics = solve(path, st.contact_point, st.wheel_centre, force, ca.SX.zeros(3), moment,
                    given=given)
    forces = dict(statics.pickups)
    compliances = {n: bushing_compliance(mechanism, p, n, b) for n, b in compliance.bushings}
    # The redundant squeeze of an arm between two bushed pivots: t·a added to one pivot's
    # force on the body and taken from the other's, t minimising U.
    for c in path:
        if isinstance(c, SplitEqually) and c.first in compliances and c.second in compliances:
            a = c.axis / ca.norm_2(c.axis)
            c1, c2 = compliances[c.first], compliances[c.second]
            f1, f2 = forces[c.first], forces[c.second]
            t = -ca.dot(a, c1 @ f1 - c2 @ f2) / ca.dot(a, (c1 + c2) @ a)
            forces[c.first], forces[c.second] = f1 + t * a, f2 - t * a
    energy = ca.SX(0)
    for name, c_i in compliances.items():
        energy += 0.5 * ca.dot(forces[name], c_i @ forces[name])
    axial = statics.axial
    for name, rate in compliance.members:
        energy += 0.5 * axial[name] ** 2 / rate
    hessian = ca.hessian(energy, load)[0]
    # Constant in the load (U is quadratic in it): the load's symbols drop out.
    return ca.substitute(hessian, load, ca.SX.zeros(6))


def member_names(mechanism: Mechanism, carriers: Carriers) -> tuple[str, ...]:
    """The load path's two-force members (a compliant member is one of them)."""
    p, q, rack = mechanism.symbols()
    st = mechanism.state(p, q, rack)
    return tuple(c.name for c in mechanism.load_path(st, carriers)
                 if isinstance(c, Link) and not c.given)
