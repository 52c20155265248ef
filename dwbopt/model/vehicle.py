"""The car around a corner: the vehicle data the axle quantities need, and the definitions of
other tools that a user may ask for.

Values only; the characteristics read them from the parameter vector
(:data:`dwbopt.model.parameters.SETTINGS`), where a missing vehicle datum has a finite
stand-in (:data:`STAND_INS`) and what needs it is absent.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

#: The vehicle keys, the unit of each, and what a valid value is.
VEHICLE_KEYS: tuple[tuple[str, str, str], ...] = (
    ("wheelbase", "mm", "positive"),
    ("cg_height", "mm", "positive"),
    ("front_brake_fraction", "-", "fraction"),
    ("front_drive_fraction", "-", "fraction"),
    ("rack_travel_per_revolution", "mm", "positive"),
)


#: Vehicle data that the reports use and the model does not (no entry in the parameters).
REPORT_KEYS: tuple[tuple[str, str, str], ...] = (
    ("rack_travel", "mm", "positive"),     # the rack's travel each way from centre
)


BRAKES = ("outboard", "inboard")
AXLES = ("front", "rear")


def value_error(rule: str, value: float) -> str | None:
    """Why ``value`` breaks its key's rule (:data:`VEHICLE_KEYS`), or None."""
    if not math.isfinite(value):
        return f"expected a finite number, got {value}"
    if rule == "positive" and value <= 0:
        return f"must be greater than zero, got {value:g}"
    if rule == "fraction" and not 0 <= value <= 1:
        return f"a fraction must be within [0, 1], got {value:g}"
    return None


#: Stand-ins for missing vehicle data in the parameter vector (never reported).
STAND_INS = {"wheelbase": 2500.0, "cg_height": 1.0e4, "front_brake_fraction": 0.5,
             "front_drive_fraction": 0.5, "rack_travel_per_revolution": 100.0}


@dataclass(frozen=True)
class Vehicle:
    """Whole-car data (mm, fractions in [0, 1]); any of them may be missing (None)."""

    wheelbase: float | None = None
    cg_height: float | None = None
    front_brake_fraction: float | None = None
    front_drive_fraction: float | None = None
    brakes: str = "outboard"                  # "outboard" | "inboard"
    axle: str = "front"                       # "front" | "rear"
    rack_travel_per_revolution: float | None = None
    rack_travel: float | None = None          # ± from centre: the steering tables' span

    def __post_init__(self) -> None:
        for key, _, rule in VEHICLE_KEYS + REPORT_KEYS:
            value = getattr(self, key)
            if value is None:
                continue
            value = float(value)
            why = value_error(rule, value)
            if why:
                raise ValueError(f"{key}: {why}")
            object.__setattr__(self, key, value)
        for key, choices in (("brakes", BRAKES), ("axle", AXLES)):
            if getattr(self, key) not in choices:
                raise ValueError(f"{key}: {getattr(self, key)!r} is not one of {', '.join(choices)}")

    def settings(self) -> dict[str, float]:
        """The parameter vector's vehicle entries.  A missing key gets a finite stand-in
        (:data:`STAND_INS`), never NaN: what needs it is absent from every table and refused as
        a target, and a NaN in the parameters would reach the derivatives of everything else
        through CasADi's reverse mode (0·NaN)."""
        def value(key: str) -> float:
            v = getattr(self, key)
            return STAND_INS[key] if v is None else float(v)
        return {key: value(key) for key, _, _ in VEHICLE_KEYS} | {
            "brakes_inboard": float(self.brakes == "inboard"),
            "rear_axle": float(self.axle == "rear")}

    def replace(self, **changes: object) -> Vehicle:
        return dataclasses.replace(self, **changes)


NO_VEHICLE = Vehicle()

#: ``conventions:`` keys and their choices; the first is the default (dwbopt's own).
CONVENTION_CHOICES: dict[str, tuple[str, ...]] = {
    "stroke_reference": ("wheel_centre", "contact_point"),
    "camber": ("wheel_plane", "front_view"),
    "ackermann": ("outer_wheel", "mean_steer"),
    "turning_radius": ("outer_wheel", "axle_centre"),
}


@dataclass(frozen=True)
class Conventions:
    """Which definitions the characteristics follow.

    ``stroke_reference``: the wheel stroke s (and every d/ds) is measured at the wheel centre
    (the paper) or at the contact point (Lotus SHARK).  ``camber``: the angle of the wheel plane
    to the vertical (the paper, SAE) or its trace in the front view, tan γ_fv = tan γ / cos δ
    (Lotus).  ``ackermann`` and ``turning_radius``: see :mod:`dwbopt.characteristics.axle`
    (``mean_steer`` and ``axle_centre`` are Lotus' definitions).
    """

    stroke_reference: str = "wheel_centre"
    camber: str = "wheel_plane"
    ackermann: str = "outer_wheel"
    turning_radius: str = "outer_wheel"

    def __post_init__(self) -> None:
        for key, choices in CONVENTION_CHOICES.items():
            if getattr(self, key) not in choices:
                raise ValueError(f"{key}: {getattr(self, key)!r} is not one of {', '.join(choices)}")

    def settings(self) -> dict[str, float]:
        return {"stroke_at_contact": float(self.stroke_reference == "contact_point"),
                "camber_front_view": float(self.camber == "front_view")}

    def axle_settings(self) -> tuple[float, float]:
        """(Ackermann by the mean steer, turning radius at the axle centre) as 0/1 flags."""
        return float(self.ackermann == "mean_steer"), float(self.turning_radius == "axle_centre")

    @property
    def is_default(self) -> bool:
        return self == Conventions()
