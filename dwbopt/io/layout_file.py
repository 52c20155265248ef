"""Layout files: ``name``, ``description`` and a ``corner:`` block (or ``corners:`` with
``left`` and ``right`` for an asymmetric axle), with optional ``vehicle:`` and
``conventions:`` blocks; read and written.

Body frame O-XYZ (paper, ch. 3.1): origin on the vehicle centreline, X to the left, Y
rearward, Z up, millimetres; angles in degrees.  A right corner (``side: right``) is given as
it is on the car, at X < 0.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from ..errors import LinkageError
from ..model.actuation import DROPLINK_MEMBERS, TYPES, Actuation
from ..model.checks import check_linkage
from ..model.layout import Layout, design_kingpin, spindle_direction, spindle_point_for
from ..model.points import CORNER_TYPES, actuation_members, allowed_points, required_points
from ..model.vehicle import (
    AXLES,
    BRAKES,
    CONVENTION_CHOICES,
    REPORT_KEYS,
    VEHICLE_KEYS,
    Conventions,
    Vehicle,
    value_error,
)
from . import schema
from .compliance_block import compliance_dict, parse_compliance
from .envelopes_block import envelopes_dict, parse_envelopes
from .yamlio import Document, load_yaml

CORNER_REQUIRED = ("hardpoints", "static_toe", "static_camber", "tire_radius")
CORNER_OPTIONAL = ("type", "spindle_length", "wheel_centre", "tire_diameter", "side", "rack_axis",
                   "actuation", "anti_roll_bar", "envelopes", "compliance")
LAYOUT_OPTIONAL = ("name", "description", "vehicle", "conventions", "packaging")
#: Decimals of the free coordinates a solution writes (rounded into their packaging box).
SOLUTION_DECIMALS = 6


def _choice(doc: Document, keypath: tuple, value: object, choices: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in choices:
        raise doc.error(keypath, f"expected one of {', '.join(choices)}, got {schema.describe(value)}")
    return value


def parse_vehicle(doc: Document, keypath: tuple, block: object) -> Vehicle:
    """A ``vehicle:`` block: every key optional; lengths positive, fractions in [0, 1]."""
    keys = tuple(k for k, _, _ in VEHICLE_KEYS + REPORT_KEYS) + ("brakes", "axle")
    block = schema.check_keys(doc, keypath, block, (), keys)
    values: dict = {}
    for key, _, rule in VEHICLE_KEYS + REPORT_KEYS:
        if key in block:
            v = schema.number(doc, keypath + (key,), block[key])
            why = value_error(rule, v)          # the vehicle's own rule, said at the file's line
            if why:
                raise doc.error(keypath + (key,), why)
            values[key] = v
    for key, choices in (("brakes", BRAKES), ("axle", AXLES)):
        if key in block:
            values[key] = _choice(doc, keypath + (key,), block[key], choices)
    return Vehicle(**values)


def parse_conventions(doc: Document, keypath: tuple, block: object) -> Conventions:
    """A ``conventions:`` block: the definitions of other tools (:class:`Conventions`)."""
    block = schema.check_keys(doc, keypath, block, (), tuple(CONVENTION_CHOICES))
    return Conventions(**{k: _choice(doc, keypath + (k,), v, CONVENTION_CHOICES[k])
                          for k, v in block.items()})


def parse_corner(doc: Document, keypath: tuple, corner: object, name: str) -> Layout:
    """Validate a ``corner:`` block (at ``keypath`` in ``doc``) into a Layout.

    The wheel is given either by ``spindle_point`` (a hardpoint) and ``spindle_length`` (the
    paper) or by ``wheel_centre`` (the spindle axis then follows from static toe and camber,
    and W' is its point nearest the kingpin axis).  Damper points are optional, together."""
    corner = schema.check_keys(doc, keypath, corner, CORNER_REQUIRED, CORNER_OPTIONAL)
    by_centre = "wheel_centre" in corner
    if by_centre and "spindle_length" in corner:
        raise doc.error(keypath + ("wheel_centre",), "give the wheel either as 'wheel_centre' or "
                        "as hardpoints.spindle_point with 'spindle_length', not both")
    if not by_centre and "spindle_length" not in corner:
        raise doc.error(keypath, "missing key 'spindle_length' (or give 'wheel_centre: [x, y, z]' "
                        "instead of hardpoints.spindle_point)")
    corner_type = _choice(doc, keypath + ("type",), corner.get("type", "double_wishbone"),
                          CORNER_TYPES)
    # The wheel-centre form leaves the spindle point out.
    required = tuple(n for n in required_points(corner_type) if not (by_centre and n == "spindle_point"))
    allowed = tuple(n for n in allowed_points(corner_type)
                    if n not in required and not (by_centre and n == "spindle_point"))
    hp_raw = schema.check_keys(doc, keypath + ("hardpoints",), corner["hardpoints"], required, allowed)
    hp = {n: np.array(schema.vector3(doc, keypath + ("hardpoints", n), v)) for n, v in hp_raw.items()}
    actuation = parse_actuation(doc, keypath, corner, hp, corner_type)
    side = _choice(doc, keypath + ("side",), corner.get("side", "left"), ("left", "right"))
    toe = schema.number(doc, keypath + ("static_toe",), corner["static_toe"])
    camber = schema.number(doc, keypath + ("static_camber",), corner["static_camber"])
    for key, value in (("static_toe", toe), ("static_camber", camber)):
        if abs(value) >= 45:
            raise doc.error(keypath + (key,), f"{value:g} deg is not a static alignment angle "
                            "(degrees expected, |angle| < 45)")
    if by_centre:
        centre = np.array(schema.vector3(doc, keypath + ("wheel_centre",), corner["wheel_centre"]))
        spindle = spindle_direction(toe, camber, side)
        hp["spindle_point"] = spindle_point_for(centre, spindle, *design_kingpin(corner_type, hp))
        sw = float(np.linalg.norm(centre - hp["spindle_point"]))
        if sw < 1.0:   # the wheel centre on the kingpin: keep W' inboard, on the spindle axis
            hp["spindle_point"] = centre - 50.0 * spindle
            sw = 50.0
        if float((centre - hp["spindle_point"]) @ spindle) < 0:
            raise doc.error(keypath + ("wheel_centre",), "lies inboard of the kingpin axis: is "
                            f"the corner mirrored, or is side: {side} wrong?")
    else:
        sw = schema.number(doc, keypath + ("spindle_length",), corner["spindle_length"], positive=True)
    rt = schema.number(doc, keypath + ("tire_radius",), corner["tire_radius"], positive=True)
    dt = None
    if "tire_diameter" in corner:
        dt = schema.number(doc, keypath + ("tire_diameter",), corner["tire_diameter"], positive=True)
        if dt < 2 * rt:
            raise doc.error(keypath + ("tire_diameter",),
                            f"{dt:g} mm is smaller than twice the effective radius ({2 * rt:g} mm)")
    rack_axis = (1.0, 0.0, 0.0)
    if "rack_axis" in corner:
        rack_axis = schema.vector3(doc, keypath + ("rack_axis",), corner["rack_axis"])
        if np.linalg.norm(rack_axis) < 1e-9:
            raise doc.error(keypath + ("rack_axis",), "has no direction (all zero)")
    envelopes = (parse_envelopes(doc, keypath + ("envelopes",), corner["envelopes"])
                 if "envelopes" in corner else None)
    compliance = (parse_compliance(doc, keypath + ("compliance",), corner["compliance"])
                  if "compliance" in corner else None)
    try:
        layout = Layout(name, hp, sw, toe, camber, rt, dt, source=str(doc.path), side=side,
                        rack_axis=tuple(rack_axis), wheel_centre_given=by_centre,
                        actuation=actuation, corner_type=corner_type, envelopes=envelopes,
                        compliance=compliance)
        # Names checked against the corner's load path (CasADi: a file without envelopes or
        # compliance reads with no numerics).
        if envelopes is not None:
            from ..model.clearance import packaging
            packaging(layout)
        if compliance is not None:
            from ..analysis.compliance import checked_carriers
            checked_carriers(layout)
        return layout
    except ValueError as exc:   # the layout's own rules, said at the field they name
        raise _placed(doc, keypath, exc) from None


def _placed(doc: Document, keypath: tuple, exc: ValueError) -> Exception:
    """A layout's or actuation's ``"field.path: message"`` as the file's error at that field."""
    field, _, message = str(exc).partition(": ")
    return doc.error(keypath + tuple(field.split(".")), message)


def parse_actuation(doc: Document, keypath: tuple, corner: dict, hp: dict,
                    corner_type: str = "double_wishbone") -> Actuation:
    """The corner's ``actuation:`` block (``type``: direct, pushrod or pullrod; ``damper_on``,
    ``rod_on``, ``spring_rate``) and its ``anti_roll_bar:`` block (``droplink_on``, ``rate``), each
    checked against the points the corner gives.  A corner type with one member to carry the
    parts (a five-link's upright) has it by default."""
    block = schema.check_keys(doc, keypath + ("actuation",), corner.get("actuation") or {}, (),
                              ("type", "damper_on", "rod_on", "spring_rate"))
    kp = keypath + ("actuation",)
    members = actuation_members(corner_type, hp)
    values: dict = {}
    for key, choices in (("type", TYPES), ("damper_on", members), ("rod_on", members)):
        if key in block:
            values[key] = _choice(doc, kp + (key,), block[key], choices)
    if "spring_rate" in block:
        values["spring_rate"] = schema.number(doc, kp + ("spring_rate",), block["spring_rate"],
                                              positive=True)
    rocker = values.get("type", "direct") != "direct"
    # Which points a type needs is the layout's rule (Layout); which keys a type takes, the file's.
    if rocker and "damper_on" in values:
        raise doc.error(kp + ("damper_on",), f"a {values['type']}'s damper is on the rocker; "
                        "damper_on is for type: direct")
    if not rocker and "rod_on" in values:
        raise doc.error(kp + ("rod_on",), "rod_on is for type: pushrod or pullrod")
    bar_members = DROPLINK_MEMBERS
    if len(members) == 1:      # one member carries the parts (a five-link's upright)
        values.setdefault("rod_on" if rocker else "damper_on", members[0])
        values["droplink_on"] = members[0]
        bar_members = members + ("rocker",)
    bar = corner.get("anti_roll_bar")
    if bar is not None:
        bk = keypath + ("anti_roll_bar",)
        bar = schema.check_keys(doc, bk, bar, (), ("droplink_on", "rate"))
        if "arb_axis_a" not in hp:
            raise doc.error(bk, "needs the bar's points in hardpoints: arb_axis_a, arb_axis_b, "
                            "arb_lever, droplink_end")
        if "droplink_on" in bar:
            values["droplink_on"] = _choice(doc, bk + ("droplink_on",), bar["droplink_on"],
                                            bar_members)
        if "rate" in bar:
            values["bar_rate"] = schema.number(doc, bk + ("rate",), bar["rate"], positive=True)
    return Actuation(**values)      # every value checked above


def check_corner(doc: Document, keypath: tuple, layout: Layout) -> None:
    """:func:`check_linkage` with the fault placed at the hardpoint it names."""
    try:
        check_linkage(layout)
    except LinkageError as exc:
        point = exc.point
        where = keypath + (("hardpoints", point) if point != "spindle_point"
                           or not layout.wheel_centre_given else ("wheel_centre",))
        raise doc.error(where, exc.reason) from None


def with_car(doc: Document, data: dict, layout: Layout) -> Layout:
    """``layout`` with the file's ``vehicle:`` and ``conventions:`` blocks, if any."""
    changes: dict = {}
    if "vehicle" in data:
        changes["vehicle"] = parse_vehicle(doc, ("vehicle",), data["vehicle"])
    if "conventions" in data:
        changes["conventions"] = parse_conventions(doc, ("conventions",), data["conventions"])
    return layout.replace(**changes) if changes else layout


def read_layout(path: str | Path, text: str | None = None) -> Layout:
    """Read and validate a layout file (``name``, ``corner`` or ``corners``; ``description``,
    ``vehicle``, ``conventions`` optional); each corner must describe a linkage
    (:func:`dwbopt.model.checks.check_linkage`).  With ``corners:`` the layout is the left
    corner and the right one is its ``other``.  ``text``: the file's text, not yet saved."""
    doc = load_yaml(path, text)
    if "corner" not in doc.data and "corners" not in doc.data:  # maybe no layout at all
        raise doc.error((), "is not a layout file: it has no 'corner:' block")
    if "corner" in doc.data and "corners" in doc.data:
        raise doc.error(("corners",), "give either 'corner:' (and its mirror image) or "
                        "'corners:' with left and right, not both")
    key = "corner" if "corner" in doc.data else "corners"
    data = schema.check_keys(doc, (), doc.data, (key,), LAYOUT_OPTIONAL)
    name = schema.text(doc, ("name",), data["name"]) if "name" in data else Path(path).stem
    if key == "corner":
        layout = parse_corner(doc, ("corner",), data["corner"], name)
        check_corner(doc, ("corner",), layout)
    else:
        both = schema.check_keys(doc, ("corners",), data["corners"], ("left", "right"))
        corners = {}
        for side in ("left", "right"):
            kp = ("corners", side)
            block = both[side]
            if isinstance(block, dict) and block.get("side", side) != side:
                raise doc.error(kp + ("side",), f"the {side} corner cannot have side: {block['side']}")
            if isinstance(block, dict):
                block = {**block, "side": side}
            corners[side] = parse_corner(doc, kp, block, name)
            check_corner(doc, kp, corners[side])
        if corners["left"].rack_axis != corners["right"].rack_axis:
            raise doc.error(("corners", "right", "rack_axis"), "differs from the left corner's: "
                            "the rack is one body, both ends move along one axis")
        layout = corners["left"].replace(other=corners["right"])
    layout = with_car(doc, data, layout)
    if "packaging" in data:
        layout = layout.replace(packaging=_packaging(doc, data["packaging"], layout))
    if layout.other is not None:
        layout = layout.replace(other=layout.other.replace(vehicle=layout.vehicle,
                                                           conventions=layout.conventions))
    return layout.replace(description=str(data.get("description", "")))


def _packaging(doc: Document, block: object, layout: Layout) -> dict[str, tuple[float, float]]:
    """``packaging: {point.axis: [min, max]}``: a solution's packaging box."""
    if not isinstance(block, dict):
        raise doc.error(("packaging",), f"expected a mapping point.axis: [min, max], got "
                        f"{schema.describe(block)}")
    out = {}
    for key, value in block.items():
        kp = ("packaging", key)
        point, _, axis = str(key).partition(".")
        if key not in layout.bushing_rates and (point not in layout.hardpoints
                                                or axis not in ("x", "y", "z")):
            raise doc.error(kp, "is not a coordinate point.axis (or a bushing's rate) of this "
                            "layout")
        if not isinstance(value, list) or len(value) != 2:
            raise doc.error(kp, f"expected [min, max] in mm, got {schema.describe(value)}")
        lo, hi = (schema.number(doc, kp + (i,), v) for i, v in enumerate(value))
        if lo > hi:
            raise doc.error(kp, f"min {lo:g} is greater than max {hi:g}")
        out[key] = (lo, hi)
    return out


def inside(value: float, lower: float, upper: float, decimals: int) -> float:
    """``value`` at ``decimals``, rounded towards the inside of [lower, upper] where the nearest
    rounding would leave it."""
    step = 10.0 ** -decimals
    v = round(value, decimals)
    if v > upper:
        v = math.floor(upper / step + 1e-9) * step
    if v < lower:
        v = math.ceil(lower / step - 1e-9) * step
    return round(v, decimals)


def corner_dict(layout: Layout) -> dict:
    """One corner as the plain data of a ``corner:`` block, in the form it was given; a
    solution's free coordinates at :data:`SOLUTION_DECIMALS`, rounded into their box."""
    names = [n for n in allowed_points(layout.corner_type) if n in layout.hardpoints
             and not (layout.wheel_centre_given and n == "spindle_point")]
    corner: dict = {}
    if layout.corner_type != "double_wishbone":
        corner["type"] = layout.corner_type
    if layout.side != "left":
        corner["side"] = layout.side
    corner["hardpoints"] = {n: [schema.tidy(v) for v in layout.hardpoints[n]] for n in names}
    for key, (lo, hi) in layout.packaging.items():
        point, _, axis = key.partition(".")
        if point in corner["hardpoints"] and axis in ("x", "y", "z"):
            i = "xyz".index(axis)
            corner["hardpoints"][point][i] = schema.tidy(
                inside(float(layout.hardpoints[point][i]), lo, hi, SOLUTION_DECIMALS))
    if layout.wheel_centre_given:
        corner["wheel_centre"] = [schema.tidy(v) for v in layout.wheel_centre]
    else:
        corner["spindle_length"] = schema.tidy(layout.spindle_length)
    corner["static_toe"] = schema.tidy(layout.static_toe)
    corner["static_camber"] = schema.tidy(layout.static_camber)
    corner["tire_radius"] = schema.tidy(layout.tire_radius)
    if layout.tire_diameter is not None:
        corner["tire_diameter"] = schema.tidy(layout.tire_diameter)
    if layout.rack_axis != (1.0, 0.0, 0.0):
        corner["rack_axis"] = [schema.tidy(v) for v in layout.rack_axis]
    act = layout.actuation
    block: dict = {}
    if act.type != "direct":
        block["type"] = act.type
        if act.rod_on != "lower_arm":
            block["rod_on"] = act.rod_on
    elif act.damper_on != "lower_arm":
        block["damper_on"] = act.damper_on
    if act.spring_rate is not None:
        block["spring_rate"] = schema.tidy(act.spring_rate)
    if block:
        corner["actuation"] = block
    if layout.has("anti_roll_bar"):
        corner["anti_roll_bar"] = {"droplink_on": act.droplink_on} | (
            {"rate": schema.tidy(act.bar_rate)} if act.bar_rate is not None else {})
    if layout.envelopes is not None:
        corner["envelopes"] = envelopes_dict(layout.envelopes)
    if layout.compliance is not None:
        corner["compliance"] = compliance_dict(layout.compliance)
    return corner


def layout_dict(layout: Layout) -> dict:
    """The layout as the plain data of a layout file."""
    out: dict = {"name": layout.name}
    if layout.description:
        out["description"] = layout.description
    if layout.other is None:
        out["corner"] = corner_dict(layout)
    else:
        left, right = corner_dict(layout), corner_dict(layout.other)
        left.pop("side", None)
        right.pop("side", None)
        out["corners"] = {"left": left, "right": right}
    vehicle = layout.vehicle
    if vehicle != Vehicle():
        block = {k: schema.tidy(getattr(vehicle, k)) for k, _, _ in VEHICLE_KEYS + REPORT_KEYS
                 if getattr(vehicle, k) is not None}
        block.update({k: getattr(vehicle, k) for k in ("brakes", "axle")
                      if getattr(vehicle, k) != getattr(Vehicle(), k)})
        out["vehicle"] = block
    if not layout.conventions.is_default:
        out["conventions"] = {k: getattr(layout.conventions, k) for k in CONVENTION_CHOICES}
    if layout.packaging:
        out["packaging"] = {k: [schema.tidy(lo), schema.tidy(hi)] for k, (lo, hi) in layout.packaging.items()}
    return out


class _FlowListDumper(yaml.SafeDumper):
    pass


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowListDumper.add_representer(list, _represent_list)


def _represent_str(dumper: yaml.SafeDumper, data: str):
    # A text of several lines (a description) as a block, as people write it.
    return dumper.represent_scalar("tag:yaml.org,2002:str", data, style="|" if "\n" in data else None)


_FlowListDumper.add_representer(str, _represent_str)


class FlowItem(dict):
    """A mapping written on one line (a problem file's target or constraint item)."""


_FlowListDumper.add_representer(
    FlowItem, lambda dumper, data: dumper.represent_mapping("tag:yaml.org,2002:map", data,
                                                             flow_style=True))


def yaml_text(data: dict) -> str:
    """Plain data as a dwbopt file's YAML: keys in their order, numeric lists on one line."""
    return yaml.dump(data, Dumper=_FlowListDumper, sort_keys=False, width=100, allow_unicode=True)


def layout_yaml(layout: Layout) -> str:
    """The text of a layout file that :func:`read_layout` reads back as the same layout."""
    return yaml.dump(layout_dict(layout), Dumper=_FlowListDumper, sort_keys=False, width=100)
