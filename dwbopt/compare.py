"""``dwbopt compare``: layouts side by side, in the paper's figures and one table.

The table has one column per layout and the differences from the first; the figures are
the paper's Fig. 14 (toe change versus wheel stroke), Fig. 15 (body camber versus wheel
stroke at rack 0, 25, 50 mm with the "camber zero to the ground" line) and Fig. 16 (camber
versus the tyre's actual steer angle), plus camber versus rack stroke, caster trail and
roll-centre height versus stroke.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import analysis as an
from . import plots
from .layout import Layout, read_layout
from .output import result_folder

STROKES = np.arange(-60.0, 60.5, 1.0)
RACKS = (0.0, 25.0, 50.0)


@dataclass
class Compared:
    label: str
    layout: Layout
    sweep: an.Analysis          # strokes × racks
    steering: an.Analysis       # rack swept at θ_L = 0
    static: dict[str, float]


def study_layout(layout: Layout, label: str | None = None) -> Compared:
    s, r = an.grid(STROKES, np.asarray(RACKS))
    sweep = an.analyze_states(layout, r, strokes=s)
    an.require_assembled(sweep)
    steering = an.steering_sweep(layout, [max(RACKS)], arm_mode=True)
    an.require_assembled(steering)
    return Compared(label or layout.name, layout, sweep, steering, an.design_values(layout))


def _at_rack(c: Compared, rack: float) -> dict[str, np.ndarray]:
    sel = np.isclose(c.sweep.rack, rack)
    return {k: v[sel] for k, v in c.sweep.values.items()}


def metrics(c: Compared, reference: Compared) -> dict[str, float]:
    """The figures of the offset-caster study, for one layout against a reference layout."""
    here, ref = _at_rack(c, 0.0), _at_rack(reference, 0.0)
    steer = {float(r): float(v) for r, v in zip(c.steering.rack, c.steering["steer_angle"], strict=True)}
    at50 = _at_rack(c, 50.0)
    return {
        "max_toe_change": float(np.max(np.abs(here["toe_change"]))),
        "camber_rms_deviation": float(np.sqrt(np.mean((here["camber"] - ref["camber"]) ** 2))),
        "roll_centre_shift": abs(c.static["roll_centre_height"] - reference.static["roll_centre_height"]),
        "swing_arm_angle_change": abs(c.static["side_view_swing_arm_angle"]
                                      - reference.static["side_view_swing_arm_angle"]),
        "camber_at_minus_60": float(here["camber"][0]),
        "camber_at_plus_60": float(here["camber"][-1]),
        "ground_camber_60_rack_50": float(at50["ground_camber"][-1]),
        "steer_25": steer[25.0],
        "steer_50": steer[50.0],
    }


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


def md(text: str) -> str:
    """Text for a markdown table cell (a bare '|' would end the cell)."""
    return text.replace("|", "\\|")


def comparison_markdown(items: list[Compared], title: str = "Layout comparison") -> str:
    ref = items[0]
    ms = [metrics(c, ref) for c in items]
    head = "| | " + " | ".join(c.label for c in items) + " | " + " | ".join(
        f"Δ {c.label}" for c in items[1:]) + " |"
    sep = "|---|" + "---:|" * (2 * len(items) - 1)
    lines = [f"# {title}", "", f"Differences (Δ) are from the first layout, {ref.label}. "
             "Static values at the design position; sweeps over wheel stroke −60…+60 mm in 1 mm "
             "steps.", "", head, sep]
    for key, label, kind in ROWS:
        vals = [c.static[key] if kind == "static" else m[key] for c, m in zip(items, ms, strict=True)]
        digits = 5 if key in ("camber_gain",) else 3 if abs(vals[0]) < 1000 else 1
        cells = [f"{v:.{digits}f}" for v in vals] + [f"{v - vals[0]:+.{digits}f}" for v in vals[1:]]
        lines.append(f"| {md(label)} | " + " | ".join(cells) + " |")
    lines.append("")
    lines += ["Files: " + ", ".join(f"{c.label} = `{c.layout.path or c.layout.name}`" for c in items),
              ""]
    return "\n".join(lines)


def comparison_figures(items: list[Compared], folder: Path) -> list[str]:
    """The paper's Fig. 14-16 and companions, with the same axes for every layout."""
    datasets = [(c.label, c.sweep.values) for c in items]
    steering = [(c.label, c.steering.values) for c in items]
    rack0 = [(c.label, _at_rack(c, 0.0)) for c in items]
    half_track = items[0].static["half_track"]
    plots.versus_stroke(rack0, "toe_change", folder / "fig14_toe_change.png",
                        "Fig. 14: toe change versus wheel stroke (rack 0)", racks=[0.0])
    plots.versus_stroke(datasets, "camber", folder / "fig15_camber.png",
                        "Fig. 15: camber versus wheel stroke at rack 0, 25, 50 mm",
                        racks=list(RACKS), zero_line=half_track)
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


def write_comparison(items: list[Compared], folder: Path, title: str = "Layout comparison") -> None:
    (folder / "comparison.md").write_text(comparison_markdown(items, title), encoding="utf-8")
    comparison_figures(items, folder)


def load(paths: list[Path]) -> list[Compared]:
    items = []
    for path in paths:
        layout = read_layout(path)
        items.append(study_layout(layout))
    labels = [c.label for c in items]
    for i, c in enumerate(items):  # two files with one name still get told apart
        if labels.count(c.label) > 1:
            c.label = f"{c.label} ({Path(paths[i]).stem})"
    return items


def run_compare(paths: list[Path], out: str | None) -> int:
    items = load(paths)
    folder = Path(out) if out else Path("results") / "comparison"
    with result_folder(folder) as tmp:
        write_comparison(items, tmp)
    print(comparison_markdown(items))
    print(f"wrote {folder}/")
    return 0
