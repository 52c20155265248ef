"""Layouts side by side: each analysed over the same states, and the figures of the
offset-caster study computed for each against the first."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.layout import Layout
from ..problem.grid import Grid
from .analyze import Analysis, analyze, design_values, require_assembled, steering_sweep

#: The states of every comparison: wheel stroke −60…+60 mm in 1 mm steps at the paper's racks.
COMPARISON_GRID = Grid(np.arange(-60.0, 60.5, 1.0), (0.0, 25.0, 50.0))


@dataclass
class Compared:
    label: str
    layout: Layout
    sweep: Analysis          # strokes × racks of COMPARISON_GRID
    steering: Analysis       # rack swept at θ_L = 0
    static: dict[str, float]


@dataclass
class Comparison:
    """Layouts side by side; ``metrics[i]`` are :func:`metrics` of layout i against the first."""

    items: list[Compared]
    metrics: list[dict[str, float]]

    @property
    def reference(self) -> Compared:
        return self.items[0]


def compared(layout: Layout, label: str | None = None, grid: Grid = COMPARISON_GRID) -> Compared:
    """One layout analysed for a comparison; raises GeometryError where it cannot assemble."""
    sweep = analyze(layout, grid)
    require_assembled(sweep)
    steering = steering_sweep(layout, [float(max(grid.racks))], arm_mode=True)
    require_assembled(steering)
    return Compared(label or layout.name, layout, sweep, steering, design_values(layout))


def metrics(c: Compared, reference: Compared) -> dict[str, float]:
    """The figures of the offset-caster study, for one layout against a reference layout."""
    here, ref = c.sweep.at_rack(0.0), reference.sweep.at_rack(0.0)
    steer = {float(r): float(v) for r, v in zip(c.steering.rack, c.steering["steer_angle"], strict=True)}
    at50 = c.sweep.at_rack(50.0)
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


def compare(layouts: list[Layout], labels: list[str] | None = None) -> Comparison:
    """Analyse every layout over the comparison states; the first is the reference."""
    labels = labels or [layout.name for layout in layouts]
    items = [compared(layout, label) for layout, label in zip(layouts, labels, strict=True)]
    return Comparison(items, [metrics(c, items[0]) for c in items])
