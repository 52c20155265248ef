"""What ``dwbopt loads`` writes: ``loads.csv`` (every load of every case at every state, long
form), ``report.md``/``report.html`` (the cases, the peaks of each member and joint and where
they occur, the conventions) and ``loads_view.png`` (the linkage with its members coloured by
their force, for each case at the state nearest design)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..analysis.compliance import ComplianceOver
from ..analysis.loads import Loads, carriers
from . import render
from .compliance import compliance_section, write_compliance
from .document import Column, Document, Figure, Paragraph, Table, render_markdown
from .html import write_html


def body_note(arm: str) -> str:
    """The convention of an arm (``lower``, ``upper``) that is a body of the load path."""
    return (f"The {arm} arm carries a part (the spring or the rod rides on it), so it is a body "
            "on its two pivots, not two two-force legs: its pivot forces are reported, and its "
            "legs' forces are not (they also bend). Statics leaves open how the two pivots share "
            "the force along their common axis; they take equal shares (the smallest pivot "
            "forces).")


def _states(r: Loads) -> tuple[np.ndarray, np.ndarray]:
    return r.analysis.values["wheel_stroke"], r.analysis.rack


def in_frame(r: Loads, values: np.ndarray, frame: str) -> np.ndarray:
    """``values`` (rows × states) with every vector's components (``force_x`` …, ``moment_x`` …)
    in the team's ``frame`` (:data:`dwbopt.io.hardpoint_table.FRAMES`, proper rotations: forces
    and moments alike turn by it)."""
    from ..io.hardpoint_table import FRAMES

    matrix = FRAMES[frame]
    out = values.copy()
    for member, quantity, _ in r.names:
        if quantity.endswith("_x"):
            rows = [r.row(member, quantity[:-1] + c) for c in "xyz"]
            out[rows] = matrix @ values[rows]
    return out


def write_csv(r: Loads, path: Path, frame: str = "dwbopt") -> None:
    """The long form; with roll points, a ``roll_deg`` column after the rack's (empty at the
    stroke × rack states)."""
    strokes, racks = _states(r)
    rolled = r.has_rolls
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "wheel_stroke_mm", "rack_stroke_mm", *(["roll_deg"] if rolled else []),
                    "member", "quantity", "value", "unit"])
        for case in r.cases:
            v = in_frame(r, r.values[case.name], frame)
            for k in range(v.shape[1]):
                state = [f"{round(strokes[k], 9) + 0.0:g}", f"{racks[k]:g}"]
                if rolled:
                    state.append(f"{r.rolls[k]:g}" if np.isfinite(r.rolls[k]) else "")
                for i, (member, quantity, unit) in enumerate(r.names):
                    w.writerow([case.name, *state, member, quantity, f"{v[i, k]:.6f}", unit])


def _where(r: Loads, case: str, k: int) -> str:
    strokes, racks = _states(r)
    if np.isfinite(r.rolls[k]):
        return f"{case}, roll {r.rolls[k]:g}° (stroke {round(strokes[k], 2) + 0.0:g} mm)"
    return f"{case}, stroke {round(strokes[k], 6) + 0.0:g} mm, rack {racks[k]:g} mm"


def _extreme(r: Loads, row: int, largest: bool) -> tuple[float, str]:
    """The largest (or smallest) value of one row over every case and state, and where."""
    best, where = None, ""
    for case in r.cases:
        v = r.values[case.name][row]
        if not v.size:
            continue
        k = int(np.argmax(v) if largest else np.argmin(v))
        if best is None or (v[k] > best if largest else v[k] < best):
            best, where = float(v[k]), _where(r, case.name, k)
    return (np.nan if best is None else best), where


def loads_document(r: Loads, frame: str = "dwbopt") -> Document:
    lay = r.layout
    strokes, racks = _states(r)
    block = ~np.isfinite(r.rolls)
    rolls = r.rolls[~block]
    doc = Document(f"{lay.name}: member loads")
    doc.blocks.append(Paragraph(
        f"{len(r.cases)} load case(s) at {strokes.size} state(s) of the "
        f"{lay.corner_type.replace('_', '-')} corner (wheel strokes "
        f"{strokes[block].min() if block.any() else 0:g} to "
        f"{strokes[block].max() if block.any() else 0:g} mm, rack strokes "
        f"{', '.join(f'{x:g}' for x in np.unique(racks[block]))} mm"
        + (f"; body roll {rolls.min():g} to {rolls.max():g}° towards this corner, the opposite "
           "wheel at the opposite roll" if rolls.size else "") + "). Forces in N, "
        "moments in N·mm, in dwbopt's frame (X outboard on a left corner, Y rearward, Z up). "
        "Two-force members: axial force, tension positive. Joints (ball joints): the force the "
        "upright exerts on the arm. Pickups: the force the suspension exerts on the body at "
        "that point. Every value at every state is in `loads.csv`"
        + ("." if frame == "dwbopt" else f", its vectors' components in the {frame} frame "
           "(magnitudes, axial forces and the rack and jacking forces are the same in any "
           "frame).")))
    cases = Table([Column("case"), Column("contact-patch force [N]"),
                   Column("wheel-centre force [N]"), Column("moment [N·mm]")])
    for c in r.cases:
        cases.add(c.name, *(", ".join(f"{x + 0.0:.0f}" for x in np.round(v)) for v in c.vectors()))
    doc.section("Load cases").blocks.append(cases)
    members = Table([Column("member"), Column("peak tension [N]", numeric=True), Column("at"),
                     Column("peak compression [N]", numeric=True), Column("at")])
    for m in r.members:
        row = r.row(m, "axial_force")
        hi, hi_at = _extreme(r, row, True)
        lo, lo_at = _extreme(r, row, False)
        members.add(m, f"{max(hi, 0.0):.1f}", hi_at if hi > 0 else "never in tension",
                    f"{min(lo, 0.0):.1f}", lo_at if lo < 0 else "never in compression")
    doc.section("Two-force members").blocks.append(members)
    if r.sections:
        doc.blocks.append(_margins(r))
    joints = Table([Column("joint or pickup"), Column("largest |force| [N]", numeric=True),
                    Column("at")])
    for m, q, _ in r.names:
        if q == "force":
            value, at = _extreme(r, r.row(m, "force"), True)
            joints.add(m, f"{value:.1f}", at)
    doc.section("Joints and pickups").blocks.append(joints)
    other = Table([Column("quantity"), Column("largest [N]", numeric=True), Column("at"),
                   Column("smallest [N]", numeric=True), Column("at")])
    for m, q in (("rack", "rack_force"), ("body", "jacking_force")):
        row = r.row(m, q)
        hi, hi_at = _extreme(r, row, True)
        lo, lo_at = _extreme(r, row, False)
        other.add(q, f"{hi:.1f}", hi_at, f"{lo:.1f}", lo_at)
    section = doc.section("Rack and jacking forces")
    section.blocks.append(other)
    section.blocks.append(Paragraph(
        "Rack force: the tie rod's pull on the rack along the rack's axis (positive towards "
        "+rack stroke), what the pinion holds. Jacking force: the wheel's vertical load that the "
        "links, not the spring, pass to the body (positive lifts the body): the vertical force "
        "less the load the spring supports, found from the motion of the stroke by virtual "
        "work."))
    bodies = carriers(lay).loaded_arms
    notes = [body_note(arm) for arm in ("lower", "upper") if f"{arm}_arm" in bodies]
    notes.append("The spring is the separate spring where the corner has one (a damper carries "
                 "no force at rest), else the damper unit (a coil-over; a MacPherson's strut, whose "
                 "top mount also carries the strut's side load).")
    if lay.has("anti_roll_bar"):
        rate = lay.actuation.bar_rate
        notes.append(
            "The anti-roll bar and the spring hold the stroke together, and statics alone cannot "
            "split the load between them: the drop link's force is the bar's, its rate times its "
            "twist over the lever's arm about the bar's axis, and the spring takes the rest. At "
            "the stroke × rack states both wheels are at one stroke, the bar does not twist and "
            "its drop link carries nothing"
            + (f"; at the roll points the bar twists between the two wheels, its rate "
               f"{rate:g} N·mm/deg" if rolls.size else "")
            + ". The bar with its bearings counts as the body: the drop link's pull on its lever "
            "is the `arb_lever` pickup's force.")
    if r.analysis.failures:
        notes.append(f"{len(r.analysis.failures)} requested state(s) do not assemble and have "
                     "no loads: " + "; ".join(f.describe() for f in r.analysis.failures[:5]))
    conventions = doc.section("Conventions")
    for n in notes:
        conventions.blocks.append(Paragraph(n))
    return doc


MARGINS = (("buckling_utilisation", "buckling", "never in compression"),
           ("yield_utilisation", "yield", ""), ("rod_end_utilisation", "rod end", ""))


def _section_text(section) -> str:
    parts = []
    if section.has_tube:
        parts.append(f"tube {section.outer_diameter:g}×{section.wall:g} mm, E {section.youngs_modulus:g}, "
                     f"σ_y {section.yield_strength:g} N/mm²")
    if section.rod_end_rating is not None:
        parts.append(f"rod ends {section.rod_end_rating:g} N")
    return "; ".join(parts)


def _margins(r: Loads):
    """Each sized member's least factor of safety (1 / its largest utilisation) per margin."""
    from .document import Section as DocSection

    table = Table([Column("member"), Column("section"), Column("margin"),
                   Column("least factor of safety", numeric=True), Column("at")])
    for member, section in r.sections.items():
        for quantity, label, never in MARGINS:
            if not any((member, quantity) == (m, q) for m, q, _ in r.names):
                continue
            worst, at = _extreme(r, r.row(member, quantity), True)
            fos = f"{1 / worst:.2f}" if worst > 0 else "∞"
            table.add(member, _section_text(section), label, fos, at if worst > 0 else never)
    out = DocSection("Margins")
    out.blocks += [Paragraph(
        "Factors of safety of the members given a section: Euler buckling P_E = π²·E·I/L² "
        "(both ends pinned, L the member's length at the state) over the compression; yield "
        "σ_y·A over |T|; the rod ends' static rating over |T|. Their reciprocals, the "
        "utilisations, are in `loads.csv` (`buckling_utilisation` is negative in tension)."),
        table]
    return out


