"""What ``dwbopt pareto`` writes: the front's table, its figure, a layout per point, the report."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..io.layout_file import layout_yaml
from ..studies.pareto import Front
from .document import Bullets, Column, Document, Paragraph, Table, render_markdown
from .html import write_html


def _g(v: float) -> str:
    return "" if not np.isfinite(v) else f"{v:.6g}"


def pareto_document(front: Front) -> Document:
    a, b = front.between
    problem = front.problem
    doc = Document(f"{problem.name}: Pareto front between {a} and {b}")
    if problem.description:
        doc.blocks.append(Paragraph(problem.description.strip()))
    doc.blocks.append(Paragraph(
        f"ε-constraint method: minimise the targets of group `{a}` subject to those of group "
        f"`{b}` ≤ ε, for {len(front.points)} values of ε from `{b}`'s own minimum to `{b}` at "
        f"`{a}`'s minimum; each point warm-started from its neighbour, on {front.workers} "
        f"({front.seconds:.1f} s). Each goal is its targets' share of the objective (weight × "
        "sum or mean of squared deviations), from the closed-form re-analysis of the point's "
        "layout. Dominated and failed points are dropped from the front."))
    table = Table([Column("point"), Column("ε", numeric=True), Column(a, numeric=True),
                   Column(b, numeric=True), Column(f"price of ε ({a} per unit of {b})", numeric=True),
                   Column("on the front"), Column("what else binds")])
    for p in front.points:
        state = "yes" if p.kept else ("dominated" if p.verified else f"no: {p.message or p.status}")
        table.add(str(p.index + 1), f"{p.epsilon:.6g}", _g(p.goal_a), _g(p.goal_b), _g(p.price),
                  state, "; ".join(p.binding) or "nothing")
    doc.section("Points").blocks.append(table)
    doc.blocks.append(Paragraph(
        f"The price of ε is IPOPT's multiplier of the ε row: how much `{a}` falls per unit of "
        f"`{b}` allowed, the front's slope at the point. Every point's layout is "
        "`point-K/solution.yaml`."))
    marks = Table([Column("layout"), Column(a, numeric=True), Column(b, numeric=True),
                   Column("against the front")])
    for m in front.marks:
        if m.note:
            where = m.note
        elif m.dominated_by is not None:
            where = f"dominated: point {m.dominated_by + 1} is better in both goals"
        else:
            where = "not dominated by any point traced (on or beyond the front)"
        marks.add(m.label, _g(m.goal_a), _g(m.goal_b), where)
    doc.section("Layouts on the same axes").blocks.append(marks)
    dropped = [p for p in front.points if not p.kept]
    if dropped:
        doc.section("Dropped points").blocks.append(Bullets(
            [f"point {p.index + 1} (ε {p.epsilon:.6g}): "
             + ("dominated" if p.verified else f"{p.status}: {p.message}") for p in dropped]))
    doc.blocks.append(Paragraph("The figure: `front.png`; every point's numbers: `front.csv`."))
    return doc


def write_front(front: Front, folder: Path, plots: bool = True) -> None:
    names = [f.name for f in front.problem.free]
    a, b = front.between
    with open(folder / "front.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["point", "epsilon", a, b, "status", "verified", "dominated", "iterations"]
                   + [f"{n}_mm" for n in names])
        for p in front.points:
            w.writerow([p.index + 1, f"{p.epsilon:.9g}", _g(p.goal_a), _g(p.goal_b), p.status,
                        int(p.verified), int(p.dominated), p.iterations,
                        *("" if np.isnan(v) else f"{v:.6f}" for v in p.free)])
    for p in front.kept:
        sub = folder / f"point-{p.index + 1}"
        sub.mkdir()
        layout = front.layout(p, f"{front.problem.name}-point-{p.index + 1}")
        sub.joinpath("solution.yaml").write_text(
            f"# Point {p.index + 1} of the Pareto front of {front.problem.origin}: {a} "
            f"{p.goal_a:.6g}, {b} {p.goal_b:.6g} (ε {p.epsilon:.6g})\n" + layout_yaml(layout),
            encoding="utf-8")
    doc = pareto_document(front)
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots:
        from . import plots as figures  # matplotlib only for the commands that plot

        figures.front_figure(front, folder / "front.png")
    write_html(doc, folder)
