"""Packaging in the reports: each pair's least clearance over the motion, the check between
the grid points after a solve, and the view of the least clearance (the linkage at that state,
its envelopes, and the pair's nearest points joined in red)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.clearance import (
    DENSITY,
    DenseResult,
    PackagingOver,
    PairClearance,
    Scene,
    outlines,
)
from ..characteristics.catalogue import quantity_info
from ..model.layout import Layout
from . import render
from .document import Column, Document, Figure, Paragraph, Section, Table
from .views import COLOURS, draw_view, parts_legend, pose, project

ENVELOPE_COLOUR = "#999999"
PAIR_COLOUR = "#d62728"


def pairs_table(minima: list[PairClearance], labels: list[str]) -> Table:
    """Each pair's least clearance and the state (``labels``: each analysed state's) it is at."""
    table = Table([Column("pair"), Column("least clearance", "mm", True), Column("at")])
    for m in sorted(minima, key=lambda m: m.clearance):
        table.add(f"{m.pair[0]} – {m.pair[1]}",
                  f"{m.clearance:.2f}" + (" **interferes**" if m.clearance < 0 else ""),
                  labels[m.state])
    return table


def packaging_columns(quantities: tuple[str, ...]) -> list[tuple[str, str]]:
    """(CSV column, key) of ``packaging.csv``: the state, then each packaging quantity."""
    return ([("wheel_stroke_mm", "wheel_stroke"), ("rack_stroke_mm", "rack_stroke"),
             ("roll_deg", "roll_deg")] + [(quantity_info(q).column, q) for q in quantities])


def over_section(over: PackagingOver, figures: bool = True) -> Section:
    """``dwbopt analyze``'s packaging over the motion: each pair's least clearance, each rod
    end's largest swing and the driveshaft's ranges (``packaging.csv`` has every state)."""
    section = Section("Packaging over the motion")
    section.blocks += [Paragraph(
        "Each pair's least clearance (surface to surface; negative: they interfere) over the grid "
        "and the roll points, and where it is least; every state's values are in `packaging.csv`."),
        pairs_table(over.minima, over.labels)]
    swings = [q for q in over.quantities if not q.startswith("clearance.")]
    if swings:
        table = Table([Column("quantity"), Column("least", numeric=True),
                       Column("largest", numeric=True), Column("at largest")])
        for q in swings:
            v = over.values[q]
            k = int(np.nanargmax(v))
            unit = quantity_info(q).unit
            table.add(q, f"{np.nanmin(v):.3f} {unit}", f"{v[k]:.3f} {unit}", over.labels[k])
        section.blocks += [Paragraph("Rod ends' and joints' swing from design (seen from the body "
                                     "each is mounted on) and the driveshaft:"), table]
    if over.scene is not None and figures:
        section.blocks.append(Figure("clearance_view.png", "the least clearance"))
    return section


def between_section(doc: Document, dense: list[DenseResult], refined: list[str]) -> None:
    """The solve report's check of each packaging limit between the grid points."""
    if not dense:
        return
    section = doc.section("Packaging between grid points")
    section.blocks.append(Paragraph(
        f"Each packaging limit re-checked on a sweep {DENSITY} times as fine as the grid over the "
        "strokes, racks and rolls it selects (the solved layout, closed-form analysis): its "
        "worst value at the grid points and between them."))
    table = Table([Column("quantity"), Column("min", numeric=True), Column("max", numeric=True),
                   Column("worst at grid", numeric=True), Column("worst between", numeric=True),
                   Column("where"), Column("")])
    for d in dense:
        verdict = ("**missed between grid points**" if d.missed_between else
                   "met" if d.met_dense else "**violated**")
        table.add(d.quantity, "" if d.lower is None else f"{d.lower:g}",
                  "" if d.upper is None else f"{d.upper:g}", f"{d.grid_extreme:.4f}",
                  f"{d.dense_extreme:.4f}", d.where, verdict)
    section.blocks.append(table)
    for k, added in enumerate(refined, 1):
        section.blocks.append(Paragraph(f"Refinement {k}: a limit was met at the grid and missed "
                                        f"between; the grid gained {added} and was solved again."))
    if any(d.missed_between for d in dense):
        section.blocks.append(Paragraph("A limit is met at the grid points and missed between "
                                        "them: give the problem `refine_grid: N` to add the worst "
                                        "state to the grid and solve again, up to N times."))


def _draw_envelopes(ax, view: str, scene: Scene) -> None:
    """The scene's members' capsules and envelopes in grey, the least pair in red."""
    radius = {name: r for name, (_, _, r) in scene.shapes.items()}
    for name, line in outlines(scene):
        seg = project(view, line)
        capsule = line.shape[1] == 2 and scene.kinds.get(name) != "box"
        ax.plot(seg[0], seg[1], color=ENVELOPE_COLOUR,
                linewidth=max(1.0, radius[name] / 4) if capsule else 0.8,
                alpha=0.6 if capsule else 1.0, solid_capstyle="round")
    pa, pb = scene.worst.on_first, scene.worst.on_second
    seg = project(view, np.stack([pa, pb], axis=1))
    ax.plot(seg[0], seg[1], color=PAIR_COLOUR, linewidth=1.6, marker="o", markersize=3)


def clearance_figure(items: list[tuple[str, Layout, Scene]], path: Path) -> None:
    """Front and top views of each layout (a row each) at its least clearance, with its
    envelopes and that pair's nearest points joined in red."""
    fig = render.figure(figsize=(9.6, 4.4 * len(items) + 0.6), dpi=100)
    poses = []
    for row, (label, layout, scene) in enumerate(items):
        p = pose(layout, scene.stroke, scene.rack, label)
        poses.append(p)
        for k, view in enumerate(("front", "top")):
            ax = fig.add_subplot(len(items), 2, 2 * row + k + 1)
            draw_view(ax, view, [p], construction=False)
            _draw_envelopes(ax, view, scene)
            w = scene.worst
            ax.set_title(f"{label}, {view}: {w.pair[0]} – {w.pair[1]} {w.clearance:.1f} mm at "
                         f"stroke {scene.stroke:.1f}, rack {scene.rack:.1f}", fontsize=8,
                         color=COLOURS[row % len(COLOURS)])
    parts_legend(fig, poses[:1])
    fig.suptitle("least clearance over the grid (red: the pair's nearest points)", fontsize=9)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.92, wspace=0.25, hspace=0.3)
    render.save(fig, path, pil_kwargs={"compress_level": 3})
