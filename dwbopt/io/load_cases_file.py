"""Load-case files (``dwbopt loads --cases FILE``)::

    vehicle:                       # only for cases given as accelerations
      mass: 300                    # kg, with the driver
      front_weight: 0.47           # the front axle's share of the weight
      front_lateral_transfer: 0.55 # the front axle's share of the lateral load transfer
      # cg_height, wheelbase, front_brake, front_drive, brakes and axle default to the layout's
      # vehicle block; track to the layout's own at design
    members:                       # optional: sections, for each member's margins
      default: {outer_diameter: 19.05, wall: 1.25, youngs_modulus: 205000, yield_strength: 360}
      pushrod: {outer_diameter: 22.2, wall: 1.6, youngs_modulus: 205000, yield_strength: 360,
                rod_end_rating: 28000}
    cases:
      bump_3g:     {vertical_g: 3}
      braking:     {longitudinal_g: 1.5}            # deceleration; negative: acceleration
      cornering:   {lateral_g: 1.6}                 # positive: the corner is the outer wheel
      kerb_strike: {at: contact_patch, force: [-2000, 0, 6000], moment: [0, 0, 0]}

A direct case is a force ``at`` the contact patch or the wheel centre (N, dwbopt's frame,
acting on the wheel) and an optional couple ``moment`` (N·mm); a vehicle case is turned into the
corner's forces as :mod:`dwbopt.problem.load_cases` says.  ``members:`` gives sections (a round
tube: mm and N/mm²; a rod end's static rating: N) by member name; ``default`` every two-force
member not named but the spring (a coil-over is no tube).
"""

from __future__ import annotations

import math
from pathlib import Path

from ..model.layout import Layout
from ..problem.load_cases import AT, CarLoads, LoadCase, LoadSet, Section
from . import schema
from .yamlio import Document, load_yaml

ACCELERATIONS = ("longitudinal_g", "lateral_g", "vertical_g")
#: ``vehicle:`` keys: (the layout's vehicle attribute it defaults to, or '').
VEHICLE = {"mass": "", "front_weight": "", "cg_height": "cg_height", "wheelbase": "wheelbase",
           "track": "", "front_lateral_transfer": "", "front_brake": "front_brake_fraction",
           "front_drive": "front_drive_fraction", "brakes": "brakes", "axle": "axle"}
FRACTIONS = ("front_weight", "front_lateral_transfer", "front_brake", "front_drive")
CHOICES = {"brakes": ("outboard", "inboard"), "axle": ("front", "rear")}


def _car(doc: Document, at: tuple, block: object, layout: Layout, track: float) -> CarLoads:
    block = schema.check_keys(doc, at + ("vehicle",), block, (), tuple(VEHICLE))
    values: dict[str, object] = {}
    for key, default in VEHICLE.items():
        where = at + ("vehicle", key)
        if key in block:
            if key in CHOICES:
                if block[key] not in CHOICES[key]:
                    raise doc.error(where, f"expected one of {', '.join(CHOICES[key])}, got "
                                    f"{schema.describe(block[key])}")
                values[key] = block[key]
                continue
            v = schema.number(doc, where, block[key], positive=key not in FRACTIONS)
            if key in FRACTIONS and not 0 <= v <= 1:
                raise doc.error(where, f"a fraction must be within [0, 1], got {v:g}")
            values[key] = v
        elif key == "track":
            values[key] = track
        elif default and getattr(layout.vehicle, default) is not None:
            values[key] = getattr(layout.vehicle, default)
        else:
            also = f" (or the layout's vehicle.{default})" if default else ""
            raise doc.error(at + ("vehicle",), f"missing key '{key}'{also}: a case given as "
                            "accelerations needs it")
    return CarLoads(**values)


