"""The whole car: a front and a rear axle placed one wheelbase apart, its masses and tyres.

Plain data, validated when made.  Each axle is a layout in its own axle frame (X to the left,
Y rearward from its axle line, Z up), as a corner file gives it; the car frame is the front
axle's, and the rear axle sits ``wheelbase`` behind it, lowered or raised so that the two
axles' design contact points share one ground plane.  The layouts carry the car's vehicle data
(:meth:`Car.axle_layout`), so that the corner quantities that need a car (the anti-features)
see this one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import casadi as ca

from . import kinematics as km
from .layout import Layout
from .vehicle import Vehicle

#: The car's axles, in order.
CAR_AXLES = ("front", "rear")
#: g in m/s², for the weights and the per-g quantities.
GRAVITY = 9.80665


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name}: must be a positive number, got {value:g}")
    return value


@dataclass(frozen=True)
class Masses:
    """The sprung mass and its centre of gravity, and each corner's unsprung mass.

    ``cg_height`` is the sprung mass's centre above the ground, ``cg_to_front_axle`` its
    distance behind the front axle line (a, mm).  Each unsprung mass (kg per corner) has its
    centre at the wheel centre unless a height is given."""

    sprung: float                      # kg
    cg_height: float                   # mm above the ground
    cg_to_front_axle: float            # mm behind the front axle line
    unsprung_front: float              # kg per corner
    unsprung_rear: float               # kg per corner
    unsprung_height_front: float | None = None   # mm; default the wheel centre's height
    unsprung_height_rear: float | None = None

    def __post_init__(self) -> None:
        for key in ("sprung", "cg_height", "unsprung_front", "unsprung_rear",
                    "unsprung_height_front", "unsprung_height_rear"):
            value = getattr(self, key)
            if value is not None:
                object.__setattr__(self, key, _positive(key, value))
        object.__setattr__(self, "cg_to_front_axle", float(self.cg_to_front_axle))

    def unsprung(self, axle: str) -> float:
        return self.unsprung_front if axle == "front" else self.unsprung_rear


@dataclass(frozen=True)
class Car:
    """Two axles, a wheelbase, masses, tyre rates and the brake and drive split.

    ``front`` and ``rear`` are each axle's design corner (its axle is it and its mirror image,
    or its ``other``); ``rear_steer`` is the rear rack's travel per mm of the front rack's (0: a
    rear toe link that does not move)."""

    name: str
    front: Layout
    rear: Layout
    wheelbase: float                   # mm
    masses: Masses
    tyre_rate_front: float             # N/mm, one tyre's vertical rate
    tyre_rate_rear: float
    front_brake_fraction: float = 0.6
    front_drive_fraction: float = 0.0
    rear_steer: float = 0.0
    description: str = ""
    source: str = ""
    #: One tyre's cornering and camber stiffness at its static load (N/deg), per axle: for the
    #: tyres' and the roll camber's parts of the understeer gradient (None: not given).
    cornering_stiffness: tuple[float, float] | None = None
    camber_stiffness: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for key in ("wheelbase", "tyre_rate_front", "tyre_rate_rear"):
            object.__setattr__(self, key, _positive(key, getattr(self, key)))
        for key in ("front_brake_fraction", "front_drive_fraction"):
            value = float(getattr(self, key))
            if not 0 <= value <= 1:
                raise ValueError(f"{key}: a fraction must be within [0, 1], got {value:g}")
            object.__setattr__(self, key, value)
        if not 0 < self.masses.cg_to_front_axle < self.wheelbase:
            raise ValueError(f"masses.cg_to_front_axle: must lie between the axles (0 to "
                             f"{self.wheelbase:g} mm), got {self.masses.cg_to_front_axle:g}")
        object.__setattr__(self, "rear_steer", float(self.rear_steer))
        for key in ("cornering_stiffness", "camber_stiffness"):
            value = getattr(self, key)
            if value is not None:
                value = tuple(float(v) for v in value)
                if len(value) != 2 or not all(math.isfinite(v) and v > 0 for v in value):
                    raise ValueError(f"tyres.{key}: front and rear must be positive N/deg, got "
                                     f"{value}")
                object.__setattr__(self, key, value)
        if (self.cornering_stiffness is None) != (self.camber_stiffness is None):
            raise ValueError("tyres: give both the cornering and the camber stiffness")

    @property
    def has_tyres(self) -> bool:
        """Whether the tyres' cornering and camber stiffnesses are given."""
        return self.cornering_stiffness is not None

    def axle_load(self, axle: str) -> float:
        """The axle's static load (N): its share of the sprung mass and its unsprung masses."""
        m = self.masses
        share = ((self.wheelbase - m.cg_to_front_axle) if axle == "front"
                 else m.cg_to_front_axle) / self.wheelbase
        return (m.sprung * share + 2 * m.unsprung(axle)) * GRAVITY

    def axle(self, axle: str) -> Layout:
        """An axle's design corner as the car sees it: with the car's vehicle data."""
        return self.front if axle == "front" else self.rear

    def tyre_rate(self, axle: str) -> float:
        return self.tyre_rate_front if axle == "front" else self.tyre_rate_rear

    @property
    def total_mass(self) -> float:
        m = self.masses
        return m.sprung + 2 * (m.unsprung_front + m.unsprung_rear)

    def unsprung_height(self, axle: str) -> float:
        m = self.masses
        given = m.unsprung_height_front if axle == "front" else m.unsprung_height_rear
        layout = self.axle(axle)
        return float(given) if given is not None else float(layout.wheel_centre[2]
                                                             - ground_height(layout))

    @property
    def cg_height(self) -> float:
        """The whole car's centre of gravity above the ground, sprung and unsprung."""
        m = self.masses
        moment = m.sprung * m.cg_height + sum(2 * m.unsprung(a) * self.unsprung_height(a)
                                              for a in CAR_AXLES)
        return moment / self.total_mass

    @property
    def cg_to_front(self) -> float:
        """The whole car's centre of gravity behind the front axle line (mm)."""
        m = self.masses
        return (m.sprung * m.cg_to_front_axle + 2 * m.unsprung_rear * self.wheelbase) / self.total_mass

    def vehicle(self, axle: str, base: Vehicle) -> Vehicle:
        """``base`` (an axle layout's own vehicle data) with the car's: the wheelbase, the
        whole car's centre-of-gravity height, the brake and drive split and the axle."""
        return base.replace(wheelbase=self.wheelbase, cg_height=self.cg_height,
                            front_brake_fraction=self.front_brake_fraction,
                            front_drive_fraction=self.front_drive_fraction, axle=axle)

    def replace(self, **changes: object) -> Car:
        return dataclasses.replace(self, **changes)

    def with_axles(self, front: Layout, rear: Layout) -> Car:
        """This car with other axle layouts, given the car's vehicle data."""
        return self.replace(front=front.replace(vehicle=self.vehicle("front", front.vehicle)),
                            rear=rear.replace(vehicle=self.vehicle("rear", rear.vehicle)))

    def placement(self, axle: str) -> tuple[float, float]:
        """(ΔY, ΔZ) that take an axle's frame into the car's: the rear axle one wheelbase back,
        its design ground on the front's."""
        if axle == "front":
            return 0.0, 0.0
        return self.wheelbase, ground_height(self.front) - ground_height(self.rear)


def ground_height(layout: Layout) -> float:
    """The design ground's Z in the layout's frame: its design contact point's height (the
    lowest point of the tyre's circle, eq. 53's R at design)."""
    return float(km.design_contact_point(ca.DM(layout.params()))[2])
