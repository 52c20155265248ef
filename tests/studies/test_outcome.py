"""One solve pipeline for the command line, the web app, the study and explore: its outcome is
complete (the report renders it and computes nothing but the linkage's pictures) and its
summary is plain data."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dwbopt.analysis.analyze import steering_sweep
from dwbopt.analysis.axle import analyze_with_axle
from dwbopt.io.problem_file import read_problem
from dwbopt.report.solve import write_solution
from dwbopt.studies.outcome import complete, solve_problem


@pytest.fixture
def problem(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(f"""
name: pipeline
start: {Path("problems/fs_front_axle.yaml").resolve()}
design: {{tie_rod_inner.z: {{within: 20}}}}
grid: {{wheel_stroke: [-30, 0, 30], rack_stroke: [0, 20]}}
targets:
  - {{quantity: toe_change, target: 0}}
constraints:
  - {{quantity: caster_trail, stroke: 0, rack: 0, min: 0}}
  - {{quantity: ackermann, stroke: 0, rack: 20, min: -200}}
""")
    return read_problem(path)


def test_the_outcome_is_complete_and_its_summary_is_plain_data(problem, tmp_path):
    said = []
    outcome = solve_problem(problem, compile=False, started=said.append)
    assert said and "1 free coordinates" in said[0]
    s = outcome.solution
    assert s.verified, s.message
    # The start's analysis is the analysis of the start on the grid, as `dwbopt analyze` has it.
    direct = analyze_with_axle(problem.start, problem.grid, True)
    np.testing.assert_allclose(outcome.start["toe_change"], direct["toe_change"], atol=1e-12)
    # The figures' sweeps: the rack swept for both layouts, and both wheels steered because
    # Ackermann is a limit.
    sweeps = outcome.sweeps
    assert [label for label, _ in sweeps.steering] == ["start", "solution"]
    np.testing.assert_allclose(sweeps.steering[1][1]["toe"],
                               steering_sweep(s.layout, [0.0, 20.0], False)["toe"], atol=1e-12)
    assert sweeps.axle_quantities == ("ackermann",) and len(sweeps.axles) == 2
    summary = json.loads(json.dumps(outcome.summary(("toe_change", "caster_trail"))))
    assert summary["verified"] and summary["objective"] == pytest.approx(s.objective)
    assert len(summary["solution_values"]["toe_change"]) == problem.grid.size
    assert {lim["label"] for lim in summary["limits"]} >= {"tie_rod_inner.z"}
    # The report renders it: with figures from the sweeps, without them only when asked.
    folder = tmp_path / "out"
    folder.mkdir()
    write_solution(outcome, folder, plots_too=True)
    assert (folder / "ackermann.png").is_file() and (folder / "report.md").is_file()
    bare = complete(s, figures=False)
    assert bare.sweeps is None
    with pytest.raises(ValueError, match="sweeps"):
        write_solution(bare, tmp_path, plots_too=True)
