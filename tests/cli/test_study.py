"""The flagship study and ``dwbopt compare``: dwbopt at least matches the paper's hand-tuned
offset layout, and the committed results still follow from the code."""

from __future__ import annotations

import json

import pytest

from dwbopt.cli import main
from dwbopt.io.examples import examples_folder

PROBLEMS = examples_folder()

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def committed(repo_root):
    return repo_root / "results" / "mori2014"


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "mori2014"
    assert main(["study", str(PROBLEMS / "mori2014_study.yaml"), "--out", str(out)]) == 0
    return out


def test_dwbopt_at_least_matches_the_paper_on_every_figure(study):
    data = json.loads((study / "study.json").read_text())
    fig = data["figures"]
    for key in ("max_toe_change", "camber_rms_deviation", "roll_centre_shift", "swing_arm_angle_change"):
        assert fig[key]["offset (dwbopt)"] <= fig[key]["offset (paper)"], key
        assert fig[key]["zero offset"] == pytest.approx(0.0, abs=1e-12) or key == "max_toe_change"
    assert data["at_least_as_good"]["offset (dwbopt)"] == {
        "max_toe_change": True, "camber_rms_deviation": True, "roll_centre_shift": True,
        "swing_arm_angle_change": True}
    assert data["failures"] == []
    assert fig["ground_camber_60_rack_50"]["offset (dwbopt)"] < 0
    # The paper's published figures of its own layout, as computed here.
    assert fig["max_toe_change"]["offset (paper)"] == pytest.approx(0.3046, abs=1e-4)
    solve = data["solves"]["offset (dwbopt)"]
    assert solve["status"] == "Solve_Succeeded" and solve["folder"] == "redesign"
    assert solve["recheck_difference"] <= 1e-6


def test_kingpin_offset_is_held_and_caster_trail_falls(study):
    text = (study / "redesign" / "solution.yaml").read_text()
    assert "lower_ball_joint: [700, 10, -100]" in text
    assert "upper_ball_joint: [635, 55, 325]" in text
    table = (study / "study.md").read_text()
    assert "| static caster trail [mm] | 29.5836 | 9.5836 | 9.5836 |" in table


def test_fig16_camber_follows_steer_angle_not_rack_stroke(study):
    spreads = json.loads((study / "study.json").read_text())["spreads"]
    assert spreads["camber_at_equal_steer"] < 0.01
    assert spreads["camber_at_equal_rack"] > 0.3


def test_committed_study_results_follow_from_the_code(study, committed):
    fresh = json.loads((study / "study.json").read_text())
    old = json.loads((committed / "study.json").read_text())
    solved, was = fresh["solves"]["offset (dwbopt)"]["solution"], old["solves"]["offset (dwbopt)"]["solution"]
    assert solved.keys() == was.keys()
    for key, value in was.items():
        assert solved[key] == pytest.approx(value, abs=1e-6), key
    for key, values in old["figures"].items():
        for label, value in values.items():
            assert fresh["figures"][key][label] == pytest.approx(value, abs=1e-6), (key, label)
    assert (study / "comparison.md").read_text() == (committed / "comparison.md").read_text()
    for name in ("toe_change.png", "camber.png", "camber_vs_steer.png"):
        assert (committed / name).is_file()


def test_compare_two_layouts(tmp_path):
    out = tmp_path / "cmp"
    assert main(["compare", str(PROBLEMS / "mori2014_zero_offset.yaml"),
                 str(PROBLEMS / "mori2014_offset.yaml"), "--out", str(out)]) == 0
    text = (out / "comparison.md").read_text()
    row = next(line for line in text.splitlines() if line.startswith("| static caster trail"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert float(cells[1]) == pytest.approx(29.584, abs=1e-3)
    assert float(cells[2]) == pytest.approx(9.584, abs=1e-3)
    assert float(cells[3]) == pytest.approx(-20.0, abs=1e-3)
    steer = next(line for line in text.splitlines() if "rack 50 mm, θ_L = 0" in line)
    assert "36.102" in steer and "28.696" in steer
    for name in ("toe_change.png", "camber.png", "camber_vs_steer.png",
                 "camber_vs_rack.png", "caster_trail.png", "roll_centre_height.png"):
        assert (out / name).stat().st_size > 0


def test_compare_for_any_car_at_its_own_states(tmp_path):
    from dwbopt.analysis.analyze import analyze, steer_at_zero_arm_angle
    from dwbopt.io.layout_file import read_layout
    from dwbopt.problem.grid import Grid

    car = PROBLEMS / "fs_front_axle.yaml"
    moved = tmp_path / "moved.yaml"
    moved.write_text(car.read_text().replace("tie_rod_inner:     [225, 75, 165]",
                                             "tie_rod_inner:     [225, 75, 160]"))
    out = tmp_path / "cmp"
    assert main(["compare", str(car), str(moved), "--stroke=-30:30:1", "--rack", "0,15",
                 "--no-plots", "--out", str(out)]) == 0
    text = (out / "comparison.md").read_text()
    assert "rack 50" not in text and "rack 25" not in text
    layout = read_layout(car)

    def row(start):
        import re
        line = next(r for r in text.splitlines() if r.startswith(start))
        return [float(c) for c in re.split(r"(?<!\\)\|", line.strip("|"))[1:]]
    assert row("| steer angle at rack 15 mm")[0] == pytest.approx(
        steer_at_zero_arm_angle(layout, [15.0])[15.0], abs=1e-3)
    toe = analyze(layout, Grid(range(-30, 31), [0.0]))["toe_change"]
    assert row("| max \\|toe change\\|, -30…+30 mm")[0] == pytest.approx(abs(toe).max(), abs=1e-3)
    assert row("| tie_rod_inner") == [pytest.approx(5.0)]
    # One file: a table with its own column only, no differences.
    assert main(["compare", str(car), "--no-plots", "--out", str(tmp_path / "one")]) == 0
    one = (tmp_path / "one" / "comparison.md").read_text()
    assert "Δ" not in one and "RMS deviation" not in one
