"""The corner's compliance: bushings at its body pickups and compliant members, as plain data
(:mod:`dwbopt.model.compliance` turns them into the wheel's compliance).

* A **bushing** at a body pickup (a wishbone's or a link's pivot, the inner tie-rod joint's
  rack mount, the damper's or the strut's top mount) is a linear spring between the pickup and
  the body: a ``radial`` and an ``axial`` rate (N/mm) about its ``axis`` (a wishbone pivot's
  default: its arm's pivot axis), or a full symmetric 3 × 3 translational ``stiffness``
  (N/mm, body frame).  The load path's pickups are ball joints or pivots that pass no moment
  to the body (the rocker's bearing excepted), so a bushing's torsional and conical rates do
  not enter its compliance and are not taken.
* A **compliant member**: a two-force member's axial rate (N/mm): a link, the tie rod, the
  spring (``spring``: then its stroke follows its load; without it the stroke is held).

No bushing and no member rate: the corner is rigid and every compliance is zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Vector = tuple[float, float, float]
Matrix = tuple[Vector, Vector, Vector]


@dataclass(frozen=True)
class Bushing:
    """A pickup's bushing: radial and axial rates about ``axis`` (None: the arm's pivot
    axis), or a 3 × 3 ``stiffness`` (N/mm)."""

    radial: float | None = None
    axial: float | None = None
    axis: Vector | None = None
    stiffness: Matrix | None = None

    def __post_init__(self) -> None:
        if self.stiffness is None:
            for key in ("radial", "axial"):
                v = getattr(self, key)
                if v is None or not (math.isfinite(v) and v > 0):
                    raise ValueError(f"{key}: a bushing needs a positive rate in N/mm, got {v}")
        elif self.radial is not None or self.axial is not None:
            raise ValueError("stiffness: give either radial and axial rates or a stiffness "
                             "matrix, not both")

    def mirrored(self) -> Bushing:
        """On the other side of the centre plane X = 0."""
        if self.stiffness is not None:
            flip = (-1.0, 1.0, 1.0)
            return Bushing(stiffness=tuple(tuple(flip[i] * flip[j] * self.stiffness[i][j]
                                                 for j in range(3)) for i in range(3)))
        axis = None if self.axis is None else (-self.axis[0], self.axis[1], self.axis[2])
        return Bushing(self.radial, self.axial, axis)

    def scaled(self, factor: float) -> Bushing:
        if self.stiffness is not None:
            return Bushing(stiffness=tuple(tuple(factor * v for v in row) for row in self.stiffness))
        return Bushing(factor * self.radial, factor * self.axial, self.axis)


@dataclass(frozen=True)
class Compliance:
    """The corner's bushings (pickup, bushing) and compliant members (member, axial rate)."""

    bushings: tuple[tuple[str, Bushing], ...] = ()
    members: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        for name, rate in self.members:
            if not (math.isfinite(rate) and rate > 0):
                raise ValueError(f"members.{name}: an axial rate must be positive (N/mm), got {rate}")

    def mirrored(self) -> Compliance:
        return Compliance(tuple((n, b.mirrored()) for n, b in self.bushings), self.members)

    def scaled(self, factor: float) -> Compliance:
        """Every rate times ``factor``."""
        return Compliance(tuple((n, b.scaled(factor)) for n, b in self.bushings),
                          tuple((n, factor * r) for n, r in self.members))
