"""CSV tables of analysed states, with the column names that problem files refer to."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..characteristics.catalogue import QUANTITIES, STATE_POINTS


def columns() -> list[tuple[str, str]]:
    """(CSV column, key in the analysis values) in file order."""
    cols = [("wheel_stroke_mm", "wheel_stroke"), ("lower_arm_angle_deg", "lower_arm_angle"),
            ("rack_stroke_mm", "rack_stroke")]
    cols += [(q.column, q.name) for q in QUANTITIES]
    cols += [("upper_closure_mm", "upper_closure"), ("tie_rod_closure_mm", "tie_rod_closure")]
    cols += [(f"{pt}_{a}_mm", f"{pt}_{a}") for pt in STATE_POINTS for a in "xyz"]
    return cols


def write_csv(path: Path, values: dict[str, np.ndarray]) -> None:
    """One row per state of an analysis' ``values``, the columns of :func:`columns`."""
    cols = columns()
    n = len(values["rack_stroke"])
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([c for c, _ in cols])
        for i in range(n):
            writer.writerow([_fmt(values[key][i]) for _, key in cols])


def _fmt(v: float) -> str:
    v = float(v)
    if v == 0:
        return "0"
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
    return {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(header)}
