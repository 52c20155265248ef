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


def test_solve_writes_a_car_that_analyses_to_the_solution(tmp_path):
    """``dwbopt solve`` of the car problem writes the solved car (car.yaml and its two layouts)
    that ``read_car`` takes back: its car quantities are the solve's, to the rounding of the
    written coordinates."""
    import csv

    from dwbopt.io.car_file import read_car

    code, out, err = run_cli(["solve", str(PROBLEM), "--no-plots", "--out", str(tmp_path / "s")])
    assert code == 0, err
    assert "car re-check" in out
    solved, _ = read_car(tmp_path / "s" / "car.yaml")
    again = car_values(solved)
    with open(tmp_path / "s" / "car_quantities.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["quantity"] for r in rows} == set(again)
    for r in rows:
        assert again[r["quantity"]] == pytest.approx(float(r["solution"]), rel=1e-4, abs=1e-4), r
    assert (tmp_path / "s" / "front" / "report.md").is_file()
    assert (tmp_path / "s" / "rear" / "solution.yaml").is_file()


ROAD_CAR = """name: road-car
car:
  front: macpherson_front.yaml
  rear: five_link_rear_bushed.yaml
  wheelbase: 2700
  masses: {sprung: 1300, cg_height: 520, cg_to_front_axle: 1150, unsprung_front: 40,
           unsprung_rear: 45}
  tyre_rate: {front: 230, rear: 230}
  front_brake_fraction: 0.7
  front_drive_fraction: 1.0
  tyres:
    cornering_stiffness: {front: 1200, rear: 1300}
    camber_stiffness: {front: 60, rear: 60}
"""
ROAD_PROBLEM = """name: road-car-design
car: car.yaml
front: macpherson_front_design.yaml
rear: five_link_rear_compliance_design.yaml
design:
  front.spring_rate: [10, 80]
  rear.spring_rate: [10, 80]
targets:
  - {quantity: front_ride_frequency, target: 1.3, weight: 100}
  - {quantity: rear_ride_frequency, target: 1.45, weight: 100}
  - {quantity: understeer_gradient, target: 1.5, weight: 10}
"""


def test_a_car_of_other_mechanisms_solves_and_re_verifies(tmp_path):
    """A MacPherson front with a bar and a bushed five-link rear without one (Newton's method
    for both, the rear's compliance steer in the understeer gradient): every car quantity is a
    number, and the car problem solves, its targets met where they can be."""
    for name in ("macpherson_front.yaml", "macpherson_front_design.yaml",
                 "five_link_rear_bushed.yaml", "five_link_rear_compliance_design.yaml"):
        text = (ROOT / "problems" / name).read_text()
        write_file(tmp_path, text.replace("anti_roll_bar: {droplink_on: upright}",
                                          "anti_roll_bar: {droplink_on: upright, rate: 20000}"),
                   name)
    write_file(tmp_path, ROAD_CAR, "car.yaml")
    problem = read_car_problem(write_file(tmp_path, ROAD_PROBLEM, "p.yaml"))
    start = car_values(problem.car)
    assert all(np.isfinite(v) for v in start.values()), start
    assert start["understeer_compliance_steer"] != 0
    outcome = solve_car_problem(problem, figures=False)
    assert outcome.verified, outcome.message
    assert outcome.values["front_ride_frequency"] == pytest.approx(1.3, abs=1e-3)
    assert outcome.values["rear_ride_frequency"] == pytest.approx(1.45, abs=1e-3)
