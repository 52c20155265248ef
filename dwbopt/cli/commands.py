"""One thin function per command: read → compute → write → print, and the exit code.

Heavy modules (CasADi's model, matplotlib) are imported by the command that needs them.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError
from ..io.result_folder import result_folder
from ..io.schema import RangeError, range_values


def parse_range(text: str, what: str) -> list[float]:
    """``START:STOP:STEP`` (STOP included when on the step) or a comma list."""
    try:
        if ":" in text:
            return range_values(text, "value", 100000).tolist()
        return [float(v) for v in text.split(",") if v.strip()]
    except RangeError as exc:
        raise InputError("command line", what, str(exc)) from None
    except ValueError:
        raise InputError("command line", what,
                         f"'{text}' is neither START:STOP:STEP nor a comma-separated list") from None


def _grid(strokes: list[float] | None, arm_angles: list[float] | None, racks: list[float]):
    from ..problem.grid import Grid

    try:
        if strokes is not None:
            return Grid(strokes, racks)
        return Grid(arm_angles, racks, "lower_arm_angle")
    except ValueError as exc:
        raise InputError("command line", "--stroke/--rack", str(exc)) from None


def run_analyze(path: Path, strokes: list[float] | None, arm_angles: list[float] | None,
                racks: list[float], out: str | None) -> int:
    from ..analysis.analyze import analyze_layout
    from ..characteristics.catalogue import BY_NAME
    from ..io.layout_file import read_layout
    from ..report.analyze import STATIC_ROWS, write_analysis

    layout = read_layout(path)
    folder = Path(out) if out else Path("results") / layout.name
    result = analyze_layout(layout, _grid(strokes, arm_angles, racks))
    with result_folder(folder) as tmp:
        write_analysis(result, tmp)
    print(f"{layout.name}: design position")
    for key in STATIC_ROWS:
        print(f"  {key:<28s} {result.design[key]:>12.4f} {BY_NAME[key].unit_text}")
    for r, s in result.steer_at_zero_arm.items():
        print(f"  steer angle at θ_L=0, rack {r:g} mm {s:>8.3f} deg")
    failures = result.analysis.failures
    print(f"wrote {folder}/ ({result.analysis.n} states)")
    if failures:
        for f in failures[:10]:
            print(f"dwbopt: error: {path}: cannot assemble at {f.describe()}", file=sys.stderr)
        if len(failures) > 10:
            print(f"dwbopt: ... and {len(failures) - 10} more states (see summary.md)", file=sys.stderr)
        return 1
    return 0


def _report_failure(source: object, solution) -> None:
    """One line on stderr: why a solve is not a result, and what binds."""
    named = [f"{b.label} ({b.detail})" for b in solution.binding][:5]
    why = f"; binding: {'; '.join(named)}" if named else ""
    if solution.recheck_failures:
        why += f"; re-analysis: {solution.recheck_failures[0]}"
    print(f"dwbopt: error: {source}: {solution.message}{why}", file=sys.stderr)


def run_solve(path: Path, out: str | None) -> int:
    from ..io.problem_file import read_problem
    from ..nlp.solution import solve_transcription
    from ..nlp.transcription import transcribe
    from ..report.solve import write_solution

    problem = read_problem(path)
    folder = Path(out) if out else Path("results") / problem.name
    tr = transcribe(problem)
    print(f"dwbopt solve {problem.name}: {len(problem.free)} free coordinates, "
          f"{problem.n_points} grid points, {tr.n_variables} variables, {tr.n_constraints} "
          "constraints; IPOPT ...", flush=True)
    solution = solve_transcription(tr)
    with result_folder(folder) as tmp:
        write_solution(solution, tmp)
    print(f"  {solution.message}; {solution.iterations} iterations, {solution.solver_seconds:.3f} s "
          f"solver, objective {solution.objective:.4g}, closure residual "
          f"{solution.closure_residual:.2g} mm, re-check {solution.recheck_difference:.2g}")
    print(f"wrote {folder}/")
    if not solution.verified:
        _report_failure(path, solution)
        return 1
    return 0


def run_compare(paths: list[Path], out: str | None) -> int:
    from ..analysis.compare import compare
    from ..io.layout_file import read_layout
    from ..report.compare import comparison_document, write_comparison
    from ..report.document import render_markdown

    layouts = [read_layout(p) for p in paths]
    labels = [layout.name for layout in layouts]
    # Two files with one name still get told apart.
    labels = [f"{label} ({Path(p).stem})" if labels.count(label) > 1 else label
              for label, p in zip(labels, paths, strict=True)]
    comparison = compare(layouts, labels)
    folder = Path(out) if out else Path("results") / "comparison"
    with result_folder(folder) as tmp:
        write_comparison(comparison, tmp)
    print(render_markdown(comparison_document(comparison)))
    print(f"wrote {folder}/")
    return 0


def run_study(path: Path, out: str | None) -> int:
    from ..io.study_file import read_study
    from ..nlp.solution import solve
    from ..report.study import write_study
    from ..studies.offset_caster import FIGURES, compare_with_paper

    study = read_study(path)
    problem = study.problem
    folder = Path(out) if out else Path("results") / study.name
    print(f"dwbopt study {study.name}: solving {problem.name} ({len(problem.free)} free "
          f"coordinates, {problem.n_points} grid points) ...", flush=True)
    solution = solve(problem)
    print(f"  {solution.message}; {solution.iterations} iterations, "
          f"{solution.solver_seconds:.3f} s solver")
    result = compare_with_paper(study, solution)
    with result_folder(folder) as tmp:
        write_study(result, tmp)
    m_paper, m_ours = result.comparison.metrics[1:]
    for key, label in FIGURES:
        print(f"  {label}: paper {m_paper[key]:.4f}, dwbopt {m_ours[key]:.4f}")
    print(f"wrote {folder}/")
    if not result.verified:
        why = solution.message if not solution.verified else \
            "worse than the paper on " + "; ".join(result.worse)
        print(f"dwbopt: error: {path}: {why}", file=sys.stderr)
        return 1
    return 0


def run_bench(quick: bool, out: str | None, states: int | None, budget: float | None,
              sizes: list[int] | None) -> int:
    from ..bench.runner import run_bench as bench

    return bench(quick, out, states, budget, sizes)
