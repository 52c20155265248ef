"""``dwbopt analyze``: characteristics of a fixed layout over wheel and rack stroke."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from . import analysis as an
from . import plots, tables
from .characteristics import BY_NAME
from .layout import Layout, read_layout
from .output import result_folder

STATIC_ROWS = ("caster", "kpi", "caster_trail", "scrub_radius", "roll_centre_height",
               "roll_centre_height_paper", "camber_gain", "bump_steer", "track",
               "side_view_ic_y", "side_view_ic_z", "side_view_swing_arm_angle", "spring_length",
               "lever_ratio")


def steer_at_zero_arm_angle(layout: Layout, racks: list[float]) -> dict[float, float]:
    a = an.analyze_states(layout, np.asarray(racks, float), arm_angles_deg=np.zeros(len(racks)))
    return {float(r): round(float(s), 9) + 0.0 for r, s in zip(a.rack, a["steer_angle"], strict=True)}


def summary_markdown(layout: Layout, static: dict[str, float], steer: dict[float, float],
                     upright: dict[str, float], failures: list[an.Failure]) -> str:
    lines = [f"# {layout.name}: kinematic summary", ""]
    lines += ["Design position (wheel stroke 0, rack 0).", "", "| characteristic | value | unit |",
              "|---|---:|---|"]
    for key in STATIC_ROWS:
        q = BY_NAME[key]
        lines.append(f"| {key} | {static[key]:.4f} | {q.unit} |")
    lines += ["", "Tyre actual steer angle at lower-arm angle θ_L = 0 (the paper's condition):", "",
              "| rack stroke [mm] | steer angle [deg] |", "|---:|---:|"]
    lines += [f"| {r:g} | {s:.3f} |" for r, s in steer.items()]
    lines += ["", "Upright in the spindle frame (ch. 3.4.3: origin W', x along the spindle, "
              "z towards B_U in the W'-W-B_U plane):", "", "| point | x [mm] | y [mm] | z [mm] |",
              "|---|---:|---:|---:|"]
    for pt in ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_centre"):
        lines.append(f"| {pt} | {upright[pt + '_x']:.3f} | {upright[pt + '_y']:.3f} | "
                     f"{upright[pt + '_z']:.3f} |")
    lines += ["", f"l_S = |W'B_U| = {upright['l_S']:.3f} mm, φ = {upright['phi_deg']:.3f} deg, "
              f"ψ = φ − 90° = {upright['psi_deg']:.3f} deg, kingpin length L = "
              f"{upright['kingpin_length']:.3f} mm, tie-rod length l_T = "
              f"{upright['tie_rod_length']:.3f} mm.", ""]
    if failures:
        lines += ["## States that cannot be assembled", ""]
        lines += [f"- {f.describe()}" for f in failures]
        lines.append("")
    return "\n".join(lines)


def write_upright_csv(path: Path, upright: dict[str, float]) -> None:
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("quantity,value\n")
        for k, v in upright.items():
            fh.write(f"{k},{v:.10g}\n")


def print_static(layout: Layout, static: dict[str, float], steer: dict[float, float]) -> None:
    print(f"{layout.name}: design position")
    for key in STATIC_ROWS:
        q = BY_NAME[key]
        unit = "" if q.unit == "-" else q.unit
        print(f"  {key:<28s} {static[key]:>12.4f} {unit}")
    for r, s in steer.items():
        print(f"  steer angle at θ_L=0, rack {r:g} mm {s:>8.3f} deg")


def run_analyze(path: Path, strokes: list[float] | None, arm_angles: list[float] | None,
                racks: list[float], out: str | None) -> int:
    layout = read_layout(path)
    folder = Path(out) if out else Path("results") / layout.name
    if strokes is not None:
        s, r = an.grid(np.asarray(strokes), np.asarray(racks))
        result = an.analyze_states(layout, r, strokes=s)
    else:
        s, r = an.grid(np.asarray(arm_angles), np.asarray(racks))
        result = an.analyze_states(layout, r, arm_angles_deg=s)
    static = an.design_values(layout)
    steer = steer_at_zero_arm_angle(layout, racks)
    sweep = an.steering_sweep(layout, racks, strokes is None)
    upright = an.upright_table(layout)
    with result_folder(folder) as tmp:
        tables.write_csv(tmp / "characteristics.csv", result.values)
        tables.write_csv(tmp / "steering.csv", sweep.values)
        write_upright_csv(tmp / "upright.csv", upright)
        (tmp / "summary.md").write_text(
            summary_markdown(layout, static, steer, upright, result.failures), encoding="utf-8")
        plots.standard_figures([(layout.name, result.values)], [(layout.name, sweep.values)],
                               tmp, static["half_track"])
    print_static(layout, static, steer)
    print(f"wrote {folder}/ ({result.n} states)")
    if result.failures:
        for f in result.failures[:10]:
            print(f"dwbopt: error: {path}: cannot assemble at {f.describe()}", file=sys.stderr)
        more = len(result.failures) - 10
        if more > 0:
            print(f"dwbopt: ... and {more} more states (see summary.md)", file=sys.stderr)
        return 1
    return 0
