"""Problem files: a start layout, coordinates set and held, free coordinates with packaging
bounds, the grid, targets, hard constraints and IPOPT options, read into a
:class:`~dwbopt.problem.problem.Problem`.

Reading checks the file's form here (types, keys, lists, ranges) and the problem's
consistency in the Problem itself; either way a fault names the file, the field and its line.
Reading does no numerics: a ``{layout: FILE}`` target is read as a layout, not evaluated.  The
one exception is a ``loads:`` block: its acceleration cases take the corner's design track, and
its members (``member: all``, the sections' names) are those of the corner's load path, whose
statics are built to name them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from ..characteristics.catalogue import LOAD_KINDS, load_name
from ..errors import InputError, ProblemError, did_you_mean, shorten
from ..model.parameters import AXES, POINT_NAMES
from ..problem.grid import Grid
from ..problem.load_cases import LoadSet
from ..problem.problem import (
    SOLVER_OPTIONS,
    Constraint,
    FreeCoordinate,
    LayoutReference,
    Pareto,
    Problem,
    ProblemReference,
    Selection,
    Target,
    coordinate_error,
)
from ..problem.tolerances import Tolerances
from . import schema
from .layout_file import FlowItem, check_corner, parse_corner, read_layout, with_car, yaml_text
from .tolerance_file import parse_tolerances, read_tolerances
from .yamlio import Document, load_yaml

TOP_REQUIRED = ("name", "design", "grid")
TOP_OPTIONAL = ("start", "corner", "set", "targets", "constraints", "solver", "description", "loads",
                "normalise", "vehicle", "conventions", "pareto", "tolerances", "robust",
                "minimise_movement", "refine_grid")
MAX_GRID = 5000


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
        why = coordinate_error(key)
        if why:
            raise doc.error(kp, why)
        point, _, axis = key.rpartition(".")    # a bushing's rate: bushings.PICKUP and its rate
        yield kp, point, axis, value


def _bounds(doc: Document, keypath: tuple, value: object) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise doc.error(keypath, f"expected packaging bounds [min, max] in mm, got "
                        f"{schema.describe(value)}")
    lo, hi = (schema.number(doc, keypath + (i,), v) for i, v in enumerate(value))
    return lo, hi


def _free(doc: Document, keypath: tuple, name: str, value: object, start) -> FreeCoordinate:
    """``[min, max]``, ``{bounds: [min, max], start: v}`` or ``{within: d, start: v}`` (±d mm
    around the start; ``start`` optional in both, default the start layout's value)."""
    if not isinstance(value, dict):
        lo, hi = _bounds(doc, keypath, value)
        return FreeCoordinate(name, lo, hi)
    if "bounds" in value and "within" in value:
        raise doc.error(keypath, "give either 'bounds' or 'within', not both")
    if "bounds" not in value and "within" not in value:
        raise doc.error(keypath, "needs 'bounds: [min, max]' or 'within: mm'")
    schema.check_keys(doc, keypath, value, (), ("bounds", "within", "start"))
    v0 = schema.number(doc, keypath + ("start",), value["start"]) if "start" in value else None
    if "bounds" in value:
        lo, hi = _bounds(doc, keypath + ("bounds",), value["bounds"])
        return FreeCoordinate(name, lo, hi, v0)
    within = schema.number(doc, keypath + ("within",), value["within"], positive=True)
    centre = start.coordinate(name) if v0 is None else v0
    return FreeCoordinate(name, centre - within, centre + within, v0)


def _selection(doc: Document, keypath: tuple, item: dict) -> Selection:
    given = {}
    for key in ("stroke", "rack", "roll"):
        if key not in item:
            continue
        raw = item[key]
        if isinstance(raw, list):
            given[key] = tuple(schema.number(doc, keypath + (key, i), v) for i, v in enumerate(raw))
        else:
            given[key] = schema.number(doc, keypath + (key,), raw)
    return Selection(**given)


def resolve(doc: Document, keypath: tuple, value: object) -> Path:
    """A file named by a problem or study file: a relative name must stay inside that file's
    folder (an absolute one is taken as given, on purpose); it must exist."""
    text = schema.text(doc, keypath, value)
    if "\0" in text:
        raise doc.error(keypath, "is not a usable file name")
    shown = shorten(text)
    folder = doc.path.parent.resolve()
    try:
        ref = (folder / text).resolve()
        found = ref.is_file()
    except (OSError, RuntimeError) as exc:  # a symlink loop, a name too long for the system
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise doc.error(keypath, f"file '{shown}' cannot be resolved ({reason})") from None
    if not Path(text).is_absolute() and not ref.is_relative_to(folder):
        raise doc.error(keypath, f"'{shown}' leaves the folder of {doc.path.name}; name a file "
                        "inside it, or give an absolute path to use one elsewhere")
    if not found:
        raise doc.error(keypath, f"file '{shown}' not found (looked for {shorten(str(ref))})")
    return ref


def read_layout_reference(doc: Document, keypath: tuple, value: object):
    """The layout a file field names (relative to ``doc``), as a valid layout."""
    ref = resolve(doc, keypath, value)
    try:
        return read_layout(ref)
    except InputError as exc:
        raise doc.error(keypath, f"is not a valid layout file: {exc}") from None


def _tolerances(doc: Document, value: object, start) -> Tolerances:
    """``tolerances: FILE`` (a tolerance file) or inline, ``{distribution: …, default: …,
    POINT: …, POINT.AXIS: …}``; ``default`` covers the start layout's own points."""
    points = tuple(start.hardpoints)
    if isinstance(value, str):
        ref = resolve(doc, ("tolerances",), value)
        try:
            return read_tolerances(ref, points)
        except InputError as exc:
            raise doc.error(("tolerances",), f"is not a valid tolerance file: {exc}") from None
    if not isinstance(value, dict):
        raise doc.error(("tolerances",), f"expected a tolerance file or a mapping of ± mm, got "
                        f"{schema.describe(value)}")
    block = {k: v for k, v in value.items() if k != "distribution"}
    return parse_tolerances(doc, ("tolerances",), block, value.get("distribution", "uniform"), points)


def read_problem_reference(doc: Document, keypath: tuple, value: object) -> Problem:
    """The design problem a file field names (relative to ``doc``), read whole."""
    ref = resolve(doc, keypath, value)
    if ref in _READING:
        raise doc.error(keypath, "names a problem that is being read (a cycle)")
    try:
        return read_problem(ref)
    except InputError as exc:
        raise doc.error(keypath, f"is not a valid problem file: {exc}") from None


def _target(doc: Document, keypath: tuple, value: object):
    if isinstance(value, dict):
        schema.check_keys(doc, keypath, value, ("layout",))
        layout = read_layout_reference(doc, keypath + ("layout",), value["layout"])
        return LayoutReference(layout, str(value["layout"]))
    if isinstance(value, list):
        return tuple(schema.number(doc, keypath + (i,), v) for i, v in enumerate(value))
    return schema.number(doc, keypath, value)


#: ``minimise_movement: true``: a weight small enough to leave every target as good as it was.
MOVEMENT_WEIGHT = 1e-4


def _loads(doc: Document, value: object, start) -> LoadSet:
    """``loads: FILE`` (a load-case file) or inline, ``{cases: …, vehicle: …, members: …}``,
    for the start layout's corner."""
    from ..analysis.analyze import design_values
    from ..analysis.loads import carriers, member_names
    from .load_cases_file import parse_load_set

    try:
        members = member_names(start.mechanism, carriers(start))
    except ValueError as exc:
        raise doc.error(("loads",), str(exc)) from None
    track = design_values(start)["track"]
    if isinstance(value, str):
        ref = resolve(doc, ("loads",), value)
        sub = load_yaml(ref)
        return parse_load_set(sub, (), sub.data, start, track, members)
    return parse_load_set(doc, ("loads",), value, start, track, members)


LOAD_KEYS = ("load", "member", "case")


def _names(doc: Document, keypath: tuple, value: object, every: tuple[str, ...],
           what: str) -> list[str]:
    """A name, a list of names, or ``all`` (each of ``every``)."""
    if value == "all":
        return list(every)
    items = value if isinstance(value, list) else [value]
    for i, v in enumerate(items):
        where = keypath + ((i,) if isinstance(value, list) else ())
        if not isinstance(v, str) or v not in every:
            raise doc.error(where, f"'{v}' is not {what} (one of {', '.join(every)}, or all)"
                            f"{did_you_mean(str(v), every)}")
    return list(items)


def _quantities(doc: Document, kp: tuple, item: dict, load_set: LoadSet | None,
                start) -> list[str]:
    """The quantity of a target or constraint, or with ``load: KIND`` the load quantities of
    its ``member`` (a name, a list, or all) under its ``case`` (likewise)."""
    if "load" not in item:
        if any(k in item for k in LOAD_KEYS[1:]):
            raise doc.error(kp, "'member' and 'case' go with 'load: KIND'")
        if "quantity" not in item:
            raise doc.error(kp, "missing key 'quantity' (or 'load')")
        return [str(item["quantity"])]
    if "quantity" in item:
        raise doc.error(kp, "give 'quantity' or 'load', not both")
    if load_set is None:
        raise doc.error(kp + ("load",), "a load needs the problem's 'loads:' block (its cases)")
    kind = item["load"]
    if kind not in LOAD_KINDS:
        raise doc.error(kp + ("load",), f"'{kind}' is not a load (one of {', '.join(LOAD_KINDS)})"
                        f"{did_you_mean(str(kind), tuple(LOAD_KINDS))}")
    from ..analysis.loads import carriers, load_function

    rows = load_function(start.mechanism, carriers(start), load_set.sections)[0]
    owners = tuple(dict.fromkeys(m for m, q, _ in rows if q == kind))
    for key in LOAD_KEYS[1:]:
        if key not in item:
            raise doc.error(kp, f"missing key '{key}' (a name, a list or all)")
    members = _names(doc, kp + ("member",), item["member"], owners, f"a member with a {kind}")
    cases = _names(doc, kp + ("case",), item["case"], load_set.case_names, "a load case")
    return [load_name(m, kind, c) for m in members for c in cases]


def _movement(doc: Document, value: object) -> float:
    """``minimise_movement``: true (:data:`MOVEMENT_WEIGHT`), false, or a weight ≥ 0."""
    if isinstance(value, bool):
        return MOVEMENT_WEIGHT if value else 0.0
    return schema.number(doc, ("minimise_movement",), value)


def parse_pareto(doc: Document, block: object) -> Pareto:
    """``pareto: {between: [A, B], points: N, show: [{layout: FILE} | {solution_of: FILE}, ...]}``
    (each show item with an optional ``label``)."""
    kp = ("pareto",)
    block = schema.check_keys(doc, kp, block, ("between",), ("points", "show"))
    between = block["between"]
    if not isinstance(between, list) or len(between) != 2:
        raise doc.error(kp + ("between",), f"expected two target groups [A, B], got "
                        f"{schema.describe(between)}")
    names = tuple(schema.text(doc, kp + ("between", i), v) for i, v in enumerate(between))
    points = block.get("points", 11)
    if isinstance(points, bool) or not isinstance(points, int):
        raise doc.error(kp + ("points",), f"expected a whole number, got {schema.describe(points)}")
    show = []
    for i, item in enumerate(listed(doc, kp + ("show",), block.get("show"))):
        ik = kp + ("show", i)
        if not isinstance(item, dict) or ("layout" in item) == ("solution_of" in item):
            raise doc.error(ik, "expected {layout: FILE} or {solution_of: PROBLEM_FILE}, with an "
                            "optional label")
        schema.check_keys(doc, ik, item, (), ("layout", "solution_of", "label"))
        label = schema.text(doc, ik + ("label",), item["label"]) if "label" in item else None
        if "layout" in item:
            layout = read_layout_reference(doc, ik + ("layout",), item["layout"])
            show.append(LayoutReference(layout, label or str(item["layout"])))
        else:
            other = read_problem_reference(doc, ik + ("solution_of",), item["solution_of"])
            show.append(ProblemReference(other, label or f"solution of {item['solution_of']}"))
    return Pareto(names, points, tuple(show))


def listed(doc: Document, keypath: tuple, value: object) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise doc.error(keypath, f"expected a list, got {schema.describe(value)}")
    return value


def solver_options(doc: Document, block: object) -> dict:
    """IPOPT options from the ``solver:`` block, checked by type (names by the Problem)."""
    if not isinstance(block, dict):
        raise doc.error(("solver",), f"expected a mapping of IPOPT options, got {schema.describe(block)}")
    out = {}
    for key, value in block.items():
        kp = ("solver", key)
        kind = SOLVER_OPTIONS.get(key)
        if kind is str:
            out[key] = schema.text(doc, kp, value)
        elif kind is int:
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise doc.error(kp, f"expected a whole number ≥ 0, got {schema.describe(value)}")
            out[key] = value
        elif kind is float:
            out[key] = schema.number(doc, kp, value, positive=True)
        else:
            out[key] = value
    return out


#: The problem files being read now: a ``solution_of`` cycle is an error, not a recursion.
_READING: set[Path] = set()


#: What a problem form edits: the design block and the two lists of items.
FORM_KEYS = ("design", "targets", "constraints")


def problem_form(problem: Problem, data: dict) -> dict:
    """The parts of a problem file a form edits, as the file gives them: its free coordinates
    with their boxes (mm, as ``problem`` reads them) and the ``targets`` and ``constraints``
    items of its plain ``data`` (mappings)."""
    return {"design": [{"name": f.name, "lower": f.lower, "upper": f.upper} for f in problem.free],
            "targets": list(data.get("targets") or []),
            "constraints": list(data.get("constraints") or [])}


def with_form(path: Path, text: str | None, design: list[dict], targets: list[dict],
              constraints: list[dict]) -> str:
    """The problem file's text with its design block, targets and constraints replaced by a
    form's (``design``: name, lower, upper each; each item a mapping whose values may be given
    as YAML text, ``"[0, 10]"``); its other blocks kept, its comments dropped.  Checked as
    :func:`read_problem` reads a file: a fault is an InputError naming the field."""
    doc = load_yaml(path, text)
    data = dict(doc.data)
    old = {}
    for _, point, axis, value in _expand_points(doc, ("design",), data.get("design") or {},
                                                "design"):
        old[f"{point}.{axis}"] = value
    block: dict = {}
    for i, row in enumerate(design):
        if not isinstance(row, dict) or not isinstance(row.get("name"), str):
            raise InputError(str(path), f"design.{i}", "needs a name and its bounds")
        bounds = [row.get("lower"), row.get("upper")]
        was = old.get(row["name"])
        block[row["name"]] = ({"bounds": bounds, "start": was["start"]}
                              if isinstance(was, dict) and "start" in was else bounds)
    data["design"] = block

    def item(where: str, i: int, raw: object) -> dict:
        if not isinstance(raw, dict):
            raise InputError(str(path), f"{where}.{i}", "must be a mapping")
        out = FlowItem()
        for key, value in raw.items():
            if isinstance(value, str) and key not in ("quantity", "load", "group", "label"):
                try:
                    value = yaml.safe_load(value) if value.strip() else None
                except yaml.YAMLError:
                    raise InputError(str(path), f"{where}.{i}.{key}", f"cannot read {value!r}") from None
            if value is not None and value != "":
                out[str(key)] = value
        return out

    data["targets"] = [item("targets", i, t) for i, t in enumerate(targets)]
    data["constraints"] = [item("constraints", i, c) for i, c in enumerate(constraints)]
    if not data["constraints"]:
        del data["constraints"]
    new = yaml_text(data)
    read_problem(path, new)
    return new


def read_problem(path: str | Path, text: str | None = None) -> Problem:
    """Read and validate a problem file into a Problem (every fault is an InputError);
    ``text``: the file's text, not yet saved (``path`` places the files it refers to)."""
    resolved = Path(path).resolve()
    _READING.add(resolved)
    try:
        return _read_problem(Path(path), text)
    finally:
        _READING.discard(resolved)


def _read_problem(path: Path, text: str | None = None) -> Problem:
    doc = load_yaml(path, text)
    data = schema.check_keys(doc, (), doc.data, TOP_REQUIRED, TOP_OPTIONAL)
    name = schema.text(doc, ("name",), data["name"])
    if ("start" in data) == ("corner" in data):
        raise doc.error((), "give the start layout either as 'start: FILE' or as a 'corner:' block")
    if "start" in data:
        start = read_layout_reference(doc, ("start",), data["start"])
    else:
        start = parse_corner(doc, ("corner",), data["corner"], name)
        check_corner(doc, ("corner",), start)
    start = with_car(doc, data, start)

    fixed: dict[str, float] = {}
    for kp, point, axis, value in _expand_points(doc, ("set",), data.get("set") or {}, "set"):
        fixed[f"{point}.{axis}"] = schema.number(doc, kp, value)
    start = start.with_coordinates(fixed).replace(name=name, source=str(path))

    # A free coordinate's field is "design.point.axis" whichever form the file uses; its line
    # is that of the key the file wrote.
    aliases: dict[tuple, tuple] = {}
    free: list[FreeCoordinate] = []
    for kp, point, axis, value in _expand_points(doc, ("design",), data["design"], "design"):
        free.append(_free(doc, kp, f"{point}.{axis}", value, start))
        aliases.setdefault(("design", f"{point}.{axis}"), kp)

    grid_block = schema.check_keys(doc, ("grid",), data["grid"], ("wheel_stroke", "rack_stroke"),
                                   ("roll",))
    strokes = parse_values(doc, ("grid", "wheel_stroke"), grid_block["wheel_stroke"], "wheel stroke")
    racks = parse_values(doc, ("grid", "rack_stroke"), grid_block["rack_stroke"], "rack stroke")
    rolls = np.zeros(0)
    if "roll" in grid_block:
        rolls = parse_values(doc, ("grid", "roll"), grid_block["roll"], "roll angle")
        if np.max(np.abs(rolls)) >= 30:
            raise doc.error(("grid", "roll"), "roll angles are degrees of body roll, |roll| < 30")
    if len(strokes) * len(racks) + len(rolls) > MAX_GRID:
        raise doc.error(("grid",), f"{len(strokes) * len(racks) + len(rolls)} grid points; at most "
                        f"{MAX_GRID}")

    load_set = _loads(doc, data["loads"], start) if "loads" in data else None
    # A file's target or constraint on loads of several members or cases is one item each in
    # the problem: ``origin`` takes a problem's index back to the file's.
    origin: dict[str, list[int]] = {"targets": [], "constraints": []}
    targets = []
    for i, item in enumerate(listed(doc, ("targets",), data.get("targets"))):
        kp = ("targets", i)
        schema.check_keys(doc, kp, item, ("target",), ("quantity", *LOAD_KEYS, "stroke", "rack",
                          "roll", "weight", "normalise", "group"))
        weight = schema.number(doc, kp + ("weight",), item.get("weight", 1.0))
        normalise = schema.text(doc, kp + ("normalise",), item["normalise"]) if "normalise" in item else None
        group = schema.text(doc, kp + ("group",), item["group"]) if "group" in item else "main"
        for quantity in _quantities(doc, kp, item, load_set, start):
            targets.append(Target(quantity, _target(doc, kp + ("target",), item["target"]),
                                  _selection(doc, kp, item), weight, normalise, group))
            origin["targets"].append(i)

    constraints = []
    for i, item in enumerate(listed(doc, ("constraints",), data.get("constraints"))):
        kp = ("constraints", i)
        schema.check_keys(doc, kp, item, (), ("quantity", *LOAD_KEYS, "stroke", "rack", "roll",
                                              "min", "max"))
        lo = schema.number(doc, kp + ("min",), item["min"]) if "min" in item else None
        hi = schema.number(doc, kp + ("max",), item["max"]) if "max" in item else None
        for quantity in _quantities(doc, kp, item, load_set, start):
            constraints.append(Constraint(quantity, _selection(doc, kp, item), lo, hi))
            origin["constraints"].append(i)

    pareto = parse_pareto(doc, data["pareto"]) if "pareto" in data else None
    tolerances = _tolerances(doc, data["tolerances"], start) if "tolerances" in data else None
    if "robust" in data and tolerances is None:
        raise doc.error(("robust",), "says how the tolerance stack is taken, and the problem "
                        "gives no 'tolerances'")
    try:
        normalise = schema.text(doc, ("normalise",), data["normalise"]) if "normalise" in data else "sum"
        return Problem(name, start, tuple(free), Grid(strokes, racks, rolls=rolls), tuple(targets),
                       tuple(constraints), solver_options(doc, data.get("solver") or {}), fixed,
                       str(data.get("description", "")), str(path), normalise, pareto,
                       tolerances, str(data.get("robust", "worst_case")),
                       _movement(doc, data.get("minimise_movement", False)), load_set,
                       data.get("refine_grid", 0))
    except ProblemError as exc:
        if exc.keypath and exc.keypath[0] not in data:  # not a field of the file (the set start)
            raise InputError(str(path), ".".join(map(str, exc.keypath)), exc.message) from None
        where = exc.keypath
        if len(where) > 1 and where[0] in origin and isinstance(where[1], int):
            where = (where[0], origin[where[0]][where[1]], *where[2:])
        raise doc.error(aliases.get(where, where), exc.message) from None
