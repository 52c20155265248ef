"""The design problem as one nonlinear program (simultaneous formulation).

Decision variables ``x = [free hardpoint coordinates; q_1; …; q_N]``, ``q_j = [θ_L, θ_U, θ_P]``
the state angles of grid point j.  At every grid point (wheel stroke s_j, rack x_j):

* loop closures g(p, q_j, x_j) = 0 from :func:`dwbopt.model.kinematics.loop_closures`, with L
  and l_T functions of the free hardpoints at the design position;
* stroke definition Z_W(p, q_j, x_j) − Z_W0(p) = s_j.

Characteristics, including the stroke derivatives obtained by implicit differentiation of
the closures, come from :func:`dwbopt.characteristics.corner.characteristic_exprs` — the same
expressions as ``analyze``.  Objective: Σ weight·Σ (value − target)² (or the mean over the
target's points, with ``normalise: mean``).  Hard constraints:
bounds on characteristics at their grid points.  Packaging: box bounds on the free
coordinates.  The per-point model is one SX function, mapped over the grid and expanded.

The rows of g come in named blocks (:attr:`Transcription.blocks`): ``kingpin_loop``,
``tie_rod_loop`` and ``stroke`` (one row per grid point each, in grid order), then
``constraints.K`` (one row per selected point of hard constraint K).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..analysis.analyze import analyze, analyze_points
from ..characteristics.catalogue import QUANTITY_NAMES
from ..characteristics.corner import characteristic_exprs
from ..errors import GeometryError
from ..model import kinematics as km
from ..model.parameters import CORNER
from ..problem.problem import LayoutReference, Problem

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


#: Row of :func:`point_function`'s output for each characteristic.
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
    blocks: dict[str, slice]            # named row blocks of g
    target_values: list[np.ndarray]     # each target's values at its selected points
    n_free: int
    values: ca.Function     # x → (n_outputs × N) per-point outputs at x
    params: ca.Function     # x → full parameter vector p
    p0: np.ndarray | None = None          # the NLP's parameter values, if it has parameters
    derivatives: dict | None = None       # custom grad_f, jac_g, hess_lag for nlpsol

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(free coordinates, q as 3 × N)."""
        x = np.asarray(x, float).ravel()
        return x[:self.n_free], x[self.n_free:].reshape(-1, 3).T

    @property
    def n_variables(self) -> int:
        return len(self.x0)

    @property
    def n_constraints(self) -> int:
        return len(self.lbg)


def _where(problem: Problem) -> str:
    return problem.source or problem.name


def initial_states(problem: Problem) -> np.ndarray:
    """Closed-form analysis of the start layout at every grid point (3 × N)."""
    result = analyze(problem.start, problem.grid)
    if result.failures:
        raise GeometryError(f"{_where(problem)}: the start layout cannot assemble at "
                            f"{result.failures[0].describe()}"
                            + (f" (and {len(result.failures) - 1} more states)"
                               if len(result.failures) > 1 else ""))
    return result.q


def start_and_bounds(problem: Problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x0, lbx, ubx): the start layout's free coordinates and closed-form states, the
    packaging box, and each state angle boxed to ±STATE_BOX around its start."""
    q0 = initial_states(problem)
    x0 = np.concatenate([problem.start_values(), q0.T.ravel()])
    lbx = np.concatenate([[f.lower for f in problem.free], (q0 - STATE_BOX).T.ravel()])
    ubx = np.concatenate([[f.upper for f in problem.free], (q0 + STATE_BOX).T.ravel()])
    return x0, lbx, ubx


def target_values(problem: Problem) -> list[np.ndarray]:
    """Each target's values at its selected grid points; a reference layout is analysed here."""
    out = []
    for i, t in enumerate(problem.targets):
        idx = t.selection.indices(problem.grid)
        if isinstance(t.target, LayoutReference):
            ref = analyze_points(t.target.layout, problem.grid.point_racks[idx],
                                 strokes=problem.grid.point_strokes[idx])
            if ref.failures:
                raise GeometryError(f"{_where(problem)}: targets.{i}.target.layout: layout "
                                    f"{t.target.label or t.target.layout.name} cannot assemble at "
                                    f"{ref.failures[0].describe()}")
            out.append(ref[t.quantity])
        elif isinstance(t.target, tuple):
            out.append(np.array(t.target, dtype=float))
        else:
            out.append(np.full(len(idx), float(t.target)))
    return out


