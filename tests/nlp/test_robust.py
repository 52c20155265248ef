"""Robust design: hard constraints held at their tolerance stacks, built with the exact
sensitivities, against the independent numeric stack of the tolerance study, finite
differences of the closed form, AD of the plain construction and a Monte Carlo check."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.errors import InputError, ProblemError
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.robust import row_values, stack_values
from dwbopt.nlp.solution import solve
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from dwbopt.problem.tolerances import Tolerances
from dwbopt.studies.tolerance import limit_check, tolerance_study

from .test_structured import assert_derivatives_match


@pytest.fixture(scope="module")
def robust():
    return read_problem(example("mori2014_robust.yaml")).regrid(strokes=[-60, -20, 0, 20, 60])


def test_the_stack_is_the_tolerance_studys_linear_worst_case_and_rss(robust):
    layout, tol = robust.start, robust.tolerances
    grid = Grid([-60.0, 30.0], [0.0, 25.0])
    study = tolerance_study(layout, grid, tol, samples=200, quantities=("toe_change", "camber"),
                            compile=False, linearity=())
    a = analyze(layout, grid)
    for k, quantity in enumerate(("toe_change", "camber")):
        worst = stack_values(robust, layout.mechanism, layout.params(), a.q, a.rack, quantity)
        np.testing.assert_allclose(worst, study.worst[k], rtol=1e-9, atol=1e-12)
        rss = stack_values(robust.replace(robust="rss"), layout.mechanism, layout.params(), a.q,
                           a.rack, quantity)
        np.testing.assert_allclose(rss, 3 * study.rss[k], rtol=1e-9, atol=1e-12)


def test_the_stack_is_the_worst_corner_of_the_box_for_small_tolerances(robust):
    """For ±0.001 mm the linear worst case is the largest deviation over the box's corners
    in the sign pattern of the sensitivities, found here by perturbing the layout itself."""
    layout = robust.start
    tol = Tolerances({"tie_rod_inner": 0.001, "lower_ball_joint.z": 0.001}, "uniform")
    small = robust.replace(tolerances=tol)
    grid = Grid([40.0], [0.0])
    a = analyze(layout, grid)
    w = stack_values(small, layout.mechanism, layout.params(), a.q, a.rack, "toe_change")[0]
    base = a["toe_change"][0]
    # Central differences of the closed form give each coordinate's slope.
    slopes = []
    for name in tol.names:
        h = 1e-4
        up = analyze(layout.with_coordinates({name: layout.coordinate(name) + h}), grid)
        dn = analyze(layout.with_coordinates({name: layout.coordinate(name) - h}), grid)
        slopes.append((up["toe_change"][0] - dn["toe_change"][0]) / (2 * h))
    corner = {n: layout.coordinate(n) + 0.001 * np.sign(s) for n, s in zip(tol.names, slopes, strict=True)}
    moved = analyze(layout.with_coordinates(corner), grid)["toe_change"][0] - base
    assert w == pytest.approx(moved, rel=1e-3)
    assert w == pytest.approx(sum(abs(s) * 0.001 for s in slopes), rel=1e-6)


@pytest.mark.slow
def test_robust_rows_and_derivatives_equal_the_plain_construction(robust):
    structured, plain = transcribe(robust), transcribe_expanded(robust)
    assert structured.rows == plain.rows and structured.blocks == plain.blocks
    labels = [r.label for r in structured.rows if r.kind == "characteristic"]
    # Two-sided bump steer: a lower and an upper row per point; one-sided limits one row.
    assert sum("toe_change − tolerance stack" in s for s in labels) == 5
    assert sum("toe_change + tolerance stack" in s for s in labels) == 5
    assert sum(s.startswith("roll_centre_height − tolerance stack") for s in labels) == 1
    assert sum(s.startswith("ground_camber + tolerance stack") for s in labels) == 1
    assert not any("roll_centre_height +" in s or "ground_camber −" in s for s in labels)
    assert_derivatives_match(structured, plain, seed=5, points=2)


@pytest.mark.slow
def test_robust_solution_keeps_its_limits_for_the_parts_off_the_line(robust):
    nominal, held = solve(robust.replace(tolerances=None)), solve(robust)
    assert nominal.verified and held.verified
    # Every robust row holds at the closed-form re-analysis: value ± stack within the limit.
    rows = row_values(robust, held.layout.mechanism, held.layout.params(), held.reanalysis.q, held.values)
    for r in rows:
        assert r.stack > 0
        if r.side.upper is not None:
            assert r.value <= r.side.upper + 1e-6
        if r.side.lower is not None:
            assert r.value >= r.side.lower - 1e-6
    assert any(lim.state == "active" for lim in held.limits[len(robust.free):])
    checks = [limit_check(s.layout, robust, robust.tolerances, samples=4000, seed=1, compile=False)
              for s in (nominal, held)]
    assert checks[1].within >= 0.997
    assert checks[0].within < 0.6


@pytest.mark.parametrize("change, field, words", [
    ("robust: best", "robust", "not one of worst_case, rss"),
    ("tolerances: {default: -1}", "tolerances.default", "tolerance ≥ 0"),
    ("tolerances: {nowhere: 1}", "tolerances.nowhere", "unknown key"),
    ("tolerances: nofile.yaml", "tolerances", "not found"),
])
def test_bad_robust_fields_name_the_field(tmp_path, change, field, words):
    text = example("mori2014_robust.yaml").read_text()
    key = change.split(":")[0]
    text = "\n".join(line for line in text.splitlines() if not line.startswith(key + ":"))
    path = tmp_path / "p.yaml"
    for name in ("mori2014_zero_offset.yaml", "mori2014_tolerances.yaml"):
        (tmp_path / name).write_text(example(name).read_text())
    path.write_text(text + "\n" + change + "\n")
    with pytest.raises(InputError) as err:
        read_problem(path)
    assert err.value.field == field and words in str(err.value)


def test_axle_and_roll_constraints_are_refused_with_tolerances(robust):
    from dwbopt.problem.problem import Constraint, Selection

    axle = read_problem(example("fs_front_axle_design.yaml"))   # ackermann among its limits
    with pytest.raises(ProblemError, match="robust constraints are on corner quantities"):
        axle.replace(tolerances=Tolerances({"tie_rod_inner": 0.3}))
    rolled = robust.regrid(rolls=[1.0])
    with pytest.raises(ProblemError, match="roll points"):
        rolled.replace(constraints=(Constraint("roll_camber", Selection(roll=(1.0,)), 0, 1),))
