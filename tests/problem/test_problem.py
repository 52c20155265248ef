"""Problems built, copied and varied in Python, validated without files or numerics."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dwbopt.errors import ProblemError
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import (
    Constraint,
    FreeCoordinate,
    LayoutReference,
    Problem,
    Selection,
    Target,
)


@pytest.fixture
def problem(offset, zero_offset) -> Problem:
    return Problem(
        "python", offset, (FreeCoordinate("tie_rod_inner.z", -50, 0),),
        Grid([-40, 0, 40], [0, 30]),
        targets=(Target("toe_change", 0.0, Selection(rack=0), weight=2.0),
                 Target("camber", LayoutReference(zero_offset, "zero offset"))),
        constraints=(Constraint("caster_trail", Selection(stroke=0, rack=0), lower=5.0),))


def test_selections_resolve_against_the_grid(problem):
    assert problem.targets[0].selection.indices(problem.grid).tolist() == [0, 1, 2]
    assert problem.targets[1].selection.indices(problem.grid).tolist() == list(range(6))
    assert problem.constraints[0].selection.indices(problem.grid).tolist() == [1]
    assert problem.targets[0].selection.label == "all strokes, rack 0"
    assert problem.targets[1].source == "layout zero offset"
    assert problem.start_values().tolist() == [-29.5]


def test_regrid_is_a_method_and_the_original_stays(problem):
    finer = problem.regrid(strokes=np.arange(-40.0, 41.0, 5.0))
    assert finer.grid.size == 17 * 2 and problem.grid.size == 6
    assert finer.constraints[0].selection.indices(finer.grid).tolist() == [8]
    with pytest.raises(ProblemError) as err:
        problem.regrid(strokes=[-40.0, 40.0])  # the constraint's stroke 0 is gone
    assert err.value.keypath == ("constraints", 0, "stroke")


@pytest.mark.parametrize("change, keypath, message", [
    ({"free": (FreeCoordinate("tie_rod_inner.z", 0, -50),)}, ("design", "tie_rod_inner.z"),
     "min 0 is greater than max -50"),
    ({"free": (FreeCoordinate("tie_rod_inner.z", -20, 0),)}, ("design", "tie_rod_inner.z"),
     "the start value -29.5 mm lies outside the bounds [-20, 0]"),
    ({"free": (FreeCoordinate("tie_rod_innr.z", -50, 0),)}, ("design", "tie_rod_innr.z"),
     "did you mean 'tie_rod_inner.z'?"),
    ({"fixed": {"tie_rod_inner.z": -29.5}}, ("design", "tie_rod_inner.z"), "both set (held fixed) and free"),
    ({"free": ()}, ("design",), "frees no coordinate"),
    ({"targets": (Target("toe_chnage", 0.0),)}, ("targets", 0, "quantity"), "did you mean 'toe_change'?"),
    ({"targets": (Target("toe", (1.0, 2.0)),)}, ("targets", 0, "target"), "lists 2 values for 6"),
    ({"targets": (Target("toe", 0.0, Selection(stroke=(0, 7))),)}, ("targets", 0, "stroke", 1),
     "7 mm is not on the grid's stroke values"),
    ({"constraints": (Constraint("toe"),)}, ("constraints", 0), "needs 'min', 'max' or both"),
    ({"targets": (), "constraints": ()}, (), "nothing to design for"),
    ({"solver": {"tol": 1e-8, "max_itr": 5}}, ("solver", "max_itr"), "did you mean 'max_iter'?"),
])
def test_inconsistent_problems_name_the_field(problem, change, keypath, message):
    with pytest.raises(ProblemError) as err:
        dataclasses.replace(problem, **change)
    assert err.value.keypath == keypath
    assert message in err.value.message


def test_a_problem_is_immutable(problem):
    with pytest.raises(dataclasses.FrozenInstanceError):
        problem.name = "x"
    with pytest.raises(TypeError):
        problem.solver["tol"] = 1.0
