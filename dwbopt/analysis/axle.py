"""Analysis of the axle: both corners on one rack, steered and rolled.

* :func:`steer_axle`: both wheels at zero wheel stroke over a rack sweep, with the axle
  quantities of :mod:`dwbopt.characteristics.axle` (Ackermann, turning radius, steering-wheel
  angle and ratio).
* :func:`roll_axle`: body roll φ (deg, positive when the left side rises, as in a left turn)
  with both contact points on the ground line through the design ground point on the centre
  plane, tilted by φ: Z = Z_g − X·tan φ in the body frame.  Each wheel's stroke follows from its
  contact point lying on that line (:func:`dwbopt.analysis.analyze.analyze_rolls`).
* :func:`analyze_with_axle`, :func:`analyze_at`: a corner's analysis with the axle quantities.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..characteristics.axle import AXLE_INPUTS, AXLE_PARAMETERS, axle_exprs
from ..characteristics.catalogue import (
    AXLE_QUANTITY_NAMES,
    BY_NAME,
    EVERY_STATE_AXLE_QUANTITIES,
    ROLL_AXLE_QUANTITIES,
    available_axle,
    unavailable,
)
from ..model.axle import Axle, axle_of
from ..model.layout import Layout
from ..problem.grid import Grid
from .analyze import Analysis, Failure, analyze, analyze_points, analyze_rolls


@lru_cache(maxsize=1)
def axle_function() -> ca.Function:
    """(inputs of :data:`AXLE_INPUTS`, the :data:`AXLE_PARAMETERS`) → the axle quantities in
    catalogue order."""
    left = {name: ca.SX.sym(f"{name}_left") for name in AXLE_INPUTS}
    right = {name: ca.SX.sym(f"{name}_right") for name in AXLE_INPUTS}
    rack = ca.SX.sym("rack")
    params = {name: ca.SX.sym(name) for name in AXLE_PARAMETERS}
    exprs = axle_exprs(left, right, rack, params)
    inputs = ca.vertcat(*left.values(), *right.values(), rack)
    return ca.Function("axle", [inputs, ca.vertcat(*params.values())],
                       [ca.vertcat(*[exprs[n] for n in AXLE_QUANTITY_NAMES])])


def bar_axes(axle: Axle) -> float:
    """The dot product of the two corners' anti-roll bar axes (−1 without a bar)."""
    if not (axle.left.has("anti_roll_bar") and axle.right.has("anti_roll_bar")):
        return -1.0
    def axis(layout: Layout) -> np.ndarray:
        d = layout.hardpoints["arb_axis_b"] - layout.hardpoints["arb_axis_a"]
        return d / np.linalg.norm(d)
    return float(axis(axle.left) @ axis(axle.right))


def axle_parameters(axle: Axle) -> np.ndarray:
    """The values of :data:`AXLE_PARAMETERS` for ``axle`` (NaN for missing vehicle data)."""
    v, nan = axle.vehicle, float("nan")
    return np.array([design_track(axle), v.wheelbase or nan, v.rack_travel_per_revolution or nan,
                     *axle.left.conventions.axle_settings(), bar_axes(axle)])


def design_track(axle: Axle) -> float:
    """T: the design track at the contact points, left plus right half track."""
    return float(sum(analyze(c, Grid([0.0], [0.0]))["half_track"][0] for c in (axle.left, axle.right)))


def axle_values(axle: Axle, left: dict[str, np.ndarray], right: dict[str, np.ndarray],
                rack: np.ndarray) -> dict[str, np.ndarray]:
    """The axle quantities from both wheels' values at the same states."""
    zero = np.zeros(len(rack))
    inputs = np.vstack([side.get(name, zero) for side in (left, right) for name in AXLE_INPUTS]
                       + [rack])
    n = inputs.shape[1]
    if n == 0:
        return {name: np.zeros(0) for name in available_axle(axle.left)}
    raw = np.asarray(axle_function().map(n)(inputs, axle_parameters(axle)))
    keep = available_axle(axle.left)
    return {name: raw[i] for i, name in enumerate(AXLE_QUANTITY_NAMES) if name in keep}


