"""``dwbopt solve``: read a problem, transcribe, solve with IPOPT, re-check, write results."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from . import analysis as an
from . import plots, tables
from .output import result_folder
from .problem import Problem, read_problem
from .report import solve_report
from .solve import SolveResult, solve
from .transcription import transcribe


def grid_values(layout, problem: Problem) -> an.Analysis:
    return an.analyze_states(layout, problem.grid_racks, strokes=problem.grid_strokes)


def write_solution(result: SolveResult, folder: Path) -> None:
    """Everything a solve produces, into ``folder`` (a temporary folder of result_folder)."""
    problem = result.transcription.problem
    start = grid_values(problem.start, problem)
    solved = result.reanalysis
    # Where the solved layout does not assemble in re-analysis, report the NLP's own values.
    achieved = solved.values if not solved.failures else {
        **result.nlp_values, "rack_stroke": problem.grid_racks, "wheel_stroke": problem.grid_strokes}
    (folder / "solution.yaml").write_text(
        f"# Solved by dwbopt from {problem.path.name}: {result.message}\n"
        + result.layout.to_yaml(), encoding="utf-8")
    if not solved.failures:
        tables.write_csv(folder / "characteristics.csv", solved.values)
    tables.write_csv(folder / "start_characteristics.csv", start.values)
    (folder / "report.md").write_text(solve_report(result, achieved, start.values), encoding="utf-8")
    racks = list(problem.racks)
    datasets = [("start", start.values)]
    steering = [("start", an.steering_sweep(problem.start, racks, False).values)]
    if not solved.failures:
        datasets.append(("solution", solved.values))
        steering.append(("solution", an.steering_sweep(result.layout, racks, False).values))
    half_track = float(np.interp(0.0, start["wheel_stroke"], start["half_track"]))
    plots.standard_figures(datasets, steering, folder, half_track)


def run_solve(path: Path, out: str | None) -> int:
    problem = read_problem(path)
    folder = Path(out) if out else Path("results") / problem.name
    tr = transcribe(problem)
    print(f"dwbopt solve {problem.name}: {len(problem.free)} free coordinates, "
          f"{problem.n_points} grid points, {len(tr.x0)} variables, {len(tr.lbg)} constraints; "
          "IPOPT ...", flush=True)
    result = solve(tr)
    with result_folder(folder) as tmp:
        write_solution(result, tmp)
    print(f"  {result.message}; {result.iterations} iterations, {result.solver_seconds:.3f} s solver, "
          f"objective {result.objective:.4g}, closure residual {result.closure_residual:.2g} mm, "
          f"re-check {result.recheck_difference:.2g}")
    print(f"wrote {folder}/")
    if result.exit_code != 0:
        named = [f"{b.label} ({b.detail})" for b in result.binding][:5]
        why = f"; binding: {'; '.join(named)}" if named else ""
        if result.recheck_failures:
            why += f"; re-analysis: {result.recheck_failures[0]}"
        print(f"dwbopt: error: {problem.path}: {result.message}{why}", file=sys.stderr)
    return result.exit_code
