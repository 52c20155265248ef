"""What ``dwbopt tolerance`` writes: the spread of every characteristic at every state, linear
and Monte Carlo, what contributes to it, band plots, and the linearity check."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..characteristics.catalogue import quantity_info
from ..studies.tolerance import ToleranceStudy
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html

#: Below this linear standard deviation (in the quantity's unit) the spread is zero to print
#: precision (a static angle at the design position, which the layout fixes).
NEGLIGIBLE = 1e-9


def tolerance_document(s: ToleranceStudy) -> Document:
    tol = s.tolerances
    doc = Document(f"{s.layout.name}: tolerance stack")
    doc.blocks.append(Paragraph(
        f"{len(tol.names)} coordinates toleranced ({tol.distribution}"
        + (", ± = 3σ" if tol.distribution == "normal" else ", anywhere within ±")
        + f"; ± from {tol.plus_minus.min():g} to {tol.plus_minus.max():g} mm). Linear: the worst "
        "case Σ|∂q/∂p|·t and the RSS standard deviation from the exact sensitivities. Monte "
        f"Carlo: {s.samples:,} sampled layouts (seed {s.seed}) at every state (its speed is "
        "printed, not written, so that the same study writes the same report). Every state is "
        "in `tolerance.csv`."))
    for i in range(s.grid.size):
        table = Table([Column("quantity"), Column("unit"), Column("nominal", numeric=True),
                       Column("linear worst ±", numeric=True), Column("RSS σ", numeric=True),
                       Column("MC σ", numeric=True), Column("MC 0.135 %", numeric=True),
                       Column("MC 99.865 %", numeric=True), Column("largest contributions")])
        for k, name in enumerate(s.quantities):
            unit = quantity_info(name).unit_text
            if s.rss[k, i] < NEGLIGIBLE:
                table.add(name, unit, f"{s.nominal[k, i]:.4f}", "0", "0", f"{s.std[k, i]:.2g}", "",
                          "", "none: the layout fixes it here")
                continue
            top = ", ".join(f"{n} {100 * share:.0f} %" for n, share in s.top(k, i))
            table.add(name, unit, f"{s.nominal[k, i]:.4f}", f"{s.worst[k, i]:.4g}",
                      f"{s.rss[k, i]:.4g}", f"{s.std[k, i]:.4g}", f"{s.quantiles[k, i, 0]:.4f}",
                      f"{s.quantiles[k, i, 2]:.4f}", top)
        section = doc.section(f"At {s.grid.label(i)}")
        section.blocks.append(table)
        if s.failed[i] > 0:
            section.blocks.append(Paragraph(f"{100 * s.failed[i]:.2f} % of the samples cannot "
                                            "assemble at this state."))
    if s.linearity:
        check = Table([Column("tolerance scale"), Column("largest ±", "mm", True)]
                      + [Column(q, numeric=True) for q in s.quantities])
        for scale, ratio in s.linearity:
            check.add(f"×{scale:g}", f"{scale * tol.plus_minus.max():g}",
                      *("" if not np.isfinite(r) else f"{r:.3f}" for r in ratio))
        doc.section(f"Where the linear stack holds (at {s.grid.label(0)})").blocks += [
            Paragraph("Monte Carlo σ over the linear RSS σ, every tolerance scaled together (a "
                      "smaller sample: ±1.5 % is sampling noise). Near 1 the linear stack "
                      "describes the spread; away from it the kinematics' curvature shows."),
            check]
    return doc


def write_tolerance(s: ToleranceStudy, folder: Path, plots: bool = True) -> None:
    with open(folder / "tolerance.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["quantity", "unit", "wheel_stroke_mm", "rack_stroke_mm", "nominal",
                    "linear_worst", "rss_sigma", "mc_mean", "mc_sigma", "mc_p0.135", "mc_p50",
                    "mc_p99.865", "cannot_assemble", "top_contributor", "top_share"])
        for k, name in enumerate(s.quantities):
            for i in range(s.grid.size):
                top = s.top(k, i, 1)
                w.writerow([name, quantity_info(name).unit_text, f"{s.grid.point_strokes[i]:g}",
                            f"{s.grid.point_racks[i]:g}", *(f"{v:.10g}" for v in (
                                s.nominal[k, i], s.worst[k, i], s.rss[k, i], s.mean[k, i],
                                s.std[k, i], *s.quantiles[k, i], s.failed[i])),
                            top[0][0] if top else "", f"{top[0][1]:.4g}" if top else ""])
    doc = tolerance_document(s)
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots:
        from . import plots, render

        with render.in_parallel():
            for name in ("toe", "camber"):
                if name in s.quantities:
                    render.job(plots.band_figure, s, name, folder / f"{name}_band.png")
    write_html(doc, folder)
