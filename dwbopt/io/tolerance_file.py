"""Tolerance files: ``distribution`` and ``tolerances`` (± mm per point or per coordinate)::

    distribution: normal        # or uniform (default); with normal, ± is 3σ
    tolerances:
      default: 0.5              # every hardpoint coordinate not named below
      tie_rod_inner: 0.2        # all three coordinates of a point
      upper_ball_joint.z: 0.3   # one coordinate
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ProblemError
from ..model.parameters import AXES, POINT_NAMES
from ..problem.tolerances import Tolerances
from . import schema
from .yamlio import Document, load_yaml


def parse_tolerances(doc: Document, keypath: tuple, block: object,
                     distribution: object = "uniform", points: tuple[str, ...] = POINT_NAMES
                     ) -> Tolerances:
    """A ``tolerances:`` mapping at ``keypath`` (with ``default`` for every coordinate of
    ``points`` not named)."""
    block = schema.check_keys(doc, keypath, block, (), ("default", *POINT_NAMES,
                              *(f"{p}.{a}" for p in POINT_NAMES for a in AXES)))
    values: dict[str, float] = {}
    for key, value in block.items():
        if schema.number(doc, keypath + (key,), value) < 0:
            raise doc.error(keypath + (key,), f"expected a tolerance ≥ 0 in mm, got {value!r}")
    if "default" in block:
        default = float(block["default"])
        values.update({f"{p}.{a}": default for p in points for a in AXES})
    for key, value in block.items():
        if key == "default":
            continue
        v = float(value)
        for name in ([f"{key}.{a}" for a in AXES] if "." not in key else [key]):
            values[name] = v
    if not isinstance(distribution, str):
        raise doc.error(("distribution",), f"expected uniform or normal, got {schema.describe(distribution)}")
    try:
        return Tolerances(values, distribution)
    except ProblemError as exc:
        where = keypath + tuple(exc.keypath[1:]) if exc.keypath[0] == "tolerances" else exc.keypath
        raise doc.error(where, exc.message) from None


def read_tolerances(path: str | Path, points: tuple[str, ...] = POINT_NAMES) -> Tolerances:
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, ("tolerances",), ("distribution", "description"))
    return parse_tolerances(doc, ("tolerances",), data["tolerances"],
                            data.get("distribution", "uniform"), points)
