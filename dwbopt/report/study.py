"""What ``dwbopt study`` writes: ``study.md``/``report.html`` and ``study.json`` (every figure
for every layout, the spreads, the verdicts against the reference), the comparison of all
the study's layouts, and each solve in its own folder.  Every sentence is made from the
study file: nothing here knows which car or paper a study is about."""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..studies.study import StudyResult
from .compare import write_comparison
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html
from .solve import write_solution


def _number(value: float) -> str:
    if not math.isfinite(value):
        return "—" if math.isnan(value) else ("∞" if value > 0 else "−∞")
    return f"{value:.4f}" if abs(value) < 1e4 else f"{value:.1f}"


def _files(result: StudyResult) -> str:
    study, parts = result.study, []
    for e in result.entries:
        if e.problem is None:
            parts.append(f"{e.label} (`{e.layout.source or e.layout.name}`)")
        else:
            parts.append(f"{e.label}, solved from problem {e.problem.name} "
                         f"({len(e.problem.free)} free coordinates, {e.problem.n_points} grid "
                         f"points; the solve is in `{e.folder}/`)")
    text = "Layouts: " + "; ".join(parts) + "."
    if study.reference is None:
        return text + " No reference layout is named: the figures are reported, not judged."
    return (text + f" Judged against {study.reference} on every figure that says what is "
            f"better: {', '.join(result.judged)}.")


def _verdict(result: StudyResult) -> str:
    if not result.judged:
        return ""
    out = []
    for label in result.judged:
        worse = result.worse(label)
        out.append(f"{label} is at least as good as {result.study.reference} on every judged figure."
                   if not worse else f"{label} is worse than {result.study.reference} on: "
                   + "; ".join(worse) + ".")
    return "Verdict: " + " ".join(out)


def study_document(result: StudyResult) -> Document:
    study = result.study
    labels = [e.label for e in result.entries]
    doc = Document(f"{study.name}: {study.title}" if study.title else study.name)
    if study.description:
        doc.blocks.append(Paragraph(study.description))
    doc.blocks.append(Paragraph(_files(result)))
    judged = [f for f in study.figures if f.better is not None]
    reported = [f for f in study.figures if f.better is None]
    if judged:
        table = Table([Column("figure"), Column("better")]
                      + [Column(label, numeric=True) for label in labels]
                      + [Column(f"{label} at least as good as {study.reference}")
                         for label in result.judged])
        for f in judged:
            table.add(f.title, f.sense, *(_number(result.figures[f.key][label]) for label in labels),
                      *("yes" if result.verdicts[label][f.key] else "**no**" for label in result.judged))
        doc.blocks.append(table)
    if reported:
        table = Table([Column("other figures")] + [Column(label, numeric=True) for label in labels])
        for f in reported:
            table.add(f.title, *(_number(result.figures[f.key][label]) for label in labels))
        doc.blocks.append(table)
    if study.spreads:
        table = Table([Column("across the layouts"), Column("value", numeric=True)])
        for s in study.spreads:
            table.add(s.title, f"{result.spreads[s.key]:.3g}")
        doc.blocks.append(table)
    verdict = _verdict(result)
    if verdict:
        doc.blocks.append(Paragraph(verdict))
    for e in result.solutions:
        s = e.solution
        doc.blocks.append(Paragraph(
            f"Solve of {e.label}: {s.message}; {s.iterations} IPOPT iterations, objective "
            f"{s.objective:.5g}, largest loop-closure residual {s.closure_residual:.2g} mm, NLP "
            f"versus closed-form re-analysis {s.recheck_difference:.2g}. Details in "
            f"`{e.folder}/report.md`."))
    doc.blocks.append(Paragraph("Every characteristic of every layout, side by side: "
                                "`comparison.md`."))
    return doc


def study_summary(result: StudyResult) -> dict:
    """The study's numbers, for ``study.json``."""
    return {
        "name": result.study.name,
        "reference": result.study.reference,
        "figures": result.figures,
        "spreads": result.spreads,
        "at_least_as_good": result.verdicts,
        "failures": result.failures,
        "solves": {e.label: {"status": e.solution.status, "iterations": e.solution.iterations,
                             "objective": e.solution.objective,
                             "closure_residual_mm": e.solution.closure_residual,
                             "recheck_difference": e.solution.recheck_difference,
                             "folder": e.folder, "solution": e.solution.free_values()}
                   for e in result.solutions},
    }


def write_study(result: StudyResult, folder: Path, plots: bool = True) -> Document:
    """Each solve in its folder, the comparison, ``study.md``, ``report.html`` and
    ``study.json``; returns the study's document."""
    for e in result.solutions:
        (folder / e.folder).mkdir()
        write_solution(e.outcome, folder / e.folder, plots)
    title = result.study.name + ": " + ", ".join(e.label for e in result.entries)
    write_comparison(result.comparison, folder, title, plots)
    doc = study_document(result)
    (folder / "study.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)
    (folder / "study.json").write_text(json.dumps(study_summary(result), indent=2) + "\n",
                                       encoding="utf-8")
    return doc
