"""Figures in the style of the paper's Fig. 14-16: wheel stroke on the vertical axis.

Each figure takes a list of datasets ``(label, values)``, ``values`` being an analysis'
arrays; one colour per dataset, one line style per rack stroke, the same axes for all.
Legends stand outside the axes, so that they never cover a curve; axis labels say which sign
is which; a solve's targets and limits are drawn on the quantities they constrain (:class:`Mark`).
Figures are built on ``matplotlib.figure.Figure`` (no pyplot state, no display needed).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..characteristics.catalogue import quantity_info
from . import render

if TYPE_CHECKING:
    from matplotlib.figure import Figure

COLOURS = ("#1f4e99", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#555555")
STYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1)))
Dataset = tuple[str, dict[str, np.ndarray]]

#: Which way is positive, for the axis labels.
SIGN_HINTS = {
    "toe": "toe-in +", "toe_change": "toe-in +", "steer_angle": "toe-in +",
    "camber": "top outward +", "ground_camber": "top outward +",
    "caster": "top rearward +", "kpi": "top inboard +",
    "caster_trail": "contact behind the kingpin +", "scrub_radius": "contact outboard of the kingpin +",
    "roll_centre_height": "above the ground +", "roll_centre_height_arm_lines": "above the ground +",
    "side_view_swing_arm_angle": "centre behind and above +",
    "lever_ratio": "negative: the spring shortens in bump",
}


@dataclass(frozen=True)
class Mark:
    """A target or a hard limit of a solve, drawn on its quantity's figure."""

    quantity: str
    kind: str                   # "target", "min" or "max"
    strokes: np.ndarray         # NaN at roll points
    racks: np.ndarray
    values: np.ndarray
    rolls: np.ndarray | None = None   # the roll points' rolls (NaN elsewhere)


def axis_label(name: str) -> str:
    try:
        q = quantity_info(name)
    except KeyError:
        q = None
    unit = "" if q is None or q.unit == "-" else f" [{q.unit}]"
    hint = f" ({SIGN_HINTS[name]})" if name in SIGN_HINTS else ""
    return name.replace("_", " ") + unit + hint


#: The axes' box in figure fractions; the legend stands in the strip to the right of it.  A
#: fixed layout draws each figure once (a layout engine draws it twice: half the time).
AXES_BOX = {"left": 0.075, "right": 0.655, "bottom": 0.115, "top": 0.87}


