"""Packaging envelopes of a corner: what its members must keep clear of over the motion.

Plain data, hashable (so that the CasADi functions built from them are cached by them), in the
body frame of the layout's points (mm):

* each **member** of the linkage (a wishbone leg, a link, the tie rod, the pushrod, the damper,
  the drop link) is a capsule: its axis between its two joints, ``diameter`` across (a tube's or
  a rod end's; 0 for a member not given one: its axis line);
* the **rim**'s barrel, carried by the upright: a cylinder about the spindle axis of inner
  diameter ``inner_diameter``, ``width`` wide, its mid-plane ``offset`` mm outboard of the wheel
  centre;
* a **brake caliper** carried by the upright: a capsule given at the design position;
* **chassis keep-outs**, fixed in the body: frame tubes (capsules between two points), planes
  (the floor, a driver envelope's face: the side the normal points to is free) and boxes
  (axis-aligned);
* the **driveshaft** of a driven axle: from its inboard joint on the body (``inner``, the joint's
  axis ``inner_axis``) to its outboard joint at the wheel centre, a capsule of ``diameter``.

``ignore`` names pairs that may touch (a member on a frame tube it is mounted to).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

Vector = tuple[float, float, float]
#: The names an envelope takes in a pair (a member's own name is its load path's).
RIM, CALIPER, DRIVESHAFT = "rim", "caliper", "driveshaft"
#: Chassis keep-out kinds.
KINDS = ("tube", "plane", "box")
#: The driveshaft's quantities (:mod:`dwbopt.model.clearance`).
DRIVESHAFT_QUANTITIES = ("driveshaft.plunge", "driveshaft.inner_angle", "driveshaft.outer_angle")


def clearance_name(a: str, b: str) -> str:
    """The quantity of pair a–b's clearance."""
    return f"clearance.{a}.{b}"


def is_packaging_name(name: str) -> bool:
    """Whether ``name`` is a packaging quantity's: ``clearance.A.B``, ``clearance.min``,
    ``misalignment.MEMBER.POINT`` or a driveshaft's."""
    parts = name.split(".")
    return ((parts[0] == "clearance" and len(parts) in (2, 3) and (len(parts) == 3 or parts[1] == "min"))
            or (parts[0] == "misalignment" and len(parts) == 3) or name in DRIVESHAFT_QUANTITIES)


def _flip(v: Vector) -> Vector:
    return (-v[0], v[1], v[2])


@dataclass(frozen=True)
class Rim:
    """The rim's barrel: inner diameter and width (mm), its mid-plane ``offset`` mm outboard
    of the wheel centre along the spindle."""

    inner_diameter: float
    width: float
    offset: float = 0.0

    def __post_init__(self) -> None:
        if not (self.inner_diameter > 0 and self.width > 0):
            raise ValueError("rim: inner_diameter and width must be positive (mm)")


@dataclass(frozen=True)
class Tube:
    """A capsule from ``a`` to ``b``, ``diameter`` across: a frame tube, or the caliper."""

    name: str
    a: Vector
    b: Vector
    diameter: float = 0.0
    kind: str = "tube"

    def mirrored(self) -> Tube:
        return dataclasses.replace(self, a=_flip(self.a), b=_flip(self.b))


@dataclass(frozen=True)
class Plane:
    """A keep-out half-space: the side of ``point`` that ``normal`` (unit) points to is free."""

    name: str
    point: Vector
    normal: Vector
    kind: str = "plane"

    def mirrored(self) -> Plane:
        return dataclasses.replace(self, point=_flip(self.point), normal=_flip(self.normal))


@dataclass(frozen=True)
class Box:
    """An axis-aligned keep-out box between ``lower`` and ``upper`` corners."""

    name: str
    lower: Vector
    upper: Vector
    kind: str = "box"

    def mirrored(self) -> Box:
        lo, hi = _flip(self.lower), _flip(self.upper)
        return dataclasses.replace(self, lower=(hi[0], lo[1], lo[2]), upper=(lo[0], hi[1], hi[2]))


Keepout = Tube | Plane | Box


@dataclass(frozen=True)
class Driveshaft:
    """The driveshaft: inboard joint ``inner`` on the body with its axis ``inner_axis`` (the
    differential's output, unit), outboard joint at the wheel centre (on the spindle axis)."""

    inner: Vector
    inner_axis: Vector = (1.0, 0.0, 0.0)
    diameter: float = 0.0

    def mirrored(self) -> Driveshaft:
        return dataclasses.replace(self, inner=_flip(self.inner), inner_axis=_flip(self.inner_axis))


@dataclass(frozen=True)
class Envelopes:
    """A corner's envelopes (see the module's text); ``members``: (member, diameter) pairs."""

    members: tuple[tuple[str, float], ...] = ()
    rim: Rim | None = None
    caliper: Tube | None = None
    chassis: tuple[Keepout, ...] = ()
    driveshaft: Driveshaft | None = None
    ignore: frozenset[frozenset[str]] = frozenset()

    def __post_init__(self) -> None:
        if isinstance(self.members, Mapping):
            object.__setattr__(self, "members", tuple(sorted(self.members.items())))
        object.__setattr__(self, "chassis", tuple(self.chassis))
        object.__setattr__(self, "ignore", frozenset(frozenset(p) for p in self.ignore))
        names = [s.name for s in self.chassis]
        clash = {n for n in names if names.count(n) > 1 or n in (RIM, CALIPER, DRIVESHAFT)}
        if clash:
            raise ValueError(f"chassis: the name '{sorted(clash)[0]}' is used twice (or is "
                             "rim, caliper or driveshaft)")

    def diameter(self, member: str) -> float:
        """A member's diameter (0 when none is given: its axis)."""
        return dict(self.members).get(member, 0.0)

    @property
    def shapes(self) -> tuple[str, ...]:
        """The envelopes' names, in pair order: the rim, the caliper, the driveshaft, the
        chassis keep-outs."""
        return ((RIM,) * (self.rim is not None) + (CALIPER,) * (self.caliper is not None)
                + (DRIVESHAFT,) * (self.driveshaft is not None)
                + tuple(s.name for s in self.chassis))

    def mirrored(self) -> Envelopes:
        """On the other side of the centre plane (the rim is the wheel's: it follows it)."""
        return dataclasses.replace(
            self, caliper=None if self.caliper is None else self.caliper.mirrored(),
            chassis=tuple(s.mirrored() for s in self.chassis),
            driveshaft=None if self.driveshaft is None else self.driveshaft.mirrored())
