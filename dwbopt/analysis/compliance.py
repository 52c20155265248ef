"""The wheel's compliance over analysed states (:mod:`dwbopt.model.compliance`): the compliance
quantities of the catalogue (:data:`~dwbopt.characteristics.catalogue.COMPLIANCE_QUANTITIES`)
at each state, and under each load case the elastic toe and camber change and the toe and
camber the wheel then has (the elastokinematic curves).  The changes are linear in the load
and measured from the case named ``static`` where the cases have one (the layout's alignment
is the car's at its static load), else from the unloaded wheel."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..characteristics.catalogue import COMPLIANCE_NAMES
from ..characteristics.corner import wheel_angles
from ..model.bushings import Compliance
from ..model.compliance import check_compliance, wheel_compliance
from ..model.kinematics import side
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..model.statics import Carriers
from ..problem.grid import Grid
from ..problem.load_cases import LoadCase
from .analyze import Analysis, analyze
from .forward import folded_states_function
from .functions import on_numpy
from .loads import carriers

DEG = 180.0 / np.pi
#: The load case the elastic toe and camber changes are measured from, when there is one.
REFERENCE_CASE = "static"
#: Per kN, and per N·m (mm and N·mm inside).
KN, NM = 1000.0, 1000.0


def _turn(spindle, sign, theta):
    """(d toe, d camber) in degrees when the upright turns by the small rotation ``theta``:
    the angles' gradients in the spindle's direction times its turn θ × s."""
    s = ca.SX.sym("s", 3)
    toe, camber = wheel_angles(s, sign)
    ds = ca.cross(theta, spindle)
    rates = ca.substitute(ca.vertcat(ca.jacobian(toe, s), ca.jacobian(camber, s)), s, spindle)
    turn = DEG * (rates @ ds)
    return turn[0], turn[1]


@lru_cache(maxsize=16)
def compliance_function(mechanism: Mechanism, carried: Carriers, compliance: Compliance
                        ) -> ca.Function:
    """(p, q, rack) → the compliance quantities (:data:`COMPLIANCE_NAMES`, in order), and the
    6 × 6 compliance C_L column by column as a second output."""
    p, q, rack = mechanism.symbols()
    st = mechanism.state(p, q, rack)
    c = wheel_compliance(mechanism, carried, compliance, p, q, rack)
    sigma = side(p)
    s = st.spindle
    r, w = st.contact_point, st.wheel_centre
    inboard = ca.vertcat(-sigma, 0, 0)
    rearward = ca.DM([0.0, 1.0, 0.0])
    up = ca.DM([0.0, 0.0, 1.0])

    def response(load):
        """(the contact patch's travel, the upright's rotation) under ``load``."""
        twist = c @ load
        return twist[:3], twist[3:]

    zero = ca.DM.zeros(3)
    d_lat, th_lat = response(ca.vertcat(inboard, zero))
    d_brk, th_brk = response(ca.vertcat(rearward, zero))
    _, th_mz = response(ca.vertcat(zero, up))
    d_w, th_w = response(ca.vertcat(rearward, ca.cross(w - r, rearward)))
    _, th_w_lat = response(ca.vertcat(inboard, ca.cross(w - r, inboard)))
    toe_w_lat, camber_w_lat = _turn(s, sigma, th_w_lat)
    toe_w, camber_w = _turn(s, sigma, th_w)
    toe_lat, camber_lat = _turn(s, sigma, th_lat)
    toe_brk, camber_brk = _turn(s, sigma, th_brk)
    toe_mz, _ = _turn(s, sigma, th_mz)
    recession = ca.dot(d_w + ca.cross(th_w, w - r), rearward)
    values = {"lateral_compliance": KN * ca.dot(d_lat, inboard),
              "lateral_compliance_steer": KN * toe_lat,
              "lateral_compliance_camber": KN * camber_lat,
              "longitudinal_compliance": KN * ca.dot(d_brk, rearward),
              "braking_compliance_steer": KN * toe_brk,
              "braking_compliance_camber": KN * camber_brk,
              "centre_lateral_compliance_steer": KN * toe_w_lat,
              "centre_lateral_compliance_camber": KN * camber_w_lat,
              "centre_longitudinal_compliance_steer": KN * toe_w,
              "centre_longitudinal_compliance_camber": KN * camber_w,
              "aligning_compliance_steer": NM * toe_mz,
              "wheel_centre_recession": KN * recession}
    return ca.Function("compliance", [p, q, rack],
                       [ca.densify(ca.vertcat(*[values[n] for n in COMPLIANCE_NAMES])),
                        ca.densify(ca.vec(c))],
                       ["p", "q", "rack"], ["quantities", "matrix"])


@lru_cache(maxsize=16)
def elastic_function(mechanism: Mechanism, carried: Carriers, compliance: Compliance) -> ca.Function:
    """(p, q, rack, F_R, F_W, M) → (d toe, d camber) in degrees: the elastic turn of the wheel
    under a load case's forces (at the contact patch, at the wheel centre, a couple)."""
    p, q, rack = mechanism.symbols()
    force, centre, moment = (ca.SX.sym(n, 3) for n in ("force", "centre_force", "moment"))
    st = mechanism.state(p, q, rack)
    c = ca.reshape(compliance_function(mechanism, carried, compliance)(p, q, rack)[1], 6, 6)
    r, w = st.contact_point, st.wheel_centre
    load = ca.vertcat(force + centre, moment + ca.cross(w - r, centre))
    theta = (c @ load)[3:]
    toe, camber = _turn(st.spindle, side(p), theta)
    # Dense: a rigid corner's turn is structurally zero, and on_numpy fills dense buffers.
    return ca.Function("elastic", [p, q, rack, force, centre, moment],
                       [ca.densify(ca.vertcat(toe, camber))])


