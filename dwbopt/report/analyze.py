"""What ``dwbopt analyze`` writes: the characteristics table, the steering sweep, the upright,
the kinematic summary and the standard figures."""

from __future__ import annotations

from pathlib import Path

from ..analysis.analyze import LayoutAnalysis
from ..characteristics.catalogue import BY_NAME
from ..io import tables
from .document import Bullets, Column, Document, Paragraph, Table, render_markdown
from .html import write_html

#: The design-position values shown first, in this order.
STATIC_ROWS = ("caster", "kpi", "caster_trail", "scrub_radius", "roll_centre_height",
               "roll_centre_height_paper", "camber_gain", "bump_steer", "track",
               "side_view_ic_y", "side_view_ic_z", "side_view_swing_arm_angle", "spring_length",
               "lever_ratio")


def summary_document(result: LayoutAnalysis) -> Document:
    """The kinematic summary of one layout (``summary.md``)."""
    up = result.upright
    doc = Document(f"{result.layout.name}: kinematic summary")
    static = Table([Column("characteristic"), Column("value", numeric=True), Column("unit")])
    for key in STATIC_ROWS:
        static.add(key, f"{result.design[key]:.4f}", BY_NAME[key].unit)
    steer = Table([Column("rack stroke", "mm", True), Column("steer angle", "deg", True)])
    for r, s in result.steer_at_zero_arm.items():
        steer.add(f"{r:g}", f"{s:.3f}")
    upright = Table([Column("point")] + [Column(a, "mm", True) for a in "xyz"])
    for pt in ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_centre"):
        upright.add(pt, *(f"{up[f'{pt}_{a}']:.3f}" for a in "xyz"))
    doc.blocks += [
        Paragraph("Design position (wheel stroke 0, rack 0)."), static,
        Paragraph("Tyre actual steer angle at lower-arm angle θ_L = 0 (the paper's condition). "
                  "Steering alone moves the wheel centre, so these differ slightly from "
                  "`steering.csv`, which holds the wheel stroke at zero instead:"), steer,
        Paragraph("Upright in the spindle frame (ch. 3.4.3: origin W', x along the spindle, "
                  "z towards B_U in the W'-W-B_U plane):"), upright,
        Paragraph(f"l_S = |W'B_U| = {up['l_S']:.3f} mm, φ = {up['phi_deg']:.3f} deg, "
                  f"ψ = φ − 90° = {up['psi_deg']:.3f} deg, kingpin length L = "
                  f"{up['kingpin_length']:.3f} mm, tie-rod length l_T = "
                  f"{up['tie_rod_length']:.3f} mm."),
    ]
    if result.analysis.failures:
        doc.section("States that cannot be assembled").blocks.append(
            Bullets([f.describe() for f in result.analysis.failures]))
    return doc


def write_analysis(result: LayoutAnalysis, folder: Path, plots_too: bool = True) -> None:
    """Every file of ``dwbopt analyze`` into ``folder`` (the figures unless ``plots_too`` is
    false)."""
    tables.write_csv(folder / "characteristics.csv", result.analysis.values)
    tables.write_csv(folder / "steering.csv", result.steering.values)
    tables.write_key_values(folder / "upright.csv", result.upright)
    doc = summary_document(result)
    (folder / "summary.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots_too:
        from . import plots  # matplotlib only for the commands that plot

        plots.standard_figures([(result.layout.name, result.analysis.values)],
                               [(result.layout.name, result.steering.values)], folder,
                               result.design["half_track"])
    write_html(doc, folder)
