"""``dwbopt study`` for any car: a study file's layouts, problems, figures and reference, the
figures' statistics against direct computations, and the exit codes."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.cli import main
from dwbopt.io.examples import examples_folder
from dwbopt.io.layout_file import read_layout
from dwbopt.io.study_file import read_study
from dwbopt.problem.grid import Grid
from dwbopt.studies.study import Entry, evaluate

PROBLEMS = examples_folder()
CAR = PROBLEMS / "fs_front_axle.yaml"


def _moved(tmp_path, dz: float):
    """The FS axle with the inner tie-rod joint lowered by ``dz`` mm (less bump steer, up to
    about 20 mm)."""
    path = tmp_path / f"moved_{dz:g}.yaml"
    path.write_text(CAR.read_text().replace("tie_rod_inner:     [225, 75, 165]",
                                            f"tie_rod_inner:     [225, 75, {165 - dz:g}]"))
    return path


def _study(tmp_path, body: str):
    path = tmp_path / "study.yaml"
    path.write_text(body)
    return path


def test_figures_are_their_statistics_of_the_analysis(tmp_path):
    moved = _moved(tmp_path, 4)
    path = _study(tmp_path, f"""
name: tie-rod
layouts: {{drawn: {CAR}, lowered: {moved}}}
figures:
  bump: {{quantity: toe_change, stroke: -20:20:5, rack: [0, 10], measure: max_abs}}
  camber_rms: {{quantity: camber, stroke: -20:20:5, measure: rms, versus: drawn}}
  camber_range: {{quantity: camber, stroke: -20:20:5, measure: range, better: larger}}
  heading: {{quantity: steer_angle, lower_arm_angle: 0, rack: 20, better: none}}
  ackermann: {{quantity: ackermann, rack: 30, better: {{target: 40}}}}
spreads:
  by_steer: {{quantity: camber, along: steer_angle, lower_arm_angle: 0, rack: -30:30:1}}
""")
    study = read_study(path)
    layouts = {label: read_layout(f) for label, f in (("drawn", CAR), ("lowered", moved))}
    result = evaluate(study, [Entry(label, layout) for label, layout in layouts.items()])
    grid = Grid(np.arange(-20.0, 21.0, 5.0), [0.0, 10.0])
    for label, layout in layouts.items():
        a = analyze(layout, grid)
        assert result.figures["bump"][label] == pytest.approx(np.max(np.abs(a["toe_change"])), abs=1e-12)
        at0 = analyze(layout, Grid(np.arange(-20.0, 21.0, 5.0), [0.0]))
        ref = analyze(layouts["drawn"], Grid(np.arange(-20.0, 21.0, 5.0), [0.0]))
        assert result.figures["camber_rms"][label] == pytest.approx(
            np.sqrt(np.mean((at0["camber"] - ref["camber"]) ** 2)), abs=1e-12)
        assert result.figures["camber_range"][label] == pytest.approx(np.ptp(at0["camber"]), abs=1e-12)
        steer = analyze(layout, Grid.steering(np.array([20.0]), arm_angle=True))["steer_angle"][0]
        assert result.figures["heading"][label] == pytest.approx(steer, abs=1e-12)
    assert result.figures["camber_rms"]["drawn"] == 0.0
    assert result.figures["camber_rms"]["lowered"] > 0
    # Lowering the tie-rod joint only moves the steering: no spread of camber at equal steer
    # angle, since camber follows the kingpin's turn (a geometric identity, the paper's Fig. 16).
    assert result.spreads["by_steer"] < 1e-3
    assert result.verdicts == {}            # no reference: reported, not judged
    assert result.failures == []


def test_reference_judges_the_other_layouts_and_targets_mean_nearer(tmp_path):
    worse, better = _moved(tmp_path, -3), _moved(tmp_path, 4)
    path = _study(tmp_path, f"""
name: judged
layouts: {{drawn: {CAR}, worse: {worse}, better: {better}}}
reference: drawn
figures:
  bump: {{quantity: toe_change, stroke: -20:20:5, measure: max_abs}}
  trail: {{quantity: caster_trail, better: {{target: 2.2}}}}
