"""The axle in the design NLP: the opposite corner's states at the axle points, roll points,
exact derivatives of both, and the shipped Formula Student axle problem."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze, analyze_rolls
from dwbopt.analysis.axle import steer_axle
from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.model.axle import axle_of
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.solution import solve, solve_transcription
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from tests.helpers import write_file
from tests.nlp.test_structured import assert_derivatives_match


@pytest.fixture(scope="module")
def axle_problem():
    # The shipped problem on a coarser grid, so that the expanded reference builds quickly.
    return read_problem(example("fs_front_axle_design.yaml")).regrid(strokes=[-20, 0, 20])


@pytest.mark.slow
def test_axle_and_roll_derivatives_equal_ad_of_the_plain_construction(axle_problem):
    structured, plain = transcribe(axle_problem), transcribe_expanded(axle_problem)
    assert structured.rows == plain.rows and structured.blocks == plain.blocks
    assert "mirror_kingpin_loop" in structured.blocks
    k = len(axle_problem.axle_points)
    assert k == 5 and structured.n_variables == 11 + 3 * (axle_problem.grid.size + k)
    assert_derivatives_match(structured, plain, seed=5, points=3, inside=(0.3, 0.7))
    a, b = solve_transcription(structured), solve_transcription(plain)
    assert a.verified and b.verified
    assert a.objective == pytest.approx(b.objective, rel=1e-7, abs=1e-9)


def test_the_shipped_axle_problem_meets_its_targets():
    problem = read_problem(example("fs_front_axle_design.yaml"))
    result = solve(problem)
    assert result.verified, result.message
    layout = result.layout
    # Re-verified on the analysis path, independently of the NLP's values: both corners
    # steered, the corner rolled.
    steer = steer_axle(axle_of(layout), np.array([-30.0, -15.0, 15.0, 30.0]))
    np.testing.assert_allclose(steer.values["ackermann"][[0, 3]], 40.0, atol=0.01)
    assert np.all(steer.values["ackermann"][[1, 2]] >= 30.0 - 1e-6)
    design = analyze(layout, Grid([0.0], [0.0]))
    assert design["anti_dive"][0] == pytest.approx(20.0, abs=0.01)
    rolled = analyze_rolls(layout, np.array([1.0, 2.0]))
    np.testing.assert_allclose(rolled["roll_camber"], 0.6, atol=0.01)
    ratio = steer_axle(axle_of(layout), np.array([0.0])).values["steering_ratio"][0]
    assert 4.0 - 1e-6 <= ratio <= 7.0 + 1e-6
    start = problem.start
    assert abs(analyze(start, Grid([0.0], [0.0]))["anti_dive"][0] - 20.0) > 5   # it had to move


@pytest.mark.parametrize("item, fragment", [
    ("{quantity: ackermann, target: 40, roll: 1}", "not at roll points"),
    ("{quantity: roll_camber, target: 0.6, roll: 1, stroke: 0}", "give either roll or stroke/rack"),
    ("{quantity: lever_ratio, target: -1.5, stroke: 0, rack: 0}", "no damper points"),
    ("{quantity: steering_ratio, target: 5, stroke: 0, rack: 0}",
     "vehicle.rack_travel_per_revolution"),
])
def test_axle_targets_that_cannot_be_are_refused(tmp_path, item, fragment):
    layout = (example("fs_front_axle.yaml")).read_text()
    layout = layout.replace(
        "  rack_travel_per_revolution: 90      # mm of rack per steering-wheel turn\n", "")
    layout = layout.replace("    damper_body:       [270, 40, 520]\n", "").replace(
        "    damper_arm:        [500, 10, 140]\n", "")
    write_file(tmp_path, layout, "car.yaml")
    path = write_file(tmp_path, f"""name: refused
start: car.yaml
design: {{tie_rod_outer.y: [50, 90]}}
grid: {{wheel_stroke: [0], rack_stroke: [0], roll: [1]}}
targets:
  - {item}
""", "p.yaml")
    with pytest.raises(InputError) as err:
        read_problem(path)
    assert fragment in str(err.value) and "p.yaml" in str(err.value)
