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

import numpy as np
from matplotlib.figure import Figure

from ..characteristics.catalogue import BY_NAME

COLOURS = ("#1f4e99", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#555555")
STYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1)))
Dataset = tuple[str, dict[str, np.ndarray]]

#: Which way is positive, for the axis labels.
SIGN_HINTS = {
    "toe": "toe-in +", "toe_change": "toe-in +", "steer_angle": "toe-in +",
    "camber": "top outward +", "ground_camber": "top outward +",
    "caster": "top rearward +", "kpi": "top inboard +",
    "caster_trail": "contact behind the kingpin +", "scrub_radius": "contact outboard of the kingpin +",
    "roll_centre_height": "above the ground +", "roll_centre_height_paper": "above the ground +",
    "side_view_swing_arm_angle": "centre behind and above +",
    "lever_ratio": "negative: the spring shortens in bump",
}


@dataclass(frozen=True)
class Mark:
    """A target or a hard limit of a solve, drawn on its quantity's figure."""

    quantity: str
    kind: str                   # "target", "min" or "max"
    strokes: np.ndarray
    racks: np.ndarray
    values: np.ndarray


def axis_label(name: str) -> str:
    q = BY_NAME.get(name)
    unit = "" if q is None or q.unit == "-" else f" [{q.unit}]"
    hint = f" ({SIGN_HINTS[name]})" if name in SIGN_HINTS else ""
    return name.replace("_", " ") + unit + hint


#: The axes' box in figure fractions; the legend stands in the strip to the right of it.  A
#: fixed layout draws each figure once (a layout engine draws it twice: half the time).
AXES_BOX = {"left": 0.075, "right": 0.655, "bottom": 0.115, "top": 0.87}


def _new(title: str) -> tuple[Figure, object]:
    fig = Figure(figsize=(9.0, 4.8), dpi=110)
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
    fig.savefig(path, pil_kwargs={"compress_level": 3})  # zlib's default (6) is slower for little


def _marks(ax, marks: list[Mark], quantity: str, racks: list[float], offset) -> None:
    style = {"target": ("x", "target"), "min": (">", "lower limit"), "max": ("<", "upper limit")}
    for kind, (marker, label) in style.items():
        xs, ys = [], []
        for m in marks:
            if m.quantity != quantity or m.kind != kind:
                continue
            keep = np.isin(np.round(m.racks, 9), np.round(racks, 9))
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
    """The figures a chassis engineer looks at first; returns the file names written."""
    written = []

    def out(name: str) -> Path:
        written.append(name)
        return folder / name

    several_racks = len(_racks(datasets)) > 1
    versus_stroke(datasets, "toe_change", out("toe_change.png"),
                  "Bump steer: toe change versus wheel stroke"
                  + ("\n(each rack from its own toe at stroke 0)" if several_racks else ""),
                  relative=several_racks, marks=marks)
    versus_stroke(datasets, "camber", out("camber.png"),
                  "Camber versus wheel stroke", zero_line=half_track, marks=marks)
    camber_versus(steering, "steer_angle", out("camber_vs_steer.png"),
                  "Camber versus tyre steer angle (wheel stroke 0)")
    versus_stroke(datasets, "caster_trail", out("caster_trail.png"),
                  "Caster trail versus wheel stroke", marks=marks)
    versus_stroke(datasets, "roll_centre_height", out("roll_centre_height.png"),
                  "Kinematic roll-centre height versus wheel stroke", marks=marks)
    shown = {"toe_change", "camber", "caster_trail", "roll_centre_height"}
    for quantity in sorted({m.quantity for m in marks} - shown):
        name = f"{quantity}.png"
        versus_stroke(datasets, quantity, out(name),
                      f"{quantity.replace('_', ' ').capitalize()} versus wheel stroke", marks=marks)
    return written


def heat_map(matrix: np.ndarray, rows: list[str], columns: list[str], path: Path, title: str,
             colour_label: str) -> Figure:
    """A quantities × parameters map, diverging around 0, clipped at the 95th percentile of
    the magnitudes (so that one huge entry does not wash out the rest)."""
    finite = np.where(np.isfinite(matrix), matrix, 0.0)
    scale = float(np.percentile(np.abs(finite), 95)) or 1.0
    fig = Figure(figsize=(max(8.0, 0.28 * len(columns) + 3), max(4.0, 0.3 * len(rows) + 2)), dpi=110,
                 layout="constrained")  # one figure per run: the layout engine's cost is nothing
    ax = fig.add_subplot(1, 1, 1)
    image = ax.imshow(np.clip(finite, -scale, scale), cmap="RdBu_r", vmin=-scale, vmax=scale,
                      aspect="auto")
    ax.set_xticks(range(len(columns)), columns, rotation=90, fontsize=7)
    ax.set_yticks(range(len(rows)), rows, fontsize=8)
    ax.set_title(title)
    fig.colorbar(image, ax=ax, label=colour_label)
    fig.savefig(path)
    return fig
