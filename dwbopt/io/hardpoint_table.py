"""Hardpoint tables in and out of CAD: CSV, XLSX (openpyxl) or YAML, chosen by suffix.

A table holds one corner: its points in the team's frame (``dwbopt``, ``iso8855``, ``sae`` or
``lotus``) relative to the team's origin (given in dwbopt's frame), and the wheel data.  The
axis maps, v_frame = M·(v_dwbopt − origin):

* ``dwbopt``: X to the left, Y rearward, Z up (this tool's frame);
* ``iso8855`` (and open-kinematics): X forward, Y to the left, Z up;
* ``sae`` (J670): X forward, Y to the right, Z down;
* ``lotus`` (SHARK): X rearward, Y to the right, Z up.

Point names: dwbopt's, or on import the aliases of other tools (Lotus SHARK's point names and
numbers, open-kinematics' upper-case names).  Writing at enough decimals and reading back gives
the same corner (the maps are signed permutations: exact).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import yaml

from ..errors import InputError
from ..model.layout import Layout, spindle_direction
from ..model.parameters import POINT_NAMES
from . import schema
from .layout_file import check_corner, inside, parse_corner
from .yamlio import Document, load_yaml

FRAMES: dict[str, np.ndarray] = {
    "dwbopt": np.eye(3),
    "iso8855": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "sae": np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),
    "lotus": np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
}

#: Other tools' names for dwbopt's points (compared without case, spaces or underscores).
ALIASES: dict[str, str] = {
    # Lotus SHARK: point numbers and names (double wishbone, damper to the lower wishbone).
    "1": "lower_front_pivot", "lower wishbone front pivot": "lower_front_pivot",
    "2": "lower_rear_pivot", "lower wishbone rear pivot": "lower_rear_pivot",
    "3": "lower_ball_joint", "lower wishbone outer ball joint": "lower_ball_joint",
    "5": "upper_front_pivot", "upper wishbone front pivot": "upper_front_pivot",
    "6": "upper_rear_pivot", "upper wishbone rear pivot": "upper_rear_pivot",
    "7": "upper_ball_joint", "upper wishbone outer ball joint": "upper_ball_joint",
    "8": "damper_arm", "damper wishbone end": "damper_arm",
    "9": "damper_body", "damper body end": "damper_body",
    "11": "tie_rod_outer", "outer track rod ball joint": "tie_rod_outer",
    "12": "tie_rod_inner", "inner track rod ball joint": "tie_rod_inner",
    "18": "spindle_point", "wheel spindle point": "spindle_point",
    "19": "wheel_centre", "wheel centre point": "wheel_centre",
    # open-kinematics
    "lower_wishbone_inboard_front": "lower_front_pivot",
    "lower_wishbone_inboard_rear": "lower_rear_pivot",
    "lower_wishbone_outboard": "lower_ball_joint",
    "upper_wishbone_inboard_front": "upper_front_pivot",
    "upper_wishbone_inboard_rear": "upper_rear_pivot",
    "upper_wishbone_outboard": "upper_ball_joint",
    "trackrod_outboard": "tie_rod_outer", "trackrod_inboard": "tie_rod_inner",
    "axle_inboard": "spindle_point", "wheel_center": "wheel_centre",
    "pushrod_outboard": "rod_outboard", "pushrod_inboard": "rod_inboard",
    "strut_top": "damper_body", "strut_bottom": "damper_arm",
    "arb_u_bar_axis_a": "arb_axis_a", "arb_u_bar_axis_b": "arb_axis_b",
    "droplink_u_bar": "arb_lever", "droplink_rocker": "droplink_end",
}
#: Rows other tools write that a dwbopt corner does not use (Lotus' spring pivots, which
#: repeat the damper's here, and its parts' centres of gravity).
IGNORED = {"16", "17", "20", "21", "22", "23", "upper spring pivot point", "lower spring pivot point",
           "part 1 c of g", "part 2 c of g", "part 3 c of g", "part 4 c of g", "axle_outboard"}
WHEEL_KEYS = ("static_toe", "static_camber", "tire_radius", "tire_diameter", "spindle_length")
META_KEYS = ("name", "side", "frame", "origin", "rack_axis")
#: The actuation's settings a table carries with its points (the ``actuation:`` and
#: ``anti_roll_bar:`` blocks' keys).
ACTUATION_KEYS = ("actuation", "damper_on", "rod_on", "spring_rate", "droplink_on")


def _key(name: object) -> str:
    return " ".join(str(name).strip().lower().replace("_", " ").split())


_ALIAS = {_key(k): v for k, v in ALIASES.items()} | {_key(n): n for n in POINT_NAMES} | {
    "wheel centre": "wheel_centre"}
_IGNORED = {_key(k) for k in IGNORED}


def point_name(name: object) -> str | None:
    """dwbopt's name for a table's point name (None: a row dwbopt does not use)."""
    key = _key(name)
    if key in _IGNORED:
        return None
    if key not in _ALIAS:
        raise KeyError(name)
    return _ALIAS[key]


# -- export ---------------------------------------------------------------------------------

def _round(value: float, decimals: int) -> float:
    v = round(float(value), decimals) + 0.0
    return int(v) if v == int(v) and abs(v) < 1e12 else v


def table(layout: Layout, frame: str = "dwbopt", origin: tuple[float, float, float] = (0, 0, 0),
          decimals: int = 9) -> dict:
    """The corner as plain data: ``meta``, ``points`` (name → [x, y, z] in ``frame``) and
    ``wheel``.  Free coordinates of a solution (its ``packaging`` box) are rounded towards the
    inside of their box, never out of it."""
    matrix, o = FRAMES[frame], np.asarray(origin, dtype=float)
    values = {n: np.array(v, dtype=float) for n, v in layout.hardpoints.items()}
    for name, (lo, hi) in layout.packaging.items():
        point, axis = name.split(".")
        i = "xyz".index(axis)
        values[point][i] = inside(values[point][i], lo, hi, decimals)
    values["wheel_centre"] = layout.wheel_centre
    points = {n: [_round(c, decimals) for c in matrix @ (v - o)] for n, v in values.items()}
    wheel = {"static_toe": layout.static_toe, "static_camber": layout.static_camber,
             "tire_radius": layout.tire_radius}
    if layout.tire_diameter is not None:
        wheel["tire_diameter"] = layout.tire_diameter
    wheel = {k: _round(v, decimals) for k, v in wheel.items()}
    meta = {"name": layout.name, "side": layout.side, "frame": frame,
            "origin": [_round(c, decimals) for c in o],
            "rack_axis": [_round(c, 12) for c in matrix @ np.asarray(layout.rack_axis)]}
    act = layout.actuation
    if act.rocker:
        meta |= {"actuation": act.type, "rod_on": act.rod_on}
    elif act.damper_on != "lower_arm":
        meta["damper_on"] = act.damper_on
    if act.spring_rate is not None:
        meta["spring_rate"] = act.spring_rate
    if layout.has("anti_roll_bar"):
        meta["droplink_on"] = act.droplink_on
    return {"meta": meta, "points": points, "wheel": wheel}


def write_table(layout: Layout, path: Path, frame: str = "dwbopt",
                origin: tuple[float, float, float] = (0, 0, 0), decimals: int = 9) -> None:
    data = table(layout, frame, origin, decimals)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        return
    # CSV and XLSX hold the same two tables: the points, then key-value rows.
    points = [["point", "x_mm", "y_mm", "z_mm"]] + [[n, *xyz] for n, xyz in data["points"].items()]
    keys = [["key", "value"]] + [[k, ",".join(map(str, v)) if isinstance(v, list) else v]
                                 for k, v in {**data["meta"], **data["wheel"]}.items()]
    if suffix == ".csv":
        with open(path, "w", newline="", encoding="utf-8") as fh:
            csv.writer(fh).writerows(points + [[]] + keys)
    elif suffix == ".xlsx":
        from openpyxl import Workbook

        book = Workbook()
        sheets = [book.active, book.create_sheet("wheel")]
        sheets[0].title = "hardpoints"
        for sheet, rows in zip(sheets, (points, keys), strict=True):
            for row in rows:
                sheet.append(row)
        book.save(path)
    else:
        raise ValueError(f"unknown table format '{path.suffix}'")


# -- import ---------------------------------------------------------------------------------

def _rows(path: Path) -> tuple[list[list], list[list]]:
    """(point rows, key-value rows) of a CSV or XLSX table."""
    if path.suffix.lower() == ".csv":
        with open(path, newline="", encoding="utf-8-sig") as fh:
            rows = [r for r in csv.reader(fh)]
    else:
        from openpyxl import load_workbook

        book = load_workbook(path, read_only=True, data_only=True)
        rows = [list(r) for r in book[book.sheetnames[0]].iter_rows(values_only=True)]
        if len(book.sheetnames) > 1:
            rows += [[]] + [list(r) for r in book[book.sheetnames[1]].iter_rows(values_only=True)]
    points, keys, part = [], [], "points"
    for r in rows:
        cells = ["" if c is None else c for c in r]
        if not any(str(c).strip() for c in cells):
            continue
        head = _key(cells[0])
        if head in ("point", "name") and len(cells) >= 4:
            part = "points"
            continue
        if head == "key":
            part = "keys"
            continue
        (points if part == "points" and len(cells) >= 4 and str(cells[1]).strip() else keys).append(cells)
    return points, keys


def _vector(where: str, key: str, text: object, expected: str) -> np.ndarray:
    """Three numbers from a table's ``key`` row: a list (YAML) or "x,y,z" (CSV, XLSX)."""
    values = text if isinstance(text, list) else str(text).split(",")
    try:
        vector = np.array([float(v) for v in values])
    except (TypeError, ValueError):
        raise InputError(where, key, f"expected {expected}, got {text!r}") from None
    if vector.shape != (3,):
        raise InputError(where, key, f"expected {expected}, got {text!r}")
    return vector


