"""What a solve writes: ``solution.yaml``, the characteristics of start and solution, the
figures, and ``report.md`` — every target, constraint and free coordinate, requested versus
achieved, with the solver's status and the independent re-check."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.compare import changes
from ..characteristics.catalogue import quantity_info
from ..io import tables
from ..io.layout_file import layout_yaml
from ..nlp.limits import AT_LIMIT, NEAR
from ..nlp.solution import RECHECK_TOL, RELAX, Solution
from ..studies.outcome import SolveOutcome
from ..studies.tolerance import Robustness
from .document import Bullets, Column, Document, Figure, Paragraph, Table, render_markdown
from .html import write_html

STEERING_AXIS = "rack stroke [mm] (both inner tie-rod joints towards +X, the left)"


def _unit(quantity: str) -> str:
    return quantity_info(quantity).unit_text


def solve_document(solution: Solution, start_values: dict[str, np.ndarray],
                   robustness: Robustness | None = None) -> Document:
    """The solve report; ``start_values`` are the start layout's values on the grid;
    ``robustness``: a robust solve's check (:func:`dwbopt.studies.tolerance.robustness`)."""
    tr = solution.transcription
    problem = tr.problem
    grid = problem.grid
    achieved = solution.values
    doc = Document(f"{problem.name}: design solve")
    if problem.description:
        doc.blocks.append(Paragraph(problem.description.strip()))
    verdict = "SOLVED" if solution.verified else "NOT SOLVED"
    doc.blocks.append(Paragraph(f"**{verdict}** — {solution.message} (IPOPT status "
                                f"`{solution.status}`)."))
    facts = Table([Column(""), Column("")])
    for key, value in (
            ("problem file", f"`{problem.origin}`"),
            ("free coordinates", len(problem.free)),
            ("grid", f"{len(grid.strokes)} wheel strokes × {len(grid.racks)} rack strokes"
                     + (f" + {len(grid.rolls)} roll points" if len(grid.rolls) else "")
                     + f" = {grid.size} points"
                     + (f"; the opposite corner too at {len(problem.axle_points)}"
                        if len(problem.axle_points) else "")),
            ("NLP size", f"{tr.n_variables} variables, {tr.n_constraints} constraints"),
            ("iterations", solution.iterations),
            ("objective", f"{solution.objective:.6g}"),
            ("constraint violation", f"{solution.violation:.3g}"),
            ("largest loop-closure residual", f"{solution.closure_residual:.3g} mm"),
            (f"NLP vs {solution.reanalysis_kind}", _recheck(solution)),
            ("values in this report", f"from {solution.values_source}")):
        facts.add(key, value)
    doc.blocks.append(facts)
    if solution.recheck_failures:
        doc.blocks += [Paragraph("The solved layout does not assemble at every grid point in the "
                                 f"{solution.reanalysis_kind}:"), Bullets(solution.recheck_failures)]

    section = doc.section("Free coordinates")
    free = Table([Column("coordinate"), Column("start", "mm", True), Column("solution", "mm", True),
                  Column("change", "mm", True), Column("bounds", "mm"), Column("")])
    for j, (f, lim) in enumerate(zip(problem.free, solution.bound_limits(), strict=True)):
        v, v0 = solution.x[j], problem.start.coordinate(f.name)
        free.add(f.label, f"{v0:.4f}", f"{v:.4f}", f"{v - v0:+.4f}", f"[{f.lower:g}, {f.upper:g}]",
                 "**at bound**" if lim.state == "active" else "")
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
                        f"{np.sqrt(np.mean(dev0**2)):.4g} {u}",
                        f"{t.factor(len(idx), problem.normalise) * np.sum(dev**2):.4g}")
            for k, j in enumerate(idx):
                points.add(t.quantity, grid.short_label(j), f"{values[k]:.4f}",
                           f"{achieved[t.quantity][j]:.4f}", f"{start_values[t.quantity][j]:.4f}")
        section.blocks += [Paragraph("Each term is weight × Σ (achieved − target)² over its grid "
                                     "points (`sum`), or weight × the mean (`mean`): "
                                     f"{_normalise_text(problem)}."), summary,
                           Paragraph("Requested versus achieved at each point:"), points]

    if problem.constraints:
        doc.section("Hard constraints").blocks += _constraints(solution, start_values)
    _changes_section(doc, solution, start_values)
    if robustness is not None:
        _robust_section(doc, solution, robustness)

    if solution.elastic is not None:
        _elastic_section(doc, solution)

    binds = doc.section("What binds")
    binds.blocks.append(Paragraph(
        "Violated limits first, then every active packaging bound and hard constraint, ranked by "
        "its price: the objective's change per unit of relaxation (IPOPT's multiplier). A limit "
        "is active when its value lies within "
        f"{AT_LIMIT:g} of its size (the box width, or the limit's magnitude above 1), or within "
        f"{NEAR:g} of it when its price × size, as a share of the objective, is larger than that "
        "relative distance: a rule that holds at every objective scale. Each limit it finds is "
        f"confirmed by solving again with that limit relaxed by {RELAX:g} of its size: it binds "
        "only if the objective then falls."))
    if solution.binding:
        binds.blocks.append(Bullets([f"{b.label}: {b.detail}" for b in solution.binding]))
    else:
        binds.blocks.append(Paragraph("Nothing: no free coordinate at a bound, no hard constraint "
                                      "active."))
    return doc