@dataclass
class AxleSteering:
    """Both wheels over a rack sweep at zero wheel stroke."""

    axle: Axle
    rack: np.ndarray
    left: Analysis
    right: Analysis
    values: dict[str, np.ndarray]     # rack_stroke, the axle quantities
    failures: list[Failure] = field(default_factory=list)


def steer_axle(axle: Axle, racks: np.ndarray) -> AxleSteering:
    """Both wheels at zero wheel stroke at each rack stroke where both assemble."""
    racks = np.unique(np.asarray(racks, dtype=float))
    left, right = (analyze(c, Grid.steering(racks)) for c in (axle.left, axle.right))
    both = np.intersect1d(left.rack, right.rack)
    li, ri = np.searchsorted(left.rack, both), np.searchsorted(right.rack, both)
    lv = {k: v[li] for k, v in left.values.items()}
    rv = {k: v[ri] for k, v in right.values.items()}
    values = {"rack_stroke": both} | {k: v for k, v in axle_values(axle, lv, rv, both).items()
                                      if k not in ROLL_AXLE_QUANTITIES}   # none of steering
    return AxleSteering(axle, both, left, right, values, left.failures + right.failures)


def _ground_z(layout: Layout) -> float:
    return float(analyze(layout, Grid([0.0], [0.0]))["contact_point_z"][0])


def _axle_and_other(layout: Layout) -> tuple[Axle, Layout]:
    """The axle of ``layout`` and its opposite corner."""
    axle = axle_of(layout)
    return axle, axle.corner("right" if layout.side == "left" else "left")


def _with_axle(layout: Layout, mine: Analysis, racks: np.ndarray, strokes: np.ndarray,
               size: int, inputs_only: bool = False) -> Analysis:
    """``mine`` with the axle quantities at its first ``len(racks)`` states (stroke × rack
    points), NaN up to ``size`` states: the opposite corner analysed at the same states (only
    its :data:`AXLE_INPUTS` with ``inputs_only``).  Either corner's failures are the result's."""
    axle, other = _axle_and_other(layout)
    theirs = analyze_points(other, racks, strokes=strokes,
                            quantities=_axle_inputs(other) if inputs_only else None)
    failures = mine.failures + [_opposite(f) for f in theirs.failures]
    parts = mine.part_failures + [_opposite(f) for f in theirs.part_failures]
    if failures:
        return Analysis(layout, mine.values, mine.q, mine.rack, failures, mine.assembled, parts)
    n = len(racks)
    side = {layout.side: {k: v[:n] for k, v in mine.values.items()}, other.side: theirs.values}
    values = {name: np.concatenate([v, np.full(size - n, np.nan)])
              for name, v in axle_values(axle, side["left"], side["right"], racks).items()}
    for name in ROLL_AXLE_QUANTITIES:       # of body roll: not at stroke × rack points
        if name in values:
            values[name][:n] = np.nan
    return Analysis(layout, mine.values | values, mine.q, mine.rack, [], mine.assembled, parts)


def _axle_inputs(layout: Layout) -> tuple[str, ...]:
    """The :data:`AXLE_INPUTS` ``layout`` has (a corner without a bar has no lever angle)."""
    return tuple(n for n in AXLE_INPUTS if n not in BY_NAME or unavailable(n, layout) is None
                 ) + ("wheel_stroke",)


def axle_points(layout: Layout, racks: np.ndarray, strokes: np.ndarray,
                quantities: tuple[str, ...]) -> Analysis:
    """``quantities`` of ``layout`` at (rack, stroke) pairs, the axle quantities among them
    computed from both corners' :data:`AXLE_INPUTS` alone: :func:`analyze_with_axle`'s numbers
    at a fraction of its cost, for a few curves."""
    corner = tuple(q for q in quantities if q not in AXLE_QUANTITY_NAMES)
    mine = analyze_points(layout, racks, strokes=strokes,
                          quantities=tuple(dict.fromkeys(corner + _axle_inputs(layout))))
    return _with_axle(layout, mine, racks, strokes, len(racks), inputs_only=True)


