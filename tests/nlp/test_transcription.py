"""The transcription's structure: sizes, named row blocks, bounds, and its values at the start."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.structured import transcribe
from dwbopt.nlp.transcription import PointRows, target_values
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import (
    Constraint,
    FreeCoordinate,
    LayoutReference,
    Problem,
    Selection,
    Target,
)


@pytest.fixture(scope="module")
def problem(offset, zero_offset) -> Problem:
    return Problem(
        "structure", offset,
        (FreeCoordinate("tie_rod_inner.z", -50, 0), FreeCoordinate("upper_front_pivot.z", 280, 330)),
        Grid([-40, -20, 0, 20, 40], [0, 30]),
        targets=(Target("camber", LayoutReference(zero_offset)),),
        constraints=(Constraint("caster_trail", Selection(stroke=0), lower=5.0, upper=20.0),
                     Constraint("toe_change", Selection(rack=0), upper=0.5)))


@pytest.mark.parametrize("construct", [transcribe, transcribe_expanded])
def test_sizes_and_row_blocks(problem, construct):
    tr = construct(problem)
    n = problem.grid.size
    assert tr.n_variables == 2 + 3 * n and tr.nlp["x"].shape == (tr.n_variables, 1)
    assert tr.n_constraints == 3 * n + 2 + 5 == tr.nlp["g"].shape[0] == len(tr.rows)
    assert list(tr.blocks) == ["kingpin_loop", "tie_rod_loop", "stroke", "constraints.0",
                               "constraints.1"]
    # The blocks cover every row once, in order.
    covered = np.concatenate([np.arange(tr.n_constraints)[s] for s in tr.blocks.values()])
    assert covered.tolist() == list(range(tr.n_constraints))
    for name, kind in (("kingpin_loop", "closure"), ("tie_rod_loop", "closure"), ("stroke", "stroke")):
        rows = tr.rows[tr.blocks[name]]
        assert len(rows) == n and {r.kind for r in rows} == {kind}
        assert rows[7].label.endswith(problem.grid.label(7))
        assert (tr.lbg[tr.blocks[name]] == 0).all() and (tr.ubg[tr.blocks[name]] == 0).all()
    c0 = tr.blocks["constraints.0"]
    assert [r.label for r in tr.rows[c0]] == ["caster_trail at stroke 0 mm, rack 0 mm",
                                              "caster_trail at stroke 0 mm, rack 30 mm"]
    assert tr.lbg[c0].tolist() == [5.0, 5.0] and tr.ubg[c0].tolist() == [20.0, 20.0]
    c1 = tr.blocks["constraints.1"]
    assert np.isneginf(tr.lbg[c1]).all() and (tr.ubg[c1] == 0.5).all()
    assert tr.lbx[:2].tolist() == [-50, 280] and tr.ubx[:2].tolist() == [0, 330]


@pytest.mark.parametrize("construct", [transcribe, transcribe_expanded])
def test_the_start_point_closes_the_loops_and_matches_the_analysis(problem, construct):
    tr = construct(problem)
    start = analyze(problem.start, problem.grid)
    free, q = tr.split(tr.x0)
    assert free.tolist() == problem.start_values().tolist()
    np.testing.assert_allclose(q, start.q, atol=1e-12)
    out = np.asarray(tr.values(tr.x0))
    row = PointRows.of(tr.mechanism)
    for closure in tr.mechanism.closure_names:
        np.testing.assert_allclose(out[row[closure]], 0, atol=1e-9)
    np.testing.assert_allclose(out[row["wheel_stroke"]], problem.grid.point_strokes, atol=1e-9)
    np.testing.assert_allclose(out[row["caster_trail"]], start["caster_trail"], atol=1e-9)


def test_a_reference_layout_is_evaluated_at_transcription(problem, zero_offset):
    (values,) = target_values(problem)
    np.testing.assert_allclose(values, analyze(zero_offset, problem.grid)["camber"], atol=1e-12)
