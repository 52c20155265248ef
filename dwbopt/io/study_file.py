"""Study files: the layouts and design problems of a study, the figures to compare them on,
and an optional reference layout to beat (:mod:`dwbopt.studies.study`).

::

    name: fs-front-axle-study
    layouts:   {as drawn: fs_front_axle.yaml}             # label: layout file
    problems:  {designed: fs_front_axle_design.yaml}      # label: problem file, or
                                                          #   {problem: FILE, folder: NAME}
    reference: as drawn                                    # optional: the layout to beat
    states:    {stroke: -30:30:1, rack: [0, 15, 30]}      # optional: the comparison's states
    figures:
      bump_steer: {quantity: toe_change, stroke: -30:30:1, measure: max_abs, better: smaller}
      ackermann:  {quantity: ackermann, rack: 30, better: {target: 40}}
    spreads:
      camber_by_steer: {quantity: camber, along: steer_angle, lower_arm_angle: 0, rack: -50:50:1}
"""

from __future__ import annotations

import re
from pathlib import Path

from ..characteristics.catalogue import BY_NAME, unavailable, wrong_states
from ..problem.grid import Grid
from ..studies.study import MEASURES, SENSES, STATE_AXES, Figure, Spread, States, Study
from . import schema
from .problem_file import parse_values, read_layout_reference, read_problem_reference
from .yamlio import Document, load_yaml

TOP_REQUIRED = ("name", "figures")
TOP_OPTIONAL = ("title", "description", "layouts", "problems", "reference", "states", "spreads")
STATE_KEYS = ("stroke", "lower_arm_angle", "rack", "roll")
FIGURE_KEYS = STATE_KEYS + ("measure", "versus", "better", "label")


def _mapping(doc: Document, keypath: tuple, value: object) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise doc.error(keypath, f"expected a mapping, got {schema.describe(value)}")
    return value


def _arm_angles_apply(doc: Document, keypath: tuple, states: States, layouts: dict) -> None:
    """A lower-arm angle sweep needs every layout to have a lower arm (a five-link has none)."""
    if states.by != "lower_arm_angle":
        return
    for label, layout in layouts.items():
        if not layout.has_arm_angle:
            raise doc.error(keypath + ("lower_arm_angle",), f"'{label}' is a "
                            f"{layout.corner_type.replace('_', '-')} corner without a lower arm: "
                            "it has no lower-arm angle to sweep; give 'stroke' instead")


def _states(doc: Document, keypath: tuple, item: dict) -> States:
    """``stroke`` or ``lower_arm_angle`` with ``rack`` (each default 0), or ``roll``."""
    if "stroke" in item and "lower_arm_angle" in item:
        raise doc.error(keypath, "give 'stroke' or 'lower_arm_angle', not both")
    if "roll" in item:
        extra = [k for k in ("stroke", "lower_arm_angle", "rack") if k in item]
        if extra:
            raise doc.error(keypath + (extra[0],), "roll states are at rack 0 with the stroke "
                            "the roll gives; drop this key or 'roll'")
        rolls = parse_values(doc, keypath + ("roll",), item["roll"], "roll angle")
        return States(rolls=tuple(float(r) for r in rolls))
    by = "lower_arm_angle" if "lower_arm_angle" in item else "wheel_stroke"
    key = "lower_arm_angle" if by == "lower_arm_angle" else "stroke"
    strokes = parse_values(doc, keypath + (key,), item.get(key, 0.0), key.replace("_", " "))
    racks = parse_values(doc, keypath + ("rack",), item.get("rack", 0.0), "rack stroke")
    return States(tuple(float(s) for s in strokes), tuple(float(r) for r in racks), by)


def _quantity(doc: Document, keypath: tuple, value: object, layouts: dict) -> str:
    name = schema.text(doc, keypath, value)
    if name not in BY_NAME:
        raise doc.error(keypath, f"unknown quantity '{name}'{schema.did_you_mean(name, tuple(BY_NAME))}")
    for label, layout in layouts.items():
        why = unavailable(name, layout)
        if why:
            raise doc.error(keypath, f"'{name}' cannot be computed for {label}: {why}")
    return name


def _better(doc: Document, keypath: tuple, value: object) -> str | float | None:
    if value == "none":
        return None
    if isinstance(value, dict):
        schema.check_keys(doc, keypath, value, ("target",))
        return schema.number(doc, keypath + ("target",), value["target"])
    if value not in SENSES:
        raise doc.error(keypath, f"expected smaller, larger, none or {{target: VALUE}}, got "
                        f"{schema.describe(value)}")
    return str(value)


def _label(doc: Document, keypath: tuple, value: object, labels: list[str]) -> str:
    label = schema.text(doc, keypath, value)
    if label not in labels:
        raise doc.error(keypath, f"'{label}' is none of the study's layouts and problems "
                        f"({', '.join(labels)})")
    return label


