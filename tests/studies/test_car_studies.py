"""A car problem's multistart and Pareto front: the starts reach the one optimum `dwbopt solve`
finds and re-verifies; the front's points hold their ε, trade one goal for the other
monotonically, end at each goal's own minimum, and agree with the ε-constraint NLP's
derivatives of the expanded assembly."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from dwbopt.io.car_file import read_car_problem
from dwbopt.nlp.car import transcribe_car
from dwbopt.studies.car import car_goal, explore_car, solve_car_problem, trace_car

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def pareto_problem():
    return read_car_problem(ROOT / "problems" / "fs_car_ride_roll.yaml")


def test_the_front_trades_one_goal_for_the_other(pareto_problem):
    front = trace_car(pareto_problem, points=4)
    assert len(front.kept) == 4
    a, b = front.between
    for p in front.points:
        assert p.goal_b <= p.epsilon + 1e-6 * max(1.0, p.epsilon)
    kept = front.kept
    goals_a = [p.goal_a for p in kept]
    assert all(x >= y - 1e-9 for x, y in zip(goals_a, goals_a[1:], strict=False))
    assert goals_a[0] > 2 * goals_a[-1]            # a real trade, not one point
    # The ε row's multiplier is the front's slope: −Δ goal A / Δ goal B between neighbours
    # lies between the prices at its two ends (the front is convex here).
    for p, q in zip(kept, kept[1:], strict=False):
        slope = -(q.goal_a - p.goal_a) / (q.goal_b - p.goal_b)
        assert q.price - 1e-6 <= slope <= p.price + 1e-6
    # Its A end is the problem solved whole with goal B's weights at zero.
    alone = pareto_problem.replace(targets=tuple(
        dataclasses.replace(t, weight=0.0) if t.group == b else t for t in pareto_problem.targets))
    whole = solve_car_problem(alone, figures=False)
    assert car_goal(whole, a) == pytest.approx(kept[-1].goal_a, rel=1e-5)
    assert front.start[0] == pytest.approx(car_goal(whole, a, start=True), rel=1e-12)


def test_epsilon_nlp_derivatives_are_the_expanded_ones(pareto_problem):
    between = pareto_problem.pareto.between
    s = transcribe_car(pareto_problem, "structured", between=between)
    e = transcribe_car(pareto_problem, "expanded", between=between)
    assert s.n_constraints == e.n_constraints and s.epsilon_row == e.n_constraints - 1
    x = e.nlp["x"]
    lam = ca.MX.sym("lam", e.n_constraints)
    ref = ca.Function("ref", [x, lam], [e.nlp["g"], ca.jacobian(e.nlp["g"], x),
                                        ca.triu(ca.hessian(e.nlp["f"] + ca.dot(lam, e.nlp["g"]),
                                                           x)[0])])
    rng = np.random.default_rng(3)
    xr = s.x0 + rng.uniform(-1e-3, 1e-3, s.n_variables)
    lg = rng.normal(size=s.n_constraints)
    g_ref, jac_ref, hess_ref = (np.asarray(ca.densify(v)) for v in ref(xr, lg))
    g_s, jac_s = (np.asarray(ca.densify(v)) for v in s.derivatives["jac_g"](xr, s.p0))
    hess_s = np.asarray(ca.densify(s.derivatives["hess_lag"](xr, s.p0, 1.0, lg)))
    np.testing.assert_allclose(g_s, g_ref, atol=1e-9)
    np.testing.assert_allclose(jac_s, jac_ref, atol=1e-9 * (1 + np.abs(jac_ref).max()))
    np.testing.assert_allclose(hess_s, hess_ref, atol=1e-9 * (1 + np.abs(hess_ref).max()))


def test_multistart_finds_the_solved_optimum():
    problem = read_car_problem(ROOT / "problems" / "fs_car_design.yaml")
    result = explore_car(problem, n_starts=3, seed=1, workers=1, progress=False, figures=False)
    assert all(o.success for o in result.outcomes)
    assert result.best is not None and result.best.verified
    whole = solve_car_problem(problem, figures=False)
    assert result.best.objective == pytest.approx(whole.objective, rel=1e-6)
    assert result.starts.shape == (4, 12)
    lower, upper = (np.array(v) for v in zip(*[(f.lower, f.upper) for a in ("front", "rear")
                                                for f in problem.axle(a).free], strict=True))
    assert np.all(result.starts[1:, :8] >= lower) and np.all(result.starts[1:, :8] <= upper)