""")
    result = evaluate(read_study(path), [Entry(k, read_layout(v)) for k, v in
                                         (("drawn", CAR), ("worse", worse), ("better", better))])
    assert set(result.verdicts) == {"worse", "better"}
    assert result.verdicts["better"] == {"bump": True, "trail": True}
    assert result.verdicts["worse"]["bump"] is False
    assert len(result.failures) == 1 and result.failures[0].startswith("worse is worse than drawn")


@pytest.mark.slow
def test_a_study_of_another_car_exits_0_with_no_word_of_the_paper(tmp_path, capsys):
    out = tmp_path / "fs"
    assert main(["study", str(PROBLEMS / "fs_front_axle_study.yaml"), "--out", str(out)]) == 0
    printed = capsys.readouterr()
    data = json.loads((out / "study.json").read_text())
    assert data["failures"] == [] and all(data["at_least_as_good"]["designed"].values())
    assert data["figures"]["ackermann_full_lock"]["designed"] == pytest.approx(40, abs=0.5)
    assert abs(data["figures"]["bump_steer"]["designed"]) < 0.05
    texts = [printed.out, printed.err] + [p.read_text(encoding="utf-8") for p in out.rglob("*")
                                          if p.suffix in (".md", ".html", ".csv", ".json", ".yaml")]
    for text in texts:
        text = re.sub(r"data:image/[a-z]+;base64,[A-Za-z0-9+/=]+", "", text)   # pictures' bytes
        assert not re.search(r"paper|mori|offset caster|offset-caster", text, re.IGNORECASE)
    assert (out / "design" / "solution.yaml").is_file()
    assert (out / "toe_change.png").stat().st_size > 0 and (out / "report.html").is_file()


def test_a_worse_solution_exits_1_with_the_report_written(tmp_path):
    problem = tmp_path / "problem.yaml"
    problem.write_text(f"""
name: tiny
start: {CAR}
design:
  tie_rod_inner: {{z: {{within: 3}}}}
grid: {{wheel_stroke: [-20, 20], rack_stroke: 0}}
targets:
  - {{quantity: toe_change, target: 0, stroke: [-20, 20]}}
""")
    path = _study(tmp_path, f"""
name: bad-aim
layouts: {{drawn: {CAR}}}
problems: {{moved: {problem}}}
reference: drawn
figures:
  bump: {{quantity: toe_change, stroke: -20:20:5, measure: max_abs, better: larger}}
""")
    out = tmp_path / "out"
    code = main(["study", str(path), "--out", str(out), "--no-plots"])
    data = json.loads((out / "study.json").read_text())
    # The solve lowers bump steer, as asked; the study's figure wanted it larger.
    assert data["solves"]["moved"]["status"] == "Solve_Succeeded"
    assert data["figures"]["bump"]["moved"] < data["figures"]["bump"]["drawn"]
    assert code == 1 and data["failures"][0].startswith("moved is worse than drawn on max |toe")
    assert data["solves"]["moved"]["folder"] == "moved"
    assert (out / "moved" / "report.md").is_file() and (out / "study.md").is_file()


@pytest.mark.parametrize("figures, field, words", [
    ("{x: {quantity: toe_chang}}", "figures.x.quantity", "did you mean"),
    ("{x: {quantity: toe, versus: nobody}}", "figures.x.versus", "none of the study's layouts"),
    ("{x: {quantity: toe, stroke: -5:5:5}}", "figures.x.measure", "exactly one state"),
    ("{x: {quantity: toe, better: best}}", "figures.x.better", "smaller, larger"),
    ("{x: {quantity: lever_ratio}}", "figures.x.quantity", "no damper points"),
    ("{x: {quantity: toe, roll: 1, rack: 0}}", "figures.x.rack", "roll states"),
    ("{2x: {quantity: toe}}", "figures.2x", "key"),
])
def test_bad_study_files_exit_2_naming_the_field(tmp_path, capsys, figures, field, words):
    car = tmp_path / "car.yaml"
    text = CAR.read_text()
    if "lever_ratio" in figures:    # a car without damper points
        text = re.sub(r"\n\s*damper_(body|arm):[^\n]*", "", text)
    car.write_text(text)
    path = _study(tmp_path, f"name: s\nlayouts: {{car: car.yaml}}\nfigures: {figures}\n")
    assert main(["study", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and field in err and words in err, err
    assert not (tmp_path / "o").exists()


def test_a_study_without_a_reference_reports_and_exits_0(tmp_path):
    moved = _moved(tmp_path, 8)
    path = _study(tmp_path, f"""
name: no-reference
layouts: {{drawn: {CAR}, lowered: {moved}}}
figures:
  bump: {{quantity: toe_change, stroke: -20:20:5, measure: max_abs, better: larger}}
""")
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--no-plots"]) == 0
    text = (out / "study.md").read_text()
    assert "No reference layout is named: the figures are reported, not judged." in text
    data = json.loads((out / "study.json").read_text())
    assert data["at_least_as_good"] == {} and data["failures"] == []
    assert data["figures"]["bump"]["lowered"] < data["figures"]["bump"]["drawn"]
