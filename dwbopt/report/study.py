"""What ``dwbopt study`` writes: ``study.md`` and ``study.json`` (dwbopt's and the paper's
figures side by side), the comparison of the three layouts, and the solve in ``redesign/``."""

from __future__ import annotations

import json
from pathlib import Path

from ..studies.offset_caster import FIGURES, SOLUTION_FOLDER, StudyResult
from .compare import write_comparison
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html
from .solve import write_solution


def study_document(result: StudyResult) -> Document:
    zero, paper, ours = result.comparison.items
    mz, mp, mo = result.comparison.metrics
    solution, spread = result.solution, result.camber_spread
    figures = Table([Column("figure (smaller is better)"), Column("zero offset", numeric=True),
                     Column("paper's offset", numeric=True), Column("dwbopt's offset", numeric=True),
                     Column("dwbopt at least as good")])
    for key, label in FIGURES:
        figures.add(label, f"{mz[key]:.4f}", f"{mp[key]:.4f}", f"{mo[key]:.4f}",
                    "yes" if result.verdicts[key] else "**no**")
    others = Table([Column("other figures"), Column("zero offset", numeric=True),
                    Column("paper's offset", numeric=True), Column("dwbopt's offset", numeric=True)])
    for key, label in (("caster_trail", "static caster trail [mm]"), ("caster", "static caster [deg]")):
        others.add(label, f"{zero.static[key]:.3f}", f"{paper.static[key]:.3f}", f"{ours.static[key]:.3f}")
    for key, label in (("ground_camber_60_rack_50", "ground camber at +60 mm bump, rack 50 mm [deg]"),
                       ("steer_25", "steer angle at rack 25 mm, θ_L = 0 [deg]"),
                       ("steer_50", "steer angle at rack 50 mm, θ_L = 0 [deg]")):
        others.add(label, f"{mz[key]:.3f}", f"{mp[key]:.3f}", f"{mo[key]:.3f}")
    return Document(f"{result.study.name}: the offset-caster study", [
        Paragraph(f"dwbopt's layout ({ours.label}) against the paper's hand-tuned offset layout "
                  f"({paper.label}), both with the kingpin 20 mm behind the wheel centre, and the "
                  f"zero-offset layout ({zero.label}) whose behaviour both aim to keep."),
        figures, others,
        Paragraph(f"Fig. 16's finding: at equal tyre steer angle the three layouts' body camber "
                  f"differs by at most {spread[0]:.2g} deg, at equal rack stroke by up to "
                  f"{spread[1]:.3f} deg."),
        Paragraph(f"Solve: {solution.message}; {solution.iterations} IPOPT iterations, objective "
                  f"{solution.objective:.5g}, largest loop-closure residual "
                  f"{solution.closure_residual:.2g} mm, NLP versus closed-form re-analysis "
                  f"{solution.recheck_difference:.2g}. Details in `{SOLUTION_FOLDER}/report.md`; "
                  "all characteristics in `comparison.md`."),
    ])


def study_summary(result: StudyResult) -> dict:
    """The study's numbers, for ``study.json``."""
    s = result.solution
    return {"solve": {"status": s.status, "iterations": s.iterations, "objective": s.objective,
                      "closure_residual_mm": s.closure_residual,
                      "recheck_difference": s.recheck_difference},
            "metrics": {c.label: m for c, m in zip(result.comparison.items, result.comparison.metrics,
                                                   strict=True)},
            "at_least_as_good": result.verdicts,
            "camber_spread_deg": {"equal_steer": result.camber_spread[0],
                                  "equal_rack": result.camber_spread[1]},
            "solution": s.free_values()}


def write_study(result: StudyResult, folder: Path, plots: bool = True) -> None:
    (folder / SOLUTION_FOLDER).mkdir()
    write_solution(result.solution, folder / SOLUTION_FOLDER, plots)
    write_comparison(result.comparison, folder,
                     f"{result.study.name}: zero offset, the paper's offset and dwbopt's", plots)
    doc = study_document(result)
    (folder / "study.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)
    (folder / "study.json").write_text(json.dumps(study_summary(result), indent=2) + "\n",
                                       encoding="utf-8")