def plain_log_ticks(ax) -> None:
    """Plain numbers on an axis in log scale: with mathtext off (:func:`render._plain_text`)
    matplotlib's own log labels would show as their TeX source."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() in ("log", "symlog"):
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(NullFormatter())


def _new(title: str) -> tuple[Figure, object]:
    fig = render.figure(figsize=(9.0, 4.8), dpi=110)
    fig.subplots_adjust(**AXES_BOX)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_title(title)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    return fig, ax


def _racks(datasets: list[Dataset]) -> list[float]:
    racks: set[float] = set()
    for _, v in datasets:
        racks.update(np.round(v["rack_stroke"], 9).tolist())
    return sorted(racks)


def _save(fig: Figure, ax, path: Path) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if handles:  # beside the axes, never over a curve
        fig.legend(handles, labels, fontsize=8, frameon=False, loc="upper left",
                   bbox_to_anchor=(AXES_BOX["right"] + 0.01, AXES_BOX["top"]))
    render.save(fig, path, pil_kwargs={"compress_level": 3})  # zlib's default (6) is slower for little


def _marks(ax, marks: list[Mark], quantity: str, racks: list[float], offset) -> None:
    style = {"target": ("x", "target"), "min": (">", "lower limit"), "max": ("<", "upper limit")}
    for kind, (marker, label) in style.items():
        xs, ys = [], []
        for m in marks:
            if m.quantity != quantity or m.kind != kind:
                continue
            keep = np.isin(np.round(m.racks, 9), np.round(racks, 9)) & np.isfinite(m.strokes)
            xs += list(m.values[keep] - offset(m.racks[keep]))
            ys += list(m.strokes[keep])
        if xs:
            ax.plot(xs, ys, linestyle="none", marker=marker, color="black", markersize=6,
                    label=label)


def versus_stroke(datasets: list[Dataset], quantity: str, path: Path, title: str,
                  racks: list[float] | None = None, zero_line: float | None = None,
                  relative: bool = False, marks: list[Mark] = ()) -> Figure:
    """``quantity`` (horizontal) against wheel stroke (vertical), one line per rack stroke.

    ``zero_line``: a half track; draws the paper's "camber angle zero line to the ground",
    body camber = −atan(s/(t/2)).  ``relative``: each curve from its own value at zero
    stroke (bump steer at a rack stroke, apart from the steer angle that rack gives).
    """
    fig, ax = _new(title)
    racks = _racks(datasets) if racks is None else racks
    first_offsets: dict[float, float] = {}
    for i, (label, v) in enumerate(datasets):
        for j, rack in enumerate(racks):
            sel = np.isclose(v["rack_stroke"], rack)
            if not sel.any():
                continue
            order = np.argsort(v["wheel_stroke"][sel])
            s, q = v["wheel_stroke"][sel][order], v[quantity][sel][order]
            name = label if len(racks) == 1 else f"{label}, rack {rack:g} mm"
            if relative:
                at_zero = float(np.interp(0.0, s, q))
                first_offsets.setdefault(rack, at_zero)
                q = q - at_zero
                name += f"\n  (from {round(at_zero, 2) + 0.0:+.2f} at stroke 0)"
            ax.plot(q, s, color=COLOURS[i % len(COLOURS)], linestyle=STYLES[j % len(STYLES)],
                    linewidth=1.4, label=name)
    _marks(ax, list(marks), quantity, racks,
           lambda r: np.array([first_offsets.get(float(x), 0.0) for x in r]) if relative else 0.0)
    if zero_line is not None:
        lo, hi = ax.get_ylim()
        left, right = ax.get_xlim()
        s = np.linspace(lo, hi, 50)
        ax.plot(-np.degrees(np.arctan(s / zero_line)), s, color="black", linewidth=0.9,
                label="camber zero to the ground")
        ax.set_ylim(lo, hi)
        ax.set_xlim(min(left, -1.0), max(right, 1.0))
    ax.axhline(0, color="#888888", linewidth=0.6)
    xlabel = axis_label(quantity)
    if relative:
        xlabel = xlabel.replace(" [", " from stroke 0 [", 1)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("wheel stroke [mm] (bump +)")
    _save(fig, ax, path)
    return fig


STEERING_AXES = {
    "steer_angle": "tyre actual steer angle [deg] (toe-in +: a right turn for the left wheel)",
    "rack_stroke": "rack stroke [mm] (inner tie-rod joint towards +X)",
}


def camber_versus(datasets: list[Dataset], along: str, path: Path, title: str) -> None:
    """Body camber against ``along`` ("steer_angle": the paper's Fig. 16, or "rack_stroke")
    over a steering sweep at fixed lower-arm angle or wheel stroke."""
    fig, ax = _new(title)
    for i, (label, v) in enumerate(datasets):
        order = np.argsort(v[along])
        ax.plot(v[along][order], v["camber"][order], color=COLOURS[i % len(COLOURS)],
                linestyle=STYLES[i % len(STYLES)], linewidth=1.4, label=label)
    ax.set_xlabel(STEERING_AXES[along])
    ax.set_ylabel("camber angle to the body [deg] (top outward +)")
    _save(fig, ax, path)


def standard_figures(datasets: list[Dataset], steering: list[Dataset], folder: Path,
                     half_track: float, marks: list[Mark] = ()) -> list[str]:
    """The figures a chassis engineer looks at first, one :func:`render.job` each; returns the
    file names written."""
    written = []

    def out(name: str) -> Path:
        written.append(name)
        return folder / name

    several_racks = len(_racks(datasets)) > 1
    render.job(versus_stroke, datasets, "toe_change", out("toe_change.png"),
               "Bump steer: toe change versus wheel stroke"
               + ("\n(each rack from its own toe at stroke 0)" if several_racks else ""),
               relative=several_racks, marks=marks)
    render.job(versus_stroke, datasets, "camber", out("camber.png"),
               "Camber versus wheel stroke", zero_line=half_track, marks=marks)
    render.job(camber_versus, steering, "steer_angle", out("camber_vs_steer.png"),
               "Camber versus tyre steer angle (wheel stroke 0)")
    render.job(versus_stroke, datasets, "caster_trail", out("caster_trail.png"),
               "Caster trail versus wheel stroke", marks=marks)
    render.job(versus_stroke, datasets, "roll_centre_height", out("roll_centre_height.png"),
               "Kinematic roll-centre height versus wheel stroke", marks=marks)
    shown = {"toe_change", "camber", "caster_trail", "roll_centre_height"}
    on_strokes = {m.quantity for m in marks if m.quantity in datasets[0][1]
                  and np.isfinite(m.strokes).any()}
    for quantity in sorted(on_strokes - shown):
        name = f"{quantity}.png"
        render.job(versus_stroke, datasets, quantity, out(name),
                   f"{quantity.replace('_', ' ').capitalize()} versus wheel stroke", marks=marks)
    return written


def roll_figure(datasets: list[Dataset], path: Path, title: str) -> Figure:
    """Body roll: both ground cambers (left) and the roll centre's height and lateral position
    (right) against the roll angle; ``values`` as :func:`dwbopt.analysis.axle.roll_axle` gives."""
    fig = render.figure(figsize=(10.6, 4.6), dpi=110)
    # Fixed margins wide enough for both outer labels and the right axis' ticks and label.
    fig.subplots_adjust(left=0.085, right=0.91, bottom=0.26, top=0.88, wspace=0.42)
    fig.suptitle(title)
    camber, centre = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    lateral = centre.twinx()
    for i, (label, v) in enumerate(datasets):
        colour = COLOURS[i % len(COLOURS)]
        camber.plot(v["roll"], v["ground_camber_left"], color=colour, linestyle="-",
                    label=f"{label}, left wheel")
        camber.plot(v["roll"], v["ground_camber_right"], color=colour, linestyle="--",
                    label=f"{label}, right wheel")
        centre.plot(v["roll"], v["roll_centre_height"], color=colour, linestyle="-",
                    label=f"{label}, height")
        lateral.plot(v["roll"], v["roll_centre_x"], color=colour, linestyle=":",
                     label=f"{label}, X (right axis)")
    for ax in (camber, centre):
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.axvline(0, color="#888888", linewidth=0.6)
        ax.set_xlabel("body roll [deg] (left side up +, a left turn)")
    camber.set_ylabel("camber to the ground [deg] (top outward +)")
    centre.set_ylabel("roll centre above the ground [mm]")
    lateral.set_ylabel("roll centre X [mm] (left +)")
    handles = camber.get_legend_handles_labels()
    more = [centre.get_legend_handles_labels(), lateral.get_legend_handles_labels()]
    for ax, (h, lab) in ((camber, handles), (centre, (more[0][0] + more[1][0], more[0][1] + more[1][1]))):
        ax.legend(h, lab, fontsize=7, frameon=False, loc="upper center",
                  bbox_to_anchor=(0.5, -0.16), ncol=2)
    render.save(fig, path, pil_kwargs={"compress_level": 3})
    return fig


def versus(datasets: list[Dataset], along: str, quantity: str, path: Path, title: str,
           xlabel: str, marks: list[Mark] = (), mark_at: str = "racks") -> Figure:
    """``quantity`` against ``along`` (a rack sweep's ``rack_stroke``, a roll sweep's ``roll``),
    one line per dataset; marks at their ``racks`` or ``rolls``."""
    fig, ax = _new(title)
    for i, (label, v) in enumerate(datasets):
        order = np.argsort(v[along])
        ax.plot(v[along][order], v[quantity][order], color=COLOURS[i % len(COLOURS)],
                linestyle=STYLES[i % len(STYLES)], linewidth=1.4, label=label)
    style = {"target": ("x", "target"), "min": ("^", "lower limit"), "max": ("v", "upper limit")}
    for kind, (marker, label) in style.items():
        xs, ys = [], []
        for m in marks:
            at = m.racks if mark_at == "racks" else m.rolls
            if m.quantity == quantity and m.kind == kind and at is not None:
                keep = np.isfinite(at)
                xs += list(at[keep])
                ys += list(m.values[keep])
        if xs:
            ax.plot(xs, ys, linestyle="none", marker=marker, color="black", markersize=6, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(axis_label(quantity))
    _save(fig, ax, path)
    return fig


def objective_per_start(exploration, path: Path) -> Figure:
    """Each start's final objective (log scale where it spans decades), coloured by the optimum
    it reached; starts that reached none at the top, as crosses."""
    fig, ax = _new(f"{exploration.problem.name}: objective reached from each start")
    outcomes = exploration.outcomes
    good = [o for o in outcomes if o.success]
    for k, opt in enumerate(exploration.optima[:len(COLOURS)]):
        xs = [o.index for o in good if exploration.which[o.index] == k]
        ys = [o.objective for o in good if exploration.which[o.index] == k]
        ax.plot(xs, ys, linestyle="none", marker="o", markersize=4, color=COLOURS[k],
                label=f"optimum {k + 1}: {opt.objective:.6g} ({len(opt.members)} starts)")
    rest = [o for o in good if exploration.which[o.index] >= len(COLOURS)]
    if rest:
        ax.plot([o.index for o in rest], [o.objective for o in rest], linestyle="none", marker="o",
                markersize=4, color="#999999", label="other optima")
    failed = [o.index for o in outcomes if not o.success]
    values = [o.objective for o in good if o.objective > 0]
    if values and max(values) / min(values) > 100:
        ax.set_yscale("log")
    if failed:
        top = max(values) if values else 1.0
        ax.plot(failed, [top] * len(failed), linestyle="none", marker="x", color="black",
                label=f"not converged ({len(failed)})")
    ax.set_xlabel("start (0: the problem's own start)")
    ax.set_ylabel("objective at the end of the solve")
    _save(fig, ax, path)
    return fig


def front_figure(front, path: Path) -> Figure:
    """Goal A against goal B: the front's points joined, the dropped ones hollow, and the
    start and shown layouts as markers (log scales where a goal spans decades).  A goal whose
    targets share a unit is drawn as their RMS deviation in that unit; one that mixes units as
    its share of the objective."""
    from ..studies.pareto import goal_unit

    a, b = front.between
    units = {g: goal_unit(front.problem, g) for g in (a, b)}

    def at(item, g: str) -> float:
        first = g == a
        if units[g] is not None:
            return item.rms_a if first else item.rms_b
        return item.goal_a if first else item.goal_b

    fig, ax = _new(f"{front.problem.name}: Pareto front")
    kept = front.kept
    ax.plot([at(p, b) for p in kept], [at(p, a) for p in kept], color=COLOURS[0], marker="o",
            markersize=4, linewidth=1.2, label="front")
    dominated = [p for p in front.points if p.verified and p.dominated]
    if dominated:
        ax.plot([at(p, b) for p in dominated], [at(p, a) for p in dominated], linestyle="none",
                marker="o", markerfacecolor="none", color=COLOURS[0], label="dominated points")
    symbols = ("s", "D", "^", "v", "P", "*")
    shown = [m for m in front.marks if np.isfinite(at(m, a)) and np.isfinite(at(m, b))]
    for i, m in enumerate(shown):
        ax.plot([at(m, b)], [at(m, a)], linestyle="none", marker=symbols[i % len(symbols)],
                markersize=7, color=COLOURS[(i + 1) % len(COLOURS)], label=m.label)
    xs = [at(p, b) for p in kept] + [at(m, b) for m in shown]
    ys = [at(p, a) for p in kept] + [at(m, a) for m in shown]
    for values, setter in ((xs, ax.set_xscale), (ys, ax.set_yscale)):
        positive = [v for v in values if v > 0]
        if positive and max(positive) / min(positive) > 100:
            # A goal met exactly (a target layout's own) sits at 0: linear near it, log beyond.
            if len(positive) == len(values):
                setter("log")
            else:
                setter("symlog", linthresh=min(positive))

    def label(g: str) -> str:
        if units[g] is None:
            return f"{g} (its targets' share of the objective)"
        return f"{g}: RMS deviation from its targets [{units[g]}]"

    ax.set_xlabel(label(b))
    ax.set_ylabel(label(a))
    plain_log_ticks(ax)
    _save(fig, ax, path)
    return fig


def band_figure(study, quantity: str, path: Path) -> Figure:
    """``quantity`` against wheel stroke (vertical, as the paper draws it): the nominal curve,
    the Monte Carlo 0.135–99.865 % band and the linear ±3σ, one panel per rack stroke, each
    scaled to its own curve (side by side on one axis, a steered curve 17° away would leave
    every band a hairline)."""
    k = study.quantities.index(quantity)
    grid = study.grid
    racks = list(grid.racks)
    fig = render.figure(figsize=(max(6.0, 3.6 * len(racks) + 1.4), 5.2), dpi=110)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.22, top=0.86, wspace=0.3)
    fig.suptitle(f"{quantity.replace('_', ' ').capitalize()} with its tolerance band")
    axes = [fig.add_subplot(1, len(racks), j + 1) for j in range(len(racks))]
    for j, (rack, ax) in enumerate(zip(racks, axes, strict=True)):
        idx = np.flatnonzero(np.isclose(grid.point_racks, rack))
        order = idx[np.argsort(grid.point_strokes[idx])]
        s = grid.point_strokes[order]
        colour = COLOURS[j % len(COLOURS)]
        ax.plot(study.nominal[k, order], s, color=colour, linewidth=1.4, label="nominal")
        ax.fill_betweenx(s, study.quantiles[k, order, 0], study.quantiles[k, order, 2], color=colour,
                         alpha=0.2, label="Monte Carlo 0.135–99.865 %")
        for sign in (-1, 1):
            ax.plot(study.nominal[k, order] + sign * 3 * study.rss[k, order], s, color=colour,
                    linestyle="--", linewidth=0.9, label="linear ±3σ" if sign > 0 else None)
        ax.set_title(f"rack {rack:g} mm", fontsize=10)
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.axhline(0, color="#888888", linewidth=0.6)
        ax.set_xlabel(axis_label(quantity))
        if j == 0:
            ax.set_ylabel("wheel stroke [mm] (bump +)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, frameon=False, loc="lower center", ncol=3,
               bbox_to_anchor=(0.5, 0.0))
    render.save(fig, path, pil_kwargs={"compress_level": 3})
    return fig


def heat_map(matrix: np.ndarray, rows: list[str], columns: list[str], path: Path, title: str,
             colour_label: str) -> Figure:
    """A quantities × parameters map, diverging around 0, clipped at the 95th percentile of
    the magnitudes (so that one huge entry does not wash out the rest)."""
    finite = np.where(np.isfinite(matrix), matrix, 0.0)
    scale = float(np.percentile(np.abs(finite), 95)) or 1.0
    fig = render.figure(figsize=(max(8.0, 0.28 * len(columns) + 3), max(4.0, 0.3 * len(rows) + 2)), dpi=110,
                 layout="constrained")  # one figure per run: the layout engine's cost is nothing
    ax = fig.add_subplot(1, 1, 1)
    image = ax.imshow(np.clip(finite, -scale, scale), cmap="RdBu_r", vmin=-scale, vmax=scale,
                      aspect="auto")
    ax.set_xticks(range(len(columns)), columns, rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=8)
    ax.set_title(title)
    fig.colorbar(image, ax=ax, label=colour_label)
    render.save(fig, path)
    return fig
