"""What ``dwbopt analyze`` writes: the characteristics table, the steering sweep, the upright,
the kinematic summary and the standard figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.summary import LayoutAnalysis
from ..characteristics.catalogue import AXLE_QUANTITY_NAMES, BY_NAME
from ..io import tables
from .compliance import compliance_section, write_compliance
from .document import Bullets, Column, Document, Paragraph, Section, Table, render_markdown
from .html import write_html
from .packaging import over_section, packaging_columns

#: The design-position values shown first, in this order.
STATIC_ROWS = ("caster", "kpi", "caster_trail", "mechanical_trail_normal", "scrub_radius",
               "kingpin_offset_at_wheel_centre", "roll_centre_height", "roll_centre_height_arm_lines",
               "camber_gain", "bump_steer", "track", "front_view_ic_x", "front_view_ic_z",
               "front_view_swing_arm_length", "side_view_ic_y", "side_view_ic_z",
               "side_view_swing_arm_angle", "anti_dive", "anti_lift", "anti_squat",
               "spring_length", "lever_ratio", "damper_length", "motion_ratio",
               "motion_ratio_gradient", "spring_motion_ratio", "wheel_rate", "arb_ratio")


def summary_document(result: LayoutAnalysis, figures: bool = True) -> Document:
    """The kinematic summary of one layout (``summary.md``); ``figures``: with the pictures
    the folder gets."""
    up = result.upright
    doc = Document(f"{result.layout.name}: kinematic summary")
    static = Table([Column("characteristic"), Column("value", numeric=True), Column("unit")])
    for key in (k for k in STATIC_ROWS if k in result.design):  # what this layout has
        static.add(key, f"{result.design[key]:.4f}", BY_NAME[key].unit)
    steer = Table([Column("rack stroke", "mm", True), Column("steer angle", "deg", True)])
    for r, s in result.steer_at_zero_arm.items():
        steer.add(f"{r:g}", f"{s:.3f}")
    upright = Table([Column("point")] + [Column(a, "mm", True) for a in "xyz"])
    for pt in ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_centre"):
        upright.add(pt, *(f"{up[f'{pt}_{a}']:.3f}" for a in "xyz"))
    doc.blocks += [Paragraph("Design position (wheel stroke 0, rack 0)."), static]
    if result.steer_at_zero_arm:
        doc.blocks += [
            Paragraph("Tyre actual steer angle at lower-arm angle θ_L = 0 (the paper's "
                      "condition). Steering alone moves the wheel centre, so these differ "
                      "slightly from `steering.csv`, which holds the wheel stroke at zero "
                      "instead:"), steer]
    doc.blocks += [
        Paragraph("Upright in the spindle frame (ch. 3.4.3: origin W', x along the spindle, "
                  "z towards B_U in the W'-W-B_U plane):"), upright,
        Paragraph(f"l_S = |W'B_U| = {up['l_S']:.3f} mm, φ = {up['phi_deg']:.3f} deg, "
                  f"ψ = φ − 90° = {up['psi_deg']:.3f} deg, kingpin length L = "
                  f"{up['kingpin_length']:.3f} mm, tie-rod length l_T = "
                  f"{up['tie_rod_length']:.3f} mm."),
    ]
    doc.blocks.append(hardpoint_section(result.layout))
    if result.axle is not None:
        doc.blocks.append(axle_section(result))
    if result.roll is not None:
        doc.blocks.append(roll_section(result))
    if result.packaging is not None:
        doc.blocks.append(over_section(result.packaging, figures))
    if result.compliance is not None:
        doc.blocks.append(compliance_section(result.compliance, figures))
    failures = [f.describe() for f in result.analysis.failures]
    if result.roll is not None:
        failures += result.roll.failures
    if failures:
        doc.section("States that cannot be assembled").blocks.append(Bullets(failures))
    parts = result.analysis.part_failures
    if parts:
        doc.section("Parts that cannot be assembled").blocks += [
            Paragraph("At these states only the named part fails; its own columns (those that "
                      "depend on its points) are left blank, every other column is the state's."),
            Bullets([f.describe() for f in parts])]
    warned = result.warnings
    if warned:
        doc.section("Warnings").blocks.append(Bullets(warned))
    return doc


def hardpoint_section(layout) -> Section:
    """The layout's hardpoints and wheel centre (body frame), for the report and the page."""
    table = Table([Column("point")] + [Column(a, "mm", True) for a in "xyz"])
    for name, xyz in (*layout.hardpoints.items(), ("wheel_centre", layout.wheel_centre)):
        table.add(name, *(f"{v:.3f}" for v in xyz))
    section = Section(f"Hardpoints ({layout.side} corner; X to the left, Y rearward, Z up)")
    section.blocks += [table, Paragraph("`view_front.png` … `view_iso.png`: the linkage at the "
                                        "design position (`dwbopt view` for other states).")]
    return section


