"""A corner's ``envelopes:`` block (:mod:`dwbopt.model.envelopes`), read and written.

.. code-block:: yaml

    envelopes:
      members: {tie_rod: 16, lower_front_leg: 22}    # capsule diameters, mm (others: 0)
      rim: {inner_diameter: 230, width: 180, offset: 0}
      caliper: {a: [560, -60, 280], b: [560, 40, 320], diameter: 50}
      chassis:
        - {name: frame_lower, tube: [[200, -300, 100], [200, 300, 100]], diameter: 25}
        - {name: floor, plane: {point: [0, 0, 40], normal: [0, 0, 1]}}
        - {name: cockpit, box: [[-250, 300, 50], [250, 900, 900]]}
      driveshaft: {inner: [150, 0, 250], inner_axis: [1, 0, 0], diameter: 30}
      ignore: [[pushrod, frame_lower]]
"""

from __future__ import annotations

import numpy as np

from ..model.envelopes import KINDS, Box, Driveshaft, Envelopes, Plane, Rim, Tube
from . import schema
from .yamlio import Document

KEYS = ("members", "rim", "caliper", "chassis", "driveshaft", "ignore")


def _point(doc: Document, kp: tuple, value: object) -> tuple[float, float, float]:
    return tuple(schema.vector3(doc, kp, value))


def _two_points(doc: Document, kp: tuple, value: object) -> tuple[tuple, tuple]:
    if not isinstance(value, list) or len(value) != 2:
        raise doc.error(kp, f"expected two points [[x, y, z], [x, y, z]], got {schema.describe(value)}")
    return _point(doc, kp + (0,), value[0]), _point(doc, kp + (1,), value[1])


def _direction(doc: Document, kp: tuple, value: object) -> tuple[float, float, float]:
    v = np.array(_point(doc, kp, value))
    norm = float(np.linalg.norm(v))
    if norm < 1e-9:
        raise doc.error(kp, "has no direction (all zero)")
    return tuple(float(x) for x in v / norm)


def _diameter(doc: Document, kp: tuple, block: dict) -> float:
    if "diameter" not in block:
        return 0.0
    value = schema.number(doc, kp + ("diameter",), block["diameter"])
    if value < 0:
        raise doc.error(kp + ("diameter",), f"must not be negative, got {value:g}")
    return value


def _keepout(doc: Document, kp: tuple, item: object) -> Tube | Plane | Box:
    if not isinstance(item, dict):
        raise doc.error(kp, f"expected a mapping with name and one of {', '.join(KINDS)}, got "
                        f"{schema.describe(item)}")
    kinds = [k for k in KINDS if k in item]
    if len(kinds) != 1:
        raise doc.error(kp, f"give exactly one of {', '.join(KINDS)}")
    kind = kinds[0]
    allowed = ("diameter",) if kind == "tube" else ()
    item = schema.check_keys(doc, kp, item, ("name", kind), allowed)
    name = schema.text(doc, kp + ("name",), item["name"])
    if not name.isidentifier():
        raise doc.error(kp + ("name",), f"'{name}' must be one word (letters, digits, _)")
    if kind == "tube":
        a, b = _two_points(doc, kp + ("tube",), item["tube"])
        return Tube(name, a, b, _diameter(doc, kp, item))
    if kind == "plane":
        plane = schema.check_keys(doc, kp + ("plane",), item["plane"], ("point", "normal"))
        return Plane(name, _point(doc, kp + ("plane", "point"), plane["point"]),
                     _direction(doc, kp + ("plane", "normal"), plane["normal"]))
    lo, hi = _two_points(doc, kp + ("box",), item["box"])
    if any(a >= b for a, b in zip(lo, hi, strict=True)):
        raise doc.error(kp + ("box",), "the first corner must be below the second in x, y and z")
    return Box(name, lo, hi)