def _changes_section(doc: Document, solution: Solution, start_values: dict[str, np.ndarray]) -> None:
    problem = solution.problem
    asked = {t.quantity: "target" for t in problem.targets} | {
        c.quantity: "constraint" for c in problem.constraints}
    moved = changes(start_values, solution.values)
    section = doc.section("What else changed")
    section.blocks.append(Paragraph(
        "Every quantity of the catalogue that moved by more than its typical deviation (0.1 deg "
        "of toe or camber, 1 mm of trail, 5 mm of roll-centre height, ...) from the start to the "
        "solution, targeted or not, at the grid point where it moved most, most moved first "
        "(in typical deviations)."))
    if not moved:
        section.blocks.append(Paragraph("Nothing moved that far."))
        return
    table = Table([Column("quantity"), Column("asked for"), Column("grid point"),
                   Column("start", numeric=True), Column("solution", numeric=True),
                   Column("change", numeric=True), Column("× typical", numeric=True)])
    for c in moved:
        u = _unit(c.quantity)
        table.add(c.quantity, asked.get(c.quantity, "—"), problem.grid.short_label(c.point),
                  f"{c.before:.4g} {u}".strip(), f"{c.after:.4g} {u}".strip(),
                  f"{c.change:+.4g} {u}".strip(), f"{c.typicals:.1f}")
    section.blocks.append(table)


def _constraints(solution: Solution, start_values: dict[str, np.ndarray]) -> list:
    """The hard-constraint table: a row per constraint row of g (with tolerances, the nominal
    value, its stack and the worst case the limit holds)."""
    problem, grid = solution.problem, solution.problem.grid
    robust = problem.tolerances is not None
    first = len(problem.free)
    cols = [Column("quantity"), Column("grid point"), Column("min", numeric=True),
            Column("max", numeric=True), Column("achieved", numeric=True)]
    if robust:
        cols += [Column("stack ±", numeric=True), Column("worst case", numeric=True)]
    hard = Table(cols + [Column("start", numeric=True), Column("status")])
    rows = _least_pairs(solution, [(r, solution.limits[first + k])
                                   for k, r in enumerate(solution.constraint_rows)])
    for r, lim in rows:
        low, high = r.side.lower, r.side.upper
        name = r.side.quantity
        if problem.constraints[r.constraint].quantity == "clearance.min":
            name = f"clearance.min (least: {name.removeprefix('clearance.')})"
        cells = [name, grid.short_label(r.point), "" if low is None else f"{low:g}",
                 "" if high is None else f"{high:g}", f"{r.nominal:.6f}"]
        if robust:
            cells += [f"{r.stack:.6f}", f"{r.value:.6f}"]
        start_name = problem.constraints[r.constraint].quantity if r.side.sign == 0 else r.side.quantity
        hard.add(*cells, f"{start_values[start_name][r.point]:.4f}",
                 "**violated**" if lim.state == "violated" else lim.state)
    blocks = [hard]
    if robust:
        how = ("the linear worst case over the tolerance box, Σ|∂c/∂p_i|·t_i"
               if problem.robust == "worst_case" else
               "three standard deviations of the linear stack, 3·√Σ(∂c/∂p_i·σ_i)²")
        tol = problem.tolerances
        blocks.insert(0, Paragraph(
            f"Robust design: each limit holds at the value minus (min) or plus (max) its "
            f"tolerance stack, {how}, from the exact sensitivities through the loop closures "
            f"({len(tol.names)} coordinates toleranced, {tol.distribution}, ± "
            f"{min(tol.plus_minus):g} to {max(tol.plus_minus):g} mm)."))
    return blocks


_STATE_ORDER = ("violated", "active", "met")