def _in_roll(layout: Layout, mine: dict[str, np.ndarray], rolls: np.ndarray):
    """The roll axle quantities at roll points (``mine``: this corner's values there), the
    opposite wheel at the opposite roll; or its failures."""
    axle, other = _axle_and_other(layout)
    theirs = analyze_rolls(other, -rolls)
    if theirs.failures:
        return None, [_opposite(f) for f in theirs.failures]
    side = {layout.side: mine, other.side: theirs.values}
    values = axle_values(axle, side["left"], side["right"], np.zeros(len(rolls)))
    return {name: values[name] for name in ROLL_AXLE_QUANTITIES + EVERY_STATE_AXLE_QUANTITIES
            if name in values}, []


def bar_twist_in_roll(layout: Layout, rolls: np.ndarray) -> tuple[Analysis, np.ndarray]:
    """``layout`` at the roll points ``rolls`` (deg towards it, :func:`analyze_rolls`) and the
    anti-roll bar's twist there about this corner's bar axis (deg, its lever's turn less the
    other's, the opposite wheel at the opposite roll; NaN where either corner fails to
    assemble).  Without a bar the twist is zero."""
    rolls = np.asarray(rolls, dtype=float)
    mine = analyze_rolls(layout, rolls)
    twist = np.full(len(rolls), np.nan)
    if not layout.has("anti_roll_bar"):
        twist[mine.assembled] = 0.0
        return mine, twist
    axle, other = _axle_and_other(layout)
    theirs = analyze_rolls(other, -rolls)
    both = mine.assembled & theirs.assembled
    psi_mine = np.full(len(rolls), np.nan)
    psi_theirs = np.full(len(rolls), np.nan)
    psi_mine[mine.assembled] = mine["arb_lever_angle"]
    psi_theirs[theirs.assembled] = theirs["arb_lever_angle"]
    twist[both] = psi_mine[both] - bar_axes(axle) * psi_theirs[both]
    mine.failures = mine.failures + [_opposite(f) for f in theirs.failures]
    return mine, twist


def analyze_with_axle(layout: Layout, grid: Grid, axle: bool) -> Analysis:
    """:func:`analyze` on ``grid``, with the axle quantities among the values when ``axle``
    (those of steering at the stroke × rack points, those of roll at the roll points, NaN
    elsewhere); the opposite corner's failures count as the analysis' own."""
    analysis = analyze(layout, grid)
    if not axle:
        return analysis
    n = grid.block_size
    result = _with_axle(layout, analysis, grid.point_racks[:n], grid.point_strokes[:n], grid.size)
    if result.failures or not len(grid.rolls):
        return result
    rolled, failures = _in_roll(layout, {k: v[n:] for k, v in result.values.items()}, grid.rolls)
    if failures:
        return Analysis(layout, result.values, result.q, result.rack, failures, result.assembled,
                        result.part_failures)
    for name, v in rolled.items():
        result.values[name][n:] = v
    return result


def analyze_at(layout: Layout, grid: Grid, indices: np.ndarray, axle: bool = False,
               quantities: tuple[str, ...] | None = None) -> Analysis:
    """:func:`analyze_with_axle` at the grid points ``indices`` only (in their order): a
    reference layout's values where a target needs them, not over the whole grid; with
    ``quantities`` (corner quantities, no axle), only those at the stroke × rack points."""
    indices = np.asarray(indices, dtype=int)
    block = indices[indices < grid.block_size]
    rolls = indices[indices >= grid.block_size]
    if rolls.size and block.size:
        raise ValueError("a selection is either stroke × rack points or roll points")
    if rolls.size:
        mine = analyze_rolls(layout, grid.point_rolls[rolls])
        if not axle or mine.failures:
            return mine
        rolled, failures = _in_roll(layout, mine.values, grid.point_rolls[rolls])
        return Analysis(layout, mine.values | (rolled or {}), mine.q, mine.rack, failures,
                        mine.assembled, mine.part_failures)
    racks, strokes = grid.point_racks[block], grid.point_strokes[block]
    mine = analyze_points(layout, racks, strokes=strokes, quantities=None if axle else quantities)
    return _with_axle(layout, mine, racks, strokes, len(block)) if axle else mine


