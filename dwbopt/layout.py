"""The corner's layout: hardpoints and wheel data, read from and written to YAML.

Body frame O-XYZ (paper, ch. 3.1): origin on the vehicle centreline, X outboard (left),
Y rearward, Z up, millimetres.  The modelled corner is the left front wheel.  Angles are
degrees in files and radians inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from . import schema
from .yamlio import Document, load_yaml

#: Hardpoint names in file order, with the paper's symbols.
HARDPOINTS: tuple[tuple[str, str], ...] = (
    ("lower_rear_pivot", "A_L"),
    ("lower_ball_joint", "B_L"),
    ("lower_front_pivot", "C_L"),
    ("upper_rear_pivot", "A_U"),
    ("upper_ball_joint", "B_U"),
    ("upper_front_pivot", "C_U"),
    ("tie_rod_outer", "K"),
    ("tie_rod_inner", "S_B"),
    ("spindle_point", "W'"),
    ("damper_body", "E_U"),
    ("damper_arm", "E_L"),
)
POINT_NAMES: tuple[str, ...] = tuple(name for name, _ in HARDPOINTS)
AXES = ("x", "y", "z")

#: Scalar wheel data in the parameter vector, after the 33 coordinates.
SCALARS: tuple[str, ...] = ("spindle_length", "static_toe", "static_camber", "tire_radius")
N_PARAMS = 3 * len(POINT_NAMES) + len(SCALARS)


def coordinate_index(point: str, axis: str) -> int:
    """Index of ``point.axis`` in the parameter vector."""
    return 3 * POINT_NAMES.index(point) + AXES.index(axis)


@dataclass
class Layout:
    """One corner: hardpoints in mm, static toe/camber in degrees, tyre radii in mm."""

    name: str
    hardpoints: dict[str, np.ndarray]
    spindle_length: float
    static_toe: float
    static_camber: float
    tire_radius: float
    tire_diameter: float | None = None
    description: str = ""   # written to the file
    path: str = ""          # where it was read from (not written)

    def params(self) -> np.ndarray:
        """The model's parameter vector: 33 coordinates, SW, toe0 and camber0 (rad), R_T."""
        coords = np.concatenate([self.hardpoints[n] for n in POINT_NAMES])
        scalars = [self.spindle_length, math.radians(self.static_toe),
                   math.radians(self.static_camber), self.tire_radius]
        return np.concatenate([coords, scalars]).astype(float)

    def with_params(self, params: np.ndarray, name: str | None = None) -> Layout:
        """A copy with the coordinates of ``params`` (scalars are kept from ``params`` too)."""
        p = np.asarray(params, dtype=float).ravel()
        hp = {n: p[3 * i:3 * i + 3].copy() for i, n in enumerate(POINT_NAMES)}
        return Layout(name or self.name, hp, float(p[33]), math.degrees(p[34]),
                      math.degrees(p[35]), float(p[36]), self.tire_diameter, self.description,
                      self.path)

    def to_dict(self) -> dict:
        corner: dict = {"hardpoints": {n: [_clean(v) for v in self.hardpoints[n]]
                                       for n in POINT_NAMES}}
        corner["spindle_length"] = _clean(self.spindle_length)
        corner["static_toe"] = _clean(self.static_toe)
        corner["static_camber"] = _clean(self.static_camber)
        corner["tire_radius"] = _clean(self.tire_radius)
        if self.tire_diameter is not None:
            corner["tire_diameter"] = _clean(self.tire_diameter)
        out: dict = {"name": self.name}
        if self.description:
            out["description"] = self.description
        out["corner"] = corner
        return out

    def to_yaml(self) -> str:
        return _dump(self.to_dict())


def _clean(value: float) -> float | int:
    """Round off binary noise so files stay readable, keeping 1e-9 mm."""
    v = round(float(value), 9)
    return int(v) if v == int(v) and abs(v) < 1e12 else v


class _FlowListDumper(yaml.SafeDumper):
    pass


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowListDumper.add_representer(list, _represent_list)


def _dump(data: dict) -> str:
    return yaml.dump(data, Dumper=_FlowListDumper, sort_keys=False, width=100)


CORNER_REQUIRED = ("hardpoints", "spindle_length", "static_toe", "static_camber", "tire_radius")
CORNER_OPTIONAL = ("tire_diameter",)


def parse_corner(doc: Document, keypath: tuple, corner: object, name: str) -> Layout:
    """Validate a ``corner:`` block (at ``keypath`` in ``doc``) into a Layout."""
    corner = schema.check_keys(doc, keypath, corner, CORNER_REQUIRED, CORNER_OPTIONAL)
    hp_raw = schema.check_keys(doc, keypath + ("hardpoints",), corner["hardpoints"], POINT_NAMES)
    hp = {n: np.array(schema.vector3(doc, keypath + ("hardpoints", n), hp_raw[n]))
          for n in POINT_NAMES}
    sw = schema.number(doc, keypath + ("spindle_length",), corner["spindle_length"], positive=True)
    toe = schema.number(doc, keypath + ("static_toe",), corner["static_toe"])
    camber = schema.number(doc, keypath + ("static_camber",), corner["static_camber"])
    for key, value in (("static_toe", toe), ("static_camber", camber)):
        if abs(value) >= 45:
            raise doc.error(keypath + (key,), f"{value:g} deg is not a static alignment angle "
                            "(degrees expected, |angle| < 45)")
    rt = schema.number(doc, keypath + ("tire_radius",), corner["tire_radius"], positive=True)
    dt = None
    if "tire_diameter" in corner:
        dt = schema.number(doc, keypath + ("tire_diameter",), corner["tire_diameter"], positive=True)
        if dt < 2 * rt:
            raise doc.error(keypath + ("tire_diameter",),
                            f"{dt:g} mm is smaller than twice the effective radius ({2 * rt:g} mm)")
    return Layout(name, hp, sw, toe, camber, rt, dt, path=str(doc.path))


def read_layout(path: str | Path) -> Layout:
    """Read and validate a layout file (``name``, ``corner``; ``description`` optional)."""
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, ("corner",), ("name", "description"))
    name = schema.text(doc, ("name",), data["name"]) if "name" in data else Path(path).stem
    layout = parse_corner(doc, ("corner",), data["corner"], name)
    from .checks import check_layout  # here, so that every layout read is a linkage

    check_layout(layout, str(path), doc=doc)
    layout.description = str(data.get("description", ""))
    return layout
