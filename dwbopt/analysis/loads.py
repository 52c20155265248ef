"""Loads: the force in every member and pickup of a layout, for each load case at every state
of a stroke × rack grid.

The statics (:mod:`dwbopt.model.statics`) at a state are one linear solve over the mechanism's
load path; it is written once as a CasADi function of (p, q, rack, the case's forces) and mapped
over the grid's states.  Beside the members' and joints' forces:

* the **rack force**: the tie rod's pull on the rack along the rack's axis (N; positive pulls
  the rack towards +rack stroke), what the pinion holds;
* the **jacking force**: the vertical load on the wheel that the links, not the spring, pass to
  the body: the wheel's total vertical force less the load the spring supports,
  ``F_z − (F·v_R + F_W·dW/ds + M·ω_s)/v_Rz`` (N, positive lifts the body), W the wheel centre,
  ω_s the upright's turn per unit stroke (rack held) and v_R = dW/ds + ω_s × (R − W) the
  velocity of the wheel's point at the contact patch R (not the rate of the geometric contact
  point, which slides round the tyre as the wheel cambers; the two differ in X and Y only).
  Under a vertical force at the contact patch alone it is zero; under a lateral force F_x it
  is the classical −F_x·v_Rx/v_Rz (the tangent of the line from the contact patch to the
  front-view instant centre).  By virtual work the spring's share is T/T_1 — the spring's
  force T over its force T_1 under a unit vertical force at the contact patch — which the
  statics gives from the same factorisation, with no derivative of the motion.

A member given a **section** (:class:`~dwbopt.problem.load_cases.Section`) has its margins,
each a utilisation (failure at 1; its factor of safety is the reciprocal):

* ``buckling_utilisation`` = −T/P_E, P_E = π²·E·I/L² (Euler, both ends pinned: rod ends or
  ball joints; L the member's length at the state), positive in compression;
* ``yield_utilisation`` = |T|/(σ_y·A);
* ``rod_end_utilisation`` = |T|/(the rod end's static rating).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..model import kinematics as km
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..model.statics import Carriers, drop_link_force, solve
from ..problem.grid import Grid
from ..problem.load_cases import LoadCase, Section
from .analyze import Analysis, analyze_points
from .axle import bar_twist_in_roll
from .forward import folded_states_function
from .functions import on_numpy

N, NMM = "N", "N·mm"


def carriers(layout: Layout) -> Carriers:
    """Where ``layout``'s parts ride, for its load path; a layout without a damper (or spring)
    has nothing that holds the wheel's stroke, and no loads."""
    if not layout.has("damper"):
        raise ValueError("the layout has no damper (damper_body, damper_arm): nothing holds the "
                         "wheel's stroke, so its member loads are not determined")
    act = layout.actuation
    member = "upright" if layout.corner_type == "macpherson" else act.damper_member
    return Carriers(member, layout.has("spring"), act.type if act.rocker else "",
                    act.rod_on if act.rocker else "",
                    act.droplink_on if layout.has("anti_roll_bar") else "")


def row_index(names: tuple[tuple[str, str, str], ...]) -> dict[tuple[str, str], int]:
    """(member, quantity) → its row of :func:`load_function`."""
    return {(m, q): i for i, (m, q, _) in enumerate(names)}


def member_names(mechanism: Mechanism, carried: Carriers) -> tuple[str, ...]:
    """The two-force members of the load path, in its order."""
    return tuple(load_function(mechanism, carried)[1])