def _least_pairs(solution: Solution, rows: list) -> list:
    """``rows`` (row value, limit) with the pairs' rows of each ``clearance.min`` limit at a
    grid point reduced to the least pair's, marked with the worst state among them."""
    problem = solution.problem
    out, least = [], {}
    for r, lim in rows:
        if problem.constraints[r.constraint].quantity != "clearance.min":
            out.append((r, lim))
            continue
        key = (r.constraint, r.point)
        if key not in least:
            least[key] = len(out)
            out.append((r, lim))
            continue
        held_r, held_lim = out[least[key]]
        worse = min((held_lim, lim), key=lambda x: _STATE_ORDER.index(x.state)
                    if x.state in _STATE_ORDER else 0)
        out[least[key]] = (r if r.nominal < held_r.nominal else held_r, worse)
    return out


def _robust_section(doc: Document, solution: Solution, robustness: Robustness) -> None:
    problem, nominal = solution.problem, robustness.nominal
    checks = [("robust solution (this one)", solution, robustness.robust_check),
              ("nominal solution (the same problem without tolerances)", nominal,
               robustness.nominal_check)]
    table = Table([Column("layout"), Column("objective", numeric=True),
                   Column("within every hard limit", numeric=True)]
                  + [Column(f"within constraints.{i} ({c.quantity})", numeric=True)
                     for i, c in enumerate(problem.constraints)]
                  + [Column("cannot assemble", numeric=True)])
    for label, s, check in checks:
        if check is None:
            table.add(label, f"{s.objective:.6g}", f"not solved: {s.message}",
                      *([""] * (len(problem.constraints) + 1)))
            continue
        table.add(label, f"{s.objective:.6g}", f"{100 * check.within:.2f} %",
                  *(f"{100 * v:.2f} %" for v in check.per_constraint), f"{100 * check.failed:.2f} %")
    n = robustness.robust_check.samples if robustness.robust_check else 0
    section = doc.section("Monte Carlo check")
    section.blocks += [Paragraph(
        f"{n:,} corners sampled within the tolerances (seed {robustness.robust_check.seed if n else 0}"
        "), each evaluated in closed form at every constrained grid point; a sample counts as "
        "within a limit only where it assembles. The same samples for both layouts."), table]
    if nominal.verified:
        moved = [f"{f.name} {nominal.x[j]:.4f} → {solution.x[j]:.4f} mm"
                 for j, f in enumerate(problem.free) if abs(nominal.x[j] - solution.x[j]) > 1e-4]
        if moved:
            section.blocks.append(Paragraph("From the nominal to the robust solution: "
                                            + "; ".join(moved) + "."))


def _normalise_text(problem) -> str:
    modes = {t.normalise or problem.normalise for t in problem.targets}
    return "every term here is a " + " or a ".join(sorted(modes))


def _elastic_section(doc: Document, solution: Solution) -> None:
    el = solution.elastic
    section = doc.section("Closest layout (elastic mode)")
    section.blocks.append(Paragraph(
        "No layout inside the packaging box meets every hard constraint, so dwbopt also solved "
        "the elastic problem: the loops and the packaging box held, the hard constraints allowed "
        f"to be missed, their total miss (each scaled to its limit's size) minimised. IPOPT: "
        f"{el.message} (`{el.status}`); total scaled miss {el.total_violation:.4g}. The layout is "
        f"`closest.yaml`; the misses below are from its {solution.reanalysis_kind}."))
    if el.reanalysis.failures:
        section.blocks.append(Paragraph("The closest layout does not assemble at every grid point: "
                                        + el.reanalysis.failures[0].describe()))
        return
    misses = Table([Column("limit"), Column("side"), Column("limit value", numeric=True),
                    Column("closest layout", numeric=True), Column("missed by", numeric=True),
                    Column("unit")])
    for m in sorted(el.misses, key=lambda m: -m.relative):
        misses.add(m.label, m.side, f"{m.limit:g}", f"{m.value:.6g}", f"{m.miss:.4g}", m.unit)
    section.blocks.append(misses if el.misses else Paragraph("It misses no limit."))
    moved = Table([Column("coordinate"), Column("start", "mm", True), Column("closest", "mm", True)])
    for f in solution.problem.free:
        moved.add(f.name, f"{solution.problem.start.coordinate(f.name):.4f}",
                  f"{el.layout.coordinate(f.name):.4f}")
    section.blocks.append(moved)


def _recheck(solution: Solution) -> str:
    if solution.reanalysis.failures:
        return "not possible: the solved layout does not assemble at every grid point"
    text = f"{solution.recheck_difference:.3g} (must be ≤ {RECHECK_TOL:g})"
    if not solution.success:
        text += "; IPOPT's last iterate is no solution, so the two need not agree"
    return text


