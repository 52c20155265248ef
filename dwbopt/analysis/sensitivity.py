"""Exact sensitivities: the derivative of every characteristic with respect to every hardpoint
coordinate and wheel datum, at states of fixed wheel stroke and rack stroke.

A state is the solution q(p) of h(p, q) = [loop closures; Z_W − Z_W0 − s] = 0 for the given
stroke s and rack.  By the implicit function theorem dq/dp = −(∂h/∂q)⁻¹ ∂h/∂p, so for a
characteristic c(p, q)

    dc/dp = ∂c/∂p + ∂c/∂q · dq/dp,

all from the same CasADi model as the analysis (the derivative characteristics, themselves
implicit derivatives along the stroke, are differentiated through exactly): no finite
differences.  Angles in the parameter vector are radians; the sensitivities to static toe and
camber are given per degree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..characteristics.catalogue import BY_NAME, QUANTITY_NAMES
from ..characteristics.corner import characteristic_exprs
from ..model import kinematics as km
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..model.parameters import AXES, CORNER
from ..problem.grid import Grid
from ..problem.tolerances import STACKS
from .analyze import analyze, require_assembled


def _design_fields(layout: Layout | None = None):
    """The hardpoints (those ``layout`` gives, when named) and the wheel data."""
    return [f for f in CORNER.design_fields()
            if layout is None or f.kind != "point" or f.name in layout.hardpoints]


def parameter_names(layout: Layout | None = None) -> list[str]:
    """Every design entry of the parameter vector: ``point.axis`` and the wheel data (of the
    points ``layout`` gives, when named)."""
    return [f"{f.name}.{a}" if f.size == 3 else f.name for f in _design_fields(layout)
            for a in (AXES if f.size == 3 else ("",))]


def parameter_units(layout: Layout | None = None) -> list[str]:
    """The unit each sensitivity is "per": mm for lengths, deg for the static angles."""
    return ["deg" if f.unit == "rad" else "mm" for f in _design_fields(layout) for _ in range(f.size)]


def _design_entries(layout: Layout | None = None) -> list[int]:
    return [f.offset + i for f in _design_fields(layout) for i in range(f.size)]


def total_derivatives(mechanism: Mechanism, p: ca.SX, q: ca.SX, rack: ca.SX, values: ca.SX,
                      roll: bool = False) -> ca.SX:
    """d values / dp at the state q(p) that keeps the wheel stroke (or, with ``roll``, the roll
    angle) and the rack: ∂v/∂p + ∂v/∂q·dq/dp, dq/dp = −(∂h/∂q)⁻¹ ∂h/∂p, h the mechanism's
    closures and the held position."""
    held = (characteristic_exprs(mechanism, p, q, rack, ("roll_angle",))["roll_angle"] if roll
            else km.stroke_of(p, mechanism.state(p, q, rack)))
    state = ca.vertcat(mechanism.residual_vector(p, q, rack), held)
    dq_dp = -ca.solve(ca.jacobian(state, q), ca.jacobian(state, p))
    return ca.jacobian(values, p) + ca.jacobian(values, q) @ dq_dp


@lru_cache(maxsize=4)
def sensitivity_function(mechanism: Mechanism) -> ca.Function:
    """(p, q, x_rs) → (the characteristics, their total derivatives d/dp with the wheel stroke
    and rack held), in ``QUANTITY_NAMES`` order."""
    p, q, rack = mechanism.symbols()
    exprs = characteristic_exprs(mechanism, p, q, rack)
    values = ca.vertcat(*[exprs[name] for name in QUANTITY_NAMES])
    return ca.Function("sensitivity", [p, q, rack],
                       [values, total_derivatives(mechanism, p, q, rack, values)],
                       ["p", "q", "rack"], ["values", "dvalues_dp"])


def stack_function(mechanism: Mechanism, quantities: tuple[str, ...], indices: tuple[int, ...],
                   plus_minus: tuple[float, ...], sigma: tuple[float, ...], stack: str,
                   roll: bool = False) -> ca.Function:
    """(p, q, x_rs) → each quantity's linear tolerance stack at the state (the ± half-width):
    Σ_i |∂c/∂p_i|·t_i (``worst_case``) or 3·√Σ_i (∂c/∂p_i·σ_i)² (``rss``) over the toleranced
    parameter entries ``indices`` (t_i: ``plus_minus``, σ_i: ``sigma``); ``q`` the
    mechanism's states."""
    if stack not in STACKS:
        raise ValueError(f"stack must be one of {', '.join(STACKS)}, got {stack!r}")
    p, q, rack = mechanism.symbols()
    exprs = characteristic_exprs(mechanism, p, q, rack, quantities)
    values = ca.vertcat(*[exprs[name] for name in quantities])
    d = total_derivatives(mechanism, p, q, rack, values, roll)[:, list(indices)]
    if stack == "worst_case":
        out = ca.mtimes(ca.fabs(d), ca.DM(plus_minus))
    else:
        out = 3.0 * ca.sqrt(ca.mtimes(d**2, ca.DM(sigma) ** 2))
    return ca.Function("tolerance_stack", [p, q, rack], [out], ["p", "q", "rack"], ["stack"])


@dataclass
class Sensitivity:
    """``d[k, i, j]``: d quantity k / d parameter j at state i (per mm, or per deg)."""

    layout: Layout
    grid: Grid
    quantities: list[str]
    parameters: list[str]
    units: list[str]          # per parameter: "mm" or "deg"
    values: np.ndarray        # quantity × state
    d: np.ndarray             # quantity × state × parameter

    def unit(self, k: int, j: int) -> str:
        """E.g. "deg/mm" for d camber / d coordinate."""
        q = BY_NAME[self.quantities[k]].unit_text or "1"
        return f"{q}/{self.units[j]}"

    def ranked(self, k: int, i: int, top: int = 5) -> list[tuple[str, float]]:
        """The ``top`` largest influences on quantity k at state i (finite ones only)."""
        row = self.d[k, i]
        # Only real influences: a list padded with zeros says nothing.
        floor = 1e-12 * max(1.0, float(np.nanmax(np.abs(row), initial=0.0)))
        order = [j for j in np.argsort(-np.abs(row)) if np.isfinite(row[j]) and abs(row[j]) > floor][:top]
        return [(self.parameters[j], float(row[j])) for j in order]


def sensitivity(layout: Layout, grid: Grid | None = None,
                quantities: list[str] | None = None) -> Sensitivity:
    """Exact sensitivities at every point of ``grid`` (default: the design position)."""
    grid = grid or Grid([0.0], [0.0])
    analysis = analyze(layout, grid)
    require_assembled(analysis)
    names = list(quantities or analysis.quantities)
    rows = [QUANTITY_NAMES.index(n) for n in names]
    f = sensitivity_function(layout.mechanism)
    values = np.empty((len(names), grid.size))
    entries = _design_entries(layout)
    d = np.empty((len(names), grid.size, len(entries)))
    per_degree = np.array([math.pi / 180 if u == "deg" else 1.0 for u in parameter_units(layout)])
    params = layout.params()
    for i in range(grid.size):
        v, dv = f(params, analysis.q[:, i], analysis.rack[i])
        values[:, i] = np.asarray(v).ravel()[rows]
        d[:, i, :] = np.asarray(dv)[rows][:, entries] * per_degree
    return Sensitivity(layout, grid, names, parameter_names(layout), parameter_units(layout),
                       values, d)
