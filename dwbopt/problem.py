"""The design-problem schema: what may move, within which box, over which grid, to what end.

A problem file names a start layout, coordinates set and held, free coordinates with
packaging bounds, a wheel-stroke × rack-stroke grid, least-squares targets and hard
constraints on characteristics at chosen grid points, and IPOPT options.  This module only
reads and validates; :mod:`dwbopt.transcription` turns a Problem into an NLP.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import schema
from .characteristics import QUANTITY_NAMES
from .errors import InputError
from .layout import AXES, POINT_NAMES, Layout, coordinate_index, parse_corner, read_layout
from .yamlio import Document, load_yaml

TOP_REQUIRED = ("name", "design", "grid")
TOP_OPTIONAL = ("start", "corner", "set", "targets", "constraints", "solver", "description")
MAX_GRID = 5000


@dataclass
class FreeCoordinate:
    name: str          # "point.axis"
    index: int         # in the parameter vector
    lower: float
    upper: float
    start: float


@dataclass
class Selection:
    """Grid points chosen by ``stroke``/``rack`` (absent = all), as indices into the grid."""

    indices: np.ndarray
    label: str


@dataclass
class Target:
    quantity: str
    selection: Selection
    values: np.ndarray
    weight: float
    source: str          # how the target was given, for the report


@dataclass
class Constraint:
    quantity: str
    selection: Selection
    lower: float | None
    upper: float | None


@dataclass
class Problem:
    name: str
    path: Path
    start: Layout
    free: list[FreeCoordinate]
    strokes: np.ndarray
    racks: np.ndarray
    targets: list[Target] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)
    solver: dict = field(default_factory=dict)
    fixed: dict[str, float] = field(default_factory=dict)
    description: str = ""

    @property
    def grid_strokes(self) -> np.ndarray:
        """Wheel stroke of every grid point (rack-major order: one block per rack)."""
        return np.tile(self.strokes, len(self.racks))

    @property
    def grid_racks(self) -> np.ndarray:
        return np.repeat(self.racks, len(self.strokes))

    @property
    def n_points(self) -> int:
        return len(self.strokes) * len(self.racks)


def parse_values(doc: Document, keypath: tuple, value: object, what: str) -> np.ndarray:
    """A grid axis: ``START:STOP:STEP`` (STOP included when on the step), a list, or a number."""
    if isinstance(value, str):
        try:
            return schema.range_values(value, what, MAX_GRID)
        except schema.RangeError as exc:
            raise doc.error(keypath, str(exc)) from None
        except ValueError:
            raise doc.error(keypath, f"'{value}' is not START:STOP:STEP") from None
    if isinstance(value, list):
        if not value:
            raise doc.error(keypath, f"needs at least one {what}")
        vals = np.array([schema.number(doc, keypath + (i,), v) for i, v in enumerate(value)])
    else:
        vals = np.array([schema.number(doc, keypath, value)])
    if len(np.unique(vals)) != len(vals):
        raise doc.error(keypath, f"lists a {what} twice")
    return vals


def _coordinate(doc: Document, keypath: tuple, key: object) -> tuple[str, str]:
    if not isinstance(key, str) or key.count(".") != 1:
        raise doc.error(keypath, "expected a coordinate 'point.x', 'point.y' or 'point.z'")
    point, axis = key.split(".")
    if point not in POINT_NAMES:
        hint = schema.did_you_mean(point, POINT_NAMES)
        hint = hint.replace("'?", f".{axis}'?")  # suggest the whole coordinate
        raise doc.error(keypath, f"'{point}' is not a hardpoint{hint}")
    if axis not in AXES:
        raise doc.error(keypath, f"'{axis}' is not an axis (x, y or z)")
    return point, axis


def _bounds(doc: Document, keypath: tuple, value: object) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise doc.error(keypath, f"expected packaging bounds [min, max] in mm, got "
                        f"{schema.describe(value)}")
    lo, hi = (schema.number(doc, keypath + (i,), v) for i, v in enumerate(value))
    if lo > hi:
        raise doc.error(keypath, f"min {lo:g} is greater than max {hi:g}")
    return lo, hi


def _expand_points(doc: Document, keypath: tuple, mapping: object, kind: str):
    """Yield (keypath, point, axis, value) for ``point.axis: v`` and ``point: {x: v, ...}``."""
    if not isinstance(mapping, dict):
        raise doc.error(keypath, f"expected a mapping of coordinates, got {schema.describe(mapping)}")
    for key, value in mapping.items():
        kp = keypath + (key,)
        if isinstance(key, str) and "." not in key and key in POINT_NAMES:
            if kind == "set" and isinstance(value, list):
                for axis, v in zip(AXES, schema.vector3(doc, kp, value), strict=True):
                    yield kp, key, axis, v
                continue
            if not isinstance(value, dict):
                raise doc.error(kp, "a whole point takes a mapping {x: ..., y: ..., z: ...}")
            for axis, v in value.items():
                if axis not in AXES:
                    raise doc.error(kp + (axis,), f"'{axis}' is not an axis (x, y or z)")
                yield kp + (axis,), key, axis, v
            continue
        point, axis = _coordinate(doc, kp, key)
        yield kp, point, axis, value


def _selection(doc: Document, keypath: tuple, item: dict, strokes: np.ndarray,
               racks: np.ndarray) -> Selection:
    n_s = len(strokes)
    chosen = []
    for key, axis_values in (("stroke", strokes), ("rack", racks)):
        if key not in item:
            chosen.append(np.arange(len(axis_values)))
            continue
        raw = item[key]
        vals = raw if isinstance(raw, list) else [raw]
        idx = []
        for i, v in enumerate(vals):
            kp = keypath + (key,) + ((i,) if isinstance(raw, list) else ())
            v = schema.number(doc, kp, v)
            hit = np.flatnonzero(np.isclose(axis_values, v, atol=1e-9))
            if hit.size == 0:
                grid = ", ".join(f"{a:g}" for a in axis_values[:12])
                raise doc.error(kp, f"{v:g} mm is not on the grid's {key} values ({grid}"
                                f"{', ...' if len(axis_values) > 12 else ''})")
            idx.append(int(hit[0]))
        chosen.append(np.array(idx))
    s_idx, r_idx = chosen
    indices = np.array([r * n_s + s for r in r_idx for s in s_idx])
    label_s = "all strokes" if "stroke" not in item else f"stroke {item['stroke']}"
    label_r = "all racks" if "rack" not in item else f"rack {item['rack']}"
    return Selection(indices, f"{label_s}, {label_r}")


def _quantity(doc: Document, keypath: tuple, item: dict) -> str:
    name = item.get("quantity")
    if name not in QUANTITY_NAMES:
        raise doc.error(keypath + ("quantity",), f"'{name}' is not a characteristic"
                        f"{schema.did_you_mean(name, QUANTITY_NAMES)}")
    return name


def read_problem(path: str | Path) -> Problem:
    """Read and validate a problem file into a Problem (every fault is an InputError)."""
    from .checks import check_layout

    path = Path(path)
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, TOP_REQUIRED, TOP_OPTIONAL)
    name = schema.text(doc, ("name",), data["name"])
    if ("start" in data) == ("corner" in data):
        raise doc.error((), "give the start layout either as 'start: FILE' or as a 'corner:' block")
    if "start" in data:
        ref = resolve(doc, ("start",), data["start"])
        try:
            start = read_layout(ref)
        except InputError as exc:
            raise doc.error(("start",), f"is not a valid layout file: {exc}") from None
    else:
        start = parse_corner(doc, ("corner",), data["corner"], name)
    start.name = name
    params = start.params()

    fixed: dict[str, float] = {}
    for kp, point, axis, value in _expand_points(doc, ("set",), data.get("set") or {}, "set"):
        params[coordinate_index(point, axis)] = schema.number(doc, kp, value)
        fixed[f"{point}.{axis}"] = params[coordinate_index(point, axis)]
    start = start.with_params(params, name)
    start.path = str(path)
    check_layout(start, str(path), prefix="start (after set)")

    free: list[FreeCoordinate] = []
    for kp, point, axis, value in _expand_points(doc, ("design",), data["design"], "design"):
        coord = f"{point}.{axis}"
        if coord in fixed:
            raise doc.error(kp, f"{coord} is both set (held fixed) and free")
        if any(f.name == coord for f in free):
            raise doc.error(kp, f"{coord} is freed twice")
        lo, hi = _bounds(doc, kp, value)
        index = coordinate_index(point, axis)
        value0 = params[index]
        if not lo - 1e-9 <= value0 <= hi + 1e-9:
            raise doc.error(kp, f"the start value {value0:g} mm lies outside the bounds "
                            f"[{lo:g}, {hi:g}]")
        free.append(FreeCoordinate(coord, index, lo, hi, value0))
    if not free:
        raise doc.error(("design",), "frees no coordinate; nothing to design")

    grid = schema.check_keys(doc, ("grid",), data["grid"], ("wheel_stroke", "rack_stroke"))
    strokes = parse_values(doc, ("grid", "wheel_stroke"), grid["wheel_stroke"], "wheel stroke")
    racks = parse_values(doc, ("grid", "rack_stroke"), grid["rack_stroke"], "rack stroke")
    if len(strokes) * len(racks) > MAX_GRID:
        raise doc.error(("grid",), f"{len(strokes) * len(racks)} grid points; at most {MAX_GRID}")
    problem = Problem(name, path, start, free, strokes, racks, fixed=fixed,
                      description=str(data.get("description", "")))

    for i, item in enumerate(_list(doc, ("targets",), data.get("targets"))):
        kp = ("targets", i)
        schema.check_keys(doc, kp, item, ("quantity", "target"), ("stroke", "rack", "weight"))
        quantity = _quantity(doc, kp, item)
        sel = _selection(doc, kp, item, strokes, racks)
        weight = schema.number(doc, kp + ("weight",), item.get("weight", 1.0))
        if weight < 0:
            raise doc.error(kp + ("weight",), f"must not be negative, got {weight:g}")
        values, source = _target_values(doc, kp + ("target",), item["target"], quantity, sel,
                                        problem)
        problem.targets.append(Target(quantity, sel, values, weight, source))

    for i, item in enumerate(_list(doc, ("constraints",), data.get("constraints"))):
        kp = ("constraints", i)
        schema.check_keys(doc, kp, item, ("quantity",), ("stroke", "rack", "min", "max"))
        quantity = _quantity(doc, kp, item)
        sel = _selection(doc, kp, item, strokes, racks)
        lo = schema.number(doc, kp + ("min",), item["min"]) if "min" in item else None
        hi = schema.number(doc, kp + ("max",), item["max"]) if "max" in item else None
        if lo is None and hi is None:
            raise doc.error(kp, "needs 'min', 'max' or both")
        if lo is not None and hi is not None and lo > hi:
            raise doc.error(kp, f"min {lo:g} is greater than max {hi:g}")
        problem.constraints.append(Constraint(quantity, sel, lo, hi))
    if not problem.targets and not problem.constraints:
        raise doc.error((), "has neither targets nor constraints; nothing to design for")

    problem.solver = _solver_options(doc, data.get("solver") or {})
    return problem


def _list(doc: Document, keypath: tuple, value: object) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise doc.error(keypath, f"expected a list, got {schema.describe(value)}")
    return value


def resolve(doc: Document, keypath: tuple, value: object) -> Path:
    """A file named relative to the problem file; it must exist."""
    text = schema.text(doc, keypath, value)
    ref = (doc.path.parent / text).resolve()
    if not ref.is_file():
        raise doc.error(keypath, f"file '{text}' not found (looked for {ref})")
    return ref


def _target_values(doc: Document, keypath: tuple, value: object, quantity: str, sel: Selection,
                   problem: Problem) -> tuple[np.ndarray, str]:
    n = len(sel.indices)
    if isinstance(value, dict):
        schema.check_keys(doc, keypath, value, ("layout",))
        ref = resolve(doc, keypath + ("layout",), value["layout"])
        try:
            layout = read_layout(ref)
        except InputError as exc:
            raise doc.error(keypath + ("layout",), f"is not a valid layout file: {exc}") from None
        from . import analysis as an

        result = an.analyze_states(layout, problem.grid_racks[sel.indices],
                                   strokes=problem.grid_strokes[sel.indices])
        if result.failures:
            raise doc.error(keypath + ("layout",), f"layout {ref.name} cannot assemble at "
                            f"{result.failures[0].describe()}")
        return result[quantity], f"layout {value['layout']}"
    if isinstance(value, list):
        if len(value) != n:
            raise doc.error(keypath, f"lists {len(value)} values for {n} selected grid points")
        return np.array([schema.number(doc, keypath + (i,), v) for i, v in enumerate(value)]), \
            "list"
    v = schema.number(doc, keypath, value)
    return np.full(n, v), f"{v:g}"


SOLVER_KEYS = {"tol": float, "max_iter": int, "acceptable_tol": float, "constr_viol_tol": float,
               "hessian_approximation": str, "mu_strategy": str, "linear_solver": str,
               "print_level": int, "max_cpu_time": float, "nlp_scaling_method": str,
               "bound_push": float, "bound_frac": float}


def _solver_options(doc: Document, block: object) -> dict:
    """IPOPT options from the ``solver:`` block (a documented subset, checked by type)."""
    if not isinstance(block, dict):
        raise doc.error(("solver",), f"expected a mapping of IPOPT options, got {schema.describe(block)}")
    out = {}
    for key, value in block.items():
        kp = ("solver", key)
        if key not in SOLVER_KEYS:
            raise doc.error(kp, f"unknown IPOPT option{schema.did_you_mean(key, SOLVER_KEYS, True)}")
        kind = SOLVER_KEYS[key]
        if kind is str:
            out[key] = schema.text(doc, kp, value)
        elif kind is int:
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise doc.error(kp, f"expected a whole number ≥ 0, got {schema.describe(value)}")
            out[key] = value
        else:
            out[key] = schema.number(doc, kp, value, positive=True)
    return out