def parse_envelopes(doc: Document, kp: tuple, block: object) -> Envelopes:
    """The ``envelopes:`` block at ``kp`` (see the module's text)."""
    block = schema.check_keys(doc, kp, block, (), KEYS)
    values: dict = {}
    if "members" in block:
        members = schema.check_keys(doc, kp + ("members",), block["members"], (),
                                    tuple(str(k) for k in (block["members"] or {})))
        out = {}
        for name, value in members.items():
            d = schema.number(doc, kp + ("members", name), value)
            if d < 0:
                raise doc.error(kp + ("members", name), f"a diameter must not be negative, got {d:g}")
            out[str(name)] = d
        values["members"] = out
    if "rim" in block:
        rk = kp + ("rim",)
        rim = schema.check_keys(doc, rk, block["rim"], ("inner_diameter", "width"), ("offset",))
        values["rim"] = Rim(schema.number(doc, rk + ("inner_diameter",), rim["inner_diameter"],
                                          positive=True),
                            schema.number(doc, rk + ("width",), rim["width"], positive=True),
                            schema.number(doc, rk + ("offset",), rim.get("offset", 0)))
    if "caliper" in block:
        ck = kp + ("caliper",)
        cal = schema.check_keys(doc, ck, block["caliper"], ("a", "b"), ("diameter",))
        values["caliper"] = Tube("caliper", _point(doc, ck + ("a",), cal["a"]),
                                 _point(doc, ck + ("b",), cal["b"]), _diameter(doc, ck, cal))
    if "chassis" in block:
        items = block["chassis"]
        if not isinstance(items, list):
            raise doc.error(kp + ("chassis",), f"expected a list of keep-outs, got {schema.describe(items)}")
        shapes = [_keepout(doc, kp + ("chassis", i), item) for i, item in enumerate(items)]
        names = [s.name for s in shapes]
        for i, name in enumerate(names):
            if name in names[:i] or name in ("rim", "caliper", "driveshaft"):
                raise doc.error(kp + ("chassis", i, "name"), f"'{name}' is taken (each keep-out "
                                "has its own name; rim, caliper and driveshaft are the wheel's)")
        values["chassis"] = tuple(shapes)
    if "driveshaft" in block:
        dk = kp + ("driveshaft",)
        ds = schema.check_keys(doc, dk, block["driveshaft"], ("inner",), ("inner_axis", "diameter"))
        values["driveshaft"] = Driveshaft(
            _point(doc, dk + ("inner",), ds["inner"]),
            _direction(doc, dk + ("inner_axis",), ds["inner_axis"]) if "inner_axis" in ds
            else (1.0, 0.0, 0.0), _diameter(doc, dk, ds))
    if "ignore" in block:
        pairs = block["ignore"]
        ik = kp + ("ignore",)
        if not isinstance(pairs, list):
            raise doc.error(ik, f"expected a list of pairs [a, b], got {schema.describe(pairs)}")
        for i, pair in enumerate(pairs):
            if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(n, str) for n in pair)):
                raise doc.error(ik + (i,), f"expected a pair [a, b] of names, got {schema.describe(pair)}")
        values["ignore"] = frozenset(frozenset(p) for p in pairs)
    return Envelopes(**values)


def _vec(v: tuple) -> list:
    return [schema.tidy(x) for x in v]


def envelopes_dict(env: Envelopes) -> dict:
    """The plain data of an ``envelopes:`` block that :func:`parse_envelopes` reads back."""
    out: dict = {}
    if env.members:
        out["members"] = {k: schema.tidy(v) for k, v in env.members}
    if env.rim is not None:
        out["rim"] = {"inner_diameter": schema.tidy(env.rim.inner_diameter),
                      "width": schema.tidy(env.rim.width), "offset": schema.tidy(env.rim.offset)}
    if env.caliper is not None:
        out["caliper"] = {"a": _vec(env.caliper.a), "b": _vec(env.caliper.b),
                          "diameter": schema.tidy(env.caliper.diameter)}
    chassis = []
    for s in env.chassis:
        if isinstance(s, Tube):
            chassis.append({"name": s.name, "tube": [_vec(s.a), _vec(s.b)],
                            "diameter": schema.tidy(s.diameter)})
        elif isinstance(s, Plane):
            chassis.append({"name": s.name, "plane": {"point": _vec(s.point),
                                                      "normal": _vec(s.normal)}})
        else:
            chassis.append({"name": s.name, "box": [_vec(s.lower), _vec(s.upper)]})
    if chassis:
        out["chassis"] = chassis
    if env.driveshaft is not None:
        ds = env.driveshaft
        out["driveshaft"] = {"inner": _vec(ds.inner), "inner_axis": _vec(ds.inner_axis),
                             "diameter": schema.tidy(ds.diameter)}
    if env.ignore:
        out["ignore"] = sorted(sorted(p) for p in env.ignore)
    return out
