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

from ..errors import InputError, did_you_mean
from ..model.layout import Layout, spindle_direction
from ..model.parameters import POINT_NAMES
from ..model.points import CORNER_TYPES, required_points
from . import schema
from .layout_file import check_corner, inside, layout_dict, parse_corner, with_car
from .yamlio import Document, load_yaml

#: A table's point that is not one of the model's: the rocker's pivot, with ``rocker_axis``.
ROCKER_PIVOT = "rocker_pivot"
#: How far along its axis the second rocker axis point is put (any length gives one axis).
ROCKER_AXIS_MM = 100.0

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
    # A rocker as teams give it: one pivot point, and the axis direction as the key
    # ``rocker_axis`` (see read_table).
    "rocker_pivot": ROCKER_PIVOT, "rocker pivot": ROCKER_PIVOT, "bellcrank pivot": ROCKER_PIVOT,
    "bell crank pivot": ROCKER_PIVOT,
}
#: Rows other tools write that a dwbopt corner does not use (Lotus' spring pivots, which
#: repeat the damper's here, and its parts' centres of gravity).
IGNORED = {"16", "17", "20", "21", "22", "23", "upper spring pivot point", "lower spring pivot point",
           "part 1 c of g", "part 2 c of g", "part 3 c of g", "part 4 c of g", "axle_outboard"}
WHEEL_KEYS = ("static_toe", "static_camber", "tire_radius", "tire_diameter", "spindle_length")
META_KEYS = ("name", "type", "side", "frame", "origin", "rack_axis", "rocker_axis")
#: A layout file's blocks of the whole car, kept through a table: ``vehicle.wheelbase`` rows
#: in CSV and XLSX, ``vehicle:`` mappings in YAML.
CAR_BLOCKS = ("vehicle", "conventions")
#: The actuation's settings a table carries with its points (the ``actuation:`` and
#: ``anti_roll_bar:`` blocks' keys).
ACTUATION_KEYS = ("actuation", "damper_on", "rod_on", "spring_rate", "droplink_on", "bar_rate")


def _key(name: object) -> str:
    return " ".join(str(name).strip().lower().replace("_", " ").split())


_ALIAS = {_key(k): v for k, v in ALIASES.items()} | {_key(n): n for n in POINT_NAMES} | {
    "wheel centre": "wheel_centre"}
