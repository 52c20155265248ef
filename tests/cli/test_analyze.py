"""``dwbopt analyze`` end to end: files, columns, exit codes, messages."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from dwbopt.cli import main
from dwbopt.io.examples import examples_folder
from dwbopt.io.tables import read_csv

PROBLEMS = examples_folder()

REQUIRED = ("wheel_stroke_mm, lower_arm_angle_deg, rack_stroke_mm, toe_deg, steer_angle_deg, camber_deg, "
            "ground_camber_deg, caster_deg, kpi_deg, caster_trail_mm, scrub_radius_mm, "
            "roll_centre_height_mm, roll_centre_height_arm_lines_mm, camber_gain_deg_per_mm, "
            "bump_steer_deg_per_mm, track_mm, side_view_ic_y_mm, side_view_ic_z_mm, spring_length_mm, "
            "lever_ratio, upper_closure_mm, tie_rod_closure_mm").split(", ")


def test_analyze_writes_the_table_and_plots(tmp_path, capsys):
    out = tmp_path / "offset"
    code = main(["analyze", str(PROBLEMS / "mori2014_offset.yaml"), "--stroke", "-60:60:10",
                 "--rack", "0,25,50", "--out", str(out)])
    assert code == 0
    table = read_csv(out / "characteristics.csv")
    for col in REQUIRED:
        assert col in table
    assert len(table["wheel_stroke_mm"]) == 13 * 3
    assert np.abs(table["upper_closure_mm"]).max() <= 1e-9
    for name in ("toe_change.png", "camber.png", "camber_vs_steer.png", "caster_trail.png",
                 "roll_centre_height.png", "summary.md", "steering.csv", "upright.csv"):
        assert (out / name).stat().st_size > 0
    printed = capsys.readouterr().out
    assert "caster_trail" in printed and "17.533" in printed


def test_arm_angle_sweep_reproduces_the_paper_condition(tmp_path):
    out = tmp_path / "arm"
    assert main(["analyze", str(PROBLEMS / "mori2014_offset.yaml"), "--arm-angle", "-2:2:1",
                 "--rack", "0,25,50", "--out", str(out)]) == 0
    table = read_csv(out / "characteristics.csv")
    sel = table["lower_arm_angle_deg"] == 0
    assert table["steer_angle_deg"][sel] == pytest.approx([0.0, 17.533, 36.102], abs=0.001)
    # Steering alone moves the wheel centre: θ_L = 0 is not zero stroke at rack 50 mm.
    assert abs(table["wheel_stroke_mm"][sel][2]) > 0.1


def test_states_that_cannot_assemble_are_named(tmp_path, capsys):
    out = tmp_path / "far"
    code = main(["analyze", str(PROBLEMS / "mori2014_offset.yaml"), "--stroke", "0",
                 "--rack", "0,400", "--out", str(out)])
    assert code == 1
    err = capsys.readouterr().err
    assert "rack 400 mm" in err and "tie rod" in err
    table = read_csv(out / "characteristics.csv")
    assert np.isfinite(table["toe_deg"]).all() and len(table["toe_deg"]) == 1


def test_bad_layout_is_one_line_with_exit_code_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    text = (PROBLEMS / "mori2014_offset.yaml").read_text().replace(
        "lower_ball_joint:  [700, 10, -100]", "lower_ball_jiont:  [700, 10, -100]")
    bad.write_text(text)
    assert main(["analyze", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "bad.yaml:" in err and "lower_ball_jiont" in err and "did you mean 'lower_ball_joint'" in err
    assert not (tmp_path / "o").exists()


def test_previous_results_survive_a_failed_run(tmp_path):
    out = tmp_path / "keep"
    assert main(["analyze", str(PROBLEMS / "mori2014_offset.yaml"), "--stroke", "0",
                 "--out", str(out)]) == 0
    before = (out / "characteristics.csv").read_bytes()
    layout = tmp_path / "l.yaml"
    shutil.copy(PROBLEMS / "mori2014_offset.yaml", layout)
    layout.write_text(layout.read_text().replace("tire_radius: 285", "tire_radius: -5"))
    assert main(["analyze", str(layout), "--out", str(out)]) == 2
    assert (out / "characteristics.csv").read_bytes() == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".tmp")] == []


def test_the_steering_table_spans_the_cars_rack_travel(tmp_path):
    from dwbopt.io.examples import example
    from dwbopt.io.tables import read_csv
    from tests.helpers import run_cli

    text = example("fs_front_axle.yaml").read_text().replace(
        "vehicle:\n", "vehicle:\n  rack_travel: 22.5\n")
    layout = tmp_path / "car.yaml"
    layout.write_text(text)
    code, _, err = run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(tmp_path / "o")])
    assert code == 0, err
    racks = read_csv(tmp_path / "o" / "steering.csv")["rack_stroke_mm"]
    assert racks.min() == -22.5 and racks.max() == 22.5 and 0.0 in racks
    # And it is kept when the layout is written again (a solution's file).
    from dwbopt.io.layout_file import layout_yaml, read_layout

    assert "rack_travel: 22.5" in layout_yaml(read_layout(layout))