def checked_carriers(layout: Layout) -> Carriers:
    """The layout's load path carriers, its compliance checked against them (a ValueError
    naming the field, ``compliance.bushings.PICKUP: ...``)."""
    try:
        carried = carriers(layout)
    except ValueError as exc:
        raise ValueError(f"compliance: {exc}") from None
    try:
        check_compliance(layout.mechanism, carried, layout.compliance)
    except ValueError as exc:
        raise ValueError(f"compliance.{exc}") from None
    return carried


@dataclass
class ComplianceOver:
    """A layout's compliance at the assembled states of ``analysis``: ``values`` the compliance
    quantities per state; ``cases``: per load case, the elastic toe and camber change and the
    toe and camber under the load (``toe``, ``camber``, ``toe_change``, ``camber_change``)."""

    layout: Layout
    analysis: Analysis
    values: dict[str, np.ndarray]
    cases: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)


def compliance_values(layout: Layout, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
                      racks: np.ndarray, names: tuple[str, ...],
                      carried: Carriers | None = None) -> dict[str, np.ndarray]:
    """Each compliance quantity of ``names`` at the states ``q`` (``mechanism``'s states × n)
    of ``layout`` with parameter vector ``params`` (``carried``: its carriers, when known)."""
    if not names or q.shape[1] == 0:
        return {n: np.zeros(q.shape[1]) for n in names}
    f = compliance_function(mechanism, carried or carriers(layout), layout.compliance)
    rows = np.asarray(f.map(q.shape[1])(params, q, np.asarray(racks, float)[None, :])[0])
    return {n: rows[COMPLIANCE_NAMES.index(n)] for n in names}


def compliance_over(layout: Layout, grid: Grid, cases: tuple[LoadCase, ...] = ()) -> ComplianceOver:
    """The compliance of ``layout`` (it must give ``compliance:``) at every state of ``grid``
    that assembles, and its elastokinematics under ``cases``."""
    carried = checked_carriers(layout)
    a = analyze(layout, grid, quantities=("toe", "camber", "wheel_stroke"))
    return compliance_at(layout, a, carried, cases)


def compliance_at(layout: Layout, a: Analysis, carried: Carriers,
                  cases: tuple[LoadCase, ...] = ()) -> ComplianceOver:
    """:class:`ComplianceOver` at the states of ``a`` (which holds toe and camber)."""
    mech, params = layout.mechanism, layout.params()
    n = a.q.shape[1]
    out = ComplianceOver(layout, a, {k: np.zeros(0) for k in COMPLIANCE_NAMES})
    if n == 0:
        return out
    out.values = compliance_values(layout, mech, params, a.q, a.rack, COMPLIANCE_NAMES, carried)
    g = elastic_function(mech, carried, layout.compliance).map(n)
    # The layout's alignment is the car's at its static load: a case named "static" is the
    # reference the elastic changes are measured from (without one, the unloaded wheel).
    static = next((c for c in cases if c.name == REFERENCE_CASE), None)
    zero = on_numpy(g, params, a.q, a.rack[None, :], *static.vectors()) if static else 0.0
    for case in cases:
        d = on_numpy(g, params, a.q, a.rack[None, :], *case.vectors()) - zero
        out.cases[case.name] = {"toe_change": d[0], "camber_change": d[1],
                                "toe": a.values["toe"] + d[0], "camber": a.values["camber"] + d[1]}
    return out


def folded_compliance_function(layout: Layout, n: int, jit: bool = True,
                               threads: int = 2) -> ca.Function:
    """:func:`compliance_function`'s quantities in their fastest form, for many states of one
    layout: its numbers folded into the expressions, JIT-compiled where a C compiler is present,
    mapped over ``n`` states on ``threads`` threads: (q, x_rs) rows → the quantities."""
    f = compliance_function(layout.mechanism, carriers(layout), layout.compliance)
    return folded_states_function("compliance_folded", layout,
                                  lambda p, q, rack: f(p, q, rack)[0], n, jit, threads)