def _value(v: float, fmt: str) -> str:
    return "undefined" if not np.isfinite(v) else format(v, fmt)


def axle_section(result: LayoutAnalysis) -> Section:
    """The axle over the steering sweep (``axle.csv``): a few racks of it."""
    v = result.axle.values
    racks = v["rack_stroke"]
    section = Section("The axle in steering (zero wheel stroke)")
    columns = [Column("rack stroke", "mm", True)] + [
        Column(BY_NAME[q].name.replace("_", " "), BY_NAME[q].unit_text, True)
        for q in AXLE_QUANTITY_NAMES if q in v]
    table = Table(columns)
    picks = sorted({int(np.argmin(np.abs(racks - r))) for r in
                    np.linspace(racks.min(), racks.max(), 9)}) if racks.size else []
    for i in picks:
        table.add(f"{racks[i]:g}", *(_value(v[q][i], ".3f") for q in AXLE_QUANTITY_NAMES if q in v))
    section.blocks += [Paragraph("Steer angles positive to the left (a left turn has both "
                                 "positive); Ackermann and the turning radius are undefined "
                                 "within 0.5° of straight ahead. Every rack stroke of the sweep "
                                 "is in `axle.csv`."), table]
    return section


def roll_section(result: LayoutAnalysis) -> Section:
    """The axle in body roll (``roll.csv``)."""
    v = result.roll.values
    section = Section("The axle in body roll (rack 0)")
    table = Table([Column("roll", "deg", True), Column("stroke left", "mm", True),
                   Column("stroke right", "mm", True), Column("ground camber left", "deg", True),
                   Column("ground camber right", "deg", True), Column("roll centre X", "mm", True),
                   Column("roll centre height", "mm", True), Column("roll camber", "deg/deg", True),
                   Column("roll steer", "deg/deg", True)]
                  + ([Column("bar twist", "deg", True), Column("bar twist per roll", "deg/deg", True)]
                     if "arb_twist" in v else []))
    for i in range(len(v["roll"])):
        table.add(*(f"{v[k][i]:.3f}" for k in ("roll", "stroke_left", "stroke_right",
                                              "ground_camber_left", "ground_camber_right",
                                              "roll_centre_x", "roll_centre_height")),
                  f"{v['roll_camber'][i]:.4f}", f"{v['roll_steer'][i]:.4f}",
                  *((f"{v['arb_twist'][i]:.3f}", f"{v['arb_twist_per_roll'][i]:.4f}")
                    if "arb_twist" in v else ()))
    section.blocks += [Paragraph("Roll positive when the left side of the body rises (a left "
                                 "turn): both contact points on the ground line through the "
                                 "design ground point on the centre plane; the roll centre where "
                                 "the wheels' normals to their contact paths meet, its height "
                                 "above the rolled ground; roll camber and roll steer of the "
                                 "outer wheel (the right one for roll ≥ 0) per degree"
                                 + ("; the anti-roll bar's twist, left lever minus right lever "
                                    "about the bar's axis, and its rate per degree of roll."
                                    if "arb_twist" in v else ".")), table]
    return section


def write_analysis(result: LayoutAnalysis, folder: Path, plots_too: bool = True) -> None:
    """Every file of ``dwbopt analyze`` into ``folder`` (the figures unless ``plots_too`` is
    false)."""
    tables.write_csv(folder / "characteristics.csv", result.analysis.values)
    tables.write_csv(folder / "steering.csv", result.steering.values)
    tables.write_key_values(folder / "upright.csv", result.upright)
    if result.axle is not None:
        tables.write_table(folder / "axle.csv", result.axle.values, tables.axle_columns())
    if result.roll is not None:
        tables.write_table(folder / "roll.csv", result.roll.values, tables.ROLL_CSV)
    over = result.packaging
    if over is not None:
        tables.write_table(folder / "packaging.csv", over.values, packaging_columns(over.quantities))
    if result.compliance is not None:
        write_compliance(result.compliance, folder, plots_too)
    doc = summary_document(result, plots_too)
    (folder / "summary.md").write_text(render_markdown(doc), encoding="utf-8")
    if plots_too:
        from . import plots, render
        from .packaging import clearance_figure
        from .views import pose, view_figures

        with render.in_parallel():
            plots.standard_figures([(result.layout.name, result.analysis.values)],
                                   [(result.layout.name, result.steering.values)], folder,
                                   result.design["half_track"])
            view_figures([pose(result.layout)], folder)
            if over is not None and over.scene is not None:
                render.job(clearance_figure, [(result.layout.name, result.layout, over.scene)],
                           folder / "clearance_view.png")
            if result.roll is not None and len(result.roll.values["roll"]):
                render.job(plots.roll_figure, [(result.layout.name, result.roll.values)],
                           folder / "roll.png", "Body roll: camber to the ground and the roll centre")
    write_html(doc, folder)
