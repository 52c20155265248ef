"""The whole car against independent computations: the springs' and the bar's energy over
the car's own roll and heave states (finite differences of states that put every wheel on the
ground), the textbook quasi-static load transfer and roll gradient from those stiffnesses, the
roll centres of the axle's own roll analysis and the masses, a moment balance, the pitch centre
from the contact points' travel under pitch, and a car of two equal axles against its axle."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from dwbopt.analysis.axle import bar_axes, roll_axle
from dwbopt.analysis.car import analyze_car_states, car_grid, car_values, wheel_on_ground
from dwbopt.io.car_file import read_car
from dwbopt.model.axle import axle_of
from dwbopt.model.car import GRAVITY
from tests.helpers import run_cli, write_file

ROOT = Path(__file__).resolve().parents[2]
CAR_FILE = ROOT / "problems" / "fs_car.yaml"
DELTA = 0.02      # deg or mm: the finite differences' step


@pytest.fixture(scope="module")
def car():
    return read_car(CAR_FILE)[0]


@pytest.fixture(scope="module")
def values(car):
    return car_values(car)


def _states(**given: float) -> dict[str, np.ndarray]:
    """Two car states: each given state at ±its value, the others 0."""
    return {k: np.array([given.get(k, 0.0), -given.get(k, 0.0)]) for k in
            ("heave", "pitch", "roll", "rack")}


def _energies(car, axle: str, states: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray,
                                                                       np.ndarray]:
    """(the springs' energy, the bar's energy, each wheel's stroke) of one axle at the states,
    from the analysis' own spring lengths and bar lever angles."""
    layout = car.axle(axle)
    k_spring, k_bar = layout.actuation.spring_rate, layout.actuation.bar_rate
    a = axle_of(layout)
    springs, levers, strokes = 0.0, [], []
    for side in ("left", "right"):
        corner = a.corner(side)
        result, ok, _ = wheel_on_ground(car, corner, axle, states)
        assert ok.all()
        design = wheel_on_ground(car, corner, axle, _states())[0]
        springs = springs + 0.5 * k_spring * (result["spring_length"]
                                              - design["spring_length"][0]) ** 2
        levers.append(result["arb_lever_angle"])
        strokes.append(result["wheel_stroke"])
    twist = levers[0] - bar_axes(a) * levers[1]
    return springs, 0.5 * k_bar * twist**2 * math.pi / 180, np.array(strokes)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_roll_stiffness_is_the_second_derivative_of_the_energy_in_roll(car, values, axle):
    springs, bar, _ = _energies(car, axle, _states(roll=DELTA))
    # M = dU/dφ_rad; K = dM/dφ_deg = (180/π)·d²U/dφ_deg², U(0) = 0.
    def stiffness(u):
        return 180 / math.pi * u.sum() / DELTA**2 / 1000
    assert stiffness(springs) == pytest.approx(values[f"{axle}_roll_stiffness_springs"], rel=1e-4)
    assert stiffness(bar) == pytest.approx(values[f"{axle}_roll_stiffness_bar"], rel=1e-4)
    # The textbook's k_w·T²/2 misses only the contact point's sideways travel: within 3 %.
    track = 2 * abs(car_states_contact_x(car, axle))
    textbook = values[f"{axle}_wheel_rate"] * track**2 / 2 * math.pi / 180 / 1000
    assert values[f"{axle}_roll_stiffness_springs"] == pytest.approx(textbook, rel=0.03)


def car_states_contact_x(car, axle: str) -> float:
    result = analyze_car_states(car, _states())
    return float(result.wheels["fl" if axle == "front" else "rl"]["contact_point_x"][0])


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_wheel_rate_is_the_second_derivative_of_the_springs_energy_in_heave(car, values, axle):
    springs, bar, strokes = _energies(car, axle, _states(heave=DELTA))
    assert np.all(np.abs(bar) < 1e-12)         # heave does not twist the bar
    # Per wheel, U = ½·k_w·s² + O(s³): the odd term cancels between +δ and −δ.
    rate = np.mean([springs[i] / strokes[0][i] ** 2 for i in range(2)])
    assert rate == pytest.approx(values[f"{axle}_wheel_rate"], rel=1e-4)
    ride = rate * car.tyre_rate(axle) / (rate + car.tyre_rate(axle))
    share = (car.wheelbase - car.masses.cg_to_front_axle if axle == "front"
             else car.masses.cg_to_front_axle) / car.wheelbase
    frequency = math.sqrt(ride * 1000 / (car.masses.sprung * share / 2)) / (2 * math.pi)
    assert values[f"{axle}_ride_frequency"] == pytest.approx(frequency, rel=1e-4)


def _roll_centres(car) -> dict[str, float]:
    """Each axle's roll centre from its own roll analysis at zero roll (the axle's, not the
    corner quantity the car uses)."""
    return {a: float(roll_axle(axle_of(car.axle(a)), np.zeros(1)).values["roll_centre_height"][0])
            for a in ("front", "rear")}


def test_load_transfer_and_roll_gradient_are_the_textbook_ones(car, values):
    centres = _roll_centres(car)
    m = car.masses
    weight, wb, a = m.sprung * GRAVITY, car.wheelbase, m.cg_to_front_axle
    track = {k: 2 * abs(car_states_contact_x(car, k)) for k in ("front", "rear")}
    stiff = {}
    for k in ("front", "rear"):      # N·mm/deg, from the energies, in series with the tyres
        springs, bar, _ = _energies(car, k, _states(roll=DELTA))
        suspension = 180 / math.pi * (springs.sum() + bar.sum()) / DELTA**2
        tyres = car.tyre_rate(k) * track[k] ** 2 / 2 * math.pi / 180
        stiff[k] = suspension * tyres / (suspension + tyres)
    h1 = m.cg_height - (centres["front"] + (centres["rear"] - centres["front"]) * a / wb)
    denominator = stiff["front"] + stiff["rear"] - weight * h1 * math.pi / 180
    gradient = weight * h1 / denominator                        # Gillespie (18.9)
    assert values["roll_gradient"] == pytest.approx(gradient, rel=1e-4)
    share = {"front": (wb - a) / wb, "rear": a / wb}
    transfer = {k: weight / track[k] * (h1 * stiff[k] / denominator + share[k] * centres[k])
                + 2 * m.unsprung(k) * GRAVITY * car.unsprung_height(k) / track[k]
                for k in ("front", "rear")}
    for k in ("front", "rear"):
        assert values[f"{k}_load_transfer"] == pytest.approx(transfer[k], rel=1e-4)
    lltd = 100 * transfer["front"] / (transfer["front"] + transfer["rear"])
    assert values["lltd_front"] == pytest.approx(lltd, rel=1e-4)
    parts = sum(values[f"lltd_front_{p}"] for p in ("elastic", "geometric", "unsprung"))
    assert parts == pytest.approx(values["lltd_front"], rel=1e-12)


def test_load_transfer_balances_the_overturning_moment(car, values):
    """At 1 g the wheels' load transfer carries the whole car's overturning moment, the sprung
    mass's rolled-out centre of gravity included (N·mm)."""
    m = car.masses
    tracks = {k: 2 * abs(car_states_contact_x(car, k)) for k in ("front", "rear")}
    carried = sum(values[f"{k}_load_transfer"] * tracks[k] for k in ("front", "rear"))
    moment = (m.sprung * GRAVITY * (m.cg_height + values["roll_moment_arm"]
                                    * math.radians(values["roll_gradient"]))
              + sum(2 * m.unsprung(k) * GRAVITY * car.unsprung_height(k) for k in ("front", "rear")))
    assert carried == pytest.approx(moment, rel=1e-12)


def test_pitch_centre_meets_the_contact_points_paths_under_pitch(car, values):
    result = analyze_car_states(car, {k: np.array([v, 0.0, -v]) for k, v in
                                      (("heave", 0.0), ("pitch", DELTA), ("roll", 0.0),
                                       ("rack", 0.0))})
    lines = []
    for short in ("fl", "rl"):
        y, z = (result.wheels[short][f"contact_point_{a}"] for a in "yz")
        tangent = np.array([y[0] - y[2], z[0] - z[2]])
        lines.append((tangent, tangent @ np.array([y[1], z[1]])))
    (n1, c1), (n2, c2) = lines
    centre = np.linalg.solve(np.array([n1, n2]), np.array([c1, c2]))
    assert result.wheels["fl"]["wheel_stroke"][1] == pytest.approx(0.0, abs=1e-9)
    assert values["pitch_centre_y"] == pytest.approx(centre[0], abs=0.05)
    # The design state's contact point is on the design ground.
    height = centre[1] - result.wheels["fl"]["contact_point_z"][1]
    assert values["pitch_centre_height"] == pytest.approx(height, abs=0.05)


def test_two_equal_axles_are_the_axle(car):
    """Equal axles and a centred mass: the axle's own roll analysis, a 50 % split, a level
    roll axis; each wheel in heave where its corner's contact point meets the raised ground."""
    equal = car.with_axles(car.front, car.front.replace(name="copy")).replace(
        masses=car.masses.__class__(215, 290, car.wheelbase / 2, 11, 11))
    values = car_values(equal)
    assert values["lltd_front"] == pytest.approx(50.0, abs=1e-9)
    assert values["roll_axis_inclination"] == pytest.approx(0.0, abs=1e-12)
    assert values["front_roll_centre_height"] == pytest.approx(_roll_centres(equal)["front"],
                                                              abs=1e-9)
    rolls = np.array([-2.0, 1.0, 2.5])
    states = {"heave": np.zeros(3), "pitch": np.zeros(3), "roll": rolls, "rack": np.zeros(3)}
    result = analyze_car_states(equal, states)
    axle = roll_axle(axle_of(car.front), rolls).values
    for short in ("fl", "rl"):
        w = result.wheels[short]
        np.testing.assert_allclose(w["wheel_stroke"], axle["stroke_left"], atol=1e-8)
        np.testing.assert_allclose(w["ground_camber"], axle["ground_camber_left"], atol=1e-8)
        np.testing.assert_allclose(w["steer_angle"], axle["steer_angle_left"], atol=1e-8)
    np.testing.assert_allclose(result.axles["rear"]["roll_centre_height"],
                               axle["roll_centre_height"], atol=1e-8)


def test_heave_puts_each_contact_point_on_the_raised_ground(car):
    result = analyze_car_states(car, car_grid({"heave": np.array([-25.0, 30.0]),
                                               "pitch": np.array([0.7]),
                                               "roll": np.array([-1.5]),
                                               "rack": np.array([15.0])}))
    assert not result.failures
    heave, pitch, roll = (result.states[k] for k in ("heave", "pitch", "roll"))
    ground0 = float(analyze_car_states(car, _states()).wheels["fl"]["contact_point_z"][0])
    for short in ("fl", "fr", "rl", "rr"):
        w = result.wheels[short]
        plane = (ground0 + heave - w["contact_point_x"] * np.tan(np.radians(roll))
                 - (w["contact_point_y"] - car.masses.cg_to_front_axle) * np.tan(np.radians(pitch)))
        np.testing.assert_allclose(w["contact_point_z"], plane, atol=1e-8)


def test_analyze_writes_the_car(tmp_path):
    code, out, err = run_cli(["analyze", str(CAR_FILE), "--roll=-1,0,1", "--heave", "0",
                              "--pitch", "0", "--rack", "0", "--out", str(tmp_path / "car")])
    assert code == 0, err
    header = (tmp_path / "car" / "car.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["heave_mm", "pitch_deg", "roll_deg", "rack_mm"]
    assert "rr_ground_camber_deg" in header and "rear_roll_centre_height_mm" in header
    assert "lltd_front" in (tmp_path / "car" / "car.md").read_text()


def test_a_bad_car_file_is_one_line(tmp_path):
    text = CAR_FILE.read_text().replace("cg_to_front_axle: 720", "cg_to_front_axle: 1600")
    path = write_file(tmp_path, text.replace("fs_pushrod_corner.yaml",
                                             str(ROOT / "problems" / "fs_pushrod_corner.yaml"))
                      .replace("fs_rear_corner.yaml", str(ROOT / "problems" / "fs_rear_corner.yaml")))
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2
    assert err.count("\n") == 1 and "cg_to_front_axle" in err and "between the axles" in err


def test_understeer_parts_from_the_tyres_and_the_car_states(car, values):
    """The tyres' part from the masses alone; roll steer's and roll camber's from each axle's
    steer and the outer wheels' ground camber over the car's own roll states (finite
    differences, not the corners' roll_steer and roll_camber)."""
    m = car.masses
    share = (car.wheelbase - m.cg_to_front_axle) / car.wheelbase
    load = {"front": (m.sprung * share + 2 * m.unsprung_front) * GRAVITY,
            "rear": (m.sprung * (1 - share) + 2 * m.unsprung_rear) * GRAVITY}
    c_alpha = dict(zip(("front", "rear"), car.cornering_stiffness, strict=True))
    c_gamma = dict(zip(("front", "rear"), car.camber_stiffness, strict=True))
    tyres = load["front"] / (2 * c_alpha["front"]) - load["rear"] / (2 * c_alpha["rear"])
    assert values["understeer_tyres"] == pytest.approx(tyres, rel=1e-12)
    result = analyze_car_states(car, _states(roll=DELTA))
    steer = {a: (result.axles[a]["steer_angle"][0] - result.axles[a]["steer_angle"][1])
             / (2 * DELTA) for a in ("front", "rear")}
    # Positive roll: the right wheel is the outer one.
    camber = {a: (result.wheels[w]["ground_camber"][0] - result.wheels[w]["ground_camber"][1])
              / (2 * DELTA) for a, w in (("front", "fr"), ("rear", "rr"))}
    gradient = values["roll_gradient"]
    assert values["understeer_roll_steer"] == pytest.approx(
        (steer["rear"] - steer["front"]) * gradient, abs=1e-6)
    assert values["understeer_roll_camber"] == pytest.approx(
        (c_gamma["front"] / c_alpha["front"] * camber["front"]
         - c_gamma["rear"] / c_alpha["rear"] * camber["rear"]) * gradient, abs=1e-7)
    assert "understeer_compliance_steer" not in values       # no axle has bushings
    assert values["understeer_gradient"] == pytest.approx(
        tyres + values["understeer_roll_steer"] + values["understeer_roll_camber"], rel=1e-12)


def test_compliance_steer_part_is_the_mean_toe_under_the_axle_load(car, tmp_path):
    """A rear axle on bushings: its wheels' toe under the lateral load per g, the outer
    wheel's force inboard and the inner's outboard, from the corner's compliance matrix at
    design; toe-in of the outer rear wheel is understeer."""
    from dwbopt.analysis.compliance import compliance_values
    from dwbopt.io.layout_file import read_layout

    text = (ROOT / "problems" / "fs_rear_corner.yaml").read_text().replace(
        "  anti_roll_bar: {droplink_on: rocker, rate: 4000}\n",
        "  anti_roll_bar: {droplink_on: rocker, rate: 4000}\n  compliance:\n    bushings:\n"
        + "".join(f"      {p}: {{radial: 3000, axial: 600}}\n" for p in
                  ("lower_front_pivot", "lower_rear_pivot", "upper_front_pivot",
                   "upper_rear_pivot"))
        + "      tie_rod_inner: {radial: 2000, axial: 2000, axis: [1, 0, 0]}\n")
    rear = read_layout(write_file(tmp_path, text, "rear.yaml"))
    bushed = car.with_axles(car.front, rear)
    values = car_values(bushed)
    corner = bushed.rear
    from dwbopt.analysis.analyze import analyze_points
    design = analyze_points(corner, np.zeros(1), strokes=np.zeros(1))
    c = compliance_values(corner, corner.mechanism, corner.params(), design.q, design.rack,
                          ("lateral_compliance_steer",))["lateral_compliance_steer"][0]
    load = bushed.axle_load("rear")
    # Outer (right) wheel: inboard force F_o, toe change c·F_o, heading +c·F_o; inner (left):
    # outboard force F_i, toe change −c·F_i, heading +c·F_i: the mean c·(F_o + F_i)/2.
    mean_rear = c * load / 1000 / 2
    assert values["understeer_compliance_steer"] == pytest.approx(mean_rear, rel=1e-12)
    assert np.sign(values["understeer_compliance_steer"]) == np.sign(c)


@pytest.mark.parametrize("command", ["solve", "explore", "pareto"])
def test_a_car_file_given_for_a_design_problem_says_what_to_do(command, tmp_path):
    code, _, err = run_cli([command, str(CAR_FILE), "--out", str(tmp_path / "o")])
    assert code == 2 and err.count("\n") == 1
    assert "is a car file, not a design problem" in err and "dwbopt analyze" in err


def test_a_missing_axle_file_is_one_line(tmp_path):
    write_file(tmp_path, (ROOT / "problems" / "fs_pushrod_corner.yaml").read_text(),
               "fs_pushrod_corner.yaml")
    path = write_file(tmp_path, CAR_FILE.read_text().replace("rear: fs_rear_corner.yaml",
                                                             "rear: nothere.yaml"), "car.yaml")
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and err.count("\n") == 1
    assert "car.rear" in err and "nothere.yaml" in err and "not found" in err
