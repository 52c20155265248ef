"""The design NLP built whole, for CasADi to expand and differentiate: the baseline of the
structured construction (:mod:`dwbopt.nlp.structured`), kept for the bench and as a
cross-check of its assembly.

Both are assembled from the one formulation (:mod:`dwbopt.nlp.formulation`): here each group's
point model is mapped over its points and CasADi derives the NLP's Jacobian and Hessian from
the whole; there each point model is differentiated once and the derivatives assembled by index.
The rows of g are the same rows, in the same order, with the same blocks.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..problem.problem import Problem
from .formulation import groups, point_data, point_model, points
from .transcription import (
    Transcription,
    epsilon_rows,
    grid_values_function,
    movement_term,
    n_variables,
    nlp_mechanism,
    start_and_bounds,
    target_values,
)


def transcribe_expanded(problem: Problem, between: tuple[str, str] | None = None) -> Transcription:
    """The NLP of ``problem`` built whole (see the module's text).

    With ``between = (A, B)``: the ε-constraint NLP of a Pareto front, minimise the targets of
    group A with those of group B as one more row, block ``epsilon``, ≤ ε (ε is its upper bound,
    ``ubg``, +inf as built)."""
    grid = problem.grid
    mech = nlp_mechanism(problem)
    n, nf, ns = grid.size, len(problem.free), mech.n_states
    targets = target_values(problem)
    pts, layout = points(problem, targets, between)
    x = ca.MX.sym("x", n_variables(problem))
    pf, qs = x[:nf], ca.reshape(x[nf:nf + ns * n], ns, n)
    q_mirror = ca.reshape(x[nf + ns * n:], ns, len(problem.axle_points))
    base = ca.DM(problem.start.params())

    g_parts, g_rows = [], []
    main, epsilon = ca.MX(0), ca.MX(0)
    for key, members in groups(pts).items():
        q = qs[:, members]
        if key[4]:    # with the opposite corner's states at the axle points
            q = ca.vertcat(q, q_mirror[:, [pts[j].mirror for j in members]])
        mapped = point_model(problem, key).map(len(members))
        out = mapped(pf=pf, q=q, base=base, d=ca.DM(point_data(problem, pts, members)))
        g_parts.append(ca.vec(out["g"]))
        g_rows.append(np.array([pts[j].rows for j in members]).ravel())
        main += ca.sum2(out["f"])
        if "f_eps" in out:
            epsilon += ca.sum2(out["f_eps"])

    order = np.argsort(np.concatenate(g_rows), kind="stable")
    g = ca.vertcat(*g_parts)[order.tolist()]
    if between is not None:
        g = ca.vertcat(g, epsilon)
    x0, lbx, ubx = start_and_bounds(problem)
    start = float(ca.Function("start_objective", [x], [main])(x0))
    if problem.minimise_movement:
        main += movement_term(problem, pf, start)[0]
    rows, blocks, lbg, ubg = epsilon_rows(layout, between)
    values, params, axle_values = grid_values_function(problem, x)
    return Transcription(problem, {"x": x, "f": main, "g": g}, x0, lbx, ubx, lbg, ubg, rows,
                         blocks, targets, nf, values, params, axle_values=axle_values,
                         mechanism=mech, start_objective=start)
