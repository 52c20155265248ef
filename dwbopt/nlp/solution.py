"""Solving a design problem with IPOPT, and the Solution: the layout, its values, the limits
that bind, and an independent closed-form re-check.

Every value a report shows comes from one evaluation: the closed-form re-analysis of the
solved layout (:attr:`Solution.values`), or, where that layout does not assemble at every grid
point, the NLP's last iterate — :attr:`Solution.values_source` names which.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import interrupts
from ..analysis.analyze import Analysis
from ..analysis.axle import analyze_with_axle
from ..analysis.clearance import packaging_names, packaging_values
from ..analysis.compliance import compliance_values
from ..characteristics.catalogue import AXLE_QUANTITY_NAMES, quantity_info
from ..model.clearance import packaging
from ..model.layout import Layout
from ..problem.problem import Problem
from .compliance import compliance_names
from .derived import with_problem_quantities
from .elastic import INFEASIBLE, ElasticResult, solve_elastic
from .ipopt import DEFAULT_OPTIONS, STATUS_TEXT, SUCCESS, make_solver
from .limits import Limit, limit, limit_size, objective_scale, ranked
from .loads import load_names, load_values, nlp_torques
from .robust import RowValue, row_values
from .structured import transcribe
from .transcription import PointRows, Transcription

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
    lam_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lam_g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    limits: list[Limit] = field(default_factory=list)   # bounds, then constraint rows
    binding: list[Binding] = field(default_factory=list)
    elastic: ElasticResult | None = None   # the closest layout, when no layout is feasible
    constraint_rows: list[RowValue] = field(default_factory=list)   # in the order of g
    start_objective: float = float("nan")   # the objective at the start (its scale)

    @property
    def values(self) -> dict[str, np.ndarray]:
        """The solution's values on the grid, from one evaluation (see the module's text)."""
        if not self.reanalysis.failures:
            return self.reanalysis.values
        grid = self.problem.grid
        return {**self.nlp_values, "rack_stroke": grid.point_racks, "wheel_stroke": grid.point_strokes}

    @property
    def values_source(self) -> str:
        return ("the NLP's last iterate (the solved layout does not assemble everywhere)"
                if self.reanalysis.failures else f"the {self.reanalysis_kind} of the solved layout")

    @property
    def reanalysis_kind(self) -> str:
        """How the solved layout was analysed again: in closed form, or by Newton's method on
        its mechanism's closures (a five-link)."""
        return ("closed-form re-analysis" if self.problem.start.mechanism.has_closed_form
                else "Newton re-analysis")

    def bound_limits(self) -> list[Limit]:
        return self.limits[:len(self.problem.free)]

    def constraint_limits(self, i: int) -> list[Limit]:
        """The limits of hard constraint ``i``, one per selected grid point."""
        block = self.transcription.blocks[f"constraints.{i}"]
        first = self.transcription.blocks["constraints.0"].start if self.problem.constraints else 0
        n_free = len(self.problem.free)
        return self.limits[n_free + block.start - first:n_free + block.stop - first]

    @property
    def problem(self) -> Problem:
        return self.transcription.problem

    @property
    def recheck_failures(self) -> list[str]:
        """Grid states at which the solved layout does not assemble in the re-analysis."""
        return [f.describe() for f in self.reanalysis.failures + self.reanalysis.part_failures]

    @property
    def verified(self) -> bool:
        """Solved, and confirmed by the closed-form re-analysis at every grid point (every
        characteristic a number there)."""
        return (self.success and self.recheck_difference <= RECHECK_TOL and not self.recheck_failures
                and not self.reanalysis.not_a_number())

    def free_values(self) -> dict[str, float]:
        return {f.name: float(self.x[j]) for j, f in enumerate(self.problem.free)}


def solve(problem: Problem, compile: bool = False) -> Solution:
    """Transcribe ``problem``, solve it with IPOPT and re-check the answer; ``compile`` takes
    the point functions from the compile cache (:mod:`dwbopt.compiled`)."""
    return solve_transcription(transcribe(problem, compile=compile))