def view_state(r: Loads) -> int:
    """The state drawn: the stroke × rack state nearest design (stroke 0, rack 0)."""
    strokes, racks = _states(r)
    return int(np.argmin(np.abs(strokes) + np.abs(racks) + np.where(np.isfinite(r.rolls), np.inf, 0)))


def loads_view(pose, forces: dict[str, dict[str, float]], ends: dict[str, tuple[str, str]],
               path: Path) -> None:
    """Each case's front and isometric views of ``pose``, every two-force member drawn in a
    colour of its axial force (``forces[case][member]``; red tension, blue compression, one
    scale for all)."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    from . import views

    peak = max((abs(v) for f in forces.values() for v in f.values()), default=1.0) or 1.0
    norm, cmap = Normalize(-peak, peak), colormaps["coolwarm"]
    n = len(forces)
    height = 2.7 * n + 1.0
    fig = render.figure(figsize=(6.4, height), dpi=100)
    for j, (case, members) in enumerate(forces.items()):
        for col, view in enumerate(("front", "iso")):
            ax = fig.add_subplot(n, 2, 2 * j + col + 1)
            views.draw_view(ax, view, [pose], construction=False)
            for line in ax.lines:       # the linkage faded behind the members' forces
                line.set_alpha(0.3)
            for m, value in members.items():
                a, b = ends[m]
                if a in pose.points and b in pose.points:
                    seg = views.project(view, np.stack([pose.points[a], pose.points[b]], axis=1))
                    ax.plot(seg[0], seg[1], color=cmap(norm(value)), linewidth=3.2,
                            solid_capstyle="round", zorder=5)
                    if view == "front":
                        ax.annotate(f"{value / 1000:+.2f}", tuple(seg.mean(axis=1)), fontsize=5.5,
                                    zorder=6, color="#111111", ha="center")
            ax.set_title(f"{case}: {'front view' if view == 'front' else 'isometric'}", fontsize=8)
    fig.subplots_adjust(left=0.1, right=0.97, top=1 - 0.75 / height, bottom=0.95 / height,
                        hspace=0.45, wspace=0.25)
    bar = fig.colorbar(ScalarMappable(norm, cmap), cax=fig.add_axes(
        [0.15, 0.35 / height, 0.7, 0.12 / height]), orientation="horizontal")
    bar.set_label("axial force [N] (tension +); front views labelled in kN", fontsize=7)
    bar.ax.tick_params(labelsize=6)
    fig.suptitle(f"{pose.label}: stroke {pose.stroke:.1f} mm, rack {pose.rack:.1f} mm",
                 fontsize=9)
    render.save(fig, path)


def roll_figure(rolls: np.ndarray, forces: dict[str, dict[str, np.ndarray]], title: str,
                path: Path) -> None:
    """Each case's two-force members' axial forces over the body roll (one panel a case)."""
    n = len(forces)
    cols = 2 if n > 1 else 1
    rows = -(-n // cols)
    fig = render.figure(figsize=(6.4, 2.4 * rows + 0.8), dpi=100)
    order = np.argsort(rolls)
    for j, (case, members) in enumerate(forces.items()):
        ax = fig.add_subplot(rows, cols, j + 1)
        for m, v in members.items():
            ax.plot(rolls[order], v[order] / 1000, marker=".", markersize=3, linewidth=1, label=m)
        ax.axhline(0, color="#888888", linewidth=0.6)
        ax.set_title(case, fontsize=8)
        ax.set_xlabel("body roll towards this corner [deg]", fontsize=7)
        ax.set_ylabel("axial force [kN]", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(True, linewidth=0.3)
    fig.axes[0].legend(fontsize=5.5, ncol=2, loc="best")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    render.save(fig, path)


def write_loads(r: Loads, folder: Path, plots: bool = True, frame: str = "dwbopt",
                compliance: ComplianceOver | None = None) -> None:
    """``loads.csv``, the report and its figures; with the layout's ``compliance``, its
    ``compliance.csv`` and section under the same cases too."""
    write_csv(r, folder / "loads.csv", frame)
    doc = loads_document(r, frame)
    if compliance is not None:
        write_compliance(compliance, folder, plots)
        doc.blocks.append(compliance_section(compliance, plots))
    if plots and r.analysis.q.shape[1]:
        from .views import pose

        with render.in_parallel():      # both figures on the two cores
            if r.has_rolls:
                rolled = np.isfinite(r.rolls)
                in_roll = {c.name: {m: r.values[c.name][r.row(m, "axial_force"), rolled]
                                    for m in r.members} for c in r.cases}
                doc.blocks.append(Figure("loads_roll.png", "Each case's member forces over the "
                                         "body roll (the opposite wheel at the opposite roll)"))
                render.job(roll_figure, r.rolls[rolled], in_roll,
                           f"{r.layout.name}: member forces in roll", folder / "loads_roll.png")
            k = view_state(r)
            strokes, racks = _states(r)
            forces = {c.name: {m: float(r.values[c.name][r.row(m, "axial_force"), k])
                               for m in r.members} for c in r.cases}
            doc.blocks.append(Figure("loads_view.png", "Each case at the state nearest design: "
                                     "the two-force members coloured by their axial force"))
            render.job(loads_view, pose(r.layout, float(strokes[k]), float(racks[k])), forces,
                       r.ends, folder / "loads_view.png")
    (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    write_html(doc, folder)
