"""The one formulation against the analysis' own function: every row of g and the objective,
rebuilt by name from the characteristics that ``analyze`` evaluates (a separate CasADi
function of the same model), at random points of the box; and the Pareto ε row in both
constructions."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.structured import transcribe
from dwbopt.nlp.transcription import POSITION, PointRows
from dwbopt.studies.pareto import goal

from .test_structured import assert_derivatives_match


def rows_from_the_analysis(tr, x: np.ndarray) -> tuple[np.ndarray, float]:
    """g (the design corner's rows and the nominal constraint rows) and the objective, from
    the per-point values of the analysis' characteristics function, by name."""
    problem, grid = tr.problem, tr.problem.grid
    out = np.asarray(tr.values(x))
    row = PointRows.of(tr.mechanism)
    g = np.full(tr.n_constraints, np.nan)
    for name in tr.mechanism.rows(POSITION):
        block = tr.blocks[name]
        if name == POSITION:
            g[block] = out[row["wheel_stroke"]] - grid.point_strokes
        else:
            g[block] = out[row[name]]
    for i, c in enumerate(problem.constraints):
        g[tr.blocks[f"constraints.{i}"]] = out[row[c.quantity], c.selection.indices(grid)]
    values = {name: out[row[name]] for name in row.names}
    f = sum(goal(problem, values, tr.target_values, group)
            for group in dict.fromkeys(t.group for t in problem.targets))
    return g, f


@pytest.mark.parametrize("name", ["mori2014_offset_redesign.yaml", "fs_pushrod_design.yaml"])
def test_every_row_and_the_objective_equal_the_analysis_values_by_name(name):
    problem = read_problem(example(name)).regrid(strokes=[-30, 0, 25, 60])
    for construct in (transcribe, transcribe_expanded):
        tr = construct(problem)
        assert tr.mechanism.n_states == (4 if problem.start.actuation.rocker else 3)
        rng = np.random.default_rng(5)
        for _ in range(3):
            x = tr.lbx + rng.uniform(0.3, 0.7, tr.n_variables) * (tr.ubx - tr.lbx)
            args = (x, tr.p0) if tr.p0 is not None else (x,)
            g = np.asarray(tr.derivatives["jac_g"](*args)[0] if tr.derivatives
                           else _g(tr)(x)).ravel()
            want_g, want_f = rows_from_the_analysis(tr, x)
            np.testing.assert_allclose(g, want_g, rtol=1e-10, atol=1e-9)
            assert tr.objective(x) == pytest.approx(want_f, rel=1e-10, abs=1e-12)


def _g(tr):
    import casadi as ca
    return ca.Function("g", [tr.nlp["x"]], [tr.nlp["g"]])


@pytest.fixture(scope="module")
def pareto_problem():
    return read_problem(example("mori2014_pareto.yaml")).regrid(strokes=[-60, -20, 0, 20, 60])


def test_the_epsilon_row_is_group_b_in_both_constructions(pareto_problem):
    between = pareto_problem.pareto.between
    structured = transcribe(pareto_problem, between=between)
    plain = transcribe_expanded(pareto_problem, between=between)
    assert structured.rows == plain.rows and structured.blocks == plain.blocks
    assert list(structured.blocks)[-1] == "epsilon" and np.isinf(structured.ubg[-1])
    rng = np.random.default_rng(2)
    x = structured.lbx + rng.uniform(0.3, 0.7, structured.n_variables) * (
        structured.ubx - structured.lbx)
    out = np.asarray(structured.values(x))
    values = dict(zip(PointRows.of(structured.mechanism).names, out, strict=True))
    g = np.asarray(structured.derivatives["jac_g"](x, structured.p0)[0]).ravel()
    # The ε row is group B's share, the objective group A's: from the analysis' values.
    assert g[-1] == pytest.approx(goal(pareto_problem, values, structured.target_values,
                                       between[1]), rel=1e-10)
    assert structured.objective(x) == pytest.approx(
        goal(pareto_problem, values, structured.target_values, between[0]), rel=1e-10)
    assert_derivatives_match(structured, plain, seed=4, points=2)