def solution_header(solution: Solution) -> str:
    """The first line of ``solution.yaml``: what the layout is, in plain words."""
    problem = solution.problem
    origin = problem.origin
    if solution.verified:
        return f"# Solved by dwbopt from {origin}: {solution.message}\n"
    return (f"# NOT SOLVED: dwbopt's last iterate for {origin}, no solution ({solution.message}); "
            "see report.md\n")


def write_solution(outcome: SolveOutcome, folder: Path, plots_too: bool = True) -> None:
    """Everything a solve produces, into ``folder`` (a temporary folder of result_folder),
    rendered from its complete ``outcome`` (:func:`dwbopt.studies.outcome.complete`); the
    figures unless ``plots_too`` is false (they need the outcome's sweeps)."""
    from . import render
    from .packaging import between_section, clearance_figure
    from .render import in_parallel

    solution, start = outcome.solution, outcome.start
    problem = solution.problem
    solved = solution.reanalysis
    with in_parallel():   # the figures first: a renderer draws them while the rest is written
        if plots_too:
            if outcome.sweeps is None:
                raise ValueError("a solve's figures need its outcome's sweeps: complete(..., figures=True)")
            _figures(outcome, folder)
        (folder / "solution.yaml").write_text(solution_header(solution)
                                              + layout_yaml(solution.layout), encoding="utf-8")
        if solution.elastic is not None:
            (folder / "closest.yaml").write_text(
                f"# The layout closest to the hard constraints of {problem.name} (dwbopt's elastic "
                "mode; see report.md)\n" + layout_yaml(solution.elastic.layout), encoding="utf-8")
        if not solved.failures:
            tables.write_csv(folder / "characteristics.csv", solved.values)
        tables.write_csv(folder / "start_characteristics.csv", start.values)
        doc = solve_document(solution, start.values, outcome.robustness)
        between_section(doc, outcome.dense, outcome.refined)
        if plots_too and outcome.scenes:
            render.job(clearance_figure, outcome.scenes, folder / "clearance_view.png")
            doc.section("Least clearance").blocks += [Paragraph(
                "The linkage at each layout's least clearance over the grid, with its envelopes "
                "(grey) and that pair's nearest points joined in red."),
                Figure("clearance_view.png", "least clearance, start and solution")]
        (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)


def marks(solution: Solution) -> list:
    """The problem's targets and hard limits, for the figures."""
    from .plots import Mark

    problem, tr = solution.problem, solution.transcription
    grid = problem.grid
    out = []
    for t, values in zip(problem.targets, tr.target_values, strict=True):
        idx = t.selection.indices(grid)
        out.append(Mark(t.quantity, "target", grid.point_strokes[idx], grid.point_racks[idx],
                        np.asarray(values, float), grid.point_rolls[idx]))
    for c in problem.constraints:
        idx = c.selection.indices(grid)
        for kind, value in (("min", c.lower), ("max", c.upper)):
            if value is not None:
                out.append(Mark(c.quantity, kind, grid.point_strokes[idx], grid.point_racks[idx],
                                np.full(len(idx), value), grid.point_rolls[idx]))
    return out


def _figures(outcome: SolveOutcome, folder: Path) -> None:
    from . import plots, render

    solution, sweeps = outcome.solution, outcome.sweeps
    problem = solution.problem
    grid = problem.grid
    block = grid.block_size     # the stroke × rack points; the roll points have figures of their own

    def cut(values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {k: v[:block] for k, v in values.items()}

    layouts = outcome.layouts
    datasets = [("start", cut(outcome.start.values))]
    if not solution.reanalysis.failures:
        datasets.append(("solution", cut(solution.reanalysis.values)))
    half_track = float(np.interp(0.0, datasets[0][1]["wheel_stroke"], datasets[0][1]["half_track"]))
    all_marks = marks(solution)
    plots.standard_figures(datasets, sweeps.steering, folder, half_track, all_marks)
    from .views import pose, view_figures

    view_figures([pose(layout, label=label) for label, layout in layouts], folder)
    for quantity in sweeps.axle_quantities:
        render.job(plots.versus, sweeps.axles, "rack_stroke", quantity, folder / f"{quantity}.png",
                   f"{quantity.replace('_', ' ').capitalize()} versus rack stroke "
                   "(wheel stroke 0)", STEERING_AXIS, all_marks)
    for quantity in sweeps.roll_quantities:
        shown = [(label, v) for label, v in sweeps.rolled if quantity in v]
        if not shown:       # the opposite wheel cannot reach some roll of the sweep
            continue
        render.job(plots.versus, shown, "roll", quantity, folder / f"{quantity}_in_roll.png",
                   f"{quantity.replace('_', ' ').capitalize()} versus body roll towards "
                   "the corner", "body roll towards the corner [deg] (it is the outer wheel)",
                   all_marks, mark_at="rolls")
