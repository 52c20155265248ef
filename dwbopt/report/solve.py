"""What a solve writes: ``solution.yaml``, the characteristics of start and solution, the
figures, and ``report.md`` — every target, constraint and free coordinate, requested versus
achieved, with the solver's status and the independent re-check."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.analyze import Analysis, analyze, steering_sweep
from ..characteristics.catalogue import BY_NAME
from ..io import tables
from ..io.layout_file import layout_yaml
from ..nlp.solution import RECHECK_TOL, Solution, constraint_state
from . import plots
from .document import Bullets, Column, Document, Paragraph, Table, render_markdown


def _unit(quantity: str) -> str:
    return BY_NAME[quantity].unit_text


def achieved_values(solution: Solution) -> dict[str, np.ndarray]:
    """The solution's values on the grid: the closed-form re-analysis, or the NLP's own values
    where the solved layout does not assemble in re-analysis."""
    solved = solution.reanalysis
    if not solved.failures:
        return solved.values
    grid = solution.problem.grid
    return {**solution.nlp_values, "rack_stroke": grid.point_racks, "wheel_stroke": grid.point_strokes}


def solve_document(solution: Solution, start_values: dict[str, np.ndarray]) -> Document:
    """The solve report; ``start_values`` are the start layout's values on the grid."""
    tr = solution.transcription
    problem = tr.problem
    grid = problem.grid
    achieved = achieved_values(solution)
    doc = Document(f"{problem.name}: design solve")
    if problem.description:
        doc.blocks.append(Paragraph(problem.description.strip()))
    verdict = "SOLVED" if solution.verified else "NOT SOLVED"
    doc.blocks.append(Paragraph(f"**{verdict}** — {solution.message} (IPOPT status "
                                f"`{solution.status}`)."))
    facts = Table([Column(""), Column("")])
    for key, value in (
            ("problem file", f"`{Path(problem.source).name if problem.source else problem.name}`"),
            ("free coordinates", len(problem.free)),
            ("grid", f"{len(grid.strokes)} wheel strokes × {len(grid.racks)} rack strokes "
                     f"= {grid.size} points"),
            ("NLP size", f"{tr.n_variables} variables, {tr.n_constraints} constraints"),
            ("iterations", solution.iterations),
            ("solver time", f"{solution.solver_seconds:.3f} s"),
            ("wall time (with model build)", f"{solution.wall_seconds:.3f} s"),
            ("objective", f"{solution.objective:.6g}"),
            ("constraint violation", f"{solution.violation:.3g}"),
            ("largest loop-closure residual", f"{solution.closure_residual:.3g} mm"),
            ("NLP vs closed-form re-analysis",
             f"{solution.recheck_difference:.3g} (must be ≤ {RECHECK_TOL:g})")):
        facts.add(key, value)
    doc.blocks.append(facts)
    if solution.recheck_failures:
        doc.blocks += [Paragraph("The solved layout does not assemble at every grid point in the "
                                 "closed-form re-analysis:"), Bullets(solution.recheck_failures)]

    section = doc.section("Free coordinates")
    free = Table([Column("coordinate"), Column("start", "mm", True), Column("solution", "mm", True),
                  Column("change", "mm", True), Column("bounds", "mm"), Column("")])
    at_bound = {b.label for b in solution.binding}
    for j, f in enumerate(problem.free):
        v, v0 = solution.x[j], problem.start.coordinate(f.name)
        free.add(f.name, f"{v0:.4f}", f"{v:.4f}", f"{v - v0:+.4f}", f"[{f.lower:g}, {f.upper:g}]",
                 "**at bound**" if f.name in at_bound else "")
    section.blocks.append(free)
    if problem.fixed:
        section.blocks.append(Paragraph(
            "Set and held: " + ", ".join(f"{k} = {v:g} mm" for k, v in problem.fixed.items()) + "."))

    if problem.targets:
        section = doc.section("Targets (least squares)")
        summary = Table([Column("quantity"), Column("points"), Column("target"),
                         Column("weight", numeric=True), Column("RMS deviation", numeric=True),
                         Column("max deviation", numeric=True),
                         Column("start RMS deviation", numeric=True), Column("term", numeric=True)])
        points = Table([Column("quantity"), Column("grid point"), Column("requested", numeric=True),
                        Column("achieved", numeric=True), Column("start", numeric=True)])
        for t, values in zip(problem.targets, tr.target_values, strict=True):
            idx = t.selection.indices(grid)
            dev = achieved[t.quantity][idx] - values
            dev0 = start_values[t.quantity][idx] - values
            u = _unit(t.quantity)
            summary.add(t.quantity, f"{t.selection.label} ({len(idx)})", t.source, f"{t.weight:g}",
                        f"{np.sqrt(np.mean(dev**2)):.4g} {u}", f"{np.max(np.abs(dev)):.4g} {u}",
                        f"{np.sqrt(np.mean(dev0**2)):.4g} {u}", f"{t.weight * np.sum(dev**2):.4g}")
            for k, j in enumerate(idx):
                points.add(t.quantity, grid.short_label(j), f"{values[k]:.4f}",
                           f"{achieved[t.quantity][j]:.4f}", f"{start_values[t.quantity][j]:.4f}")
        section.blocks += [Paragraph("Each term is weight × Σ (achieved − target)² over its grid "
                                     "points."), summary,
                           Paragraph("Requested versus achieved at each point:"), points]

    if problem.constraints:
        hard = Table([Column("quantity"), Column("grid point"), Column("min", numeric=True),
                      Column("max", numeric=True), Column("achieved", numeric=True),
                      Column("start", numeric=True), Column("status")])
        for c in problem.constraints:
            for j in c.selection.indices(grid):
                v = achieved[c.quantity][j]
                state, _ = constraint_state(v, c.lower, c.upper)
                hard.add(c.quantity, grid.short_label(j), "" if c.lower is None else f"{c.lower:g}",
                         "" if c.upper is None else f"{c.upper:g}", f"{v:.6f}",
                         f"{start_values[c.quantity][j]:.4f}",
                         "**violated**" if state == "violated" else state)
        doc.section("Hard constraints").blocks.append(hard)

    binds = doc.section("What binds at the last iterate")
    if solution.binding:
        binds.blocks.append(Bullets([f"{b.label}: {b.detail}" for b in solution.binding]))
    else:
        binds.blocks.append(Paragraph("Nothing: no free coordinate at a bound, no hard constraint "
                                      "active."))
    return doc


