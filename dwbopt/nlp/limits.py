"""Which limits bind: packaging bounds and hard constraints, classified by one rule.

A limit is *violated* when its value lies beyond it by more than :data:`VIOLATION_TOL`
(relative to the value's magnitude above 1).  It is *active* when IPOPT's multiplier for it
is non-zero beyond its tolerances (``|λ| > MULTIPLIER_TOL · max(1, |objective|)``) or when
the value lies within :data:`ACTIVE_DISTANCE` of it, scaled by the box width for a packaging
bound and by the limit's magnitude (above 1) for a hard constraint.  IPOPT stops a little
inside (or, by its bound relaxation, a few 1e-6 mm outside) an active bound, which is why a
plain distance test alone misses most of them.  Otherwise it is *met*.

The multiplier is also the limit's *price*: the objective's change per unit of relaxation
(per mm for a packaging bound, per unit of the quantity for a constraint).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

VIOLATION_TOL = 1e-6
ACTIVE_DISTANCE = 1e-4
MULTIPLIER_TOL = 1e-6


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
             objective: float, scale: float) -> tuple[str, str]:
    """(state, side) of a value between its limits; ``scale`` sets the active distance."""
    lo = -np.inf if lower is None else lower
    hi = np.inf if upper is None else upper
    slack = VIOLATION_TOL * max(1.0, abs(value))
    if np.isfinite(lo) and value < lo - slack:
        return "violated", "min"
    if np.isfinite(hi) and value > hi + slack:
        return "violated", "max"
    near = "min" if value - lo <= hi - value else "max"
    distance = (value - lo) if near == "min" else (hi - value)
    priced = abs(multiplier) > MULTIPLIER_TOL * max(1.0, abs(objective))
    if np.isfinite(distance) and (priced or distance <= ACTIVE_DISTANCE * scale):
        return "active", near
    return "met", ""


def limit(label: str, kind: str, value: float, lower: float | None, upper: float | None,
          multiplier: float, objective: float, unit: str) -> Limit:
    if kind == "bound":
        scale = max(1.0, (upper or 0.0) - (lower or 0.0))
    else:
        bounds = [abs(v) for v in (lower, upper) if v is not None and np.isfinite(v)]
        scale = max([1.0, *bounds])
    state, side = classify(value, lower, upper, multiplier, objective, scale)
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
