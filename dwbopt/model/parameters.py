"""The named parameter spec: which slice of the model's parameter vector ``p`` holds what.

The symbolic model reads every hardpoint and every piece of wheel data by name from one
spec, never by position, so that a new point (a rocker pivot, the other corner of an axle)
is one more entry here and nowhere else.

Body frame O-XYZ (paper, ch. 3.1): origin on the vehicle centreline, X outboard (left),
Y rearward, Z up, millimetres.  Angles are radians inside ``p``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

#: Hardpoint names in file order, with the paper's symbols and what they are.
HARDPOINTS: tuple[tuple[str, str, str], ...] = (
    ("lower_rear_pivot", "A_L", "lower arm rear (body) pivot"),
    ("lower_ball_joint", "B_L", "lower ball joint"),
    ("lower_front_pivot", "C_L", "lower arm front (body) pivot"),
    ("upper_rear_pivot", "A_U", "upper arm rear (body) pivot"),
    ("upper_ball_joint", "B_U", "upper ball joint"),
    ("upper_front_pivot", "C_U", "upper arm front (body) pivot"),
    ("tie_rod_outer", "K", "outer tie-rod (knuckle-arm) ball joint"),
    ("tie_rod_inner", "S_B", "inner tie-rod ball joint at the rack end"),
    ("spindle_point", "W'", "spindle point, where kingpin and spindle cross"),
    ("damper_body", "E_U", "spring/damper body mount"),
    ("damper_arm", "E_L", "spring/damper moving end: on the lower arm (the paper's), or on the "
     "member the actuation names"),
    ("rod_outboard", "", "pushrod/pullrod outboard end, on the member the actuation names"),
    ("rod_inboard", "", "pushrod/pullrod inboard end, on the rocker"),
    ("rocker_axis_a", "", "rocker pivot axis, first body point"),
    ("rocker_axis_b", "", "rocker pivot axis, second body point (turning right-handed a → b)"),
    ("spring_body", "", "separate spring's body mount"),
    ("spring_arm", "", "separate spring's moving end, on the damper's member"),
    ("arb_axis_a", "", "anti-roll bar's axis, first body point"),
    ("arb_axis_b", "", "anti-roll bar's axis, second body point (turning right-handed a → b)"),
    ("arb_lever", "", "anti-roll bar lever end (the drop link's upper joint), on the bar"),
    ("droplink_end", "", "drop link's lower joint, on the member the bar names"),
    # A five-link's outer joints (a double wishbone's stand-ins: its ball joints).
    ("upper_front_outer", "", "five-link: upper front link's joint on the upright"),
    ("upper_rear_outer", "", "five-link: upper rear link's joint on the upright"),
    ("lower_front_outer", "", "five-link: lower front link's joint on the upright"),
    ("lower_rear_outer", "", "five-link: lower rear link's joint on the upright"),
    # A MacPherson strut's top mount on the body and a second point of its axis on the upright.
    ("strut_top", "", "MacPherson: the strut's top mount on the body (the steering axis' top)"),
    ("strut_lower", "", "MacPherson: a point of the strut's axis on the upright, below the top"),
)
POINT_NAMES: tuple[str, ...] = tuple(name for name, _, _ in HARDPOINTS)
#: The parts' points a corner may leave out, in groups given whole or not at all; what needs a
#: group left out is absent from every table (finite stand-ins fill the parameter vector).
#: Which other points a corner gives depends on its type (:mod:`dwbopt.model.points`).
OPTIONAL_GROUPS: dict[str, tuple[str, ...]] = {
    "damper": ("damper_body", "damper_arm"),
    "rocker": ("rod_outboard", "rod_inboard", "rocker_axis_a", "rocker_axis_b"),
    "spring": ("spring_body", "spring_arm"),
    "anti_roll_bar": ("arb_axis_a", "arb_axis_b", "arb_lever", "droplink_end"),
}
OPTIONAL_POINTS: tuple[str, ...] = tuple(n for group in OPTIONAL_GROUPS.values() for n in group)
AXES: tuple[str, ...] = ("x", "y", "z")

#: Scalar wheel data: name, the paper's symbol, unit inside ``p``.
WHEEL_DATA: tuple[tuple[str, str, str], ...] = (
    ("spindle_length", "SW", "mm"),
    ("static_toe", "δ0", "rad"),
    ("static_camber", "γ0", "rad"),
    ("tire_radius", "R_T", "mm"),
)

#: Settings of the corner and its car that the characteristics read: the rack's direction, the
#: side (+1 left, −1 right, so that one expression serves both), the definitions chosen
#: (0/1 flags) and the vehicle data (NaN when the layout has no ``vehicle:`` block).
SETTINGS: tuple[tuple[str, int, str, str], ...] = (
    ("rack_axis", 3, "a_rs", "-"),
    ("side", 1, "σ", "-"),
    ("stroke_at_contact", 1, "", "-"),
    ("camber_front_view", 1, "", "-"),
    ("wheelbase", 1, "WB", "mm"),
    ("cg_height", 1, "h", "mm"),
    ("front_brake_fraction", 1, "f_b", "-"),
    ("front_drive_fraction", 1, "f_d", "-"),
    ("brakes_inboard", 1, "", "-"),
    ("rear_axle", 1, "", "-"),
    ("rack_travel_per_revolution", 1, "c_rs", "mm"),
    # The actuation's members as 0/1 flags (all 0: the lower arm), and the spring's rate.
    ("damper_on_upper_arm", 1, "", "-"),
    ("damper_on_upright", 1, "", "-"),
    ("damper_on_rocker", 1, "", "-"),
    ("rod_on_upper_arm", 1, "", "-"),
    ("rod_on_upright", 1, "", "-"),
    ("droplink_on_upper_arm", 1, "", "-"),
    ("droplink_on_upright", 1, "", "-"),
    ("droplink_on_rocker", 1, "", "-"),
    ("spring_rate", 1, "k", "N/mm"),
    ("separate_spring", 1, "", "-"),
)


#: The body pickups a bushing may sit at (:mod:`dwbopt.model.bushings`), each with a radial and
#: an axial rate in the parameter vector (N/mm; 0 where the layout has no such bushing, or one
#: given by a stiffness matrix): what a design may free as ``bushings.PICKUP.radial``.
BUSHED_PICKUPS: tuple[str, ...] = (
    "lower_front_pivot", "lower_rear_pivot", "upper_front_pivot", "upper_rear_pivot",
    "tie_rod_inner", "damper_body", "spring_body", "strut_top")
RATES: tuple[str, ...] = ("radial", "axial")


def rate_name(pickup: str, rate: str) -> str:
    """A bushing rate's name in the parameter vector and in a problem's ``design:``."""
    return f"bushings.{pickup}.{rate}"


@dataclass(frozen=True)
class Field:
    """One named block of the parameter vector."""

    name: str
    offset: int
    size: int
    symbol: str
    unit: str
    kind: str = "point"      # "point" (a hardpoint), "wheel" (wheel data), "rate" (a
    #                          bushing's) or "setting"

    @property
    def slice(self) -> slice:
        return slice(self.offset, self.offset + self.size)


class ParameterSpec:
    """Named slices of a parameter vector: points (3 entries) and scalars (1 entry)."""

    def __init__(self, fields: Sequence[tuple[str, int, str, str, str]]):
        built, offset = [], 0
        for name, size, symbol, unit, kind in fields:
            built.append(Field(name, offset, size, symbol, unit, kind))
            offset += size
        self.fields: tuple[Field, ...] = tuple(built)
        self.size = offset
        self._by_name = {f.name: f for f in self.fields}

    def __contains__(self, name: str) -> bool:
        return name in self._by_name

    def field(self, name: str) -> Field:
        return self._by_name[name]

    def get(self, p, name: str):
        """The entries of ``name`` in ``p`` (a CasADi expression or a numpy array); a scalar
        field gives its one entry."""
        f = self._by_name[name]
        return p[f.offset] if f.size == 1 else p[f.slice]

    def index(self, coordinate: str) -> int:
        """Index of ``point.axis`` (or of a scalar field) in the parameter vector."""
        if coordinate in self._by_name and self._by_name[coordinate].size == 1:
            return self._by_name[coordinate].offset
        if "." in coordinate:
            point, axis = coordinate.split(".")
            return self._by_name[point].offset + AXES.index(axis)
        f = self._by_name[coordinate]
        if f.size != 1:
            raise KeyError(f"{coordinate} is a point; name one axis ({coordinate}.x)")
        return f.offset

    def points(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields if f.kind == "point")

    def design_fields(self) -> tuple[Field, ...]:
        """The hardpoints and the wheel data (not the bushings' rates, not the settings)."""
        return tuple(f for f in self.fields if f.kind in ("point", "wheel"))

    def coordinates(self) -> tuple[str, ...]:
        """Every ``point.axis`` name, in vector order."""
        return tuple(f"{p}.{a}" for p in self.points() for a in AXES)

    def pack(self, values: Mapping[str, object]) -> np.ndarray:
        """A parameter vector from a value per field name (every field must be given)."""
        p = np.empty(self.size)
        for f in self.fields:
            p[f.slice] = np.asarray(values[f.name], dtype=float).ravel()
        return p

    def unpack(self, p: np.ndarray) -> dict[str, np.ndarray | float]:
        p = np.asarray(p, dtype=float).ravel()
        return {f.name: float(p[f.offset]) if f.size == 1 else p[f.slice].copy() for f in self.fields}


#: The corner's parameter vector: the hardpoints, the wheel data, then the settings.
CORNER = ParameterSpec([(name, 3, symbol, "mm", "point") for name, symbol, _ in HARDPOINTS]
                       + [(name, 1, symbol, unit, "wheel") for name, symbol, unit in WHEEL_DATA]
                       + [(*setting, "setting") for setting in SETTINGS]
                       + [(rate_name(pickup, rate), 1, "", "N/mm", "rate")
                          for pickup in BUSHED_PICKUPS for rate in RATES])


def is_rate(name: object) -> bool:
    """Whether ``name`` is a bushing's rate in :data:`CORNER`, ``bushings.PICKUP.radial`` or
    ``.axial``."""
    return isinstance(name, str) and name in CORNER and CORNER.field(name).kind == "rate"
