"""The wheel's compliance in the reports: ``compliance.csv`` (each state's compliance
quantities and, per load case, the toe and camber under the load), a table at the design
position, and the elastokinematic curves (toe and camber over the stroke, unloaded and under
each case)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.compliance import REFERENCE_CASE, ComplianceOver
from ..characteristics.catalogue import COMPLIANCE_QUANTITIES
from ..io import tables
from . import render
from .document import Column, Figure, Paragraph, Section, Table

CASE_KEYS = (("toe", "deg"), ("camber", "deg"), ("toe_change", "deg"), ("camber_change", "deg"))


def _wide(over: ComplianceOver) -> tuple[dict[str, np.ndarray], list[tuple[str, str]]]:
    a = over.analysis
    values = {"wheel_stroke": a.values["wheel_stroke"], "rack_stroke": a.rack} | over.values
    cols = [("wheel_stroke_mm", "wheel_stroke"), ("rack_stroke_mm", "rack_stroke")]
    cols += [(q.column, q.name) for q in COMPLIANCE_QUANTITIES]
    for case, v in over.cases.items():
        for key, unit in CASE_KEYS:
            name = f"{key}@{case}"
            values[name] = v[key]
            cols.append((f"{name}_{unit}", name))
    return values, cols


def write_compliance(over: ComplianceOver, folder: Path, plots: bool = True) -> None:
    """``compliance.csv`` and, with cases and ``plots``, ``elastokinematics.png``."""
    values, cols = _wide(over)
    tables.write_table(folder / "compliance.csv", values, cols)
    if plots and over.cases and over.analysis.n:
        render.job(elastokinematics_figure, over, folder / "elastokinematics.png")


def compliance_section(over: ComplianceOver, figures: bool = True) -> Section:
    """The compliance at the state nearest the design position, and what the CSV holds."""
    section = Section("Compliance (bushings and compliant members)")
    a = over.analysis
    if not a.n:
        section.blocks.append(Paragraph("No state assembles: no compliance."))
        return section
    k = int(np.argmin(np.abs(a.values["wheel_stroke"]) + np.abs(a.rack)))
    table = Table([Column("quantity"), Column("value", numeric=True), Column("unit"),
                   Column("meaning")])
    for q in COMPLIANCE_QUANTITIES:
        table.add(q.name, f"{over.values[q.name][k]:.4g}", q.unit, q.description)
    section.blocks += [Paragraph(
        f"Linear, small-deflection compliance at wheel stroke {a.values['wheel_stroke'][k]:.3g} mm, "
        f"rack {a.rack[k]:.3g} mm (every state's in `compliance.csv`): the complementary energy "
        "of the bushings and compliant members under the statics' pickup and member forces, "
        "differentiated twice (Castigliano). Lateral forces inboard, longitudinal rearward, at "
        "the contact patch; toe-in positive."), table]
    if over.cases:
        reference = ("the case `static` (the layout's alignment is the car's at rest)"
                     if REFERENCE_CASE in over.cases else "the unloaded wheel")
        section.blocks += [Paragraph(
            "Under each load case (`compliance.csv`: `toe@CASE`, `camber@CASE` and their elastic "
            f"changes, measured from {reference})" + (", toe and camber over the stroke, "
                                                       "kinematic and loaded:" if figures else ".")
        )] + ([Figure("elastokinematics.png", "elastokinematic curves")] if figures else [])
    return section


def elastokinematics_figure(over: ComplianceOver, path: Path) -> None:
    """Toe and camber over the wheel stroke at the first rack stroke: kinematic, and under each
    load case."""
    a = over.analysis
    at = np.isclose(a.rack, a.rack[0])
    s = a.values["wheel_stroke"][at]
    order = np.argsort(s)
    fig = render.figure(figsize=(8.4, 3.6), dpi=100)
    for k, key in enumerate(("toe", "camber")):
        ax = fig.add_subplot(1, 2, k + 1)
        ax.plot(s[order], a.values[key][at][order], color="#222222", label="kinematic")
        for case, v in over.cases.items():
            ax.plot(s[order], v[key][at][order], linestyle="--", label=case)
        ax.set_xlabel("wheel stroke [mm]")
        ax.set_ylabel(f"{key} [deg]")
        ax.grid(True, color="#eeeeee", linewidth=0.5)
        ax.set_title(f"{key} under load (rack {a.rack[0]:g} mm)", fontsize=9)
    fig.axes[0].legend(fontsize=7, frameon=False)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.16, top=0.9, wspace=0.3)
    render.save(fig, path)
