"""Elastic mode: for a problem with no feasible layout, the layout closest to feasible.

The hard constraints become elastic: each row gets a slack s ≥ 0 with lower − s ≤ g ≤ upper + s,
and IPOPT minimises Σ s / max(1, |limit|), the total violation scaled to each limit's size.
The loop closures, the stroke definitions and the packaging box stay hard: a layout that does
not assemble, or that leaves its packaging, is no answer.  The closest layout is re-analysed
in closed form, and every limit it still misses is reported with the miss.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import interrupts
from ..analysis.analyze import Analysis
from ..analysis.axle import analyze_with_axle
from ..characteristics.catalogue import quantity_info
from ..model.layout import Layout
from .derived import with_problem_quantities
from .ipopt import STATUS_TEXT, SUCCESS, ipopt_options, nlpsol_options
from .limits import classify
from .robust import row_values
from .transcription import Transcription

#: IPOPT statuses after which the elastic problem is worth solving.
INFEASIBLE = ("Infeasible_Problem_Detected", "Restoration_Failed",
              "Search_Direction_Becomes_Too_Small")


@dataclass
class Miss:
    label: str
    side: str          # "min" or "max"
    limit: float
    value: float       # in the closed-form re-analysis of the closest layout
    unit: str

    @property
    def miss(self) -> float:
        return self.limit - self.value if self.side == "min" else self.value - self.limit

    @property
    def relative(self) -> float:
        """The miss against the limit's size (above 1), to rank misses of different units."""
        return self.miss / max(1.0, abs(self.limit))


@dataclass
class ElasticResult:
    status: str
    message: str
    success: bool
    total_violation: float          # the minimised Σ s / max(1, |limit|)
    layout: Layout
    reanalysis: Analysis
    misses: list[Miss] = field(default_factory=list)


def _elastic_derivatives(tr: Transcription, first: int, scale: np.ndarray) -> dict[str, ca.Function]:
    """The elastic NLP's exact derivatives from the structured construction's own
    (``tr.derivatives``): nothing to expand, so they hold for compiled point functions too.

    With X = (x, s), g_e = (g_eq, g_c + s, g_c − s) and f_e = Σ s/scale: ∇f_e = (0, 1/scale);
    ∂g_e/∂X = [J_eq 0; J_c I; J_c −I]; and since f_e and the slacks are linear, the Lagrangian's
    Hessian is that of g alone, with the two multipliers of each constraint row added."""
    nx, n_c = tr.n_variables, len(scale)
    xe, p = ca.MX.sym("x", nx + n_c), ca.MX.sym("p", tr.nlp["p"].numel())
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", first + 2 * n_c)
    x, s = xe[:nx], xe[nx:]
    g, jac = tr.derivatives["jac_g"](x, p)
    weights = ca.DM(1.0 / scale)
    eye = ca.MX(ca.DM.eye(n_c))
    jac_e = ca.vertcat(ca.horzcat(jac[:first, :], ca.MX(first, n_c)),
                       ca.horzcat(jac[first:, :], eye), ca.horzcat(jac[first:, :], -eye))
    lam = ca.vertcat(lam_g[:first], lam_g[first:first + n_c] + lam_g[first + n_c:])
    hess = tr.derivatives["hess_lag"](x, p, 0, lam)
    return {
        # Dense: IPOPT's interface copies the gradient's nonzeros as if it were.
        "grad_f": ca.Function("elastic_grad_f", [xe, p], [ca.dot(weights, s),
                              ca.densify(ca.vertcat(ca.MX(nx, 1), weights))],
                              ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("elastic_jac_g", [xe, p],
                             [ca.vertcat(g[:first], g[first:] + s, g[first:] - s), jac_e],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("elastic_hess_l", [xe, p, lam_f, lam_g],
                                [ca.diagcat(hess, ca.MX(n_c, n_c))],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }


def solve_elastic(tr: Transcription) -> ElasticResult:
    """The layout closest to meeting every hard constraint of ``tr``."""
    first = tr.blocks["constraints.0"].start
    g = tr.nlp["g"]
    g_eq, g_c = g[:first], g[first:]
    lb, ub = tr.lbg[first:], tr.ubg[first:]
    n_c = len(lb)
    slack = ca.MX.sym("slack", n_c)
    scale = np.array([max(1.0, *(abs(v) for v in (lo, hi) if np.isfinite(v)))
                      for lo, hi in zip(lb, ub, strict=True)])
    nlp = {"x": ca.vertcat(tr.nlp["x"], slack), "f": ca.sum1(slack / ca.DM(scale)),
           "g": ca.vertcat(g_eq, g_c + slack, g_c - slack)}
    has_p = "p" in tr.nlp
    if has_p:
        nlp["p"] = tr.nlp["p"]
    p_arg = {"p": tr.p0} if has_p else {}
    opts = nlpsol_options(True)
    if tr.derivatives:   # structured (perhaps compiled, which cannot be expanded): its own derivatives
        opts.update({"expand": False, "no_nlp_grad": True, "calc_lam_p": False,
                     **_elastic_derivatives(tr, first, scale)})
    opts.update(ipopt_options(tr.problem.solver))
    solver = ca.nlpsol("dwbopt_elastic", "ipopt", nlp, opts)
    inputs = [tr.nlp["x"]] + ([tr.nlp["p"]] if has_p else [])
    g0 = np.asarray(ca.Function("g_c", inputs, [g_c])(tr.x0, *([tr.p0] if has_p else []))).ravel()
    s0 = np.maximum(0.0, np.maximum(lb - g0, g0 - ub))
    with interrupts.deferred():
        sol = solver(x0=np.concatenate([tr.x0, s0]),
                     lbx=np.concatenate([tr.lbx, np.zeros(n_c)]),
                     ubx=np.concatenate([tr.ubx, np.full(n_c, np.inf)]),
                     lbg=np.concatenate([tr.lbg[:first], lb, np.full(n_c, -np.inf)]),
                     ubg=np.concatenate([tr.ubg[:first], np.full(n_c, np.inf), ub]), **p_arg)
    status = solver.stats().get("return_status", "unknown")
    x = np.asarray(sol["x"]).ravel()[:tr.n_variables]
    problem = tr.problem
    layout = problem.start.with_params(np.asarray(tr.params(x)).ravel(), problem.name).replace(
        description="closest layout to the hard constraints (dwbopt's elastic mode)", source="")
    reanalysis = with_problem_quantities(problem, layout, analyze_with_axle(
        layout, problem.grid, bool(problem.axle_points.size)))
    result = ElasticResult(status, STATUS_TEXT.get(status, status), status in SUCCESS,
                           float(sol["f"]), layout, reanalysis)
    if reanalysis.failures:
        return result
    for r, row in enumerate(row_values(problem, layout.mechanism, layout.params(), reanalysis.q,
                                       reanalysis.values)):
        state, side = classify(row.value, row.side.lower, row.side.upper, 0.0, 1.0, 1.0)  # the limits' rule
        if state == "violated":
            limit = row.side.lower if side == "min" else row.side.upper
            result.misses.append(Miss(tr.rows[first + r].label, side, limit, row.value,
                                      quantity_info(row.side.quantity).unit_text))
    return result
