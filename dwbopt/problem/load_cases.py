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
