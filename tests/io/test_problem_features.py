"""Problem-file conveniences: a free coordinate's own start, bounds relative to the start, and
targets normalised by their number of points."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.solution import solve
from dwbopt.problem.problem import FreeCoordinate

from ..helpers import write_file

BASE = f"""
name: features
start: {example("mori2014_offset.yaml")}
design:
  tie_rod_inner.z: {{bounds: [-50, 0], start: -20}}
  upper_front_pivot.z: {{within: 5}}
  lower_rear_pivot: {{z: {{within: 4, start: -80}}}}
grid: {{wheel_stroke: -40:40:20, rack_stroke: [0]}}
targets:
  - {{quantity: toe_change, target: 0}}
"""


def test_free_coordinates_with_their_own_start_and_relative_bounds(tmp_path):
    problem = read_problem(write_file(tmp_path, BASE))
    assert problem.free == (FreeCoordinate("tie_rod_inner.z", -50, 0, -20),
                            FreeCoordinate("upper_front_pivot.z", 300, 310),
                            FreeCoordinate("lower_rear_pivot.z", -84, -76, -80))
    # The starts move the start layout; they are not "set and held".
    assert problem.start.coordinate("tie_rod_inner.z") == -20
    assert problem.start.coordinate("lower_rear_pivot.z") == -80
    assert problem.start.coordinate("upper_front_pivot.z") == 305
    assert problem.start_values().tolist() == [-20, 305, -80] and not problem.fixed
    assert FreeCoordinate.around("tie_rod_inner.z", -20, 3) == \
        FreeCoordinate("tie_rod_inner.z", -23, -17, -20)


@pytest.mark.parametrize("old, new, fragment", [
    ("{bounds: [-50, 0], start: -20}", "{bounds: [-50, 0], within: 3}", "either 'bounds' or 'within'"),
    ("{bounds: [-50, 0], start: -20}", "{start: -20}", "needs 'bounds: [min, max]' or 'within: mm'"),
    ("{bounds: [-50, 0], start: -20}", "{bounds: [-50, 0], start: 10}",
     "design.tie_rod_inner.z: the start value 10 mm lies outside the bounds [-50, 0]"),
    ("{within: 5}", "{within: -5}", "upper_front_pivot.z.within: must be greater than zero"),
    ("targets:", "normalise: median\ntargets:", "normalise: 'median' is not one of sum, mean"),
])
def test_bad_forms_are_named(tmp_path, old, new, fragment):
    from dwbopt.errors import InputError

    with pytest.raises(InputError) as err:
        read_problem(write_file(tmp_path, BASE.replace(old, new)))
    assert fragment in str(err.value)


def objective_on(problem, step: float) -> float:
    solution = solve(problem.regrid(strokes=np.arange(-60.0, 60.0 + step / 2, step)))
    assert solution.verified
    return solution.objective


@pytest.mark.slow
def test_mean_keeps_the_balance_whatever_the_grid_spacing(tmp_path):
    text = BASE.replace("targets:", "normalise: mean\ntargets:").replace(
        "  - {quantity: toe_change, target: 0}",
        "  - {quantity: toe_change, target: 0}\n  - {quantity: roll_centre_height, stroke: 0, "
        "target: 90, weight: 0.001}")
    mean = read_problem(write_file(tmp_path, text))
    total = mean.replace(normalise="sum")
    coarse, fine = objective_on(mean, 20.0), objective_on(mean, 2.0)
    assert fine == pytest.approx(coarse, rel=0.15)        # a mean does not grow with the points
    ratio = objective_on(total, 2.0) / objective_on(total, 20.0)
    assert ratio > 3                                       # a sum does: 61 points against 7
