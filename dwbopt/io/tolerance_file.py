"""Tolerance files: ``distribution`` and ``tolerances`` (± mm per point or per coordinate, and
± per cent, or N/mm, of a bushing's rate)::

    distribution: normal        # or uniform (default); with normal, ± is 3σ
    tolerances:
      default: 0.5              # every hardpoint coordinate not named below
      tie_rod_inner: 0.2        # all three coordinates of a point
      upper_ball_joint.z: 0.3   # one coordinate
      bushings.lower_front_pivot.radial: 15%   # ± 15 % of the layout's rate
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ProblemError
from ..model.parameters import AXES, POINT_NAMES
from ..problem.tolerances import Tolerances
from . import schema
from .yamlio import Document, load_yaml


def _rate_tolerance(doc: Document, kp: tuple, value: object, rate: float) -> float:
    """± N/mm of a rate: ``N%`` of it, or a number of N/mm."""
    if isinstance(value, str) and value.strip().endswith("%"):
        try:
            share = float(value.strip()[:-1])
        except ValueError:
            raise doc.error(kp, f"expected a per cent such as 15%, got {value!r}") from None
        if not 0 <= share < 100:
            raise doc.error(kp, f"a rate's tolerance must be from 0 to under 100 %, got {value}")
        return share / 100 * rate
    v = schema.number(doc, kp, value)
    if not 0 <= v < rate:
        raise doc.error(kp, f"expected a tolerance from 0 to under the rate ({rate:g} N/mm), "
                        f"got {v:g}")
    return v


def parse_tolerances(doc: Document, keypath: tuple, block: object,
                     distribution: object = "uniform", points: tuple[str, ...] = POINT_NAMES,
                     rates: dict[str, float] | None = None) -> Tolerances:
    """A ``tolerances:`` mapping at ``keypath`` (with ``default`` for every coordinate of
    ``points`` not named; ``rates``: the layout's bushing rates, which a tolerance may name)."""
    rates = rates or {}
    block = schema.check_keys(doc, keypath, block, (), ("default", *POINT_NAMES,
                              *(f"{p}.{a}" for p in POINT_NAMES for a in AXES), *rates))
    values: dict[str, float] = {}
    for key, value in block.items():
        if key in rates:
            values[key] = _rate_tolerance(doc, keypath + (key,), value, rates[key])
            continue
        if schema.number(doc, keypath + (key,), value) < 0:
            raise doc.error(keypath + (key,), f"expected a tolerance ≥ 0 in mm, got {value!r}")
    if "default" in block:
        default = float(block["default"])
        values.update({f"{p}.{a}": default for p in points for a in AXES})
    for key, value in block.items():
        if key == "default" or key in rates:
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


def read_tolerances(path: str | Path, points: tuple[str, ...] = POINT_NAMES,
                    rates: dict[str, float] | None = None) -> Tolerances:
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, ("tolerances",), ("distribution", "description"))
    return parse_tolerances(doc, ("tolerances",), data["tolerances"],
                            data.get("distribution", "uniform"), points, rates)
