"""The grid: the one place that knows the order, the index and the label of a point."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.problem.grid import Grid, SelectionError


def test_points_are_rack_major():
    grid = Grid([-10, 0, 10], [0, 25])
    assert grid.size == 6
    assert grid.point_strokes.tolist() == [-10, 0, 10, -10, 0, 10]
    assert grid.point_racks.tolist() == [0, 0, 0, 25, 25, 25]
    for r in range(2):
        for s in range(3):
            j = grid.index(s, r)
            assert (grid.point_strokes[j], grid.point_racks[j]) == (grid.strokes[s], grid.racks[r])
    assert grid.label(4) == "stroke 0 mm, rack 25 mm"
    assert grid.short_label(4) == "stroke 0, rack 25"
    assert Grid.steering([0, 10], arm_angle=True).label(1) == "lower-arm angle 0 deg, rack 10 mm"


def test_selection_by_value():
    grid = Grid([-10, 0, 10], [0, 25])
    assert grid.select().tolist() == list(range(6))
    assert grid.select(strokes=[10]).tolist() == [2, 5]
    assert grid.select(strokes=[10, -10], racks=[25]).tolist() == [5, 3]
    # A value must be on the grid, not merely close to it.
    with pytest.raises(SelectionError) as err:
        grid.select(strokes=[10.00005])
    assert "10.00005 mm is not on the grid's stroke values (-10, 0, 10)" in str(err.value)


def test_regrid_and_validation():
    grid = Grid([-10, 0, 10], [0, 25])
    finer = grid.regrid(strokes=np.linspace(-10, 10, 5))
    assert finer.size == 10 and finer.racks.tolist() == [0, 25]
    assert finer != grid and grid.regrid() == grid
    for strokes, racks in (([], [0]), ([0, 0], [0]), ([0], [np.nan])):
        with pytest.raises(ValueError):
            Grid(strokes, racks)
    with pytest.raises(ValueError):
        grid.strokes[0] = 5.0