def write_solution(solution: Solution, folder: Path) -> None:
    """Everything a solve produces, into ``folder`` (a temporary folder of result_folder)."""
    problem = solution.problem
    start = analyze(problem.start, problem.grid)
    solved = solution.reanalysis
    origin = Path(problem.source).name if problem.source else problem.name
    (folder / "solution.yaml").write_text(
        f"# Solved by dwbopt from {origin}: {solution.message}\n" + layout_yaml(solution.layout),
        encoding="utf-8")
    if not solved.failures:
        tables.write_csv(folder / "characteristics.csv", solved.values)
    tables.write_csv(folder / "start_characteristics.csv", start.values)
    (folder / "report.md").write_text(render_markdown(solve_document(solution, start.values)),
                                      encoding="utf-8")
    _figures(solution, start, folder)


def _figures(solution: Solution, start: Analysis, folder: Path) -> None:
    problem = solution.problem
    racks = problem.grid.racks.tolist()
    datasets = [("start", start.values)]
    steering = [("start", steering_sweep(problem.start, racks, False).values)]
    if not solution.reanalysis.failures:
        datasets.append(("solution", solution.reanalysis.values))
        steering.append(("solution", steering_sweep(solution.layout, racks, False).values))
    half_track = float(np.interp(0.0, start["wheel_stroke"], start["half_track"]))
    plots.standard_figures(datasets, steering, folder, half_track)
