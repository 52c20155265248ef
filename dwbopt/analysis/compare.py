"""Layouts side by side: each analysed over the same states, the first the reference."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..characteristics.catalogue import BY_NAME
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
    """Layouts side by side, analysed over the same states; the first is the reference."""

    items: list[Compared]
    grid: Grid = field(default_factory=lambda: COMPARISON_GRID)   # the states analysed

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


def compare(layouts: list[Layout], labels: list[str] | None = None,
            grid: Grid = COMPARISON_GRID) -> Comparison:
    """Analyse every layout over ``grid`` (default the paper's: −60…60 mm at racks 0, 25,
    50 mm); the first is the reference.  The table's rows come from the grid's own states
    (:func:`state_rows`)."""
    labels = labels or [layout.name for layout in layouts]
    items = [compared(layout, label, grid) for layout, label in zip(layouts, labels, strict=True)]
    return Comparison(items, grid)


def state_rows(comparison: Comparison) -> list[tuple[str, list[float]]]:
    """The figures of a comparison at its own states: (label, a value per layout).

    The steer angle at each rack stroke (θ_L = 0), the largest toe change and the camber at the
    ends of the stroke range at rack 0 (or the first rack), the camber's RMS deviation from the
    first layout there, and the ground camber at the largest stroke and rack."""
    grid, items = comparison.grid, comparison.items
    r0 = 0.0 if 0.0 in grid.racks else float(grid.racks[0])
    lo, hi = float(grid.strokes.min()), float(grid.strokes.max())
    rmax = float(grid.racks.max())
    rows: list[tuple[str, list[float]]] = []
    for r in (float(x) for x in sorted(grid.racks) if x != 0):
        rows.append((f"steer angle at rack {r:g} mm, θ_L = 0 [deg]",
                     [float(np.interp(r, c.steering.rack, c.steering["steer_angle"])) for c in items]))
    at = [c.sweep.at_rack(r0) for c in items]
    order = [np.argsort(a["wheel_stroke"]) for a in at]
    rows.append((f"max |toe change|, {lo:g}…{hi:+g} mm, rack {r0:g} [deg]",
                 [float(np.max(np.abs(a["toe_change"]))) for a in at]))
    rows.append((f"camber at {lo:g} mm, rack {r0:g} [deg]",
                 [float(a["camber"][o][0]) for a, o in zip(at, order, strict=True)]))
    rows.append((f"camber at {hi:+g} mm, rack {r0:g} [deg]",
                 [float(a["camber"][o][-1]) for a, o in zip(at, order, strict=True)]))
    if len(items) > 1:
        ref = at[0]["camber"][order[0]]
        rows.append((f"camber RMS deviation from the first, rack {r0:g} [deg]",
                     [float(np.sqrt(np.mean((a["camber"][o] - ref) ** 2)))
                      for a, o in zip(at, order, strict=True)]))
    top = [c.sweep.at_rack(rmax) for c in items]
    rows.append((f"ground camber at {hi:+g} mm, rack {rmax:g} mm [deg]",
                 [float(a["ground_camber"][np.argmax(a["wheel_stroke"])]) for a in top]))
    return rows


def moved_points(comparison: Comparison) -> list[tuple[str, list[float]]]:
    """Every hardpoint that differs from the first layout's, and by how far (mm) in each."""
    first = comparison.reference.layout.hardpoints
    out = []
    for name, xyz in first.items():
        dist = [float(np.linalg.norm(np.asarray(c.layout.hardpoints[name]) - xyz))
                if name in c.layout.hardpoints else float("nan") for c in comparison.items]
        if any(d > 1e-9 for d in dist[1:]):
            out.append((name, dist))
    return out


@dataclass(frozen=True)
class Change:
    """How far a quantity moved between two analyses of one grid: its largest change."""

    quantity: str
    point: int          # the grid point where it moved most
    before: float
    after: float

    @property
    def change(self) -> float:
        return self.after - self.before

    @property
    def typicals(self) -> float:
        """The change in units of the quantity's typical deviation (the catalogue's)."""
        return abs(self.change) / BY_NAME[self.quantity].typical


def changes(before: dict[str, np.ndarray], after: dict[str, np.ndarray]) -> list[Change]:
    """Every catalogue quantity that moved by more than its typical deviation somewhere on the
    grid, from ``before`` to ``after`` (the same grid's values), most moved first (in
    typicals).  A quantity finite at a point in only one of them has moved without measure
    there, and is left to the tables."""
    out = []
    for name in BY_NAME:
        if name not in before or name not in after:
            continue
        a, b = np.asarray(before[name], float), np.asarray(after[name], float)
        both = np.isfinite(a) & np.isfinite(b)
        if not both.any():
            continue
        moved = np.where(both, np.abs(b - a), -1.0)
        j = int(np.argmax(moved))
        if moved[j] > BY_NAME[name].typical:
            out.append(Change(name, j, float(a[j]), float(b[j])))
    return sorted(out, key=lambda c: -c.typicals)
