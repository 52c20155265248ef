"""Loads as quantities of the design NLP: a member's, joint's or pickup's load under one of the
problem's load cases (``MEMBER.KIND@CASE``), a target or a hard limit like any characteristic.

Their expressions are the analysis' own (:func:`dwbopt.analysis.loads.load_function`: the
statics of the mechanism's load path, one linear solve per state), evaluated on the NLP's
states with the case's forces as constants; so their derivatives with respect to the free
coordinates and the states are exact, in both constructions, for every mechanism.  After a
solve the same function gives their values on the re-analysed states.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..analysis.analyze import Analysis
from ..analysis.loads import carriers, load_function, member_names, row_index
from ..characteristics.catalogue import parse_load_name
from ..errors import ProblemError
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..problem.problem import Problem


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


def load_exprs(problem: Problem, mechanism: Mechanism, p, q, rack, names) -> dict:
    """Each load quantity of ``names`` at the state (p, q, rack) of ``mechanism``."""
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
        values = f(p, q, rack, force, centre, moment, 0.0)   # no roll: no bar twist
        out |= {n: values[i] for n, i in items}
    return out


def load_values(problem: Problem, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
                racks: np.ndarray) -> dict[str, np.ndarray]:
    """Each load quantity of the problem at the states ``q`` (``mechanism``'s states × points)
    and ``racks``."""
    names = load_names(problem)
    if not names or q.shape[1] == 0:
        return {n: np.zeros(q.shape[1]) for n in names}
    rows, _, f = _function(problem, mechanism)
    index = row_index(rows)
    mapped = f.map(q.shape[1])
    out: dict[str, np.ndarray] = {}
    for case in dict.fromkeys(parse_load_name(n)[2] for n in names):
        vectors = [v[:, None] for v in problem.loads.case(case).vectors()]
        values = np.asarray(mapped(params, q, np.asarray(racks, float)[None, :], *vectors, 0.0))
        for n in names:
            member, kind, c = parse_load_name(n)
            if c == case:
                out[n] = values[index[(member, kind)]]
    return out


def with_load_values(problem: Problem, layout: Layout, analysis: Analysis) -> Analysis:
    """``analysis`` of ``layout`` on the problem's grid with its load quantities added (NaN at
    the points that do not assemble)."""
    names = load_names(problem)
    if not names:
        return analysis
    n = problem.grid.size
    ok = (analysis.assembled if analysis.assembled is not None
          else np.ones(n, dtype=bool))[:n]
    values = load_values(problem, layout.mechanism, layout.params(), analysis.q[:, :int(ok.sum())],
                         problem.grid.point_racks[ok])
    for name, v in values.items():
        full = np.full(n, np.nan)
        full[ok] = v
        analysis.values[name] = full
    return analysis
