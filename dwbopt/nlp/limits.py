"""Which limits bind: packaging bounds and hard constraints, classified by one rule.

A limit is *violated* when its value lies beyond it by more than :data:`VIOLATION_TOL`
(relative to the value's magnitude above 1).  Otherwise two numbers, both free of units and of
the objective's scale, decide whether it holds the solution:

- its *relative distance* d = |value − limit| / size, the size being the box width of a
  packaging bound and the limit's magnitude (above 1) of a hard constraint;
- its *relative price* b = |λ| · size / F: the share of the objective that relaxing the limit
  by its own size would buy, F being the objective (or, for an objective near zero, a millionth
  of the start's objective).

IPOPT ends with the product of every multiplier and its distance near its barrier parameter,
tiny on both sides; which factor is the small one says whether the limit binds.  So a limit is
*active* when d ≤ :data:`AT_LIMIT` (on it, whatever its price), or when it lies within
:data:`NEAR` of its size and b ≥ d.  An absolute multiplier test would call every limit
active once the objective is small, and a plain distance test misses the active limits
IPOPT stops a little inside of.  Otherwise it is *met*.

The multiplier is also the limit's *price*: the objective's change per unit of relaxation
(per mm for a packaging bound, per unit of the quantity for a constraint).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

VIOLATION_TOL = 1e-6
AT_LIMIT = 1e-6
NEAR = 1e-2
#: F's floor as a share of the start's objective (an objective that reached zero).
OBJECTIVE_FLOOR = 1e-6


def objective_scale(objective: float, start_objective: float) -> float:
    """F of the module's text: the objective, floored at a millionth of the start's."""
    return max(abs(objective), OBJECTIVE_FLOOR * abs(start_objective), 1e-300)


@dataclass(frozen=True)
class Limit:
    label: str          # "tie_rod_inner.z", "caster_trail at stroke 0 mm, rack 0 mm"
    kind: str           # "bound" (packaging) or "constraint" (hard constraint)
    side: str           # "min", "max" or "" (no limit nearby)
    limit: float        # the limit on that side (nan for "")
    value: float
    unit: str
    price: float        # |λ|: objective change per unit of relaxation
    state: str          # "violated", "active" or "met"

    @property
    def detail(self) -> str:
        if self.state == "violated":
            sign = "<" if self.side == "min" else ">"
            return f"violated: {self.value:.6g} {sign} {self.side} {self.limit:g}"
        bound = {"min": "lower", "max": "upper"}.get(self.side, "")
        where = (f"at its {bound} bound {self.limit:g} {self.unit}".rstrip() if self.kind == "bound"
                 else f"active at {self.side} {self.limit:g}")
        return f"{where} (price {self.price:.3g} per {self.unit or 'unit'})"


def classify(value: float, lower: float | None, upper: float | None, multiplier: float,
             scale_f: float, size: float) -> tuple[str, str]:
    """(state, side) of a value between its limits: ``size`` is the limit's size and
    ``scale_f`` the objective's scale F (:func:`objective_scale`; see the module's text)."""
    lo = -np.inf if lower is None else lower
    hi = np.inf if upper is None else upper
    slack = VIOLATION_TOL * max(1.0, abs(value))
    if np.isfinite(lo) and value < lo - slack:
        return "violated", "min"
    if np.isfinite(hi) and value > hi + slack:
        return "violated", "max"
    near = "min" if value - lo <= hi - value else "max"
    distance = max(0.0, (value - lo) if near == "min" else (hi - value)) / size
    if not np.isfinite(distance):
        return "met", ""
    price = abs(multiplier) * size / scale_f
    if distance <= AT_LIMIT or (distance <= NEAR and price >= distance):
        return "active", near
    return "met", ""


def limit_size(kind: str, lower: float | None, upper: float | None) -> float:
    """A limit's size: its box's width for a packaging bound, its magnitude (above 1) for a
    hard constraint."""
    if kind == "bound":
        return max(1.0, (upper or 0.0) - (lower or 0.0))
    return max([1.0, *(abs(v) for v in (lower, upper) if v is not None and np.isfinite(v))])


def limit(label: str, kind: str, value: float, lower: float | None, upper: float | None,
          multiplier: float, scale_f: float, unit: str) -> Limit:
    """A limit classified (:func:`classify`); ``scale_f``: the objective's scale F."""
    state, side = classify(value, lower, upper, multiplier, scale_f, limit_size(kind, lower, upper))
    at = {"min": lower, "max": upper}.get(side)
    return Limit(label, kind, side, float("nan") if at is None else float(at), float(value), unit,
                 abs(float(multiplier)), state)


def ranked(limits: list[Limit]) -> list[Limit]:
    """The violated limits first, by how far (relative to the limit's size), then the active
    ones by price, highest first."""
    def key(lim: Limit) -> tuple[int, float]:
        if lim.state == "violated":
            return 0, -abs(lim.value - lim.limit) / max(1.0, abs(lim.limit))
        return 1, -lim.price

    return sorted((lim for lim in limits if lim.state in ("violated", "active")), key=key)
