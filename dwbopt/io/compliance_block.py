"""A corner's ``compliance:`` block (:mod:`dwbopt.model.bushings`), read and written.

.. code-block:: yaml

    compliance:
      bushings:                                  # at body pickups, N/mm
        lower_front_pivot: {radial: 4000, axial: 800}               # an A-arm's: its pivot axis
        lower_front_outer_pivot: {radial: 3000, axial: 600, axis: [0, 1, 0]}
        tie_rod_inner: {stiffness: [[9000, 0, 0], [0, 4000, 0], [0, 0, 6000]]}
      members: {tie_rod: 20000, spring: 45}      # axial rates, N/mm
"""

from __future__ import annotations

import numpy as np

from ..model.bushings import Bushing, Compliance
from . import schema
from .yamlio import Document


def _bushing(doc: Document, kp: tuple, value: object) -> Bushing:
    block = schema.check_keys(doc, kp, value, (), ("radial", "axial", "axis", "stiffness"))
    if "stiffness" in block:
        if any(k in block for k in ("radial", "axial", "axis")):
            raise doc.error(kp + ("stiffness",), "give either radial and axial rates (and an "
                            "axis) or a stiffness matrix, not both")
        rows = block["stiffness"]
        if not (isinstance(rows, list) and len(rows) == 3):
            raise doc.error(kp + ("stiffness",), "expected a 3 × 3 matrix [[..], [..], [..]] in N/mm")
        m = np.array([schema.vector3(doc, kp + ("stiffness", i), r) for i, r in enumerate(rows)])
        if not np.allclose(m, m.T, rtol=1e-9, atol=1e-9):
            raise doc.error(kp + ("stiffness",), "must be symmetric")
        if np.min(np.linalg.eigvalsh(m)) <= 0:
            raise doc.error(kp + ("stiffness",), "must be positive definite (every direction "
                            "stiff)")
        return Bushing(stiffness=tuple(tuple(float(v) for v in r) for r in m))
    for key in ("radial", "axial"):
        if key not in block:
            raise doc.error(kp, f"missing key '{key}' (or give 'stiffness')")
    axis = None
    if "axis" in block:
        axis = tuple(schema.vector3(doc, kp + ("axis",), block["axis"]))
        if np.linalg.norm(axis) < 1e-9:
            raise doc.error(kp + ("axis",), "has no direction (all zero)")
    return Bushing(schema.number(doc, kp + ("radial",), block["radial"], positive=True),
                   schema.number(doc, kp + ("axial",), block["axial"], positive=True), axis)


def parse_compliance(doc: Document, kp: tuple, block: object) -> Compliance:
    """The ``compliance:`` block at ``kp`` (see the module's text)."""
    block = schema.check_keys(doc, kp, block, (), ("bushings", "members"))
    bushings, members = [], []
    raw = block.get("bushings") or {}
    raw = schema.check_keys(doc, kp + ("bushings",), raw, (), tuple(str(k) for k in raw))
    for name, value in raw.items():
        bushings.append((str(name), _bushing(doc, kp + ("bushings", name), value)))
    raw = block.get("members") or {}
    raw = schema.check_keys(doc, kp + ("members",), raw, (), tuple(str(k) for k in raw))
    for name, value in raw.items():
        members.append((str(name), schema.number(doc, kp + ("members", name), value, positive=True)))
    return Compliance(tuple(bushings), tuple(members))


def compliance_dict(c: Compliance) -> dict:
    """The plain data of a ``compliance:`` block that :func:`parse_compliance` reads back."""
    out: dict = {}
    if c.bushings:
        out["bushings"] = {}
        for name, b in c.bushings:
            if b.stiffness is not None:
                out["bushings"][name] = {"stiffness": [[schema.tidy(v) for v in r] for r in b.stiffness]}
            else:
                out["bushings"][name] = {"radial": schema.tidy(b.radial), "axial": schema.tidy(b.axial)} | (
                    {"axis": [schema.tidy(v) for v in b.axis]} if b.axis is not None else {})
    if c.members:
        out["members"] = {n: schema.tidy(r) for n, r in c.members}
    return out
