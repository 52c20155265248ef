"""The car's design NLP: the structured assembly's derivatives are the expanded NLP's own AD,
the shipped car problem solves in both and is re-verified by the analysis path, and a car
problem's faults are one line each."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from dwbopt.analysis.car import car_values
from dwbopt.io.car_file import read_car_problem
from dwbopt.nlp.car import transcribe_car
from dwbopt.studies.car import solve_car_problem
from tests.helpers import run_cli, write_file

ROOT = Path(__file__).resolve().parents[2]
PROBLEM = ROOT / "problems" / "fs_car_design.yaml"


@pytest.fixture(scope="module")
def problem():
    return read_car_problem(PROBLEM)


def test_structured_derivatives_are_the_expanded_ones(problem):
    structured = transcribe_car(problem, "structured")
    expanded = transcribe_car(problem, "expanded")
    assert structured.n_variables == expanded.n_variables
    np.testing.assert_allclose(structured.lbg, expanded.lbg)
    x, p = expanded.nlp["x"], structured.p0
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", expanded.n_constraints)
    f, g = expanded.nlp["f"], expanded.nlp["g"]
    lagrangian = lam_f * f + ca.dot(lam_g, g)
    reference = ca.Function("reference", [x, lam_f, lam_g],
                            [f, g, ca.gradient(f, x), ca.jacobian(g, x),
                             ca.triu(ca.hessian(lagrangian, x)[0])])
    der = structured.derivatives
    rng = np.random.default_rng(7)
    for _ in range(3):
        xr = structured.x0 + rng.uniform(-1, 1, structured.n_variables) * np.minimum(
            0.02 * np.abs(structured.x0) + 1e-3, 0.5 * (structured.ubx - structured.lbx))
        lf, lg = rng.uniform(0.5, 2.0), rng.normal(size=structured.n_constraints)
        f_ref, g_ref, grad_ref, jac_ref, hess_ref = (np.asarray(ca.densify(v)) for v in
                                                     reference(xr, lf, lg))
        f_s, grad_s = (np.asarray(ca.densify(v)) for v in der["grad_f"](xr, p))
        g_s, jac_s = (np.asarray(ca.densify(v)) for v in der["jac_g"](xr, p))
        hess_s = np.asarray(ca.densify(der["hess_lag"](xr, p, lf, lg)))
        scale = 1 + np.abs(hess_ref).max()
        assert f_s == pytest.approx(f_ref, rel=1e-12)
        np.testing.assert_allclose(g_s, g_ref, atol=1e-10)
        np.testing.assert_allclose(grad_s, grad_ref, atol=1e-9 * (1 + np.abs(grad_ref).max()))
        np.testing.assert_allclose(jac_s, jac_ref, atol=1e-9 * (1 + np.abs(jac_ref).max()))
        np.testing.assert_allclose(hess_s, hess_ref, atol=1e-9 * scale)


def test_the_shipped_car_solves_and_is_re_verified(problem):
    outcomes = {c: solve_car_problem(problem, construction=c, figures=False)
                for c in ("structured", "expanded")}
    s, e = outcomes["structured"], outcomes["expanded"]
    assert s.verified and e.verified
    assert s.objective == pytest.approx(e.objective, rel=1e-8)
    for name, rate in s.rates.items():
        assert rate == pytest.approx(e.rates[name], rel=1e-6)
    # The solved car, analysed afresh from its layouts and rates, meets the car's targets and
    # limits: here every target is reachable, every limit holds.
    fresh = car_values(s.car)
    for t in problem.targets:
        assert fresh[t.quantity] == pytest.approx(t.target, abs=1e-4)
    for c in problem.constraints:
        assert c.lower is None or fresh[c.quantity] >= c.lower - 1e-6
        assert c.upper is None or fresh[c.quantity] <= c.upper + 1e-6
    # Each axle's own targets were kept: bump steer within 0.1 deg over ±30 mm (the start's
    # reaches 1.5 deg at the front; the lower roll centre costs the front some camber curve).
    for axle in ("front", "rear"):
        toe = s.axles[axle].solution.reanalysis["toe_change"]
        start_toe = s.axles[axle].start["toe_change"]
        assert np.max(np.abs(toe)) < 0.1 < np.max(np.abs(start_toe))
    # The car's free rates are in the solved layouts.
    assert s.car.front.actuation.spring_rate == pytest.approx(s.rates["front.spring_rate"])
    assert s.car.rear.actuation.bar_rate == pytest.approx(s.rates["rear.bar_rate"])


def _variant(tmp_path, replace: dict[str, str], axle_text: str | None = None) -> Path:
    """The shipped car problem with its files copied into tmp_path, edited."""
    for name in ("fs_car.yaml", "fs_pushrod_corner.yaml", "fs_rear_corner.yaml",
                 "fs_car_rear_design.yaml", "fs_car_front_design.yaml"):
        write_file(tmp_path, (ROOT / "problems" / name).read_text(), name)
    if axle_text is not None:
        write_file(tmp_path, axle_text, "fs_car_front_design.yaml")
    text = PROBLEM.read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    return write_file(tmp_path, text, "car_problem.yaml")


@pytest.mark.parametrize(("replace", "axle", "field", "words"), [
    ({"quantity: lltd_front,": "quantity: lltd_rear,"}, None, "targets.1.quantity",
     "not a car quantity"),
    ({"front.bar_rate: [1000, 30000]": "front.bar_rate: [1000, 30000]\n  front.damper_rate: [1, 2]"},
     None, "design.front.damper_rate", "not a car rate"),
    ({}, "wheel_stroke: -30:30:10", "design.front.spring_rate", "wheel_rate"),
    ({}, "wheel_stroke: [-30, -10, 10, 30]", "front", "design point"),
])
def test_car_problem_faults_are_one_line(tmp_path, replace, axle, field, words):
    axle_text = None
    if axle is not None:
        axle_text = (ROOT / "problems" / "fs_car_front_design.yaml").read_text()
        if "wheel_rate" in words:
            axle_text += "constraints:\n  - {quantity: wheel_rate, min: 10}\n"
        else:
            axle_text = axle_text.replace("wheel_stroke: -30:30:10", axle)
    path = _variant(tmp_path, replace, axle_text)
    code, _, err = run_cli(["solve", str(path), "--out", str(tmp_path / "out")])
    assert code == 2, err
    assert err.count("\n") == 1 and field in err and words in err
