"""What ``dwbopt compare`` writes: ``comparison.md`` with one column per layout and the
differences from the first (and which hardpoints moved), and toe, camber, caster trail and
roll centre with the same axes for every layout (as the paper's Fig. 14-16), at the
comparison's own states."""

from __future__ import annotations

from pathlib import Path

from ..analysis.compare import Comparison, moved_points, state_rows
from .document import Column, Document, Paragraph, Table, render_markdown
from .html import write_html

#: The design-position rows, from each layout's static values.
STATIC_ROWS = (
    ("caster", "static caster [deg]"),
    ("kpi", "static kingpin inclination [deg]"),
    ("caster_trail", "static caster trail [mm]"),
    ("scrub_radius", "static scrub radius [mm]"),
    ("roll_centre_height", "roll-centre height, kinematic [mm]"),
    ("roll_centre_height_arm_lines", "roll-centre height, arm lines in front view (eq. 65) [mm]"),
    ("side_view_ic_y", "side-view IC Y [mm]"),
    ("side_view_ic_z", "side-view IC Z [mm]"),
    ("side_view_swing_arm_angle", "side-view swing-arm angle [deg]"),
    ("camber_gain", "camber gain [deg/mm]"),
    ("lever_ratio", "lever ratio dZ_W/dL_SB"),
)


def _add(table: Table, label: str, vals: list[float], digits: int | None = None) -> None:
    if digits is None:
        digits = 3 if abs(vals[0]) < 1000 else 1
    table.add(label, *[f"{v:.{digits}f}" for v in vals],
              *[f"{v - vals[0]:+.{digits}f}" for v in vals[1:]])


def comparison_document(comparison: Comparison, title: str = "Layout comparison") -> Document:
    items, ref, grid = comparison.items, comparison.reference, comparison.grid
    table = Table([Column("")] + [Column(c.label, numeric=True) for c in items]
                  + [Column(f"Δ {c.label}", numeric=True) for c in items[1:]])
    for key, label in STATIC_ROWS:
        if all(key in c.static for c in items):     # a layout without a damper has no lever ratio
            _add(table, label, [c.static[key] for c in items], 5 if key == "camber_gain" else None)
    for label, vals in state_rows(comparison):
        _add(table, label, vals)
    blocks = [Paragraph(
        (f"Differences (Δ) are from the first layout, {ref.label}. " if len(items) > 1 else "")
        + "Static values at the design position; sweeps over wheel stroke "
        f"{grid.strokes.min():g}…{grid.strokes.max():+g} mm at rack "
        + ", ".join(f"{r:g}" for r in grid.racks) + " mm."), table]
    moved = moved_points(comparison)
    if moved:
        points = Table([Column("hardpoint")] + [Column(f"{c.label} moved", "mm", True)
                                                for c in items[1:]])
        for name, dist in moved:
            points.add(name, *(f"{d:.3f}" for d in dist[1:]))
        blocks += [Paragraph(f"Hardpoints that differ from {ref.label}'s, and by how far:"), points]
    blocks.append(Paragraph("Files: " + ", ".join(f"{c.label} = `{c.layout.source or c.layout.name}`"
                                                  for c in items)))
    return Document(title, blocks)


def comparison_figures(comparison: Comparison, folder: Path) -> list[str]:
    """The paper's Fig. 14-16 and companions, with the same axes for every layout, at the
    comparison's own states; one :func:`render.job` each."""
    from . import plots, render

    items, grid = comparison.items, comparison.grid
    racks = grid.racks.tolist()
    r0 = 0.0 if 0.0 in racks else racks[0]
    datasets = [(c.label, c.sweep.values) for c in items]
    steering = [(c.label, c.steering.values) for c in items]
    first = [(c.label, c.sweep.at_rack(r0)) for c in items]
    half_track = comparison.reference.static["half_track"]
    at = ", ".join(f"{r:g}" for r in racks)
    render.job(plots.versus_stroke, first, "toe_change", folder / "toe_change.png",
               f"Toe change versus wheel stroke (rack {r0:g})", racks=[r0])
    render.job(plots.versus_stroke, datasets, "camber", folder / "camber.png",
               f"Camber versus wheel stroke at rack {at} mm", racks=racks, zero_line=half_track)
    render.job(plots.camber_versus, steering, "steer_angle", folder / "camber_vs_steer.png",
               "Camber versus tyre steer angle (θ_L = 0)")
    render.job(plots.camber_versus, steering, "rack_stroke", folder / "camber_vs_rack.png",
               "Camber versus rack stroke (θ_L = 0)")
    render.job(plots.versus_stroke, first, "caster_trail", folder / "caster_trail.png",
               f"Caster trail versus wheel stroke (rack {r0:g})", racks=[r0])
    render.job(plots.versus_stroke, first, "roll_centre_height", folder / "roll_centre_height.png",
               f"Kinematic roll-centre height versus wheel stroke (rack {r0:g})", racks=[r0])
    return ["toe_change.png", "camber.png", "camber_vs_steer.png",
            "camber_vs_rack.png", "caster_trail.png", "roll_centre_height.png"]


def write_comparison(comparison: Comparison, folder: Path, title: str = "Layout comparison",
                     plots: bool = True) -> Document:
    """``comparison.md``, the figures and ``comparison.html``; returns the document."""
    doc = comparison_document(comparison, title)
    (folder / "comparison.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots:
        from .render import in_parallel
        from .views import pose, view_figures

        with in_parallel():
            comparison_figures(comparison, folder)
            view_figures([pose(item.layout, label=item.label) for item in comparison.items], folder)
    write_html(doc, folder, "comparison.html")
    return doc