@lru_cache(maxsize=16)
def load_function(mechanism: Mechanism, carried: Carriers,
                  sections: tuple[tuple[str, Section], ...] = ()
                  ) -> tuple[tuple[tuple[str, str, str], ...], dict[str, tuple[str, str]],
                             ca.Function]:
    """((member, quantity, unit) of each row, each two-force member's ends' point names,
    (p, q, x_rs, F_R, F_W, M, bar_torque) → the rows); ``sections``: (member, its section) for
    the members whose margins are wanted (see the module's text).  ``bar_torque`` (N·mm): the
    anti-roll bar's torque against its twist (:func:`~dwbopt.model.statics.drop_link_force`),
    zero on the states of one corner (no twist); it does nothing without a bar."""
    p, q, rack = mechanism.symbols()
    force, centre_force, moment = (ca.SX.sym(n, 3) for n in ("force", "centre_force", "moment"))
    bar_torque = ca.SX.sym("bar_torque")
    st = mechanism.state(p, q, rack)
    given = {"drop_link": drop_link_force(st, bar_torque)} if carried.droplink_member else {}
    statics = solve(mechanism.load_path(st, carried), st.contact_point, st.wheel_centre, force,
                    centre_force, moment, given=given)
    rows: dict[tuple[str, str, str], ca.SX] = {}
    for name, t in statics.axial.items():
        rows[(name, "axial_force", N)] = t
    for name, section in sections:
        t, length = statics.axial[name], statics.lengths[name]
        if section.has_tube:
            euler = ca.pi ** 2 * section.youngs_modulus * section.second_moment / length ** 2
            rows[(name, "buckling_utilisation", "-")] = -t / euler
            rows[(name, "yield_utilisation", "-")] = ca.fabs(t) / (section.yield_strength
                                                                   * section.area)
        if section.rod_end_rating is not None:
            rows[(name, "rod_end_utilisation", "-")] = ca.fabs(t) / section.rod_end_rating
    for group, unit, what in ((statics.joints, N, "force"), (statics.pickups, N, "force"),
                              (statics.pickup_moments, NMM, "moment")):
        for name, v in group.items():
            for k, axis in enumerate("xyz"):
                rows[(name, f"{what}_{axis}", unit)] = v[k]
            rows[(name, what, unit)] = ca.norm_2(v)
    rows[("rack", "rack_force", N)] = ca.dot(statics.pickups["tie_rod_inner"],
                                             ca.jacobian(km.rack_point(p, rack), rack))
    # The jacking force: the vertical load less the springs' share, T/T_1 by virtual work (see
    # the module's text), T_1 the spring's force under a unit vertical contact-patch force; the
    # bar's share is the spring force its drop link relieves.
    spring = statics.axial["spring"] - sum(
        (statics.spring_per_given[n] * statics.axial[n] for n in given), ca.SX(0))
    rows[("body", "jacking_force", N)] = (force[2] + centre_force[2]
                                         - spring / statics.spring_per_vertical_load)
    names = tuple(rows)
    return names, statics.ends, ca.Function(
        "loads", [p, q, rack, force, centre_force, moment, bar_torque], [ca.vertcat(*rows.values())],
        ["p", "q", "rack", "force", "centre_force", "moment", "bar_torque"], ["loads"],
        {"cse": True})


def folded_load_function(layout: Layout, case: LoadCase, n: int, jit: bool = True,
                         threads: int = 2) -> ca.Function:
    """:func:`load_function` in its fastest form, for many states of one layout under one case:
    the layout's numbers and the case's forces folded into the expressions, JIT-compiled where a
    C compiler is present (:func:`~dwbopt.analysis.forward.jit_options`), mapped over ``n``
    states on ``threads`` threads: (q, x_rs) rows → the rows."""
    _, _, f = load_function(layout.mechanism, carriers(layout))
    forces = [ca.DM(v) for v in case.vectors()]
    return folded_states_function("loads_folded", layout,
                                  lambda p, q, rack: f(p, q, rack, *forces, 0.0), n, jit, threads)


