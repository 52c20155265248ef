"""What ``dwbopt compare`` writes: ``comparison.md`` with one column per layout and the
differences from the first, and the paper's Fig. 14-16 and companions with the same axes for
every layout."""

from __future__ import annotations

from pathlib import Path

from ..analysis.compare import COMPARISON_GRID, Comparison
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html

ROWS = (
    ("caster", "static caster [deg]", "static"),
    ("kpi", "static kingpin inclination [deg]", "static"),
    ("caster_trail", "static caster trail [mm]", "static"),
    ("scrub_radius", "static scrub radius [mm]", "static"),
    ("roll_centre_height", "roll-centre height, kinematic [mm]", "static"),
    ("roll_centre_height_paper", "roll-centre height, paper's eq. 65 [mm]", "static"),
    ("side_view_ic_y", "side-view IC Y [mm]", "static"),
    ("side_view_ic_z", "side-view IC Z [mm]", "static"),
    ("side_view_swing_arm_angle", "side-view swing-arm angle [deg]", "static"),
    ("camber_gain", "camber gain [deg/mm]", "static"),
    ("lever_ratio", "lever ratio dZ_W/dL_SB", "static"),
    ("steer_25", "steer angle at rack 25 mm, θ_L = 0 [deg]", "metric"),
    ("steer_50", "steer angle at rack 50 mm, θ_L = 0 [deg]", "metric"),
    ("max_toe_change", "max |toe change|, ±60 mm, rack 0 [deg]", "metric"),
    ("camber_at_minus_60", "camber at −60 mm, rack 0 [deg]", "metric"),
    ("camber_at_plus_60", "camber at +60 mm, rack 0 [deg]", "metric"),
    ("camber_rms_deviation", "camber RMS deviation from the first, rack 0 [deg]", "metric"),
    ("ground_camber_60_rack_50", "ground camber at +60 mm, rack 50 mm [deg]", "metric"),
)


def comparison_document(comparison: Comparison, title: str = "Layout comparison") -> Document:
    items, ref = comparison.items, comparison.reference
    table = Table([Column("")] + [Column(c.label, numeric=True) for c in items]
                  + [Column(f"Δ {c.label}", numeric=True) for c in items[1:]])
    for key, label, kind in ROWS:
        vals = [c.static[key] if kind == "static" else m[key]
                for c, m in zip(items, comparison.metrics, strict=True)]
        digits = 5 if key in ("camber_gain",) else 3 if abs(vals[0]) < 1000 else 1
        table.add(label, *[f"{v:.{digits}f}" for v in vals],
                  *[f"{v - vals[0]:+.{digits}f}" for v in vals[1:]])
    return Document(title, [
        Paragraph(f"Differences (Δ) are from the first layout, {ref.label}. Static values at the "
                  "design position; sweeps over wheel stroke −60…+60 mm in 1 mm steps."),
        table,
        Paragraph("Files: " + ", ".join(f"{c.label} = `{c.layout.source or c.layout.name}`"
                                        for c in items)),
    ])


def comparison_figures(comparison: Comparison, folder: Path) -> list[str]:
    """The paper's Fig. 14-16 and companions, with the same axes for every layout."""
    from . import plots  # matplotlib only for the commands that plot

    items = comparison.items
    racks = COMPARISON_GRID.racks.tolist()
    datasets = [(c.label, c.sweep.values) for c in items]
    steering = [(c.label, c.steering.values) for c in items]
    rack0 = [(c.label, c.sweep.at_rack(0.0)) for c in items]
    half_track = comparison.reference.static["half_track"]
    plots.versus_stroke(rack0, "toe_change", folder / "fig14_toe_change.png",
                        "Fig. 14: toe change versus wheel stroke (rack 0)", racks=[0.0])
    plots.versus_stroke(datasets, "camber", folder / "fig15_camber.png",
                        "Fig. 15: camber versus wheel stroke at rack 0, 25, 50 mm",
                        racks=racks, zero_line=half_track)
    plots.camber_versus(steering, "steer_angle", folder / "fig16_camber_vs_steer.png",
                        "Fig. 16: camber versus tyre steer angle (θ_L = 0)")
    plots.camber_versus(steering, "rack_stroke", folder / "camber_vs_rack.png",
                        "Camber versus rack stroke (θ_L = 0)")
    plots.versus_stroke(rack0, "caster_trail", folder / "caster_trail.png",
                        "Caster trail versus wheel stroke (rack 0)", racks=[0.0])
    plots.versus_stroke(rack0, "roll_centre_height", folder / "roll_centre_height.png",
                        "Kinematic roll-centre height versus wheel stroke (rack 0)", racks=[0.0])
    return ["fig14_toe_change.png", "fig15_camber.png", "fig16_camber_vs_steer.png",
            "camber_vs_rack.png", "caster_trail.png", "roll_centre_height.png"]


def write_comparison(comparison: Comparison, folder: Path, title: str = "Layout comparison",
                     plots: bool = True) -> Document:
    """``comparison.md``, the figures and ``comparison.html``; returns the document."""
    doc = comparison_document(comparison, title)
    (folder / "comparison.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots:
        from .views import pose, view_figures

        comparison_figures(comparison, folder)
        view_figures([pose(item.layout, label=item.label) for item in comparison.items], folder)
    write_html(doc, folder, "comparison.html")
    return doc