def _figure(doc: Document, keypath: tuple, key: str, item: object, layouts: dict,
            labels: list[str]) -> Figure:
    item = schema.check_keys(doc, keypath, item, ("quantity",), FIGURE_KEYS)
    states = _states(doc, keypath, item)
    _arm_angles_apply(doc, keypath, states, layouts)
    quantity = _quantity(doc, keypath + ("quantity",), item["quantity"], layouts)
    wrong = wrong_states(quantity, bool(states.rolls))
    if wrong:
        raise doc.error(keypath + (wrong[0],), wrong[1])
    measure = schema.text(doc, keypath + ("measure",), item.get("measure", "value"))
    if measure not in MEASURES:
        raise doc.error(keypath + ("measure",), f"expected one of {', '.join(MEASURES)}, got "
                        f"'{measure}'")
    versus = _label(doc, keypath + ("versus",), item["versus"], labels) if "versus" in item else None
    better = _better(doc, keypath + ("better",), item.get("better", "smaller"))
    label = schema.text(doc, keypath + ("label",), item["label"]) if "label" in item else ""
    try:
        return Figure(key, quantity, states, measure, versus, better, label)
    except ValueError as exc:
        raise doc.error(keypath + ("measure",), str(exc)) from None


def _spread(doc: Document, keypath: tuple, key: str, item: object, layouts: dict) -> Spread:
    item = schema.check_keys(doc, keypath, item, ("quantity", "along"), STATE_KEYS)
    states = _states(doc, keypath, item)
    _arm_angles_apply(doc, keypath, states, layouts)
    if states.rolls:
        raise doc.error(keypath + ("roll",), "a spread is taken over stroke × rack states")
    quantity = _quantity(doc, keypath + ("quantity",), item["quantity"], layouts)
    along = schema.text(doc, keypath + ("along",), item["along"])
    if along not in STATE_AXES:
        along = _quantity(doc, keypath + ("along",), along, layouts)
    if states.size < 2:
        raise doc.error(keypath, "a spread needs a curve: give several strokes or racks")
    return Spread(key, quantity, along, states)


def _key(doc: Document, keypath: tuple, key: object) -> str:
    if not isinstance(key, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", key):
        raise doc.error(keypath, "a figure's key must be a name of letters, digits and '_' "
                        "(it names the figure in study.json)")
    return key


def _folder(doc: Document, keypath: tuple, value: object) -> str:
    name = schema.text(doc, keypath, value)
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", name):
        raise doc.error(keypath, f"'{name}' is not a plain folder name (letters, digits, '.', "
                        "'_', '-')")
    return name


def slug(label: str) -> str:
    """A folder name for a label: "offset (dwbopt)" → "offset-dwbopt"."""
    return re.sub(r"[^a-z0-9]+", "-", label.lower()).strip("-") or "solution"


def read_study(path: str | Path) -> Study:
    """Read a study file; the layouts keep the labels the file gives them, for the report."""
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, TOP_REQUIRED, TOP_OPTIONAL)
    name = schema.text(doc, ("name",), data["name"])
    layouts = {}
    for label, file in _mapping(doc, ("layouts",), data.get("layouts")).items():
        label = schema.text(doc, ("layouts",), label)
        layout = read_layout_reference(doc, ("layouts", label), file)
        layouts[label] = layout.replace(source=str(file))
    problems, starts = {}, {}
    for label, item in _mapping(doc, ("problems",), data.get("problems")).items():
        kp = ("problems", label)
        if label in layouts:
            raise doc.error(kp, f"'{label}' is already a layout's label")
        folder = slug(str(label))
        if isinstance(item, dict):
            schema.check_keys(doc, kp, item, ("problem",), ("folder",))
            if "folder" in item:
                folder = _folder(doc, kp + ("folder",), item["folder"])
            file, kp = item["problem"], kp + ("problem",)
        else:
            file = item
        problem = read_problem_reference(doc, kp, file)
        if folder in (p[1] for p in problems.values()):
            raise doc.error(kp, f"two problems write to folder '{folder}'; give each a 'folder'")
        problems[str(label)] = (problem, folder)
        starts[str(label)] = problem.start
    labels = list(layouts) + list(problems)
    if not labels:
        raise doc.error((), "a study needs 'layouts' or 'problems' (at least one)")
    every = layouts | starts
    reference = _label(doc, ("reference",), data["reference"], labels) if "reference" in data else None
    states = None
    if "states" in data:
        item = schema.check_keys(doc, ("states",), data["states"], (), ("stroke", "rack"))
        s = _states(doc, ("states",), item)
        _arm_angles_apply(doc, ("states",), s, every)
        states = Grid(s.strokes, s.racks) if "stroke" in item or "rack" in item else None
    figures = tuple(_figure(doc, ("figures", key), _key(doc, ("figures", key), key), item, every,
                            labels)
                    for key, item in _mapping(doc, ("figures",), data["figures"]).items())
    if not figures:
        raise doc.error(("figures",), "a study needs at least one figure")
    spreads = tuple(_spread(doc, ("spreads", key), _key(doc, ("spreads", key), key), item, every)
                    for key, item in _mapping(doc, ("spreads",), data.get("spreads")).items())
    title = schema.text(doc, ("title",), data["title"]) if "title" in data else ""
    return Study(name, layouts, problems, figures, spreads, reference, states, title,
                 str(data.get("description", "")).strip(), str(path))
