"""The figures show what they promise: bump steer readable at several racks, legends clear
of the curves, a solve's targets and limits drawn, signs named."""

from __future__ import annotations

import numpy as np

from dwbopt.analysis.analyze import analyze
from dwbopt.problem.grid import Grid
from dwbopt.report.plots import Mark, axis_label, versus_stroke


def test_bump_steer_at_several_racks_is_drawn_from_each_racks_own_toe(offset, tmp_path):
    a = analyze(offset, Grid(np.arange(-60.0, 61.0, 5.0), [0.0, 10.0, 20.0]))
    fig = versus_stroke([("offset", a.values)], "toe_change", tmp_path / "toe.png", "t",
                        relative=True)
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("offset")]
    assert len(lines) == 3
    for line in lines:
        x, y = line.get_xdata(), line.get_ydata()
        assert abs(np.interp(0.0, y, x)) < 1e-12                 # from its own toe at stroke 0
        assert np.ptp(x) < 1.0                                   # bump steer, not 7° and 14° apart
    # Without it, the racks' curves sit a steer angle apart and the bump steer is invisible.
    steer = [float(np.interp(0.0, a.at_rack(r)["wheel_stroke"], a.at_rack(r)["toe_change"]))
             for r in (10.0, 20.0)]
    assert min(abs(v) for v in steer) > 3.0
    assert "(from +" in lines[1].get_label() or "(from -" in lines[1].get_label()


def test_the_legend_stands_outside_the_axes(offset, tmp_path):
    a = analyze(offset, Grid(np.arange(-60.0, 61.0, 10.0), [0.0, 25.0, 50.0]))
    fig = versus_stroke([("a", a.values), ("b", a.values)], "camber", tmp_path / "c.png", "t")
    fig.canvas.draw()
    legend = fig.legends[0].get_window_extent()
    axes = fig.axes[0].get_window_extent()
    assert legend.x0 >= axes.x1


def test_targets_and_limits_are_drawn_and_signs_named(offset, tmp_path):
    a = analyze(offset, Grid([-20.0, 0.0, 20.0], [0.0]))
    marks = [Mark("caster_trail", "target", np.array([0.0]), np.array([0.0]), np.array([12.0])),
             Mark("caster_trail", "max", np.array([-20.0, 20.0]), np.zeros(2), np.full(2, 15.0))]
    fig = versus_stroke([("x", a.values)], "caster_trail", tmp_path / "t.png", "t", marks=marks)
    by_label = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    assert list(by_label["target"].get_xdata()) == [12.0] and list(by_label["target"].get_ydata()) == [0.0]
    assert list(by_label["upper limit"].get_xdata()) == [15.0, 15.0]
    assert "toe-in +" in axis_label("toe_change") and "top outward +" in axis_label("camber")
    assert "bump +" in fig.axes[0].get_ylabel()


def test_each_rack_gets_a_tolerance_band_panel_scaled_to_its_own_curve(offset, tmp_path):
    from dwbopt.io.examples import example
    from dwbopt.io.tolerance_file import read_tolerances
    from dwbopt.report.plots import band_figure
    from dwbopt.studies.tolerance import tolerance_study

    tol = read_tolerances(example("mori2014_tolerances.yaml"), tuple(offset.hardpoints))
    study = tolerance_study(offset, Grid(np.arange(-60.0, 61.0, 20.0), [0.0, 25.0]), tol,
                            samples=200, linearity=(), compile=False)
    fig = band_figure(study, "toe", tmp_path / "band.png")
    assert [ax.get_title() for ax in fig.axes] == ["rack 0 mm", "rack 25 mm"]
    for ax in fig.axes:   # each panel no wider than a few bands: the band stays visible
        lo, hi = ax.get_xlim()
        assert hi - lo < 3.0


def test_round_off_of_zero_is_written_as_zero(tmp_path):
    from dwbopt.io.tables import read_csv, write_table

    write_table(tmp_path / "t.csv", {"s": np.array([2.842170943e-14, 30.0, -1.5e-9]),
                                     "g": np.array([1e-13, 2e-13, 3e-13])},
                [("s", "s"), ("g", "g")])
    text = (tmp_path / "t.csv").read_text().splitlines()
    assert text[1].split(",")[0] == "0" and text[3].split(",")[0] == "-1.5e-09"
    # A column whose every value is tiny keeps them only above round-off of 1.
    np.testing.assert_array_equal(read_csv(tmp_path / "t.csv")["g"], [0, 0, 0])
