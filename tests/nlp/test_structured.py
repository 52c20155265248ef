"""The structured construction against CasADi's AD of the whole, expanded NLP: the same
objective, constraints and exact first and second derivatives at random points, and the same
optimum."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe


@pytest.fixture(scope="module")
def flagship():
    # Coarser than the shipped grid, so that the expanded reference builds quickly.
    return read_problem(example("mori2014_offset_redesign.yaml")).regrid(strokes=[-60, -20, 0, 20, 60])


def assert_derivatives_match(structured, plain, seed: int, points: int,
                             inside: tuple[float, float] = (0.2, 0.8)) -> None:
    """The structured construction's grad_f, jac_g and hess_lag equal CasADi's AD of the
    plain (expanded) one at random points of the box, to 1e-9 of their size."""
    x = plain.nlp["x"]
    f, g = plain.nlp["f"], plain.nlp["g"]
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    lagrangian = lam_f * f + ca.dot(lam_g, g)
    ref_f = ca.Function("f", [x], [f, ca.gradient(f, x)]).expand()
    ref_g = ca.Function("g", [x], [g, ca.jacobian(g, x)]).expand()
    ref_h = ca.Function("h", [x, lam_f, lam_g], [ca.triu(ca.hessian(lagrangian, x)[0])]).expand()
    d = structured.derivatives
    rng = np.random.default_rng(seed)
    for _ in range(points):
        x = plain.lbx + rng.uniform(*inside, plain.n_variables) * (plain.ubx - plain.lbx)
        lf, lg = rng.uniform(0.5, 2.0), rng.normal(size=plain.n_constraints)
        pairs = [(d["grad_f"](x, structured.p0), ref_f(x)), (d["jac_g"](x, structured.p0), ref_g(x)),
                 ((d["hess_lag"](x, structured.p0, lf, lg),), (ref_h(x, lf, lg),))]
        for got, want in pairs:
            for a, b in zip(got, want, strict=True):
                a, b = np.asarray(ca.DM(a)), np.asarray(ca.DM(b))
                scale = max(1.0, np.abs(b).max())
                assert np.abs(a - b).max() <= 1e-9 * scale


@pytest.mark.slow
def test_derivatives_equal_ad_of_the_plain_construction(flagship):
    structured, plain = transcribe(flagship), transcribe_expanded(flagship)
    assert structured.rows == plain.rows and structured.blocks == plain.blocks
    np.testing.assert_array_equal(structured.lbg, plain.lbg)
    assert_derivatives_match(structured, plain, seed=3, points=4)


def test_one_built_solver_serves_many_solves_and_finds_the_same_optimum(flagship):
    structured, plain = transcribe(flagship), transcribe_expanded(flagship)
    a, b = solve_transcription(structured), solve_transcription(plain)
    assert a.objective == pytest.approx(b.objective, rel=1e-9) and abs(a.iterations - b.iterations) <= 2
    np.testing.assert_allclose(a.x[:6], b.x[:6], atol=1e-7)
    # One built solver, another start inside the box: the same optimum, nothing built again.
    import dataclasses

    from dwbopt.nlp.ipopt import make_solver

    solver = make_solver(structured)
    x0 = structured.x0.copy()
    x0[:6] = 0.7 * structured.lbx[:6] + 0.3 * structured.ubx[:6]
    again = solve_transcription(dataclasses.replace(structured, x0=x0), solver)
    assert again.objective == pytest.approx(a.objective, rel=1e-9)
    np.testing.assert_allclose(again.x[:6], a.x[:6], atol=1e-6)
