"""What ``dwbopt explore`` writes: every start, the distinct optima, the best as a full solve
result, the others' layouts, a figure of objective versus start, and the report."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..io.layout_file import layout_yaml
from ..nlp.solution import Solution
from ..studies.explore import OPTIMUM_MM, OPTIMUM_RTOL, OPTIMUM_TOLS, Exploration
from .document import Bullets, Column, Document, Paragraph, Table, render_markdown
from .html import write_html
from .solve import write_solution


def explore_document(e: Exploration, best: Solution | None) -> Document:
    """The report of an exploration; ``best`` is the best optimum's full solve."""
    problem = e.problem
    n = len(e.outcomes)
    doc = Document(f"{problem.name}: the design space from {n} starts")
    doc.blocks.append(Paragraph(
        f"The problem's own start and {n - 1} scrambled-Sobol starts inside the packaging box "
        f"(seed {e.seed}), each solved by IPOPT with the solver its worker built once, on "
        f"{e.workers}: {e.seconds:.2f} s for the starts ({n / e.seconds:.1f} solves per second, "
        f"each worker's build included) after {e.startup_seconds:.2f} s to start the cluster; "
        f"a start takes {1000 * e.per_start_seconds:.1f} ms on its worker (median: the closed-form "
        "states of its layout and the solve). Starts reach the "
        "same optimum when the same limits are active at their ends (the rule of `What binds`) "
        f"and either their objectives agree within the solver's reach ({OPTIMUM_RTOL:g} relative, "
        f"or {OPTIMUM_TOLS} × IPOPT's tol) or no free coordinate differs by more than "
        f"{OPTIMUM_MM:g} mm; each optimum is then solved again from its best start "
        "and confirmed by the closed-form re-analysis of its layout."))
    table = Table([Column("optimum"), Column("objective", numeric=True), Column("starts", numeric=True),
                   Column("share", "%", True), Column("re-verified"), Column("folder")])
    for k, opt in enumerate(e.optima):
        folder = "`best/`" if k == 0 and opt.verified else f"`optimum-{k + 1}/`"
        table.add(str(k + 1), f"{opt.objective:.9g}", str(len(opt.members)),
                  f"{100 * len(opt.members) / n:.1f}",
                  "yes" if opt.verified else f"**no**: {opt.check}", folder)
    doc.section("Distinct optima (best first)").blocks.append(
        table if e.optima else Paragraph("No start converged."))
    free = Table([Column("coordinate"), Column("start", "mm", True)]
                 + [Column(f"optimum {k + 1}", "mm", True) for k in range(min(len(e.optima), 5))])
    for j, f in enumerate(problem.free):
        free.add(f.name, f"{problem.start.coordinate(f.name):.4f}",
                 *(f"{opt.solution[j]:.4f}" for opt in e.optima[:5]))
    if e.optima:
        doc.section("Free coordinates at each optimum").blocks.append(free)
    own = e.outcomes[0]
    section = doc.section("The problem's own start")
    if own.success:
        k = e.which[own.index]
        verdict = ("the best optimum" if k == 0 else
                   f"optimum {k + 1}, {own.objective - e.optima[0].objective:.4g} above the best")
        section.blocks.append(Paragraph(f"It reaches {verdict} (objective {own.objective:.9g})."))
    else:
        section.blocks.append(Paragraph(f"It reaches no optimum: {own.status} ({own.reason})."))
    failures = e.failures()
    section = doc.section("Starts that did not converge, by IPOPT status")
    if failures:
        section.blocks.append(Bullets([f"{status}: {count}" for status, count in
                                       sorted(failures.items(), key=lambda kv: -kv[1])]))
    else:
        section.blocks.append(Paragraph("None."))
    if best is not None:
        doc.blocks.append(Paragraph(f"`best/` holds the full solve of the best optimum (from start "
                                    f"{e.optima[0].representative}), as `dwbopt solve` writes it: "
                                    f"{best.message}."))
    return doc


def write_exploration(e: Exploration, folder: Path, plots: bool = True) -> None:
    nf = len(e.problem.free)
    names = [f.name for f in e.problem.free]
    with open(folder / "starts.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["start"] + [f"start_{n}_mm" for n in names] + ["status", "converged", "iterations",
                   "objective", "optimum"] + [f"{n}_mm" for n in names])
        for o in e.outcomes:
            k = e.which.get(o.index)
            w.writerow([o.index, *(f"{v:.10g}" for v in o.start), o.status, int(o.success),
                        o.iterations, "" if np.isnan(o.objective) else f"{o.objective:.12g}",
                        "" if k is None else k + 1,
                        *("" if np.isnan(v) else f"{v:.10g}" for v in o.solution[:nf])])
    with open(folder / "optima.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["optimum", "objective", "starts", "representative_start", "verified"]
                   + [f"{n}_mm" for n in names])
        for k, opt in enumerate(e.optima):
            w.writerow([k + 1, f"{opt.objective:.9g}", len(opt.members), opt.representative,
                        int(opt.verified), *(f"{v:.6f}" for v in opt.solution)])
    best = e.best_solution
    if e.best_outcome is not None:
        (folder / "best").mkdir()
        write_solution(e.best_outcome, folder / "best", plots)
    for k, opt in enumerate(e.optima[1:] if best is not None else e.optima,
                            start=2 if best is not None else 1):
        (folder / f"optimum-{k}").mkdir()
        layout = e.layout(opt, f"{e.problem.name}-optimum-{k}")
        (folder / f"optimum-{k}" / "solution.yaml").write_text(
            f"# Optimum {k} of dwbopt explore of {e.problem.origin}: objective {opt.objective:.9g}, "
            f"reached from {len(opt.members)} starts\n" + layout_yaml(layout), encoding="utf-8")
    doc = explore_document(e, best)
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots:
        from . import plots as figures  # matplotlib only for the commands that plot

        figures.objective_per_start(e, folder / "objective_per_start.png")
    write_html(doc, folder)