def solve_transcription(tr: Transcription, solver: ca.Function | None = None,
                        progress: Callable[[int, float, float], None] | None = None,
                        elastic: bool = True, confirm: bool = True) -> Solution:
    """Solve an NLP already built (``solver`` may be reused across solves of ``tr``);
    ``progress`` is told every iteration when the solver is built here; ``elastic``: look for
    the closest layout when no layout is feasible (a multistart does not); ``confirm``: check
    each active limit by a re-solve with it relaxed (:func:`confirmed`)."""
    wall0 = time.perf_counter()
    solver = solver or make_solver(tr, progress=progress)
    t0 = time.perf_counter()
    # A signal during the iterations stops IPOPT at the next one and is raised on leaving.
    with interrupts.deferred():
        sol = solver(x0=tr.x0, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg,
                     **({"p": tr.p0} if tr.p0 is not None else {}))
    solver_seconds = time.perf_counter() - t0
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    if status == "User_Requested_Stop":  # CasADi's own Ctrl-C check: an interrupt, not a result
        raise KeyboardInterrupt
    answer = {k: np.asarray(sol[k]).ravel() for k in ("x", "g", "lam_x", "lam_g")}
    return solution_from(tr, answer, float(sol["f"]), status, int(stats.get("iter_count", -1)),
                         solver_seconds, wall0, solver if confirm else None, elastic)


def solution_from(tr: Transcription, answer: dict[str, np.ndarray], objective: float,
                  status: str, iterations: int, solver_seconds: float, wall0: float,
                  solver: ca.Function | None = None, elastic: bool = True) -> Solution:
    """IPOPT's ``answer`` (x, g, lam_x, lam_g) for ``tr`` re-checked by the analysis path: a
    :class:`Solution`.  With ``solver`` (the one that found it) each active limit is confirmed
    by a re-solve with it relaxed; with ``elastic``, an infeasible problem's closest layout is
    looked for.  A car's solve makes one of each axle from its part of the car's answer."""
    x, g, lam_x, lam_g = (answer[k] for k in ("x", "g", "lam_x", "lam_g"))
    violation = float(max(np.max(np.maximum(tr.lbg - g, 0), initial=0),
                          np.max(np.maximum(g - tr.ubg, 0), initial=0),
                          np.max(np.maximum(tr.lbx - x, 0), initial=0),
                          np.max(np.maximum(x - tr.ubx, 0), initial=0)))
    problem = tr.problem
    params = np.asarray(tr.params(x)).ravel()
    origin = problem.origin
    layout = problem.start.with_params(params, problem.name).replace(
        description=f"solved by dwbopt from {origin}", source="",
        packaging={f.name: (f.lower, f.upper) for f in problem.free})
    out = np.asarray(tr.values(x))
    axle = problem.axle_points
    reanalysis = with_problem_quantities(problem, layout,
                                         analyze_with_axle(layout, problem.grid, bool(axle.size)))
    row = PointRows.of(tr.mechanism)
    nlp_values = {name: out[row[name]] for name in reanalysis.quantities}
    # The problem's loads, compliance and packaging on the NLP's own states.
    nlp_q, racks = tr.split(x)[1][:, :problem.grid.size], problem.grid.point_racks
    if load_names(problem):
        torques = nlp_torques(problem, tr.mechanism, params, nlp_q, tr.mirror_states(x))
        nlp_values |= load_values(problem, tr.mechanism, params, nlp_q, racks, torques)
    compliant = compliance_names(problem)
    if compliant:
        nlp_values |= compliance_values(problem.start, tr.mechanism, params, nlp_q, racks,
                                        compliant)
    packed = packaging_names(problem)
    if packed:
        nlp_values |= packaging_values(packaging(problem.start), tr.mechanism, params, nlp_q,
                                       racks, packed)
    if axle.size:
        axle_out = np.asarray(tr.axle_values(x))
        for i, name in enumerate(AXLE_QUANTITY_NAMES):
            full = np.full(problem.grid.size, np.nan)
            full[axle] = axle_out[i]
            nlp_values[name] = full
    closure = float(np.abs(out[[row[name] for name in tr.mechanism.closure_names]]).max())
    diff = recheck_difference(reanalysis, nlp_values)
    result = Solution(tr, status, STATUS_TEXT.get(status, status), status in SUCCESS,
                      iterations, solver_seconds,
                      time.perf_counter() - wall0, objective, violation, x, layout,
                      nlp_values, closure, diff, reanalysis, lam_x, lam_g,
                      start_objective=tr.start_objective)
    # The states of the values' source: the closed form's, or the NLP's own.
    states, whose = ((reanalysis.q, layout.mechanism) if not reanalysis.failures
                     else (tr.split(x)[1], tr.mechanism))
    result.constraint_rows = row_values(problem, whose, params, states, result.values)
    result.limits = confirmed(result, solver, limits(result)) if solver is not None else limits(result)
    result.binding = binding(result, g)
    if elastic and not result.success and status in INFEASIBLE and problem.constraints:
        result.elastic = solve_elastic(tr)
    if not result.verified:  # the file must not call the last iterate a solution
        result.layout = layout.replace(
            description=f"not a solution: dwbopt's last iterate for {origin} ({result.message})")
    return result


