"""Load cases: what the road (and the drive line) exerts on one wheel, given directly or made
from the car's accelerations.

Every case is a force at the contact patch, a force at the wheel centre and a couple, in
dwbopt's frame (X outboard on a left corner, Y rearward, Z up; N and N·mm), acting on the wheel
and carried whole by the upright.

A **vehicle case** (``longitudinal_g``, ``lateral_g``, ``vertical_g``) is turned into the
corner's forces by quasi-static rigid-body load transfer (``W = m·g``, ``g = 9.80665 m/s²``;
``a_x`` braking deceleration in g, negative for acceleration; ``a_y`` lateral acceleration in g,
positive when the corner is the outer wheel of the turn; ``n_z`` the vertical load factor, 1 at
rest):

* axle load ``W_a = n_z·W·w_a`` (``w_a`` the axle's share of the weight, ``front_weight`` or
  ``1 − front_weight``), plus ``± W·a_x·h/L`` (to the front under braking);
* lateral transfer: this axle's share ``λ_a`` of the roll moment ``W·a_y·h``
  (``front_lateral_transfer`` or its complement), over its track: ``ΔF_z = λ_a·W·a_y·h/t_a``;
  the corner's vertical force is ``F_z = (axle load)/2 + ΔF_z``, at the contact patch;
* lateral force: the axle's share of ``W·a_y`` is its weight share ``w_a`` (the yaw moment
  balanced), split between its wheels as their vertical loads (equal friction use), towards the
  turn's centre (inboard for the outer wheel), at the contact patch;
* braking force: ``W·a_x`` times the axle's brake share, half to each wheel (equal line
  pressure), rearward; at the contact patch with outboard brakes (the caliper on the upright
  holds the wheel), at the wheel centre with inboard brakes (the drive shaft carries the torque
  to the body);
* drive force (``a_x < 0``): ``W·|a_x|`` times the axle's drive share, half to each wheel (an
  open differential), forward, at the wheel centre (the shaft carries the torque).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G = 9.80665   # m/s²

#: Where a direct case's force acts.
AT = ("contact_patch", "wheel_centre")


@dataclass(frozen=True)
class LoadCase:
    """One case: ``force`` at the contact patch, ``centre_force`` at the wheel centre (N) and
    ``moment`` (N·mm), each [X, Y, Z] in dwbopt's frame."""

    name: str
    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    centre_force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    moment: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for key in ("force", "centre_force", "moment"):
            v = tuple(float(x) for x in getattr(self, key))
            if len(v) != 3 or not all(math.isfinite(x) for x in v):
                raise ValueError(f"{key}: needs three finite numbers")
            object.__setattr__(self, key, v)

    def vectors(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.array(self.force), np.array(self.centre_force), np.array(self.moment)


@dataclass(frozen=True)
class Section:
    """A two-force member's section and material, for its margins: a round tube
    (``outer_diameter`` and ``wall``, mm; Young's modulus and yield strength, N/mm² = MPa) and/or
    the static rating of its rod ends (N).  Either part may be missing (None)."""

    outer_diameter: float | None = None
    wall: float | None = None
    youngs_modulus: float | None = None
    yield_strength: float | None = None
    rod_end_rating: float | None = None

    def __post_init__(self) -> None:
        for key in ("outer_diameter", "wall", "youngs_modulus", "yield_strength", "rod_end_rating"):
            v = getattr(self, key)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ValueError(f"{key}: must be a positive number, got {v}")
        tube = (self.outer_diameter, self.wall, self.youngs_modulus, self.yield_strength)
        if any(v is not None for v in tube) and any(v is None for v in tube):
            raise ValueError("a tube needs outer_diameter, wall, youngs_modulus and yield_strength")
        if self.has_tube and 2 * self.wall > self.outer_diameter:
            raise ValueError(f"wall: {self.wall:g} mm is more than the tube's radius")
        if not self.has_tube and self.rod_end_rating is None:
            raise ValueError("a section needs a tube (outer_diameter, wall, youngs_modulus, "
                             "yield_strength) or a rod_end_rating")

    @property
    def has_tube(self) -> bool:
        return self.outer_diameter is not None

    @property
    def area(self) -> float:
        """A = π/4 (D² − d²)."""
        d = self.outer_diameter - 2 * self.wall
        return math.pi / 4 * (self.outer_diameter ** 2 - d ** 2)

    @property
    def second_moment(self) -> float:
        """I = π/64 (D⁴ − d⁴)."""
        d = self.outer_diameter - 2 * self.wall
        return math.pi / 64 * (self.outer_diameter ** 4 - d ** 4)


@dataclass(frozen=True)
class CarLoads:
    """The car data a vehicle case needs (kg, mm, fractions): ``mass``, ``front_weight`` (the
    front axle's share of the weight), ``cg_height``, ``wheelbase``, ``track`` (this axle's),
    ``front_lateral_transfer`` (the front axle's share of the lateral load transfer),
    ``front_brake`` and ``front_drive`` (shares of the braking and drive forces), ``brakes``
    (outboard or inboard), ``axle`` (front or rear: which axle the corner is on)."""

    mass: float
    front_weight: float
    cg_height: float
    wheelbase: float
    track: float
    front_lateral_transfer: float
    front_brake: float
    front_drive: float
    brakes: str = "outboard"
    axle: str = "front"

    def __post_init__(self) -> None:
        for key in ("mass", "cg_height", "wheelbase", "track"):
            if not (math.isfinite(getattr(self, key)) and getattr(self, key) > 0):
                raise ValueError(f"{key}: must be a positive number, got {getattr(self, key)}")
        for key in ("front_weight", "front_lateral_transfer", "front_brake", "front_drive"):
            if not 0 <= getattr(self, key) <= 1:
                raise ValueError(f"{key}: a fraction must be within [0, 1], got {getattr(self, key)}")
        if self.brakes not in ("outboard", "inboard"):
            raise ValueError(f"brakes: {self.brakes!r} is not outboard or inboard")
        if self.axle not in ("front", "rear"):
            raise ValueError(f"axle: {self.axle!r} is not front or rear")

    def _share(self, front: float) -> float:
        return front if self.axle == "front" else 1.0 - front

    def case(self, name: str, longitudinal_g: float = 0.0, lateral_g: float = 0.0,
             vertical_g: float = 1.0, side: float = 1.0) -> LoadCase:
        """The corner's forces under the accelerations (see the module's text); ``side``: σ,
        +1 for a left corner (outboard +X), −1 for a right one."""
        weight = self.mass * G
        w_a = self._share(self.front_weight)
        pitch = weight * longitudinal_g * self.cg_height / self.wheelbase
        axle_load = vertical_g * weight * w_a + (pitch if self.axle == "front" else -pitch)
        transfer = (self._share(self.front_lateral_transfer) * weight * lateral_g
                    * self.cg_height / self.track)
        fz = axle_load / 2 + transfer
        # The axle's lateral force shared by vertical load; towards the turn's centre.
        lateral = weight * lateral_g * w_a * (fz / axle_load if axle_load else 0.5)
        contact = np.array([-side * lateral, 0.0, fz])
        centre = np.zeros(3)
        if longitudinal_g > 0:
            brake = weight * longitudinal_g * self._share(self.front_brake) / 2
            (contact if self.brakes == "outboard" else centre)[1] += brake
        elif longitudinal_g < 0:
            centre[1] -= weight * -longitudinal_g * self._share(self.front_drive) / 2
        return LoadCase(name, tuple(contact), tuple(centre))


@dataclass(frozen=True)
class LoadSet:
    """A problem's loads: its cases and the sections of the members whose margins it asks for
    ((member, section) pairs)."""

    cases: tuple[LoadCase, ...]
    sections: tuple[tuple[str, Section], ...] = ()

    def __post_init__(self) -> None:
        names = [c.name for c in self.cases]
        if not names:
            raise ValueError("cases: needs at least one load case")
        if len(set(names)) != len(names):
            raise ValueError("cases: two cases have one name")
        object.__setattr__(self, "sections", tuple(sorted(dict(self.sections).items())))

    def case(self, name: str) -> LoadCase:
        return next(c for c in self.cases if c.name == name)

    @property
    def case_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.cases)
