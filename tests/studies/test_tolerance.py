"""``dwbopt tolerance``: the linear stack from the exact sensitivities against Monte Carlo."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.errors import InputError, ProblemError
from dwbopt.io.examples import example
from dwbopt.io.tolerance_file import read_tolerances
from dwbopt.problem.grid import Grid
from dwbopt.problem.tolerances import Tolerances
from dwbopt.studies.tolerance import tolerance_study
from tests.helpers import run_cli, write_file

ARMS = ("lower_rear_pivot", "lower_front_pivot", "upper_rear_pivot", "upper_front_pivot",
        "lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "tie_rod_inner")


@pytest.mark.parametrize("distribution", ["uniform", "normal"])
def test_small_tolerances_give_the_linear_rss(offset, distribution):
    tol = Tolerances({p: 0.05 for p in ARMS}, distribution)
    s = tolerance_study(offset, Grid([-50.0, 40.0], [0.0, 20.0]), tol, samples=20_000, seed=2,
                        linearity=())
    assert not s.failed.any()
    # 20,000 samples: the standard deviation's own sampling error is 0.5 %.
    np.testing.assert_allclose(s.std, s.rss, rtol=0.02)
    # The worst case bounds every sample; the Monte Carlo mean sits on the nominal value.
    assert np.all(s.quantiles[..., 2] - s.nominal <= s.worst + 1e-12)
    assert np.all(s.nominal - s.quantiles[..., 0] <= s.worst + 1e-12)
    np.testing.assert_allclose(s.mean, s.nominal, atol=0.1 * s.rss.max())


def test_the_samples_follow_their_distribution():
    tol = Tolerances({"tie_rod_inner": 0.3, "upper_ball_joint.z": 0.6}, "uniform")
    d = tol.sample(200_000, 0)
    assert d.shape == (200_000, 4) and np.all(np.abs(d) <= tol.plus_minus)
    np.testing.assert_allclose(d.std(axis=0), tol.sigma, rtol=0.01)
    normal = Tolerances({"tie_rod_inner": 0.3}, "normal")
    np.testing.assert_allclose(normal.sample(200_000, 1).std(axis=0), 0.1, rtol=0.01)
    np.testing.assert_array_equal(tol.sample(10, 5), tol.sample(10, 5))


def test_the_design_position_is_fixed_by_the_layout(offset):
    """Static toe and camber are wheel data: a hardpoint's tolerance cannot move them at the
    design position, and both stacks say so."""
    s = tolerance_study(offset, Grid([0.0], [0.0]), Tolerances({p: 0.5 for p in ARMS}),
                        samples=500, linearity=())
    for name in ("toe", "camber"):
        k = s.quantities.index(name)
        assert s.rss[k, 0] < 1e-12 and s.std[k, 0] < 1e-9


def test_the_command_writes_the_stack_and_refuses_bad_files(tmp_path):
    code, out, err = run_cli(["tolerance", str(example("mori2014_offset.yaml")), "--tolerances",
                              str(example("mori2014_tolerances.yaml")), "--stroke", "-40,0,40",
                              "--samples", "2000", "--no-plots", "--out", str(tmp_path / "t")])
    assert code == 0, err
    rows = (tmp_path / "t" / "tolerance.csv").read_text().splitlines()
    assert len(rows) == 1 + 8 * 3 and "rss_sigma" in rows[0]
    assert "Where the linear stack holds" in (tmp_path / "t" / "report.md").read_text()
    bad = write_file(tmp_path, "tolerances: {lower_ball_jiont: 0.5}\n", "bad.yaml")
    with pytest.raises(InputError) as exc:
        read_tolerances(bad)
    assert "lower_ball_jiont" in str(exc.value) and "did you mean" in str(exc.value)
    with pytest.raises(ProblemError):
        Tolerances({"tie_rod_inner": -1.0})
    # Tolerances too large for the linkage: the samples that cannot assemble are counted, exit 1.
    huge = write_file(tmp_path, "tolerances: {lower_ball_joint: 150}\n", "huge.yaml")
    code, _, err = run_cli(["tolerance", str(example("mori2014_offset.yaml")), "--tolerances",
                            str(huge), "--stroke", "60", "--samples", "500", "--no-plots",
                            "--out", str(tmp_path / "h")])
    assert code == 1 and "cannot assemble" in err


def test_monte_carlo_states_equal_the_analysis_of_each_sampled_layout(offset):
    """Far deviations (the shipped tolerances ×60): the first pass's few root steps leave some
    sample-states short of their stroke, the second pass reaches them, and every sample then
    equals the closed-form analysis of its own layout (its own Newton solve on the stroke)."""
    from dwbopt.analysis.analyze import analyze
    from dwbopt.analysis.functions import closed_form_function
    from dwbopt.studies import tolerance as mc

    tol = read_tolerances(example("mori2014_tolerances.yaml"), tuple(offset.hardpoints)).scaled(60)
    grid = Grid([-60.0, -20.0, 30.0, 60.0], [0.0])
    nominal = analyze(offset, grid)
    base, theta0 = offset.params(), nominal.q[0] * offset.sign
    slopes = [float(closed_form_function(offset.mechanism)[1](base, t, r)[3])
              for t, r in zip(theta0, grid.point_racks, strict=True)]
    quantities = ("toe", "camber", "caster_trail", "roll_centre_height")
    shared = mc.Shared(offset.mechanism, base, tol.indices, theta0, grid.point_racks,
                       grid.point_strokes, np.array(slopes), quantities, False)
    deltas = tol.sample(60, 3)
    k = len(quantities)
    first = mc._evaluate(shared, deltas, mc.ROOT_STEPS)
    assert (np.abs(first[..., k]) >= mc.REFINE_ABOVE).any()     # some needed the second pass
    raw = mc.evaluate_samples(shared, deltas)
    ok = mc._assembled(raw, k)
    assert ok.mean() > 0.9
    for i in range(len(deltas)):
        params = base.copy()
        params[tol.indices] += deltas[i]
        a = analyze(offset.with_params(params, "sample"), grid)
        assembled = np.zeros(grid.size, bool)
        assembled[a.assembled] = True
        np.testing.assert_array_equal(ok[i], assembled)
        for j, name in enumerate(quantities):
            np.testing.assert_allclose(raw[i, ok[i], j], a[name], rtol=1e-9, atol=1e-9)
