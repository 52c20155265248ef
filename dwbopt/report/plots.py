"""Figures in the style of the paper's Fig. 14-16: wheel stroke on the vertical axis.

Each figure takes a list of datasets ``(label, values)``, ``values`` being an analysis'
arrays; one colour per dataset, one line style per rack stroke, the same axes for all.
Figures are built on ``matplotlib.figure.Figure`` (no pyplot state, no display needed).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..characteristics.catalogue import BY_NAME

COLOURS = ("#1f4e99", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#555555")
STYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1)))
Dataset = tuple[str, dict[str, np.ndarray]]


def _axis_label(name: str) -> str:
    q = BY_NAME.get(name)
    unit = "" if q is None or q.unit == "-" else f" [{q.unit}]"
    return name.replace("_", " ") + unit


def _new(title: str) -> tuple[Figure, object]:
    fig = Figure(figsize=(6.4, 4.8), dpi=110)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_title(title)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    return fig, ax


def _racks(datasets: list[Dataset]) -> list[float]:
    racks: set[float] = set()
    for _, v in datasets:
        racks.update(np.round(v["rack_stroke"], 9).tolist())
    return sorted(racks)


def _save(fig: Figure, ax, path: Path, legend: bool = True) -> None:
    if legend:
        ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(path)


def versus_stroke(datasets: list[Dataset], quantity: str, path: Path, title: str,
                  racks: list[float] | None = None, zero_line: float | None = None) -> None:
    """``quantity`` (horizontal) against wheel stroke (vertical), one line per rack stroke.

    ``zero_line``: a half track; draws the paper's "camber angle zero line to the ground",
    body camber = −atan(s/(t/2)).
    """
    fig, ax = _new(title)
    racks = _racks(datasets) if racks is None else racks
    for i, (label, v) in enumerate(datasets):
        for j, rack in enumerate(racks):
            sel = np.isclose(v["rack_stroke"], rack)
            if not sel.any():
                continue
            order = np.argsort(v["wheel_stroke"][sel])
            name = label if len(racks) == 1 else f"{label}, rack {rack:g} mm"
            ax.plot(v[quantity][sel][order], v["wheel_stroke"][sel][order],
                    color=COLOURS[i % len(COLOURS)], linestyle=STYLES[j % len(STYLES)],
                    linewidth=1.4, label=name)
    if zero_line is not None:
        lo, hi = ax.get_ylim()
        left, right = ax.get_xlim()
        s = np.linspace(lo, hi, 50)
        ax.plot(-np.degrees(np.arctan(s / zero_line)), s, color="black", linewidth=0.9,
                label="camber zero to the ground")
        ax.set_ylim(lo, hi)
        ax.set_xlim(min(left, -1.0), max(right, 1.0))
    ax.axhline(0, color="#888888", linewidth=0.6)
    ax.set_xlabel(_axis_label(quantity))
    ax.set_ylabel("wheel stroke [mm] (bump +)")
    _save(fig, ax, path)


STEERING_AXES = {
    "steer_angle": "tyre actual steer angle [deg] (+ = outer wheel of a right turn)",
    "rack_stroke": "rack stroke [mm]",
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
    ax.set_ylabel("camber angle to the body [deg]")
    _save(fig, ax, path)


def standard_figures(datasets: list[Dataset], steering: list[Dataset], folder: Path,
                     half_track: float) -> list[str]:
    """The figures a chassis engineer looks at first; returns the file names written."""
    written = []

    def out(name: str) -> Path:
        written.append(name)
        return folder / name

    versus_stroke(datasets, "toe_change", out("toe_change.png"),
                  "Toe change versus wheel stroke (bump steer)")
    versus_stroke(datasets, "camber", out("camber.png"),
                  "Camber versus wheel stroke", zero_line=half_track)
    camber_versus(steering, "steer_angle", out("camber_vs_steer.png"),
                  "Camber versus tyre steer angle (wheel stroke 0)")
    versus_stroke(datasets, "caster_trail", out("caster_trail.png"),
                  "Caster trail versus wheel stroke")
    versus_stroke(datasets, "roll_centre_height", out("roll_centre_height.png"),
                  "Kinematic roll-centre height versus wheel stroke")
    return written
