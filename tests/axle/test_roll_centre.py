"""The axle's roll centre and each wheel's roll values as axle quantities: against a line
intersection written here, a geometric identity in heave, and as targets of a design at roll
points with exact derivatives."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze, analyze_rolls
from dwbopt.analysis.axle import analyze_with_axle, roll_axle
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.model.axle import axle_of
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.solution import solve
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from tests.helpers import write_file
from tests.nlp.test_structured import assert_derivatives_match

FS = example("fs_front_axle.yaml")


def intersection(left, right, phi_deg: np.ndarray, ground_z: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the two wheels' lines through their contact points, normal to their paths in the
    front view, meet: by a 2 × 2 solve per roll, its height above the ground rolled by φ."""
    x, h = [], []
    for i, phi in enumerate(np.radians(phi_deg)):
        normals = np.array([[w["contact_x_rate"][i], w["contact_z_rate"][i]] for w in (left, right)])
        points = np.array([[w["contact_point_x"][i], w["contact_point_z"][i]] for w in (left, right)])
        centre = np.linalg.solve(normals, np.sum(normals * points, axis=1))
        x.append(centre[0])
        h.append(centre[0] * np.sin(phi) + (centre[1] - ground_z) * np.cos(phi))
    return np.array(x), np.array(h)


def test_the_roll_centre_is_where_the_wheels_lines_meet():
    axle = axle_of(read_layout(FS))
    phi = np.array([-3.0, -1.0, 0.5, 2.0, 3.0])
    roll = roll_axle(axle, phi)
    left, right = analyze_rolls(axle.left, -phi), analyze_rolls(axle.right, phi)
    ground = float(analyze(axle.left, Grid([0.0], [0.0]))["contact_point_z"][0])
    x, h = intersection(left, right, phi, ground)
    np.testing.assert_allclose(roll.values["roll_centre_x"], x, atol=1e-9)
    np.testing.assert_allclose(roll.values["roll_centre_height"], h, atol=1e-9)
    assert np.ptp(x) > 10          # it moves sideways in roll


def test_in_heave_it_is_the_corners_roll_centre_on_the_centreline():
    layout = read_layout(FS)
    grid = Grid([-20.0, 0.0, 20.0], [0.0])
    a = analyze_with_axle(layout, grid, True)
    np.testing.assert_allclose(a["axle_roll_centre_x"], 0.0, atol=1e-9)
    np.testing.assert_allclose(a["axle_roll_centre_height"], a["roll_centre_height"], atol=1e-9)
    np.testing.assert_allclose(a["wheel_stroke_left"], a["wheel_stroke_right"], atol=1e-9)


PROBLEM = f"""
name: roll-centre-in-roll
start: {FS}
design:
  upper_front_pivot.z: {{within: 15}}
  upper_rear_pivot.z: {{within: 15}}
  lower_front_pivot.z: {{within: 10}}
grid: {{wheel_stroke: [0], rack_stroke: [0], roll: [1, 2]}}
targets:
  - {{quantity: axle_roll_centre_x, roll: [1, 2], target: 0, weight: 1.0e-2, normalise: mean}}
  - {{quantity: axle_roll_centre_height, roll: [1, 2], target: 40, weight: 1.0e-2, normalise: mean}}
constraints:
  - {{quantity: ground_camber_right, roll: 2, max: 0}}
"""


def test_the_roll_centres_place_in_roll_is_a_target(tmp_path):
    problem = read_problem(write_file(tmp_path, PROBLEM, "p.yaml"))
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=4, points=2, inside=(0.3, 0.7))
    solution = solve(problem)
    assert solution.verified
    start = roll_axle(axle_of(problem.start), np.array([-1.0, -2.0]))
    # Independently: both wheels of the solved layout rolled, and their lines intersected.
    # (The design corner is the left one, rolled towards it: the body roll is −φ.)
    solved = axle_of(solution.layout)
    phi = np.array([-1.0, -2.0])
    left, right = analyze_rolls(solved.left, -phi), analyze_rolls(solved.right, phi)
    ground = float(analyze(solved.left, Grid([0.0], [0.0]))["contact_point_z"][0])
    x, h = intersection(left, right, phi, ground)
    assert np.max(np.abs(x)) < 0.7 * np.max(np.abs(start.values["roll_centre_x"]))
    np.testing.assert_allclose(solution.values["axle_roll_centre_x"][-2:], x, atol=1e-6)
    np.testing.assert_allclose(solution.values["axle_roll_centre_height"][-2:], h, atol=1e-6)
    def objective(x: np.ndarray, h: np.ndarray) -> float:   # the two targets' terms
        return 1e-2 * np.mean(x**2) + 1e-2 * np.mean((h - 40) ** 2)

    before = objective(start.values["roll_centre_x"], start.values["roll_centre_height"])
    assert objective(x, h) == pytest.approx(solution.objective, rel=1e-6) and objective(x, h) < 0.7 * before
