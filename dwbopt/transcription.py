"""The design problem as one nonlinear program (simultaneous formulation).

Decision variables ``x = [free hardpoint coordinates; q_1; …; q_N]``, ``q_j = [θ_L, θ_U, θ_P]``
the state angles of grid point j.  At every grid point (wheel stroke s_j, rack x_j):

* loop closures g(p, q_j, x_j) = 0 from :func:`dwbopt.kinematics.loop_closures`, with L and
  l_T functions of the free hardpoints at the design position;
* stroke definition Z_W(p, q_j, x_j) − Z_W0(p) = s_j.

Characteristics, including the stroke derivatives obtained by implicit differentiation of
the closures, come from :func:`dwbopt.characteristics.characteristic_exprs` — the same
expressions as ``analyze``.  Objective: Σ weight·Σ (value − target)².  Hard constraints:
bounds on characteristics at their grid points.  Packaging: box bounds on the free
coordinates.  The per-point model is one SX function, mapped over the grid and expanded.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from . import analysis as an
from . import kinematics as km
from .characteristics import QUANTITY_NAMES, characteristic_exprs
from .errors import GeometryError
from .problem import Problem

#: Half-width (rad) of the box kept around each initial state angle: wide enough for the
#: design to move (about 29°), narrow enough to keep the assembly branch.
STATE_BOX = 0.5


@lru_cache(maxsize=1)
def point_function() -> ca.Function:
    """(p, q, x_rs) → [upper closure, tie-rod closure, stroke, every characteristic]."""
    p, q, rack = km.symbols()
    exprs = characteristic_exprs(p, q, rack)
    out = ca.vertcat(km.loop_closures(p, q, rack), exprs["wheel_stroke"],
                     *[exprs[name] for name in QUANTITY_NAMES])
    return ca.Function("grid_point", [p, q, rack], [out], ["p", "q", "rack"], ["out"])


ROW = {name: 3 + i for i, name in enumerate(QUANTITY_NAMES)}


@dataclass
class ConstraintRow:
    """One row of g: what it is, for reports."""

    kind: str          # "closure", "stroke" or "characteristic"
    label: str


@dataclass
class Transcription:
    problem: Problem
    nlp: dict
    x0: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    rows: list[ConstraintRow]
    n_free: int
    values: ca.Function     # x → (n_outputs × N) per-point outputs at x
    params: ca.Function     # x → full parameter vector p

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(free coordinates, q as 3 × N)."""
        x = np.asarray(x, float).ravel()
        return x[:self.n_free], x[self.n_free:].reshape(-1, 3).T


def initial_states(problem: Problem) -> np.ndarray:
    """Closed-form analysis of the start layout at every grid point (3 × N)."""
    result = an.analyze_states(problem.start, problem.grid_racks, strokes=problem.grid_strokes)
    if result.failures:
        raise GeometryError(f"{problem.path}: the start layout cannot assemble at "
                            f"{result.failures[0].describe()}"
                            + (f" (and {len(result.failures) - 1} more states)"
                               if len(result.failures) > 1 else ""))
    return result.q


def transcribe(problem: Problem) -> Transcription:
    n_free, n = len(problem.free), problem.n_points
    x = ca.MX.sym("x", n_free + 3 * n)
    base = problem.start.params()
    select = np.zeros((len(base), n_free))
    for j, f in enumerate(problem.free):
        select[f.index, j] = 1.0
        base[f.index] = 0.0
    p = ca.DM(base) + ca.DM(select) @ x[:n_free]
    q = ca.reshape(x[n_free:], 3, n)
    out = point_function().map(n)(p, q, ca.DM(problem.grid_racks).T)

    g_parts, lbg, ubg, rows = [], [], [], []
    strokes = problem.grid_strokes
    for j in range(n):
        where = f"stroke {strokes[j]:g} mm, rack {problem.grid_racks[j]:g} mm"
        g_parts += [out[0, j], out[1, j], out[2, j] - strokes[j]]
        lbg += [0.0, 0.0, 0.0]
        ubg += [0.0, 0.0, 0.0]
        rows += [ConstraintRow("closure", f"kingpin loop at {where}"),
                 ConstraintRow("closure", f"tie-rod loop at {where}"),
                 ConstraintRow("stroke", f"wheel stroke at {where}")]
    for c in problem.constraints:
        for j in c.selection.indices:
            g_parts.append(out[ROW[c.quantity], int(j)])
            lbg.append(-np.inf if c.lower is None else c.lower)
            ubg.append(np.inf if c.upper is None else c.upper)
            rows.append(ConstraintRow("characteristic", f"{c.quantity} at stroke "
                                      f"{strokes[j]:g} mm, rack {problem.grid_racks[j]:g} mm"))
    objective = ca.MX(0)
    for t in problem.targets:
        vals = ca.horzcat(*[out[ROW[t.quantity], int(j)] for j in t.selection.indices])
        objective += t.weight * ca.sumsqr(vals - ca.DM(t.values).T)

    q0 = initial_states(problem)
    x0 = np.concatenate([[f.start for f in problem.free], q0.T.ravel()])
    lbx = np.concatenate([[f.lower for f in problem.free], (q0 - STATE_BOX).T.ravel()])
    ubx = np.concatenate([[f.upper for f in problem.free], (q0 + STATE_BOX).T.ravel()])
    nlp = {"x": x, "f": objective, "g": ca.vertcat(*g_parts)}
    values = ca.Function("grid_values", [x], [out])
    params = ca.Function("params", [x], [p])
    return Transcription(problem, nlp, x0, lbx, ubx, np.array(lbg), np.array(ubg), rows, n_free,
                         values, params)
