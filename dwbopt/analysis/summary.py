"""Everything ``dwbopt analyze`` reports of one layout: the corner over the grid, the design
position, the steering sweep and the upright, and with vehicle data or rolls, the axle."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.axle import axle_of
from ..model.layout import Layout
from ..model.vehicle import Vehicle
from ..problem.grid import Grid
from .analyze import (
    Analysis,
    analyze,
    design_values,
    design_warnings,
    steer_at_zero_arm_angle,
    steering_sweep,
    upright_table,
)
from .axle import AxleRoll, AxleSteering, roll_axle, steer_axle
from .clearance import PackagingOver, packaging_over
from .compliance import ComplianceOver, checked_carriers, compliance_at


@dataclass
class LayoutAnalysis:
    """What ``dwbopt analyze`` reports of one layout."""

    layout: Layout
    grid: Grid
    analysis: Analysis                  # every grid point
    design: dict[str, float]            # at the design position
    steer_at_zero_arm: dict[float, float]
    steering: Analysis                  # the steering sweep
    upright: dict[str, float]
    axle: AxleSteering | None = None    # over the sweep's racks, with a vehicle block
    roll: AxleRoll | None = None        # when rolls are asked for
    warnings: list[str] = field(default_factory=list)   # parts near singular at design
    packaging: PackagingOver | None = None   # with envelopes: over the grid and the rolls
    compliance: ComplianceOver | None = None  # with a compliance block: over the grid


def analyze_layout(layout: Layout, grid: Grid, rolls: np.ndarray | None = None,
                   cases: tuple = ()) -> LayoutAnalysis:
    """Everything ``dwbopt analyze`` reports: the grid, the design position, the steer angles
    at θ_L = 0, the steering sweep and the upright; with a ``vehicle:`` block the axle over
    the sweep, with ``rolls`` (deg) the axle in body roll, with envelopes the packaging and
    with a ``compliance:`` block the wheel's compliance (under the load ``cases`` too)."""
    racks = grid.racks.tolist()
    sweep = steering_sweep(layout, racks, grid.by == "lower_arm_angle")
    axle = axle_of(layout)
    has_vehicle = layout.vehicle != Vehicle()
    design = design_values(layout)
    corner = analyze(layout, grid)
    compliance = (compliance_at(layout, corner, checked_carriers(layout), tuple(cases))
                  if layout.compliance is not None else None)
    return LayoutAnalysis(layout, grid, corner, design,
                          steer_at_zero_arm_angle(layout, racks), sweep, upright_table(layout),
                          steer_axle(axle, sweep.rack) if has_vehicle else None,
                          roll_axle(axle, rolls) if rolls is not None else None,
                          design_warnings(layout, design), packaging_over(layout, grid, rolls),
                          compliance)