@dataclass
class Loads:
    """Every case's loads at the assembled states of ``analysis``: ``values[case]`` an array of
    (rows × states), rows named by ``names`` (member, quantity, unit); ``rolls``: each state's
    body roll (deg towards the corner; NaN at the stroke × rack states)."""

    layout: Layout
    analysis: Analysis
    cases: tuple[LoadCase, ...]
    names: tuple[tuple[str, str, str], ...]
    ends: dict[str, tuple[str, str]]
    sections: dict[str, Section] = field(default_factory=dict)
    values: dict[str, np.ndarray] = field(default_factory=dict)
    rolls: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def members(self) -> tuple[str, ...]:
        """The two-force members, in load-path order."""
        return tuple(m for m, q, _ in self.names if q == "axial_force")

    @property
    def has_rolls(self) -> bool:
        return bool(np.isfinite(self.rolls).any())

    def row(self, member: str, quantity: str) -> int:
        return row_index(self.names)[(member, quantity)]


def _roll_states(layout: Layout, rolls: np.ndarray) -> tuple[Analysis, np.ndarray, np.ndarray]:
    """The corner at each roll point whose two wheels assemble: (its analysis there, the rolls,
    the bar's torque against its twist, N·mm)."""
    bar = layout.has("anti_roll_bar")
    rate = layout.actuation.bar_rate
    if bar and rate is None:
        raise ValueError("the anti-roll bar has no rate (anti_roll_bar.rate, N·mm/deg): in roll "
                         "it carries load, and its drop link's force is not determined")
    mine, twist = bar_twist_in_roll(layout, rolls)
    at = twist[mine.assembled]
    keep = np.isfinite(at)
    analysis = Analysis(layout, {k: v[keep] for k, v in mine.values.items()}, mine.q[:, keep],
                        mine.rack[keep], mine.failures)
    return analysis, np.asarray(rolls, float)[mine.assembled][keep], (rate or 0.0) * at[keep]


def loads(layout: Layout, grid: Grid, cases: tuple[LoadCase, ...],
          sections: dict[str, Section] | None = None) -> Loads:
    """Every member's and pickup's load for each case at each state of ``grid`` that
    assembles (the failures are the analysis'): its stroke × rack points, then its roll points
    (the opposite wheel at the opposite roll, the anti-roll bar twisted between them, its drop
    link's force from ``anti_roll_bar.rate``); with ``sections`` (member → its section), those
    members' margins too."""
    n = grid.block_size
    along = "arm_angles_deg" if grid.by == "lower_arm_angle" else "strokes"
    analysis = analyze_points(layout, grid.point_racks[:n], quantities=("wheel_stroke",),
                              **{along: grid.point_strokes[:n]})
    rolls = np.full(analysis.q.shape[1], np.nan)
    torque = np.zeros(analysis.q.shape[1])
    if len(grid.rolls):
        rolled, at, bar = _roll_states(layout, grid.rolls)
        analysis = Analysis(layout, {"wheel_stroke": np.concatenate(
            [analysis["wheel_stroke"], rolled["wheel_stroke"]])},
            np.hstack([analysis.q, rolled.q]), np.concatenate([analysis.rack, rolled.rack]),
            analysis.failures + rolled.failures)
        rolls, torque = np.concatenate([rolls, at]), np.concatenate([torque, bar])
    carried = carriers(layout)
    sized = tuple(sorted((sections or {}).items()))
    unknown = [m for m, _ in sized if m not in member_names(layout.mechanism, carried)]
    if unknown:
        raise ValueError(f"'{unknown[0]}' is not a two-force member of this corner (its members: "
                         f"{', '.join(member_names(layout.mechanism, carried))})")
    names, ends, f = load_function(layout.mechanism, carried, sized)
    m = analysis.q.shape[1]
    out = Loads(layout, analysis, tuple(cases), names, ends, dict(sized), rolls=rolls)
    if m == 0:
        out.values = {c.name: np.zeros((len(names), 0)) for c in cases}
        return out
    mapped = f.map(m)
    params = layout.params()
    for case in cases:
        out.values[case.name] = on_numpy(mapped, params, analysis.q, analysis.rack[None, :],
                                         *case.vectors(), torque[None, :])
    return out
