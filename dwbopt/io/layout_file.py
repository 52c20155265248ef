"""Layout files: ``name``, ``description`` and a ``corner:`` block, read and written.

Body frame O-XYZ (paper, ch. 3.1): origin on the vehicle centreline, X outboard (left),
Y rearward, Z up, millimetres; angles in degrees.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from ..errors import LinkageError
from ..model.checks import check_linkage
from ..model.layout import Layout
from ..model.parameters import POINT_NAMES
from . import schema
from .yamlio import Document, load_yaml

CORNER_REQUIRED = ("hardpoints", "spindle_length", "static_toe", "static_camber", "tire_radius")
CORNER_OPTIONAL = ("tire_diameter",)


def parse_corner(doc: Document, keypath: tuple, corner: object, name: str) -> Layout:
    """Validate a ``corner:`` block (at ``keypath`` in ``doc``) into a Layout."""
    corner = schema.check_keys(doc, keypath, corner, CORNER_REQUIRED, CORNER_OPTIONAL)
    hp_raw = schema.check_keys(doc, keypath + ("hardpoints",), corner["hardpoints"], POINT_NAMES)
    hp = {n: schema.vector3(doc, keypath + ("hardpoints", n), hp_raw[n]) for n in POINT_NAMES}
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
    return Layout(name, hp, sw, toe, camber, rt, dt, source=str(doc.path))


def read_layout(path: str | Path) -> Layout:
    """Read and validate a layout file (``name``, ``corner``; ``description`` optional); the
    layout must describe a linkage (:func:`dwbopt.model.checks.check_linkage`)."""
    doc = load_yaml(path)
    if "corner" not in doc.data:  # said before any key is named: it may be no layout at all
        raise doc.error((), "is not a layout file: it has no 'corner:' block")
    data = schema.check_keys(doc, (), doc.data, ("corner",), ("name", "description"))
    name = schema.text(doc, ("name",), data["name"]) if "name" in data else Path(path).stem
    layout = parse_corner(doc, ("corner",), data["corner"], name)
    try:
        check_linkage(layout)
    except LinkageError as exc:
        raise doc.error(("corner", "hardpoints", exc.point), exc.reason) from None
    return layout.replace(description=str(data.get("description", "")))


def _clean(value: float) -> float | int:
    """Round off binary noise so files stay readable, keeping 1e-9 mm."""
    v = round(float(value), 9)
    return int(v) if v == int(v) and abs(v) < 1e12 else v


def layout_dict(layout: Layout) -> dict:
    """The layout as the plain data of a layout file."""
    corner: dict = {"hardpoints": {n: [_clean(v) for v in layout.hardpoints[n]]
                                   for n in POINT_NAMES}}
    corner["spindle_length"] = _clean(layout.spindle_length)
    corner["static_toe"] = _clean(layout.static_toe)
    corner["static_camber"] = _clean(layout.static_camber)
    corner["tire_radius"] = _clean(layout.tire_radius)
    if layout.tire_diameter is not None:
        corner["tire_diameter"] = _clean(layout.tire_diameter)
    out: dict = {"name": layout.name}
    if layout.description:
        out["description"] = layout.description
    out["corner"] = corner
    return out


class _FlowListDumper(yaml.SafeDumper):
    pass


def _represent_list(dumper: yaml.SafeDumper, data: list):
    flow = all(isinstance(v, (int, float)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowListDumper.add_representer(list, _represent_list)


def layout_yaml(layout: Layout) -> str:
    """The text of a layout file that :func:`read_layout` reads back as the same layout."""
    return yaml.dump(layout_dict(layout), Dumper=_FlowListDumper, sort_keys=False, width=100)