def _case(doc: Document, at: tuple, name: str, block: object, car: _LazyCar) -> LoadCase:
    where = at + ("cases", name)
    if not isinstance(block, dict):
        raise doc.error(where, f"expected a mapping, got {schema.describe(block)}")
    if any(k in block for k in ACCELERATIONS):
        schema.check_keys(doc, where, block, (), ACCELERATIONS)
        g = {k: schema.number(doc, where + (k,), block[k]) for k in ACCELERATIONS if k in block}
        for k, v in g.items():
            if abs(v) > 10:
                raise doc.error(where + (k,), f"accelerations are in g; |{v:g}| > 10 is no "
                                "load case")
        return car().case(name, g.get("longitudinal_g", 0.0), g.get("lateral_g", 0.0),
                          g.get("vertical_g", 1.0), side=car.side)
    block = schema.check_keys(doc, where, block, ("at", "force"), ("moment",))
    if block["at"] not in AT:
        raise doc.error(where + ("at",), f"expected contact_patch or wheel_centre, got "
                        f"{schema.describe(block['at'])}")
    force = tuple(schema.vector3(doc, where + ("force",), block["force"]))
    moment = tuple(schema.vector3(doc, where + ("moment",), block.get("moment", [0, 0, 0])))
    if block["at"] == "contact_patch":
        return LoadCase(name, force=force, moment=moment)
    return LoadCase(name, centre_force=force, moment=moment)


class _LazyCar:
    """The vehicle block, read when the first vehicle case asks for it."""

    def __init__(self, doc: Document, at: tuple, data: dict, layout: Layout, track: float):
        self.doc, self.at, self.data, self.layout, self.track = doc, at, data, layout, track
        self.side = layout.sign
        self._car: CarLoads | None = None

    def __call__(self) -> CarLoads:
        if self._car is None:
            if "vehicle" not in self.data:
                raise self.doc.error(self.at + ("cases",), "a case given as accelerations "
                                     "needs a 'vehicle:' block (mass, front_weight, ...)")
            self._car = _car(self.doc, self.at, self.data["vehicle"], self.layout, self.track)
        return self._car


SECTION_KEYS = ("outer_diameter", "wall", "youngs_modulus", "yield_strength", "rod_end_rating")


def _sections(doc: Document, at: tuple, block: object,
              members: tuple[str, ...]) -> dict[str, Section]:
    """Each member's section (``default``: every member not named but the spring); with no
    ``members``, the names are not checked here (:func:`dwbopt.analysis.loads.loads` does)."""
    names = ("default", *members) if members else tuple(block) if isinstance(block, dict) else ()
    block = schema.check_keys(doc, at + ("members",), block, (), names)
    given: dict[str, Section] = {}
    for name, entry in block.items():
        where = at + ("members", name)
        entry = schema.check_keys(doc, where, entry, (), SECTION_KEYS)
        values = {k: schema.number(doc, where + (k,), v, positive=True) for k, v in entry.items()}
        try:
            given[name] = Section(**values)
        except ValueError as exc:
            raise doc.error(where, str(exc)) from None
    out = {m: s for m, s in given.items() if m != "default"}
    if "default" in given:
        out |= {m: given["default"] for m in members if m not in given and m != "spring"}
    return out


def parse_load_set(doc: Document, at: tuple, data: object, layout: Layout, track: float,
                   members: tuple[str, ...] = ()) -> LoadSet:
    """A load-case mapping at ``at`` of ``doc`` (``cases``, ``vehicle``, ``members``; see the
    module's text) for ``layout``'s corner (``track``: its axle's at design, mm), with the
    sections of its two-force ``members`` that it gives."""
    data = schema.check_keys(doc, at, data, ("cases",), ("vehicle", "description", "members"))
    cases = data["cases"]
    if not isinstance(cases, dict) or not cases:
        raise doc.error(at + ("cases",), f"expected a mapping of named cases, got "
                        f"{schema.describe(cases)}")
    car = _LazyCar(doc, at, data, layout, track)
    out = []
    for name, block in cases.items():
        if not isinstance(name, str) or not name.strip() or any(c in name for c in ",@"):
            raise doc.error(at + ("cases",), f"a case's name must be text without commas or "
                            f"'@', got {name!r}")
        case = _case(doc, at, name, block, car)
        if not all(math.isfinite(v) for v in case.force + case.centre_force + case.moment):
            raise doc.error(at + ("cases", name), "the case's forces are not finite")
        out.append(case)
    sections = _sections(doc, at, data["members"], members) if "members" in data else {}
    return LoadSet(tuple(out), tuple(sections.items()))


def read_load_cases(path: str | Path, layout: Layout, track: float,
                    members: tuple[str, ...] = ()) -> LoadSet:
    """The load-case file ``path`` (:func:`parse_load_set`)."""
    doc = load_yaml(path)
    return parse_load_set(doc, (), doc.data, layout, track, members)