def read_table(path: str | Path, frame: str | None = None,
               origin: tuple[float, float, float] | None = None) -> Layout:
    """A corner from a hardpoint table; ``frame`` and ``origin`` override the table's own."""
    path = Path(path)
    where = str(path)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        doc = load_yaml(path)
        data = schema.check_keys(doc, (), doc.data, ("points",), ("meta", "wheel"))
        raw_points = data["points"]
        if not isinstance(raw_points, dict):
            raise doc.error(("points",), f"expected a mapping name: [x, y, z], got "
                            f"{schema.describe(raw_points)}")
        points = [[k, *schema.vector3(doc, ("points", k), v)] for k, v in raw_points.items()]
        keys = [[k, v] for part in ("meta", "wheel") for k, v in (data.get(part) or {}).items()]
    elif suffix in (".csv", ".xlsx"):
        points, keys = _rows(path)
    else:
        raise InputError(where, "file", f"unknown table format '{path.suffix}' (.csv, .xlsx or .yaml)")
    info: dict[str, object] = {}
    for row in keys:
        k = _key(row[0]).replace(" ", "_")
        known = META_KEYS + ACTUATION_KEYS + WHEEL_KEYS
        if k not in known:
            raise InputError(where, str(row[0]), f"unknown key (known: {', '.join(known)})")
        info[k] = row[1] if len(row) > 1 else ""
    frame = frame or str(info.get("frame") or "dwbopt")
    if frame not in FRAMES:
        raise InputError(where, "frame", f"'{frame}' is not one of {', '.join(FRAMES)}")
    if origin is None:
        origin = tuple(_vector(where, "origin", info.get("origin") or "0,0,0", "x,y,z in mm"))
    inverse, o = FRAMES[frame].T, np.asarray(origin, dtype=float)
    hardpoints: dict[str, list[float]] = {}
    for row in points:
        try:
            name = point_name(row[0])
        except KeyError:
            raise InputError(where, str(row[0]), "is not a point dwbopt knows (its names, Lotus' "
                             "names and numbers, open-kinematics' names)") from None
        if name is None:
            continue
        try:
            xyz = np.array([float(v) for v in row[1:4]])
        except (TypeError, ValueError):
            raise InputError(where, str(row[0]), f"expected three numbers, got {row[1:4]}") from None
        if name in hardpoints:
            raise InputError(where, str(row[0]), f"gives {name} twice")
        hardpoints[name] = (inverse @ xyz + o).tolist()
    side = str(info.get("side") or ("left" if hardpoints.get("lower_ball_joint", [1])[0] >= 0 else "right"))
    corner: dict = {"side": side, "hardpoints": {k: v for k, v in hardpoints.items()
                                                 if k not in ("wheel_centre", "spindle_point")}}
    if "wheel_centre" not in hardpoints:
        if "spindle_point" not in hardpoints or "spindle_length" not in info:
            raise InputError(where, "wheel_centre", "the table needs the wheel centre (or the "
                             "spindle point and spindle_length)")
        corner["hardpoints"]["spindle_point"] = hardpoints["spindle_point"]
        corner["spindle_length"] = float(info["spindle_length"])
    else:
        corner["wheel_centre"] = hardpoints["wheel_centre"]
    for key in ("static_toe", "static_camber"):
        if key in info:
            corner[key] = float(info[key])
    if "static_toe" not in corner or "static_camber" not in corner:
        if "spindle_point" not in hardpoints or "wheel_centre" not in hardpoints:
            raise InputError(where, "static_toe", "give static_toe and static_camber, or both the "
                             "spindle point and the wheel centre (they set the spindle axis)")
        axis = np.subtract(hardpoints["wheel_centre"], hardpoints["spindle_point"])
        axis /= np.linalg.norm(axis)
        sign = 1.0 if side == "left" else -1.0
        corner.setdefault("static_toe", math.degrees(math.atan2(-axis[1], sign * axis[0])))
        corner.setdefault("static_camber", math.degrees(math.atan2(-axis[2], math.hypot(axis[0], axis[1]))))
    if "wheel_centre" in corner and "spindle_point" in hardpoints:
        # Both given: keep the table's spindle point on the axis the angles set.
        s = spindle_direction(corner["static_toe"], corner["static_camber"], side)
        length = float(np.dot(np.subtract(hardpoints["wheel_centre"], hardpoints["spindle_point"]), s))
        if length > 1.0:
            centre = np.asarray(hardpoints["wheel_centre"])
            corner["hardpoints"]["spindle_point"] = (centre - length * s).tolist()
            corner["spindle_length"] = length
            del corner["wheel_centre"]
    for key in ("tire_radius", "tire_diameter"):
        if key in info and str(info[key]).strip():
            corner[key] = float(info[key])
    if "tire_radius" not in corner:
        raise InputError(where, "tire_radius", "the table needs the loaded tyre radius (tire_radius)")
    if "rack_axis" in info:
        corner["rack_axis"] = (inverse @ _vector(where, "rack_axis", info["rack_axis"], "x,y,z")).tolist()
    block = {("type" if k == "actuation" else k): info[k]
             for k in ("actuation", "damper_on", "rod_on", "spring_rate") if k in info}
    if "spring_rate" in block:
        block["spring_rate"] = float(block["spring_rate"])
    if block:
        corner["actuation"] = block
    if "droplink_on" in info:
        corner["anti_roll_bar"] = {"droplink_on": info["droplink_on"]}
    name = str(info.get("name") or path.stem)
    doc = Document(path, {"corner": corner}, {})
    layout = parse_corner(doc, ("corner",), corner, name)
    check_corner(doc, ("corner",), layout)
    return layout
