"""The design NLP on tiny problems: recovery, hard constraints, targets, infeasibility, and
agreement of the NLP's loop closures with the analysis model."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze, analyze_points, evaluate
from dwbopt.cli import main
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.solution import solve, solve_transcription
from dwbopt.nlp.structured import transcribe

from ..helpers import write_file

OFFSET = example("mori2014_offset.yaml")
ZERO = example("mori2014_zero_offset.yaml")


def write(tmp_path, text, name="p.yaml"):
    return write_file(tmp_path, text.replace("OFFSET", str(OFFSET)).replace("ZERO", str(ZERO)), name)


RECOVERY = """
name: recovery
start: ZERO
set: {lower_ball_joint.y: 10, upper_ball_joint.y: 55}
design:
  lower_rear_pivot.z:  [-110, -60]
  lower_front_pivot.z: [-130, -70]
  tie_rod_inner.z:     [-50, 0]
grid: {wheel_stroke: -40:40:40, rack_stroke: [0, 30]}
targets:
  - {quantity: toe_change, target: {layout: OFFSET}}
  - {quantity: camber, target: {layout: OFFSET}}
solver: {tol: 1.0e-12}
"""


def test_recovery_of_a_known_layout(tmp_path):
    # Targets generated from the paper's offset layout; start from the zero-offset pivots.
    problem = read_problem(write(tmp_path, RECOVERY))
    result = solve(problem)
    assert result.success
    known = read_layout(OFFSET).hardpoints
    for f, value in zip(problem.free, result.x, strict=False):
        point, axis = f.name.split(".")
        assert value == pytest.approx(known[point]["xyz".index(axis)], abs=1e-4)
    assert result.recheck_difference <= 1e-6


def test_nlp_loop_closures_match_the_analysis_model(tmp_path):
    problem = read_problem(write(tmp_path, RECOVERY))
    tr = transcribe(problem)
    result = solve_transcription(tr)
    _, q = tr.split(result.x)
    params = result.layout.params()
    # The analysis model's closures at the NLP's own states are (numerically) zero ...
    values = evaluate(result.layout.mechanism, params, q, problem.grid.point_racks)
    assert np.abs(values["upper_closure"]).max() < 1e-9
    assert np.abs(values["tie_rod_closure"]).max() < 1e-9
    assert np.abs(values["wheel_stroke"] - problem.grid.point_strokes).max() < 1e-9
    # ... and the closed-form solution of the solved layout is the NLP's state.
    closed = analyze(result.layout, problem.grid)
    np.testing.assert_allclose(closed.q, q, atol=1e-9)


def test_hard_caster_trail_constraint_and_roll_centre_target(tmp_path):
    text = """
name: trail-rc
start: OFFSET
design:
  upper_front_pivot.z: [260, 350]
  upper_rear_pivot.z:  [240, 330]
  upper_ball_joint.y:  [30, 80]
grid: {wheel_stroke: [-40, 0, 40], rack_stroke: 0}
targets:
  - {quantity: roll_centre_height, stroke: 0, rack: 0, target: 80, weight: 1}
constraints:
  - {quantity: caster_trail, stroke: 0, rack: 0, min: 15, max: 15}
"""
    problem = read_problem(write(tmp_path, text))
    result = solve(problem)
    assert result.verified
    check = analyze_points(result.layout, np.zeros(1), strokes=np.zeros(1))
    assert check["caster_trail"][0] == pytest.approx(15.0, abs=1e-6)
    assert check["roll_centre_height"][0] == pytest.approx(80.0, abs=1e-3)


def test_infeasible_box_exits_1_and_names_the_binding_constraint(tmp_path, capsys):
    text = """
name: infeasible
start: OFFSET
design:
  upper_ball_joint.y: [50, 60]
grid: {wheel_stroke: [0], rack_stroke: [0]}
targets:
  - {quantity: toe_change, target: 0}
constraints:
  - {quantity: caster_trail, stroke: 0, rack: 0, min: 40}
"""
    out = tmp_path / "out"
    code = main(["solve", str(write(tmp_path, text)), "--out", str(out)])
    assert code == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "caster_trail" in err and "upper_ball_joint.y" in err
    report = (out / "report.md").read_text()
    assert "NOT SOLVED" in report and "caster_trail" in report and "violated" in report


def test_solve_command_writes_a_solution_that_analyze_accepts(tmp_path):
    out = tmp_path / "sol"
    assert main(["solve", str(write(tmp_path, RECOVERY)), "--out", str(out)]) == 0
    for name in ("solution.yaml", "characteristics.csv", "report.md", "toe_change.png",
                 "camber.png"):
        assert (out / name).stat().st_size > 0
    assert main(["analyze", str(out / "solution.yaml"), "--out", str(tmp_path / "re")]) == 0
    solved = read_layout(out / "solution.yaml")
    assert solved.hardpoints["tie_rod_inner"][2] == pytest.approx(-29.5, abs=1e-4)


def test_unquoted_range_in_a_problem_means_the_range(tmp_path):
    text = RECOVERY.replace("wheel_stroke: -40:40:40", "wheel_stroke: -20:20:5")
    problem = read_problem(write(tmp_path, text))
    np.testing.assert_allclose(problem.grid.strokes, np.arange(-20, 21, 5))


@pytest.mark.parametrize("change, message", [
    ("tie_rod_inner.z:     [-50, 0]", "tie_rod_inner.z:     [0, -50]"),
    ("{quantity: camber,", "{quantity: cambre,"),
    ("rack_stroke: [0, 30]", "rack_stroke: [0, 30, 30]"),
])
def test_bad_problem_files_exit_2(tmp_path, capsys, change, message):
    path = write(tmp_path, RECOVERY.replace(change, message))
    assert main(["solve", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "p.yaml:" in err
    assert not (tmp_path / "o").exists()


def test_whole_points_can_be_set_and_freed(tmp_path):
    text = """
name: whole
start: OFFSET
set:
  damper_body: [530, 60, 515]
design:
  upper_front_pivot: {x: [400, 420], z: [295, 315]}
grid: {wheel_stroke: [-30, 0, 30], rack_stroke: 0}
targets:
  - {quantity: roll_centre_height, stroke: 0, target: 70}
"""
    problem = read_problem(write(tmp_path, text))
    assert [f.name for f in problem.free] == ["upper_front_pivot.x", "upper_front_pivot.z"]
    assert problem.start.hardpoints["damper_body"].tolist() == [530, 60, 515]
    result = solve(problem)
    assert result.verified
    check = analyze_points(result.layout, np.zeros(1), strokes=np.zeros(1))
    assert check["roll_centre_height"][0] == pytest.approx(70.0, abs=1e-4)