#: Every name a table may give a point (for "did you mean").
KNOWN_NAMES = tuple(dict.fromkeys([*POINT_NAMES, "wheel_centre", ROCKER_PIVOT, *ALIASES]))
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
    meta = {"name": layout.name} | ({"type": layout.corner_type}
                                    if layout.corner_type != "double_wishbone" else {})
    meta |= {"side": layout.side, "frame": frame,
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
        if act.bar_rate is not None:
            meta["bar_rate"] = act.bar_rate
    out = {"meta": meta, "points": points, "wheel": wheel}
    # The car's blocks as a layout file writes them, so that an import gives them back.
    return out | {k: v for k, v in layout_dict(layout).items() if k in CAR_BLOCKS}


def write_table(layout: Layout, path: Path, frame: str = "dwbopt",
                origin: tuple[float, float, float] = (0, 0, 0), decimals: int = 9) -> None:
    data = table(layout, frame, origin, decimals)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        return
    # CSV and XLSX hold the same two tables: the points, then key-value rows.
    points = [["point", "x_mm", "y_mm", "z_mm"]] + [[n, *xyz] for n, xyz in data["points"].items()]
    flat = {**data["meta"], **data["wheel"]} | {f"{block}.{k}": v for block in CAR_BLOCKS
                                                for k, v in data.get(block, {}).items()}
    keys = [["key", "value"]] + [[k, ",".join(map(str, v)) if isinstance(v, list) else v]
                                 for k, v in flat.items()]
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

#: The most a workbook may hold unpacked (bytes): a 1 MB file can inflate to gigabytes.
MAX_UNPACKED_BYTES = 50 * 2**20


def _workbook(path: Path):
    """The workbook at ``path``, or an InputError: not a zip, a zip without a workbook, or
    one that unpacks to more than :data:`MAX_UNPACKED_BYTES`."""
    import zipfile

    from openpyxl import load_workbook

    where = str(path)
    try:
        with zipfile.ZipFile(path) as archive:
            unpacked = sum(info.file_size for info in archive.infolist())
    except (zipfile.BadZipFile, OSError, ValueError):
        raise InputError(where, None, "is not an Excel workbook (.xlsx is a zip archive; this is "
                         "not one)") from None
    if unpacked > MAX_UNPACKED_BYTES:
        raise InputError(where, None, f"unpacks to {unpacked:,} bytes; a hardpoint table is at "
                         f"most {MAX_UNPACKED_BYTES:,}")
    try:
        return load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:   # openpyxl's own errors, KeyError for a missing part, ...
        raise InputError(where, None, f"is not an Excel workbook openpyxl can read "
                         f"({type(exc).__name__})") from None


def _number(where: str, key: str, text: object, line: int | None = None) -> float:
    """A table's ``key`` value as a finite number, or an InputError naming it."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise InputError(where, key, f"expected a number, got {str(text)[:40]!r}", line) from None
    if not math.isfinite(value):
        raise InputError(where, key, f"expected a finite number, got {text!r}", line)
    return value


def _rows(path: Path) -> tuple[list[tuple[int, list]], list[tuple[int, list]]]:
    """(point rows, key-value rows) of a CSV or XLSX table, each with its line (CSV) or row of
    its sheet (XLSX)."""
    if path.suffix.lower() == ".csv":
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.reader(fh)
            rows = [(reader.line_num, r) for r in reader]
    else:
        book = _workbook(path)
        rows = [(i, list(r)) for i, r in enumerate(book[book.sheetnames[0]].iter_rows(values_only=True), 1)]
        if len(book.sheetnames) > 1:
            rows += [(0, [])] + [(i, list(r)) for i, r in
                                 enumerate(book[book.sheetnames[1]].iter_rows(values_only=True), 1)]
    points, keys, part = [], [], "points"
    for line, r in rows:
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
        wanted = points if part == "points" and len(cells) >= 4 and str(cells[1]).strip() else keys
        wanted.append((line, cells))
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
    """A corner from a hardpoint table; ``frame`` and ``origin`` override the table's own.
    Every item the table lacks is named in one message."""
    path = Path(path)
    where = str(path)
    suffix = path.suffix.lower()
    blocks: dict[str, dict] = {}
    if suffix in (".yaml", ".yml"):
        doc = load_yaml(path)
        data = schema.check_keys(doc, (), doc.data, ("points",), ("meta", "wheel") + CAR_BLOCKS)
        raw_points = data["points"]
        if not isinstance(raw_points, dict):
            raise doc.error(("points",), f"expected a mapping name: [x, y, z], got "
                            f"{schema.describe(raw_points)}")
        points = [(doc.line(("points", k)), [k, *schema.vector3(doc, ("points", k), v)])
                  for k, v in raw_points.items()]
        keys = [(doc.line((part, k)), [k, v]) for part in ("meta", "wheel")
                for k, v in (data.get(part) or {}).items()]
        blocks = {b: data[b] for b in CAR_BLOCKS if b in data}
    elif suffix in (".csv", ".xlsx"):
        points, keys = _rows(path)
    else:
        raise InputError(where, "file", f"unknown table format '{path.suffix}' (.csv, .xlsx or .yaml)")
    info: dict[str, object] = {}
    lines: dict[str, int | None] = {}
    known = META_KEYS + ACTUATION_KEYS + WHEEL_KEYS
    for line, row in keys:
        k = _key(row[0]).replace(" ", "_")
        if len(row) > 2 and any(str(c).strip() for c in row[2:]):   # x, y, z in cells of their own
            row = [row[0], ",".join(str(c).strip() for c in row[1:] if str(c).strip())]
        block, _, field = k.partition(".")
        if block in CAR_BLOCKS and field:     # vehicle.wheelbase: the car's blocks, flattened
            blocks.setdefault(block, {})[field] = _cell(row[1] if len(row) > 1 else "")
            continue
        if k not in known:
            raise InputError(where, str(row[0]), f"unknown key{did_you_mean(k, known, True)}", line)
        info[k] = row[1] if len(row) > 1 else ""
        lines[k] = line

    def number(key: str) -> float:
        return _number(where, key, info[key], lines.get(key))

    frame = frame or str(info.get("frame") or "dwbopt")
    if frame not in FRAMES:
        raise InputError(where, "frame", f"'{frame}' is not one of {', '.join(FRAMES)}")
    if origin is None:
        origin = tuple(_vector(where, "origin", info.get("origin") or "0,0,0", "x,y,z in mm"))
    inverse, o = FRAMES[frame].T, np.asarray(origin, dtype=float)
    hardpoints: dict[str, list[float]] = {}
    for line, row in points:
        try:
            name = point_name(row[0])
        except KeyError:
            raise InputError(where, str(row[0]), "is not a point dwbopt knows (its names, Lotus' "
                             "names and numbers, open-kinematics' names)"
                             + did_you_mean(_key(row[0]).replace(" ", "_"), KNOWN_NAMES), line) from None
        if name is None:
            continue
        try:
            xyz = np.array([float(v) for v in row[1:4]])
        except (TypeError, ValueError):
            raise InputError(where, str(row[0]), f"expected three numbers, got {row[1:4]}", line) from None
        if name in hardpoints:
            raise InputError(where, str(row[0]), f"gives {name} twice", line)
        hardpoints[name] = (inverse @ xyz + o).tolist()
    if ROCKER_PIVOT in hardpoints:
        _rocker_from_pivot(where, hardpoints, info, inverse)
    corner_type = str(info.get("type") or "double_wishbone")
    if corner_type not in CORNER_TYPES:
        raise InputError(where, "type", f"'{corner_type[:40]}' is not one of "
                         f"{', '.join(CORNER_TYPES)}", lines.get("type"))
    # open-kinematics calls a coil-over's ends strut_top and strut_bottom: a MacPherson's strut,
    # or another corner's damper.
    if corner_type == "macpherson" and "damper_arm" in hardpoints:
        hardpoints.setdefault("strut_lower", hardpoints.pop("damper_arm"))
    elif corner_type != "macpherson" and "strut_top" in hardpoints:
        hardpoints.setdefault("damper_body", hardpoints.pop("strut_top"))
    _require_everything(where, hardpoints, info, corner_type)
    # The side from a joint on the upright: the lower ball joint, or the tie rod's (every type).
    joint = hardpoints.get("lower_ball_joint", hardpoints["tie_rod_outer"])
    side = str(info.get("side") or ("left" if joint[0] >= 0 else "right"))
    if side not in ("left", "right"):
        raise InputError(where, "side", f"'{side[:40]}' is not left or right", lines.get("side"))
    corner: dict = {"side": side, "hardpoints": {k: v for k, v in hardpoints.items()
                                                 if k not in ("wheel_centre", "spindle_point")}}
    if corner_type != "double_wishbone":
        corner["type"] = corner_type
    if "wheel_centre" not in hardpoints:
        corner["hardpoints"]["spindle_point"] = hardpoints["spindle_point"]
        corner["spindle_length"] = number("spindle_length")
    else:
        corner["wheel_centre"] = hardpoints["wheel_centre"]
    for key in ("static_toe", "static_camber"):
        if key in info:
            corner[key] = number(key)
    if "static_toe" not in corner or "static_camber" not in corner:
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
            corner[key] = number(key)
    if "rack_axis" in info:
        corner["rack_axis"] = (inverse @ _vector(where, "rack_axis", info["rack_axis"], "x,y,z")).tolist()
    block = {("type" if k == "actuation" else k): info[k]
             for k in ("actuation", "damper_on", "rod_on", "spring_rate") if k in info}
    if "spring_rate" in block:
        block["spring_rate"] = number("spring_rate")
    if block:
        corner["actuation"] = block
    if "droplink_on" in info:
        corner["anti_roll_bar"] = {"droplink_on": info["droplink_on"]} | (
            {"rate": number("bar_rate")} if str(info.get("bar_rate", "")).strip() else {})
    name = str(info.get("name") or path.stem)
    data = {"corner": corner} | blocks
    doc = Document(path, data, {})
    layout = parse_corner(doc, ("corner",), corner, name)
    check_corner(doc, ("corner",), layout)
    return with_car(doc, data, layout)


def _cell(value: object) -> object:
    """A flattened block's value as its YAML would give it: a number where it reads as one."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value.strip()
    return value


def _rocker_from_pivot(where: str, hardpoints: dict, info: dict, inverse: np.ndarray) -> None:
    """The model's rocker axis (two body points) from a pivot point and ``rocker_axis``, the
    axis direction in the table's frame (the rocker turns right-handed about it)."""
    if "rocker_axis_a" in hardpoints or "rocker_axis_b" in hardpoints:
        raise InputError(where, ROCKER_PIVOT, "give the rocker's axis either as rocker_pivot with "
                         "the key rocker_axis or as the points rocker_axis_a and rocker_axis_b")
    if "rocker_axis" not in info:
        return          # named among the missing items
    direction = inverse @ _vector(where, "rocker_axis", info["rocker_axis"], "a direction x,y,z")
    norm = float(np.linalg.norm(direction))
    if not norm > 0:
        raise InputError(where, "rocker_axis", "is a zero vector; expected the axis direction")
    pivot = np.asarray(hardpoints.pop(ROCKER_PIVOT))
    hardpoints["rocker_axis_a"] = pivot.tolist()
    hardpoints["rocker_axis_b"] = (pivot + ROCKER_AXIS_MM * direction / norm).tolist()


def _require_everything(where: str, hardpoints: dict, info: dict,
                        corner_type: str = "double_wishbone") -> None:
    """Every item a corner needs and the table lacks, in one message."""
    missing = []
    if ROCKER_PIVOT in hardpoints:
        missing.append("the key rocker_axis (the direction of the rocker's axis through "
                       "rocker_pivot)")
    by_centre = "wheel_centre" in hardpoints
    if not by_centre and ("spindle_point" not in hardpoints or "spindle_length" not in info):
        missing.append("the wheel centre (or the spindle point and spindle_length)")
    required = [n for n in required_points(corner_type) if n != "spindle_point"]
    missing += [f"the point {n}" for n in required if n not in hardpoints]
    if ("static_toe" not in info or "static_camber" not in info) and not (
            "spindle_point" in hardpoints and by_centre):
        missing.append("static_toe and static_camber (or both the spindle point and the wheel "
                       "centre, which set the spindle axis)")
    if not str(info.get("tire_radius", "")).strip():
        missing.append("the loaded tyre radius (tire_radius)")
    if missing:
        raise InputError(where, None, "the table lacks " + "; ".join(missing))