def _grid_outputs(problem: Problem, x: ca.MX) -> tuple[ca.MX, ca.MX]:
    """(every point's outputs of :func:`point_function`, the model's parameter vector) at x."""
    n_free, n = len(problem.free), problem.grid.size
    base = problem.start.params()
    select = np.zeros((CORNER.size, n_free))
    for j, f in enumerate(problem.free):
        select[f.index, j] = 1.0
        base[f.index] = 0.0
    p = ca.DM(base) + ca.DM(select) @ x[:n_free]
    q = ca.reshape(x[n_free:], 3, n)
    return point_function().map(n)(p, q, ca.DM(problem.grid.point_racks).T), p


def grid_values_function(problem: Problem, x: ca.MX) -> tuple[ca.Function, ca.Function]:
    """x → every point's outputs, and x → the model's parameter vector."""
    out, p = _grid_outputs(problem, x)
    return ca.Function("grid_values", [x], [out]), ca.Function("params", [x], [p])


@dataclass
class RowLayout:
    """The rows of g, shared by both constructions: per grid point a kingpin-loop, a tie-rod
    loop and a stroke row (in three blocks), then each hard constraint's rows."""

    rows: list[ConstraintRow]
    blocks: dict[str, slice]
    lbg: np.ndarray
    ubg: np.ndarray
    constrained: list[tuple[int, int, str]]   # (row, grid point, quantity) of every constraint row


LOOPS = (("kingpin_loop", "closure", "kingpin loop"), ("tie_rod_loop", "closure", "tie-rod loop"),
         ("stroke", "stroke", "wheel stroke"))


def row_layout(problem: Problem) -> RowLayout:
    grid = problem.grid
    n = grid.size
    rows, blocks, lbg, ubg, constrained = [], {}, [0.0] * (3 * n), [0.0] * (3 * n), []
    for k, (block, kind, what) in enumerate(LOOPS):
        blocks[block] = slice(k * n, (k + 1) * n)
        rows += [ConstraintRow(kind, f"{what} at {grid.label(j)}") for j in range(n)]
    for i, c in enumerate(problem.constraints):
        start = len(rows)
        for j in c.selection.indices(grid):
            constrained.append((len(rows), int(j), c.quantity))
            rows.append(ConstraintRow("characteristic", f"{c.quantity} at {grid.label(int(j))}"))
            lbg.append(-np.inf if c.lower is None else c.lower)
            ubg.append(np.inf if c.upper is None else c.upper)
        blocks[f"constraints.{i}"] = slice(start, len(rows))
    return RowLayout(rows, blocks, np.array(lbg), np.array(ubg), constrained)


def transcribe_expanded(problem: Problem) -> Transcription:
    """The NLP of ``problem`` built whole, for CasADi to expand and differentiate: the
    baseline of the structured construction (:func:`dwbopt.nlp.structured.transcribe`), kept
    for the bench and as a cross-check."""
    grid = problem.grid
    n_free, n = len(problem.free), grid.size
    x = ca.MX.sym("x", n_free + 3 * n)
    out, p = _grid_outputs(problem, x)

    layout = row_layout(problem)
    strokes = grid.point_strokes
    g_parts = ([out[0, j] for j in range(n)] + [out[1, j] for j in range(n)]
               + [out[2, j] - strokes[j] for j in range(n)]
               + [out[ROW[quantity], j] for _, j, quantity in layout.constrained])

    targets = target_values(problem)
    objective = ca.MX(0)
    for t, values in zip(problem.targets, targets, strict=True):
        idx = t.selection.indices(grid)
        vals = ca.horzcat(*[out[ROW[t.quantity], int(j)] for j in idx])
        objective += t.factor(len(idx), problem.normalise) * ca.sumsqr(vals - ca.DM(values).T)

    x0, lbx, ubx = start_and_bounds(problem)
    nlp = {"x": x, "f": objective, "g": ca.vertcat(*g_parts)}
    values = ca.Function("grid_values", [x], [out])
    params = ca.Function("params", [x], [p])
    return Transcription(problem, nlp, x0, lbx, ubx, layout.lbg, layout.ubg, layout.rows,
                         layout.blocks, targets, n_free, values, params)
