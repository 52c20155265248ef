"""CSV tables of analysed states, with the column names that problem files refer to."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..characteristics.catalogue import AXLE_QUANTITIES, QUANTITIES, STATE_POINTS


def columns(closures: tuple[str, ...] = ("upper_closure", "tie_rod_closure")
            ) -> list[tuple[str, str]]:
    """(CSV column, key in the analysis values) in file order; ``closures``: the mechanism's
    closure columns (the double wishbone's by default)."""
    cols = [("wheel_stroke_mm", "wheel_stroke"), ("lower_arm_angle_deg", "lower_arm_angle"),
            ("rack_stroke_mm", "rack_stroke")]
    cols += [(q.column, q.name) for q in QUANTITIES]
    cols += [(f"{name}_mm", name) for name in closures]
    cols += [(f"{pt}_{a}_mm", f"{pt}_{a}") for pt in STATE_POINTS for a in "xyz"]
    return cols


def write_csv(path: Path, values: dict[str, np.ndarray]) -> None:
    """One row per state of an analysis' ``values``, the columns of :func:`columns` with the
    closure residuals its mechanism reports (``*_closure``, in its order)."""
    closures = tuple(k for k in values if k.endswith("_closure"))
    write_table(path, values, columns(closures))   # absent quantities: no column


def axle_columns() -> list[tuple[str, str]]:
    """(CSV column, key) of ``axle.csv``: the rack stroke, then the axle quantities."""
    return [("rack_stroke_mm", "rack_stroke")] + [(q.column, q.name) for q in AXLE_QUANTITIES]


#: ``roll.csv``: (column, key of :data:`dwbopt.analysis.axle.ROLL_COLUMNS`).
ROLL_CSV = (("roll_deg", "roll"), ("stroke_left_mm", "stroke_left"),
            ("stroke_right_mm", "stroke_right"), ("ground_camber_left_deg", "ground_camber_left"),
            ("ground_camber_right_deg", "ground_camber_right"),
            ("steer_angle_left_deg", "steer_angle_left"),
            ("steer_angle_right_deg", "steer_angle_right"), ("roll_centre_x_mm", "roll_centre_x"),
            ("roll_centre_height_mm", "roll_centre_height"),
            ("roll_camber_deg_per_deg", "roll_camber"), ("roll_steer_deg_per_deg", "roll_steer"),
            ("arb_twist_deg", "arb_twist"), ("arb_twist_per_roll_deg_per_deg", "arb_twist_per_roll"))


def write_table(path: Path, values: dict[str, np.ndarray], cols) -> None:
    """One row per entry of ``values``' arrays, the given (column, key) pairs that it holds."""
    cols = [(c, key) for c, key in cols if key in values]
    n = len(values[cols[0][1]])
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([c for c, _ in cols])
        floors = {key: _round_off(values[key]) for _, key in cols}
        for i in range(n):
            writer.writerow([_fmt(values[key][i], floors[key]) for _, key in cols])


#: Values within this share of a column's size (at least 1) are round-off of zero: a wheel
#: stroke of 2.8e-14 mm at θ_L = 0 is a stroke of 0.
ROUND_OFF = 1e-12


def _round_off(column: np.ndarray) -> float:
    finite = np.abs(np.asarray(column, dtype=float))
    finite = finite[np.isfinite(finite)]
    return ROUND_OFF * max(1.0, float(finite.max(initial=0.0)))


def _fmt(v: float, floor: float = 0.0) -> str:
    v = float(v)
    if v == 0 or abs(v) < floor:
        return "0"
    if np.isnan(v):       # undefined at this state (e.g. Ackermann when driving straight)
        return ""
    return f"{v:.10g}"


def write_key_values(path: Path, values: dict[str, float]) -> None:
    """A two-column table ``quantity,value``."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("quantity,value\n")
        for k, v in values.items():
            fh.write(f"{k},{v:.10g}\n")


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    return {h: np.array([float(r[i]) if r[i] else np.nan for r in body])
            for i, h in enumerate(header)}