def limits(solution: Solution) -> list[Limit]:
    """Every packaging bound and hard-constraint row, classified (:mod:`.limits`); a robust
    row by its value at the tolerance stack."""
    tr, problem = solution.transcription, solution.problem
    f = objective_scale(solution.objective, solution.start_objective)
    out = [limit(b.name, "bound", solution.x[j], b.lower, b.upper, solution.lam_x[j], f, b.unit)
           for j, b in enumerate(problem.free)]
    first = tr.blocks["constraints.0"].start if problem.constraints else 0
    for k, r in enumerate(solution.constraint_rows):
        unit = quantity_info(r.side.quantity).unit_text
        out.append(limit(tr.rows[first + k].label, "constraint", r.value, r.side.lower,
                         r.side.upper, solution.lam_g[first + k], f, unit))
    return out


#: A limit the rule calls active is relaxed by this share of its size and the problem solved
#: again from the solution, beside a solve from there with nothing relaxed (IPOPT may make a
#: little more progress from its own answer): the limit binds only if the relaxed objective is
#: lower by at least a quarter of what its price promises and by more than the solver's reach
#: (:func:`confirm_noise`).
RELAX = 1e-3


def confirm_noise(solution: Solution) -> float:
    """How far two re-solves of one problem may end apart in objective with nothing changed:
    1e-8 of F, or ten times IPOPT's ``tol`` (an under-determined design's re-solves end at
    different points of a nearly flat valley)."""
    tol = float(solution.problem.solver.get("tol", DEFAULT_OPTIONS["tol"]))
    return max(1e-8 * objective_scale(solution.objective, solution.start_objective), 10 * tol)


