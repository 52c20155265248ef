"""Solving a design problem with IPOPT, and the Solution: the layout, the NLP's values, what
binds, and an independent closed-form re-check."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import PurePath

import casadi as ca
import numpy as np

from .. import interrupts
from ..analysis.analyze import Analysis, analyze
from ..characteristics.catalogue import QUANTITY_NAMES
from ..model.layout import Layout
from ..problem.problem import Problem
from .ipopt import STATUS_TEXT, SUCCESS, make_solver
from .transcription import ROW, Transcription, transcribe

#: The largest difference allowed between the NLP's values and the closed-form re-analysis.
RECHECK_TOL = 1e-6


@dataclass
class Binding:
    label: str
    detail: str


@dataclass
class Solution:
    """One solve: IPOPT's answer and its independent re-check."""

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
    reanalysis: Analysis   # closed-form analysis of ``layout`` on the problem's grid
    binding: list[Binding] = field(default_factory=list)

    @property
    def problem(self) -> Problem:
        return self.transcription.problem

    @property
    def recheck_failures(self) -> list[str]:
        """Grid states at which the solved layout does not assemble in the re-analysis."""
        return [f.describe() for f in self.reanalysis.failures]

    @property
    def verified(self) -> bool:
        """Solved, and confirmed by the closed-form re-analysis at every grid point (every
        characteristic a number there)."""
        return (self.success and self.recheck_difference <= RECHECK_TOL and not self.recheck_failures
                and not self.reanalysis.not_a_number())

    def free_values(self) -> dict[str, float]:
        return {f.name: float(self.x[j]) for j, f in enumerate(self.problem.free)}


def solve(problem: Problem) -> Solution:
    """Transcribe ``problem``, solve it with IPOPT and re-check the answer."""
    return solve_transcription(transcribe(problem))


def solve_transcription(tr: Transcription, solver: ca.Function | None = None,
                        progress: Callable[[int, float, float], None] | None = None) -> Solution:
    """Solve an NLP already built (``solver`` may be reused across solves of ``tr``);
    ``progress`` is told every iteration when the solver is built here."""
    wall0 = time.perf_counter()
    solver = solver or make_solver(tr, progress=progress)
    t0 = time.perf_counter()
    # A signal during the iterations stops IPOPT at the next one and is raised on leaving.
    with interrupts.deferred():
        sol = solver(x0=tr.x0, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg)
    solver_seconds = time.perf_counter() - t0
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    if status == "User_Requested_Stop":  # CasADi's own Ctrl-C check: an interrupt, not a result
        raise KeyboardInterrupt
    x = np.asarray(sol["x"]).ravel()
    g = np.asarray(sol["g"]).ravel()
    violation = float(max(np.max(np.maximum(tr.lbg - g, 0), initial=0),
                          np.max(np.maximum(g - tr.ubg, 0), initial=0),
                          np.max(np.maximum(tr.lbx - x, 0), initial=0),
                          np.max(np.maximum(x - tr.ubx, 0), initial=0)))
    problem = tr.problem
    params = np.asarray(tr.params(x)).ravel()
    origin = PurePath(problem.source).name if problem.source else problem.name
    layout = problem.start.with_params(params, problem.name).replace(
        description=f"solved by dwbopt from {origin}", source="")
    out = np.asarray(tr.values(x))
    nlp_values = {name: out[ROW[name]] for name in QUANTITY_NAMES}
    closure = float(np.abs(out[0:2]).max())
    reanalysis = analyze(layout, problem.grid)
    diff = recheck_difference(reanalysis, nlp_values)
    result = Solution(tr, status, STATUS_TEXT.get(status, status), status in SUCCESS,
                      int(stats.get("iter_count", -1)), solver_seconds,
                      time.perf_counter() - wall0, float(sol["f"]), violation, x, layout,
                      nlp_values, closure, diff, reanalysis)
    result.binding = binding(tr, x, g)
    return result


def recheck_difference(result: Analysis, nlp_values: dict[str, np.ndarray]) -> float:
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
