"""The states alone (the start of a design NLP): the same states, failures and rocker angles
as the full analysis, which computes every characteristic on the way."""

from __future__ import annotations

import numpy as np

from dwbopt.analysis.analyze import analyze
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.problem.grid import Grid


def test_the_states_alone_are_the_full_analysis_states():
    for name in ("mori2014_offset.yaml", "fs_pushrod_corner.yaml"):
        layout = read_layout(example(name))
        # Far strokes and racks: some states cannot assemble, for different reasons.
        grid = Grid(np.linspace(-300.0, 300.0, 41), [0.0, 30.0, 200.0])
        full, states = analyze(layout, grid), analyze(layout, grid, quantities=())
        assert full.failures and not full.assembled.all()
        np.testing.assert_array_equal(states.assembled, full.assembled)
        assert [f.describe() for f in states.failures] == [f.describe() for f in full.failures]
        np.testing.assert_array_equal(states.q, full.q)
        if layout.actuation.rocker:
            np.testing.assert_array_equal(states["rocker_angle"], full["rocker_angle"])


def test_a_few_quantities_are_those_of_the_full_analysis():
    from dwbopt.analysis.analyze import analyze_points

    for name, quantities in (("mori2014_offset.yaml", ("camber", "roll_centre_height",
                                                        "side_view_swing_arm_angle")),
                             ("fs_pushrod_corner.yaml", ("motion_ratio", "arb_ratio", "toe_change"))):
        layout = read_layout(example(name))
        strokes, racks = np.linspace(-80.0, 80.0, 17), np.full(17, 12.0)
        full = analyze_points(layout, racks, strokes=strokes)
        few = analyze_points(layout, racks, strokes=strokes, quantities=quantities)
        np.testing.assert_array_equal(few.q, full.q)
        for quantity in quantities:
            np.testing.assert_allclose(few[quantity], full[quantity], rtol=1e-12, atol=1e-12)
