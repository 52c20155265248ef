"""Loads as quantities of the design NLP: a member's, joint's or pickup's load under one of the
problem's load cases (``MEMBER.KIND@CASE``), a target or a hard limit like any characteristic.

Their expressions are the analysis' own (:func:`dwbopt.analysis.loads.load_function`: the
statics of the mechanism's load path, one linear solve per state), evaluated on the NLP's
states with the case's forces as constants; so their derivatives with respect to the free
coordinates and the states are exact, in both constructions, for every mechanism.  After a
solve the same function gives their values on the re-analysed states.

At a roll point of a corner with an anti-roll bar the NLP carries the opposite corner (an axle
point), and the bar's torque is its rate times its twist between the two corners' levers,
:func:`bar_torque`; elsewhere the bar does not twist.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..analysis.analyze import Analysis
from ..analysis.axle import bar_twist_in_roll
from ..analysis.functions import on_numpy, state_function
from ..analysis.loads import carriers, load_function, member_names, row_index
from ..characteristics.catalogue import parse_load_name
from ..errors import ProblemError
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..problem.problem import Problem
from .transcription import bar_axes, mirror_signs


def load_names(problem: Problem) -> tuple[str, ...]:
    """Every load quantity the problem's targets and constraints ask for, in order."""
    asked = [t.quantity for t in problem.targets] + [c.quantity for c in problem.constraints]
    return tuple(dict.fromkeys(n for n in asked if parse_load_name(n) is not None))


def _function(problem: Problem, mechanism: Mechanism):
    return load_function(mechanism, carriers(problem.start), problem.loads.sections)


def check_loads(problem: Problem) -> None:
    """Each load quantity names a member, joint or pickup the problem's corner has."""
    names = load_names(problem)
    if not names:
        return
    try:
        carried = carriers(problem.start)
    except ValueError as exc:
        raise ProblemError(("start",), str(exc)) from None
    rows = {(m, q) for m, q, _ in _function(problem, problem.start.mechanism)[0]}
    for where, items in (("targets", problem.targets), ("constraints", problem.constraints)):
        for i, item in enumerate(items):
            parsed = parse_load_name(item.quantity)
            if parsed and (parsed[0], parsed[1]) not in rows:
                members = member_names(problem.start.mechanism, carried)
                raise ProblemError((where, i, "quantity"), f"this corner has no {parsed[1]} of "
                                   f"'{parsed[0]}' (its two-force members: {', '.join(members)})")


def bar_torque(problem: Problem, p, mine, theirs):
    """The anti-roll bar's torque against its twist (N·mm): its rate times ψ − (u·u')ψ', ψ this
    corner's lever turn and ψ' the opposite corner's (deg), as
    :func:`dwbopt.analysis.axle.bar_twist_in_roll` (u·u' their axes' dot product)."""
    return problem.start.actuation.bar_rate * (mine - bar_axes(p) * theirs)


def load_exprs(problem: Problem, mechanism: Mechanism, p, q, rack, names,
               torque=0.0) -> dict:
    """Each load quantity of ``names`` at the state (p, q, rack) of ``mechanism``, the bar
    resisting with ``torque`` (:func:`bar_torque`; 0: no twist)."""
    names = [n for n in names if parse_load_name(n) is not None]
    if not names:
        return {}
    rows, _, f = _function(problem, mechanism)
    index = row_index(rows)
    out, by_case = {}, {}
    for n in names:
        member, kind, case = parse_load_name(n)
        by_case.setdefault(case, []).append((n, index[(member, kind)]))
    for case, items in by_case.items():
        force, centre, moment = (ca.DM(v) for v in problem.loads.case(case).vectors())
        values = f(p, q, rack, force, centre, moment, torque)
        out |= {n: values[i] for n, i in items}
    return out


def load_values(problem: Problem, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
                racks: np.ndarray, torques: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Each load quantity of the problem at the states ``q`` (``mechanism``'s states × points)
    and ``racks``, the bar resisting with ``torques`` (N·mm per state; None: no twist)."""
    names = load_names(problem)
    if not names or q.shape[1] == 0:
        return {n: np.zeros(q.shape[1]) for n in names}
    rows, _, f = _function(problem, mechanism)
    index = row_index(rows)
    mapped = f.map(q.shape[1])
    out: dict[str, np.ndarray] = {}
    for case in dict.fromkeys(parse_load_name(n)[2] for n in names):
        vectors = problem.loads.case(case).vectors()
        twist = np.zeros(q.shape[1]) if torques is None else np.asarray(torques, float)
        values = on_numpy(mapped, params, q, np.asarray(racks, float)[None, :], *vectors,
                          twist[None, :])
        for n in names:
            member, kind, c = parse_load_name(n)
            if c == case:
                out[n] = values[index[(member, kind)]]
    return out


def nlp_torques(problem: Problem, mechanism: Mechanism, params: np.ndarray,
                q: np.ndarray, q_mirror: np.ndarray) -> np.ndarray:
    """The bar's torque (:func:`bar_torque`) at each grid point on the NLP's own states (``q``:
    every point's, ``q_mirror``: the opposite corner's at the axle points); zero but at the roll
    points of the axle points of a corner with a bar and a rate."""
    grid, axle = problem.grid, problem.axle_points
    out = np.zeros(grid.size)
    start = problem.start
    if not (start.has("anti_roll_bar") and start.actuation.bar_rate is not None):
        return out
    rolled = axle[axle >= grid.block_size]
    if not rolled.size:
        return out
    names, f = state_function(mechanism, ("arb_lever_angle",))
    k = names.index("arb_lever_angle")
    mapped = f.map(rolled.size)
    racks = grid.point_racks[rolled][None, :]
    mine = on_numpy(mapped, params, q[:, rolled], racks)[k]
    theirs = on_numpy(mapped, params * mirror_signs(), q_mirror[:, np.searchsorted(axle, rolled)],
                      racks)[k]
    p = ca.DM(params)
    out[rolled] = np.asarray(ca.DM(bar_torque(problem, p, ca.DM(mine).T, ca.DM(theirs).T))).ravel()
    return out


def with_load_values(problem: Problem, layout: Layout, analysis: Analysis) -> Analysis:
    """``analysis`` of ``layout`` on the problem's grid with its load quantities added (NaN at
    the points that do not assemble)."""
    names = load_names(problem)
    if not names:
        return analysis
    grid = problem.grid
    n = grid.size
    ok = (analysis.assembled if analysis.assembled is not None
          else np.ones(n, dtype=bool))[:n]
    torques = np.zeros(n)
    if len(grid.rolls) and layout.has("anti_roll_bar") and layout.actuation.bar_rate is not None:
        # The bar twisted between the two wheels at the roll points (NaN where the opposite
        # corner does not assemble: no load there either).
        _, twist = bar_twist_in_roll(layout, grid.rolls)
        torques[grid.block_size:] = layout.actuation.bar_rate * twist
    analysis.put(load_values(problem, layout.mechanism, layout.params(),
                             analysis.q[:, :int(ok.sum())], grid.point_racks[ok], torques[ok]), ok)
    return analysis