def confirmed(solution: Solution, solver: ca.Function, found: list[Limit]) -> list[Limit]:
    """The limits ``found`` by the rule, each active one checked by a re-solve with it relaxed
    (see :data:`RELAX`): where several limits share one multiplier (a degenerate optimum), the
    rule's multiplier test can call a limit active that, relaxed, buys nothing."""
    tr, problem = solution.transcription, solution.problem
    if not solution.success or not any(lim.state == "active" for lim in found):
        return found
    nf = len(problem.free)
    first = tr.blocks["constraints.0"].start if problem.constraints else 0
    noise = confirm_noise(solution)
    bounds = {"lbx": tr.lbx, "ubx": tr.ubx, "lbg": tr.lbg, "ubg": tr.ubg}

    def resolved(relaxed: dict[str, np.ndarray]) -> float | None:
        with interrupts.deferred():
            again = solver(x0=solution.x, **relaxed, **({"p": tr.p0} if tr.p0 is not None else {}))
        return float(again["f"]) if solver.stats().get("return_status") in SUCCESS else None

    unrelaxed = resolved(bounds)
    if unrelaxed is None:
        return found
    out = []
    for k, lim in enumerate(found):
        if lim.state != "active":
            out.append(lim)
            continue
        lower, upper = ((problem.free[k].lower, problem.free[k].upper) if k < nf
                        else (tr.lbg[first + k - nf], tr.ubg[first + k - nf]))
        delta = RELAX * limit_size(lim.kind, lower, upper)
        key, i = ("x", k) if k < nf else ("g", first + k - nf)
        side = f"lb{key}" if lim.side == "min" else f"ub{key}"
        relaxed = {**bounds, side: bounds[side].copy()}
        relaxed[side][i] += -delta if lim.side == "min" else delta
        f = resolved(relaxed)
        binds = f is not None and unrelaxed - f > max(0.25 * lim.price * delta, noise)
        out.append(lim if binds else dataclasses.replace(lim, side="", state="met"))
    return out


def active_set(tr: Transcription, x: np.ndarray, g: np.ndarray, lam_x: np.ndarray,
               lam_g: np.ndarray, objective: float, start_objective: float) -> frozenset[str]:
    """The limits active at an NLP iterate, by the limits' one rule (:mod:`.limits`), each as
    "label min" or "label max": the packaging bounds and the hard-constraint rows as the NLP
    holds them (no re-analysis; for telling optima apart)."""
    problem = tr.problem
    scale_f = objective_scale(objective, start_objective)
    out = []
    for j, b in enumerate(problem.free):
        lim = limit(b.name, "bound", x[j], b.lower, b.upper, lam_x[j], scale_f, b.unit)
        if lim.state != "met":
            out.append(f"{lim.label} {lim.side}")
    first = tr.blocks["constraints.0"].start if problem.constraints else len(g)
    for i in range(first, len(g)):
        lo, hi = tr.lbg[i], tr.ubg[i]
        lim = limit(tr.rows[i].label, "constraint", g[i], lo if np.isfinite(lo) else None,
                    hi if np.isfinite(hi) else None, lam_g[i], scale_f, "")
        if lim.state != "met":
            out.append(f"{lim.label} {lim.side}")
    return frozenset(out)


def recheck_difference(result: Analysis, nlp_values: dict[str, np.ndarray]) -> float:
    """Largest difference between the closed-form re-analysis of the solved layout and the
    NLP's values over all characteristics and the problem's loads, packaging and compliance
    quantities (absolute, or relative for values above 1 in magnitude); infinite where the
    re-analysis does not assemble every grid state."""
    if result.failures:
        return float("inf")
    worst = 0.0
    # The catalogue's, the axle's, and the problem's loads, packaging and compliance.
    names = result.quantities + tuple(n for n in nlp_values if n in result.values
                                      and n not in result.quantities)
    for name in names:
        a, b = result[name], nlp_values[name]
        finite = np.isfinite(a) & np.isfinite(b)
        scale = np.maximum(1.0, np.abs(a[finite]))
        worst = max(worst, float(np.max(np.abs(a[finite] - b[finite]) / scale, initial=0.0)))
    return worst


def binding(solution: Solution, g: np.ndarray) -> list[Binding]:
    """Loops the last iterate leaves open, then every violated and active limit, ranked."""
    tr = solution.transcription
    out = [Binding(row.label, f"not closed: residual {g[i]:.3g} mm")
           for i, row in enumerate(tr.rows) if row.kind != "characteristic" and abs(g[i]) > 1e-6]
    return out + [Binding(lim.label, lim.detail) for lim in ranked(solution.limits)]