def _opposite(failure: Failure) -> Failure:
    return Failure(failure.wheel_stroke, failure.lower_arm_angle, failure.rack,
                   f"the opposite corner: {failure.reason}", failure.roll)


ROLL_COLUMNS = ("roll", "stroke_left", "stroke_right", "ground_camber_left", "ground_camber_right",
                "steer_angle_left", "steer_angle_right", "roll_centre_x", "roll_centre_height",
                "roll_camber", "roll_steer")   # with a bar on both corners, arb_twist(_per_roll)


@dataclass
class AxleRoll:
    """Both wheels in body roll (:func:`roll_axle`)."""

    axle: Axle
    values: dict[str, np.ndarray]       # ROLL_COLUMNS over the rolls that assemble
    failures: list[str] = field(default_factory=list)


def roll_axle(axle: Axle, roll_deg: np.ndarray) -> AxleRoll:
    """Both wheels at each body roll φ (deg), at rack 0.

    Per roll: both strokes; both ground cambers (γ − φ left, γ + φ right); both steer angles;
    the axle's kinematic roll centre, where the two wheels' front-view lines through their
    contact points normal to their paths meet (X in the body frame, height above the rolled
    ground line); and the outer wheel's (the right one for φ ≥ 0) roll camber and roll steer
    per degree of roll."""
    phi = np.asarray(roll_deg, dtype=float)
    heights = (_ground_z(axle.left), _ground_z(axle.right))
    if abs(heights[0] - heights[1]) > 1e-6:
        return AxleRoll(axle, {c: np.zeros(0) for c in ROLL_COLUMNS},
                        [f"the design contact points are at different heights (Z {heights[0]:g} "
                         f"and {heights[1]:g} mm): the rolled ground line is not defined"])
    left, right = analyze_rolls(axle.left, -phi), analyze_rolls(axle.right, phi)
    if left.failures or right.failures:
        failures = [f"body roll {-f.roll:g} deg, left wheel: {f.reason}" for f in left.failures]
        failures += [f"body roll {f.roll:g} deg, right wheel: {f.reason}" for f in right.failures]
        return AxleRoll(axle, {c: np.zeros(0) for c in ROLL_COLUMNS}, failures)
    # The roll centre: the axle quantities' (the same expressions a design targets).
    axle_of_roll = axle_values(axle, left.values, right.values, np.zeros(len(phi)))
    outer = phi >= 0
    values = {
        "roll": phi, "stroke_left": left["wheel_stroke"], "stroke_right": right["wheel_stroke"],
        "ground_camber_left": left["roll_ground_camber"],
        "ground_camber_right": right["roll_ground_camber"],
        "steer_angle_left": left["heading_angle"], "steer_angle_right": right["heading_angle"],
        "roll_centre_x": axle_of_roll["axle_roll_centre_x"],
        "roll_centre_height": axle_of_roll["axle_roll_centre_height"],
        "roll_camber": np.where(outer, right["roll_camber"], left["roll_camber"]),
        "roll_steer": np.where(outer, right["roll_steer"], left["roll_steer"]),
    }
    if axle.left.has("anti_roll_bar") and axle.right.has("anti_roll_bar"):
        values |= _bar_in_roll(axle, left, right)
    return AxleRoll(axle, values)


def _bar_in_roll(axle: Axle, left: Analysis, right: Analysis) -> dict:
    """The anti-roll bar's twist (the axle quantity) and its exact rate per degree of roll:
    each lever's d angle/ds over its wheel's d roll/ds, the left wheel rolling by −φ."""
    same = bar_axes(axle)       # ±1 for one bar
    twist = axle_values(axle, left.values, right.values, np.zeros(len(left.rack)))["arb_twist"]
    rate_left = left["arb_ratio"] / left["roll_rate"]
    rate_right = right["arb_ratio"] / right["roll_rate"]
    return {"arb_twist": twist, "arb_twist_per_roll": -rate_left - same * rate_right}
