"""What ``dwbopt sensitivity`` writes: the long table, the ranked influences and a heat map."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..analysis.sensitivity import Sensitivity
from ..characteristics.catalogue import quantity_info
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html

TOP = 5


def sensitivity_document(s: Sensitivity) -> Document:
    doc = Document(f"{s.layout.name}: sensitivities")
    doc.blocks.append(Paragraph(
        "The exact derivative of each characteristic with respect to every hardpoint coordinate "
        "(per mm) and wheel datum (per mm or per degree), and with a compliance block each "
        "bushing's rate (per 1 % of it), with the wheel stroke and the rack "
        "stroke held: implicit differentiation of the loop closures, no finite differences. "
        "All of them are in `sensitivity.csv`; below, the five largest influences on each "
        "quantity. `heat_map.png` shows the first state, each row in the quantity's typical "
        "deviations (the catalogue's `typical`) per mm."))
    for i in range(s.grid.size):
        section = doc.section(f"At {s.grid.label(i)}")
        table = Table([Column("quantity"), Column("value", numeric=True), Column("unit")]
                      + [Column(f"{n}.", numeric=False) for n in range(1, TOP + 1)])
        skipped = []
        for k, name in enumerate(s.quantities):
            if not np.isfinite(s.values[k, i]):
                skipped.append(name)
                continue
            cells = [f"{param} {value:+.4g}" for param, value in s.ranked(k, i, TOP)] or [
                "none: no hardpoint moves it here"]
            table.add(name, f"{s.values[k, i]:.4f}", quantity_info(name).unit_text,
                      *(cells + [""] * (TOP - len(cells))))
        section.blocks.append(table)
        if skipped:
            section.blocks.append(Paragraph("Not differentiable here (infinite values): "
                                            + ", ".join(skipped) + "."))
    return doc


def write_sensitivity(s: Sensitivity, folder: Path) -> None:
    with open(folder / "sensitivity.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(["quantity", "wheel_stroke_mm", "rack_stroke_mm", "parameter", "value", "unit"])
        strokes, racks = s.grid.point_strokes, s.grid.point_racks
        for k, name in enumerate(s.quantities):
            for i in range(s.grid.size):
                for j, param in enumerate(s.parameters):
                    writer.writerow([name, f"{strokes[i]:g}", f"{racks[i]:g}", param,
                                     f"{s.d[k, i, j]:.10g}", s.unit(k, j)])
    doc = sensitivity_document(s)
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    from . import plots  # matplotlib only for the commands that plot

    typical = np.array([quantity_info(n).typical for n in s.quantities])
    plots.heat_map(s.d[:, 0, :] / typical[:, None], s.quantities, s.parameters,
                   folder / "heat_map.png", f"{s.layout.name}: sensitivities at {s.grid.label(0)}",
                   "typical deviations per mm (or per deg, per % of a rate)")
    write_html(doc, folder)
