"""The corner's layout as an immutable value: hardpoints and wheel data.

A changed layout is a new value (:meth:`Layout.with_coordinates`, :meth:`Layout.with_params`,
:meth:`Layout.replace`); reading and writing files is the io layer's business.
Angles are degrees here, as in files; the parameter vector holds radians.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from .parameters import AXES, CORNER, POINT_NAMES


def _frozen_point(value: object) -> np.ndarray:
    arr = np.array(value, dtype=float).ravel()
    if arr.shape != (3,):
        raise ValueError(f"a point needs 3 coordinates, got {arr.size}")
    arr.setflags(write=False)
    return arr


@dataclasses.dataclass(frozen=True, eq=False)
class Layout:
    """One corner: hardpoints in mm, static toe/camber in degrees, tyre radii in mm."""

    name: str
    hardpoints: Mapping[str, np.ndarray]
    spindle_length: float
    static_toe: float
    static_camber: float
    tire_radius: float
    tire_diameter: float | None = None
    description: str = ""
    source: str = ""        # where it was read from, for reports (not part of the value)

    def __post_init__(self) -> None:
        missing = [n for n in POINT_NAMES if n not in self.hardpoints]
        unknown = [n for n in self.hardpoints if n not in POINT_NAMES]
        if missing or unknown:
            raise ValueError(f"hardpoints: missing {missing}, unknown {unknown}")
        frozen = {n: _frozen_point(self.hardpoints[n]) for n in POINT_NAMES}
        object.__setattr__(self, "hardpoints", MappingProxyType(frozen))
        for key in ("spindle_length", "static_toe", "static_camber", "tire_radius"):
            object.__setattr__(self, key, float(getattr(self, key)))
        if self.tire_diameter is not None:
            object.__setattr__(self, "tire_diameter", float(self.tire_diameter))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Layout):
            return NotImplemented
        return (self.name == other.name and self.tire_diameter == other.tire_diameter
                and bool(np.array_equal(self.params(), other.params())))

    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def params(self) -> np.ndarray:
        """The model's parameter vector (:data:`dwbopt.model.parameters.CORNER`)."""
        return CORNER.pack({**self.hardpoints, "spindle_length": self.spindle_length,
                            "static_toe": math.radians(self.static_toe),
                            "static_camber": math.radians(self.static_camber),
                            "tire_radius": self.tire_radius})

    def with_params(self, params: np.ndarray, name: str | None = None) -> Layout:
        """A new layout with every hardpoint and wheel datum taken from ``params``."""
        v = CORNER.unpack(params)
        return dataclasses.replace(
            self, name=name or self.name, hardpoints={n: v[n] for n in POINT_NAMES},
            spindle_length=v["spindle_length"], static_toe=math.degrees(v["static_toe"]),
            static_camber=math.degrees(v["static_camber"]), tire_radius=v["tire_radius"])

    def coordinate(self, name: str) -> float:
        """The value of ``point.axis`` (mm)."""
        point, axis = name.split(".")
        return float(self.hardpoints[point][AXES.index(axis)])

    def with_coordinates(self, values: Mapping[str, object]) -> Layout:
        """A new layout with ``point.axis: value`` or whole ``point: [x, y, z]`` changed."""
        hp = {n: np.array(v) for n, v in self.hardpoints.items()}
        for key, value in values.items():
            if "." in key:
                point, axis = key.split(".")
                hp[point][AXES.index(axis)] = float(value)
            else:
                hp[key] = np.asarray(value, dtype=float)
        return dataclasses.replace(self, hardpoints=hp)

    def replace(self, **changes: object) -> Layout:
        return dataclasses.replace(self, **changes)
