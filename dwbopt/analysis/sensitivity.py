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

from ..characteristics.catalogue import COMPLIANCE_NAMES, QUANTITY_NAMES, quantity_info
from ..characteristics.corner import characteristic_exprs
from ..model import kinematics as km
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..model.parameters import AXES, CORNER
from ..problem.grid import Grid
from ..problem.tolerances import STACKS
from .analyze import analyze, require_assembled
from .compliance import checked_carriers, compliance_function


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


@lru_cache(maxsize=8)
def compliance_sensitivity_function(mechanism: Mechanism, carried, compliance) -> ca.Function:
    """(p, q, x_rs) → (the compliance quantities, their total derivatives d/dp with the wheel
    stroke and rack held), in ``COMPLIANCE_NAMES`` order."""
    p, q, rack = mechanism.symbols()
    values = compliance_function(mechanism, carried, compliance)(p, q, rack)[0]
    return ca.Function("compliance_sensitivity", [p, q, rack],
                       [values, total_derivatives(mechanism, p, q, rack, values)])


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
    units: list[str]          # per parameter: "mm", "deg" or "%" (of a bushing's rate)
    values: np.ndarray        # quantity × state
    d: np.ndarray             # quantity × state × parameter

    def unit(self, k: int, j: int) -> str:
        """E.g. "deg/mm" for d camber / d coordinate ("per %": per 1 % of a bushing's rate)."""
        q = quantity_info(self.quantities[k]).unit_text or "1"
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
    """Exact sensitivities at every point of ``grid`` (default: the design position); with a
    ``compliance:`` block also the compliance quantities', and each bushing rate is a parameter
    too (per 1 % of its rate)."""
    grid = grid or Grid([0.0], [0.0])
    analysis = analyze(layout, grid)
    require_assembled(analysis)
    compliant = layout.compliance is not None
    names = list(quantities or (analysis.quantities + (COMPLIANCE_NAMES if compliant else ())))
    kinematic = [n for n in names if n in QUANTITY_NAMES]
    rows = [QUANTITY_NAMES.index(n) for n in kinematic]
    f = sensitivity_function(layout.mechanism)
    rates = list(layout.bushing_rates)
    entries = _design_entries(layout) + [CORNER.index(r) for r in rates]
    units = parameter_units(layout) + ["%"] * len(rates)
    params = layout.params()
    # Per degree for the static angles, per 1 % of a rate (its value / 100) for a rate.
    scale = np.array([math.pi / 180 if u == "deg" else 1.0 for u in parameter_units(layout)]
                     + [params[CORNER.index(r)] / 100 for r in rates])
    values = np.empty((len(names), grid.size))
    d = np.empty((len(names), grid.size, len(entries)))
    order = [names.index(n) for n in kinematic]
    extra = [n for n in names if n not in QUANTITY_NAMES]
    if extra:
        g = compliance_sensitivity_function(layout.mechanism, checked_carriers(layout),
                                            layout.compliance)
        extra_rows = [COMPLIANCE_NAMES.index(n) for n in extra]
    for i in range(grid.size):
        v, dv = f(params, analysis.q[:, i], analysis.rack[i])
        values[order, i] = np.asarray(v).ravel()[rows]
        d[order, i, :] = np.asarray(dv)[rows][:, entries] * scale
        if extra:
            v, dv = g(params, analysis.q[:, i], analysis.rack[i])
            at = [names.index(n) for n in extra]
            values[at, i] = np.asarray(v).ravel()[extra_rows]
            d[at, i, :] = np.asarray(dv)[extra_rows][:, entries] * scale
    return Sensitivity(layout, grid, names, parameter_names(layout) + rates, units, values, d)
