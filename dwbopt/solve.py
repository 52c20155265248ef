"""Solving a transcribed design problem with IPOPT, and checking the answer independently."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import analysis as an
from .characteristics import QUANTITY_NAMES
from .layout import Layout
from .transcription import ROW, Transcription

DEFAULT_OPTIONS = {"tol": 1e-8, "max_iter": 500, "print_level": 0, "sb": "yes"}

#: IPOPT's return statuses as a user would want them said.
STATUS_TEXT = {
    "Solve_Succeeded": "solved: optimal to the requested tolerance",
    "Solved_To_Acceptable_Level": "solved to IPOPT's acceptable (looser) tolerance",
    "Feasible_Point_Found": "a feasible layout was found, not proven optimal",
    "Infeasible_Problem_Detected": "infeasible: no layout inside the packaging box meets every "
                                   "hard constraint and loop closure",
    "Search_Direction_Becomes_Too_Small": "stopped: the solver can make no further progress "
                                          "(often a problem that is nearly infeasible)",
    "Diverging_Iterates": "failed: the iterates diverged (unbounded or badly scaled problem)",
    "User_Requested_Stop": "stopped on request",
    "Maximum_Iterations_Exceeded": "not converged: the iteration limit (solver.max_iter) was reached",
    "Maximum_CpuTime_Exceeded": "not converged: the time limit (solver.max_cpu_time) was reached",
    "Maximum_WallTime_Exceeded": "not converged: the wall-time limit was reached",
    "Restoration_Failed": "failed: IPOPT could not restore feasibility (the constraints are "
                          "probably contradictory inside the box)",
    "Error_In_Step_Computation": "failed: singular step computation (a degenerate linkage or "
                                 "redundant constraints)",
    "Not_Enough_Degrees_Of_Freedom": "failed: more equality constraints than free variables",
    "Invalid_Problem_Definition": "failed: the problem is ill-posed",
    "Invalid_Option": "failed: an IPOPT option in the solver block is invalid",
    "Invalid_Number_Detected": "failed: the model produced NaN or infinity at some iterate "
                               "(a linkage driven to a singular position)",
    "Unrecoverable_Exception": "failed: IPOPT raised an internal exception",
    "NonIpopt_Exception_Thrown": "failed: an exception was raised during evaluation",
    "Insufficient_Memory": "failed: out of memory",
    "Internal_Error": "failed: IPOPT internal error",
}
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
RECHECK_TOL = 1e-6


@dataclass
class Binding:
    label: str
    detail: str


@dataclass
class SolveResult:
    transcription: Transcription
    status: str
    message: str
    success: bool
    iterations: int
    solver_seconds: float
    wall_seconds: float
    objective: float
    violation: float
    x: np.ndarray
    layout: Layout
    nlp_values: dict[str, np.ndarray]
    closure_residual: float
    recheck_difference: float
    reanalysis: an.Analysis   # closed-form analysis of ``layout`` on the problem's grid
    binding: list[Binding] = field(default_factory=list)

    @property
    def recheck_failures(self) -> list[str]:
        """Grid states at which the solved layout does not assemble in the re-analysis."""
        return [f.describe() for f in self.reanalysis.failures]

    @property
    def exit_code(self) -> int:
        ok = self.success and self.recheck_difference <= RECHECK_TOL and not self.recheck_failures
        return 0 if ok else 1


def ipopt_options(user: dict) -> dict:
    opts = dict(DEFAULT_OPTIONS)
    opts.update(user)
    return {f"ipopt.{k}": v for k, v in opts.items()}


def make_solver(tr: Transcription, expand: bool = True) -> ca.Function:
    opts = {"expand": expand, "print_time": False, "error_on_fail": False}
    opts.update(ipopt_options(tr.problem.solver))
    return ca.nlpsol("dwbopt", "ipopt", tr.nlp, opts)


def solve(tr: Transcription, solver: ca.Function | None = None) -> SolveResult:
    wall0 = time.perf_counter()
    solver = solver or make_solver(tr)
    t0 = time.perf_counter()
    sol = solver(x0=tr.x0, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg)
    solver_seconds = time.perf_counter() - t0
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    if status == "User_Requested_Stop":  # Ctrl-C inside IPOPT: an interrupt, not a result
        raise KeyboardInterrupt
    x = np.asarray(sol["x"]).ravel()
    g = np.asarray(sol["g"]).ravel()
    violation = float(max(np.max(np.maximum(tr.lbg - g, 0), initial=0),
                          np.max(np.maximum(g - tr.ubg, 0), initial=0),
                          np.max(np.maximum(tr.lbx - x, 0), initial=0),
                          np.max(np.maximum(x - tr.ubx, 0), initial=0)))
    problem = tr.problem
    params = np.asarray(tr.params(x)).ravel()
    layout = problem.start.with_params(params, problem.name)
    layout.description = f"solved by dwbopt from {problem.path.name}"
    layout.path = ""
    out = np.asarray(tr.values(x))
    nlp_values = {name: out[ROW[name]] for name in QUANTITY_NAMES}
    closure = float(np.abs(out[0:2]).max())
    reanalysis = an.analyze_states(layout, problem.grid_racks, strokes=problem.grid_strokes)
    diff = recheck_difference(reanalysis, nlp_values)
    result = SolveResult(tr, status, STATUS_TEXT.get(status, status), status in SUCCESS,
                         int(stats.get("iter_count", -1)), solver_seconds,
                         time.perf_counter() - wall0, float(sol["f"]), violation, x, layout,
                         nlp_values, closure, diff, reanalysis)
    result.binding = binding(tr, x, g)
    return result


def recheck_difference(result: an.Analysis, nlp_values: dict[str, np.ndarray]) -> float:
    """Largest difference between the closed-form re-analysis of the solved layout and the
    NLP's values over all characteristics (absolute, or relative for values above 1 in
    magnitude); infinite where the re-analysis does not assemble every grid state."""
    if result.failures:
        return float("inf")
    worst = 0.0
    for name in QUANTITY_NAMES:
        a, b = result[name], nlp_values[name]
        finite = np.isfinite(a) & np.isfinite(b)
        scale = np.maximum(1.0, np.abs(a[finite]))
        worst = max(worst, float(np.max(np.abs(a[finite] - b[finite]) / scale, initial=0.0)))
    return worst


def constraint_state(value: float, lower: float | None, upper: float | None) -> tuple[str, str]:
    """("violated" | "active" | "met", "min" | "max" | "") of a hard constraint's value.

    Violated beyond 1e-6 (relative above 1), active within 1e-4 of a limit (relative above 1).
    ``None`` or an infinite limit means no limit on that side.
    """
    lo = -np.inf if lower is None else lower
    hi = np.inf if upper is None else upper
    slack = 1e-6 * max(1.0, abs(value))
    if np.isfinite(lo) and value < lo - slack:
        return "violated", "min"
    if np.isfinite(hi) and value > hi + slack:
        return "violated", "max"
    if np.isfinite(lo) and abs(value - lo) <= 1e-4 * max(1.0, abs(lo)):
        return "active", "min"
    if np.isfinite(hi) and abs(value - hi) <= 1e-4 * max(1.0, abs(hi)):
        return "active", "max"
    return "met", ""


def binding(tr: Transcription, x: np.ndarray, g: np.ndarray, tol: float = 1e-6) -> list[Binding]:
    """Free coordinates at a packaging bound and hard constraints at (or beyond) their limit."""
    out: list[Binding] = []
    for j, f in enumerate(tr.problem.free):
        span = max(1.0, f.upper - f.lower)
        if x[j] <= f.lower + tol * span:
            out.append(Binding(f"{f.name}", f"at its lower bound {f.lower:g} mm"))
        elif x[j] >= f.upper - tol * span:
            out.append(Binding(f"{f.name}", f"at its upper bound {f.upper:g} mm"))
    for i, row in enumerate(tr.rows):
        lo, hi, v = tr.lbg[i], tr.ubg[i], g[i]
        if row.kind != "characteristic":
            if abs(v) > 1e-6:
                out.append(Binding(row.label, f"not closed: residual {v:.3g} mm"))
            continue
        state, side = constraint_state(v, lo, hi)
        limit = lo if side == "min" else hi
        if state == "violated":
            sign = "<" if side == "min" else ">"
            out.append(Binding(row.label, f"violated: {v:.6g} {sign} {side} {limit:g}"))
        elif state == "active":
            out.append(Binding(row.label, f"active at {side} {limit:g}"))
    return out
