"""The corner's layout as an immutable value: hardpoints, wheel data, side and settings.

A changed layout is a new value (:meth:`Layout.with_coordinates`, :meth:`Layout.with_params`,
:meth:`Layout.replace`); reading and writing files is the io layer's business.
Angles are degrees here, as in files; the parameter vector holds radians.

Points are in the body frame as they are on the car: a right corner (``side="right"``) has
X < 0.  Its mirror image is :meth:`Layout.mirrored`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from .actuation import DIRECT, Actuation
from .bushings import Compliance
from .envelopes import Envelopes
from .geometry_numeric import rotated
from .parameters import (
    AXES,
    BUSHED_PICKUPS,
    CORNER,
    OPTIONAL_GROUPS,
    POINT_NAMES,
    RATES,
    rate_name,
)
from .points import (
    CORNER_TYPES,
    FIVE_LINK_LINKS,
    LOWER_LINKS,
    actuation_members,
    allowed_points,
    has_arm_angle,
    lower_links,
    required_points,
)
from .vehicle import NO_VEHICLE, Conventions, Vehicle

if TYPE_CHECKING:
    from .mechanisms import Mechanism

SIDES = {"left": 1.0, "right": -1.0}


def _frozen(value: object) -> np.ndarray:
    arr = np.array(value, dtype=float).ravel()
    if arr.shape != (3,):
        raise ValueError(f"a point needs 3 coordinates, got {arr.size}")
    arr.setflags(write=False)
    return arr


def spindle_direction(toe_deg: float, camber_deg: float, side: str = "left") -> np.ndarray:
    """The unit spindle vector, outboard: s = (σ cos γ cos δ, −cos γ sin δ, −sin γ) (eq. 42)."""
    toe, camber = math.radians(toe_deg), math.radians(camber_deg)
    return np.array([SIDES[side] * math.cos(camber) * math.cos(toe),
                     -math.cos(camber) * math.sin(toe), -math.sin(camber)])


def spindle_point_for(wheel_centre: np.ndarray, spindle: np.ndarray, lower_ball_joint: np.ndarray,
                      upper_ball_joint: np.ndarray) -> np.ndarray:
    """W' for a corner given by its wheel centre: the point of the spindle axis nearest the
    kingpin axis (where they cross, when they do, as in the paper)."""
    k = upper_ball_joint - lower_ball_joint
    k = k / np.linalg.norm(k)
    d = wheel_centre - lower_ball_joint
    b = float(spindle @ k)
    denominator = 1 - b * b
    if denominator < 1e-9:       # spindle along the kingpin: no nearest point; take W's foot
        return wheel_centre - float(d @ spindle) * spindle
    t = (b * float(d @ k) - float(d @ spindle)) / denominator
    return wheel_centre + t * spindle


def virtual_joint(pivot_a: np.ndarray, outer_a: np.ndarray, pivot_b: np.ndarray,
                  outer_b: np.ndarray) -> np.ndarray:
    """Where two links' lines come nearest: the midpoint of their common perpendicular (the
    ball joint of the arm the two links make; the joint itself when they meet there)."""
    da, db = outer_a - pivot_a, outer_b - pivot_b
    w = outer_a - outer_b
    a, b, c, d, e = da @ da, da @ db, db @ db, da @ w, db @ w
    den = a * c - b * b
    if den < 1e-12 * a * c:        # parallel links: no nearest points; their outer midpoint
        return (outer_a + outer_b) / 2
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return (outer_a + s * da + outer_b + t * db) / 2


def design_kingpin(corner_type: str, hardpoints: Mapping[str, np.ndarray]
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) end of the corner's kingpin at design: its ball joints; a link pair's
    virtual joint where it has links (:func:`virtual_joint`); a MacPherson's top mount above."""
    def joint(arm: str) -> np.ndarray:
        if f"{arm}_ball_joint" in hardpoints:
            return hardpoints[f"{arm}_ball_joint"]
        return virtual_joint(*(hardpoints[f"{arm}_{end}"] for end in (
            "front_pivot", "front_outer", "rear_pivot", "rear_outer")))

    top = hardpoints["strut_top"] if corner_type == "macpherson" else joint("upper")
    return joint("lower"), top


def _rebuild(cls: type, fields: dict):
    return cls(**fields)


@dataclasses.dataclass(frozen=True, eq=False)
class Layout:
    """One corner: hardpoints in mm, static toe/camber in degrees, tyre radii in mm.

    ``rack_axis``: the unit direction the inner tie-rod joint moves for positive rack stroke
    (the same for both corners: the rack is one body).  ``wheel_centre_given``: the file gave
    the wheel centre (so it is written back that way).  ``other``: the opposite corner of an
    asymmetric axle, when given; by default the axle is this corner and its mirror image.
    """

    name: str
    hardpoints: Mapping[str, np.ndarray]
    spindle_length: float
    static_toe: float
    static_camber: float
    tire_radius: float
    tire_diameter: float | None = None
    description: str = ""
    source: str = ""        # where it was read from, for reports (not part of the value)
    side: str = "left"
    rack_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    vehicle: Vehicle = NO_VEHICLE
    conventions: Conventions = Conventions()
    wheel_centre_given: bool = False
    other: Layout | None = None
    #: For a design's solution: each free coordinate's packaging box [min, max] (mm), so that
    #: writing it rounds towards the inside of its box (metadata, not part of the value).
    packaging: Mapping[str, tuple[float, float]] = dataclasses.field(default_factory=dict)
    actuation: Actuation = DIRECT
    #: ``corner.type``: which mechanism the points make (:data:`dwbopt.model.points.CORNER_TYPES`).
    corner_type: str = "double_wishbone"
    #: What the corner's members must keep clear of (:mod:`dwbopt.model.envelopes`), if given.
    envelopes: Envelopes | None = None
    #: Its bushings and compliant members (:mod:`dwbopt.model.bushings`), if given.
    compliance: Compliance | None = None

    def __post_init__(self) -> None:
        if self.corner_type not in CORNER_TYPES:
            raise ValueError(f"type: '{self.corner_type}' is not one of {', '.join(CORNER_TYPES)}")
        allowed = allowed_points(self.corner_type)
        missing = [n for n in required_points(self.corner_type) if n not in self.hardpoints]
        unknown = [n for n in self.hardpoints if n not in allowed]
        if missing or unknown:
            raise ValueError(f"hardpoints: missing {missing}, unknown {unknown} (a "
                             f"{self.corner_type.replace('_', '-')} corner)")
        if self.corner_type == "macpherson":
            arm, links = "lower_ball_joint" in self.hardpoints, [
                n for n in LOWER_LINKS if n in self.hardpoints]
            if arm == bool(links) or len(links) == 1:
                raise ValueError("hardpoints: a MacPherson's lower arm is an A-arm "
                                 "(lower_ball_joint) or two links (lower_front_outer and "
                                 "lower_rear_outer): give one of the two, whole")
        members = actuation_members(self.corner_type, self.hardpoints)
        act = self.actuation
        bar = self.has("anti_roll_bar")
        # The damper's own points (a MacPherson's strut, its damper, rides on no member).
        damper = all(n in self.hardpoints for n in OPTIONAL_GROUPS["damper"])
        for key, member, used in (("damper_on", act.damper_on, damper and not act.rocker),
                                  ("rod_on", act.rod_on, act.rocker),
                                  ("droplink_on", act.droplink_on, bar)):
            if used and member not in members + ("rocker",):
                raise ValueError(f"actuation.{key}: this {self.corner_type.replace('_', '-')} "
                                 f"corner has no {member.replace('_', ' ')}; give one of "
                                 f"{', '.join(members)}")
        # Each message starts with the field of a corner block it is about (the file reader
        # places it there).
        for group, names in OPTIONAL_GROUPS.items():
            given = [n for n in names if n in self.hardpoints]
            if given and len(given) != len(names):
                lacking = next(n for n in names if n not in given)
                raise ValueError(f"hardpoints: missing key '{lacking}' (the "
                                 f"{group.replace('_', '-')} points come together: "
                                 f"{', '.join(names)}; give all or none)")
        if self.corner_type == "macpherson" and self.actuation.rocker:
            raise ValueError(f"actuation.type: a MacPherson strut is its own damper; it has no "
                             f"{self.actuation.type} and rocker")
        rocker_points = OPTIONAL_GROUPS["rocker"] + OPTIONAL_GROUPS["damper"]
        if self.actuation.rocker and not all(n in self.hardpoints for n in rocker_points):
            lacking = next(n for n in rocker_points if n not in self.hardpoints)
            raise ValueError(f"hardpoints: missing key '{lacking}' (a {self.actuation.type} needs "
                             "rod_outboard, rod_inboard, rocker_axis_a, rocker_axis_b and the "
                             "damper's points, damper_arm on the rocker)")
        if self.has("rocker") and not self.actuation.rocker:
            raise ValueError("actuation.type: the hardpoints give a rocker (rod_outboard ...): "
                             "say which rod it is, type: pushrod or pullrod")
        if self.actuation.droplink_on == "rocker" and not self.actuation.rocker:
            raise ValueError("anti_roll_bar.droplink_on: a direct-acting damper has no rocker to "
                             "carry the drop link")
        if self.has("spring") and not self.has("damper"):
            raise ValueError("hardpoints.spring_body: a separate spring rides on the damper's "
                             "member; give the damper points too")
        frozen = {n: _frozen(self.hardpoints[n]) for n in allowed if n in self.hardpoints}
        object.__setattr__(self, "hardpoints", MappingProxyType(frozen))
        for key in ("spindle_length", "static_toe", "static_camber", "tire_radius"):
            object.__setattr__(self, key, float(getattr(self, key)))
        if self.tire_diameter is not None:
            object.__setattr__(self, "tire_diameter", float(self.tire_diameter))
        if self.side not in SIDES:
            raise ValueError(f"side: {self.side!r} is not left or right")
        axis = np.asarray(self.rack_axis, dtype=float).ravel()
        norm = float(np.linalg.norm(axis)) if axis.shape == (3,) else 0.0
        if not norm > 1e-9:
            raise ValueError("rack_axis: needs 3 coordinates, not all zero")
        object.__setattr__(self, "rack_axis", tuple(float(v) for v in axis / norm))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Layout):
            return NotImplemented
        return (self.name == other.name and self.tire_diameter == other.tire_diameter
                and self.actuation == other.actuation and self.corner_type == other.corner_type
                and all(self.has(g) == other.has(g) for g in OPTIONAL_GROUPS)
                and self.other == other.other and self.envelopes == other.envelopes
                and self.compliance == other.compliance
                and bool(np.array_equal(self.params(), other.params(), equal_nan=True)))

    __hash__ = None  # type: ignore[assignment]  # holds arrays

    def __reduce__(self):
        """Pickled as its fields (a read-only mapping does not pickle), for worker processes."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        fields["hardpoints"] = {n: np.array(v) for n, v in self.hardpoints.items()}
        return (_rebuild, (type(self), fields))

    @property
    def sign(self) -> float:
        """σ: +1 for a left corner, −1 for a right one."""
        return SIDES[self.side]

    @property
    def mechanism(self) -> Mechanism:
        """The corner's mechanism (:mod:`dwbopt.model.mechanisms`), its parts' angles solved
        in closed form: what analysis evaluates.  (Imported here: reading a file does no
        numerics, and the mechanisms are CasADi expressions.)"""
        from .mechanisms import mechanism
        return mechanism(self.corner_type, lower_links=self.lower_links)

    @property
    def lower_links(self) -> bool:
        """A MacPherson on two lower links (not an A-arm)."""
        return lower_links(self.corner_type, self.hardpoints)

    @property
    def has_arm_angle(self) -> bool:
        """Whether the driving coordinate is a lower arm's angle (``lower_arm_angle``)."""
        return has_arm_angle(self.corner_type, self.hardpoints)

    def point(self, name: str) -> np.ndarray:
        """A hardpoint, or where the layout's type leaves it out its stand-in (a five-link's
        virtual ball joints, a double wishbone's link joints at its ball joints)."""
        if name in self.hardpoints:
            return self.hardpoints[name]
        return self._stand_ins()[name]

    def has(self, group: str) -> bool:
        """Whether the layout gives the optional points of ``group`` (:data:`OPTIONAL_GROUPS`);
        a MacPherson strut is its damper."""
        if group == "damper" and self.corner_type == "macpherson":
            return True
        return all(n in self.hardpoints for n in OPTIONAL_GROUPS[group])

    @property
    def has_damper(self) -> bool:
        return self.has("damper")

    @property
    def wheel_centre(self) -> np.ndarray:
        """W0 = W'0 + SW·s (eq. 42)."""
        return self.hardpoints["spindle_point"] + self.spindle_length * spindle_direction(
            self.static_toe, self.static_camber, self.side)

    def params(self) -> np.ndarray:
        """The model's parameter vector (:data:`dwbopt.model.parameters.CORNER`)."""
        points = {n: self.hardpoints[n] for n in self.hardpoints} | self._stand_ins()
        return CORNER.pack({**points, "spindle_length": self.spindle_length,
                            "static_toe": math.radians(self.static_toe),
                            "static_camber": math.radians(self.static_camber),
                            "tire_radius": self.tire_radius, "rack_axis": self.rack_axis,
                            "side": self.sign, **self.vehicle.settings(),
                            **self.conventions.settings(), **self.actuation.settings(),
                            "separate_spring": float(self.has("spring")), **self._rates()})

    def _rates(self) -> dict[str, float]:
        """Each bushing rate of the parameter vector: the layout's radial and axial rates, 0
        where it has none."""
        out = {rate_name(pickup, r): 0.0 for pickup in BUSHED_PICKUPS for r in RATES}
        for name, b in (self.compliance.bushings if self.compliance is not None else ()):
            if b.stiffness is None and name in BUSHED_PICKUPS:
                out[rate_name(name, "radial")], out[rate_name(name, "axial")] = b.radial, b.axial
        return out

    def with_rates(self, values: Mapping[str, float]) -> Layout:
        """A new layout with the bushing rates ``bushings.PICKUP.radial|axial: N/mm`` changed."""
        if not values:
            return self
        bushings = []
        for name, b in self.compliance.bushings:
            radial = values.get(rate_name(name, "radial"), b.radial)
            axial = values.get(rate_name(name, "axial"), b.axial)
            bushings.append((name, b if b.stiffness is not None else
                             dataclasses.replace(b, radial=float(radial), axial=float(axial))))
        return dataclasses.replace(self, compliance=dataclasses.replace(
            self.compliance, bushings=tuple(bushings)))

    def _stand_ins(self) -> dict[str, np.ndarray]:
        """Finite stand-ins for left-out optional points (never reported: what needs them is
        absent then), so that no NaN enters the parameters.  A missing rocker or bar is a lever
        on the lower arm's own axis, linked to the lower ball joint: it turns with the arm, its
        loop always closes and nothing it gives is singular."""
        hp, out = self.hardpoints, {}
        # The kingpin's ends where the type has no ball joint there: a link pair's virtual
        # joint, a MacPherson's top mount (what the upright tables and the stand-ins use).
        lower, upper = design_kingpin(self.corner_type, hp)
        out |= {name: point for name, point in (("lower_ball_joint", lower),
                                                ("upper_ball_joint", upper)) if name not in hp}
        if self.corner_type == "macpherson":
            # The strut is the damper; the upper arm's pivots are no one's.
            top = hp["strut_top"]
            out |= {"damper_body": top, "damper_arm": hp["strut_lower"],
                    "upper_front_pivot": top + np.array([-100.0, -100.0, 0.0]),
                    "upper_rear_pivot": top + np.array([-100.0, 100.0, 0.0])}
        # A double wishbone is the five-link whose link pairs meet at its ball joints.
        for (_, outer) in FIVE_LINK_LINKS:
            if outer not in hp:
                arm = outer.split("_")[0]
                out[outer] = hp.get(f"{arm}_ball_joint", out.get(f"{arm}_ball_joint"))
        if self.corner_type != "macpherson":
            out |= {"strut_top": hp.get("upper_ball_joint", out.get("upper_ball_joint")),
                    "strut_lower": hp.get("lower_ball_joint", out.get("lower_ball_joint"))}
        joint = hp.get("lower_ball_joint", out.get("lower_ball_joint"))
        front, rear = hp["lower_front_pivot"], hp["lower_rear_pivot"]
        if not self.has("damper"):
            out |= {"damper_arm": joint, "damper_body": joint + np.array([0.0, 0.0, 200.0])}
        if not self.has("spring"):
            out |= {"spring_body": hp.get("damper_body", out.get("damper_body")),
                    "spring_arm": hp.get("damper_arm", out.get("damper_arm"))}
        lever = rotated(joint, front, rear, math.pi / 2)
        if not self.has("rocker"):
            out |= {"rod_outboard": joint, "rod_inboard": lever, "rocker_axis_a": front,
                    "rocker_axis_b": rear}
        if not self.has("anti_roll_bar"):
            out |= {"droplink_end": joint, "arb_lever": lever, "arb_axis_a": front,
                    "arb_axis_b": rear}
        return out

    def with_params(self, params: np.ndarray, name: str | None = None) -> Layout:
        """A new layout with every hardpoint and wheel datum taken from ``params``."""
        v = CORNER.unpack(params)
        out = dataclasses.replace(
            self, name=name or self.name,
            hardpoints={n: v[n] for n in POINT_NAMES if n in self.hardpoints},
            spindle_length=v["spindle_length"], static_toe=math.degrees(v["static_toe"]),
            static_camber=math.degrees(v["static_camber"]), tire_radius=v["tire_radius"])
        return out.with_rates({k: v[k] for k in self.bushing_rates})

    @property
    def bushing_rates(self) -> tuple[str, ...]:
        """The rates a design may free: each radial-and-axial bushing's two."""
        return tuple(rate_name(n, r) for n, b in (self.compliance.bushings if self.compliance
                                                   else ()) if b.stiffness is None
                     and n in BUSHED_PICKUPS for r in RATES)

    def coordinate(self, name: str) -> float:
        """The value of ``point.axis`` (mm), or of a bushing's rate (N/mm)."""
        if name in self.bushing_rates:
            return float(self._rates()[name])
        point, axis = name.split(".")
        return float(self.hardpoints[point][AXES.index(axis)])

    def with_coordinates(self, values: Mapping[str, object]) -> Layout:
        """A new layout with ``point.axis: value`` or whole ``point: [x, y, z]`` changed."""
        hp = {n: np.array(v) for n, v in self.hardpoints.items()}
        rates = {k: float(v) for k, v in values.items() if k in self.bushing_rates}
        values = {k: v for k, v in values.items() if k not in rates}
        for key, value in values.items():
            if "." in key:
                point, axis = key.split(".")
                hp[point][AXES.index(axis)] = float(value)
            else:
                hp[key] = np.asarray(value, dtype=float)
        return dataclasses.replace(self, hardpoints=hp).with_rates(rates)

    def replace(self, **changes: object) -> Layout:
        return dataclasses.replace(self, **changes)

    def mirrored(self, name: str | None = None) -> Layout:
        """The same corner on the other side of the centre plane X = 0 (the rack axis, one body,
        stays as it is)."""
        flip = np.array([-1.0, 1.0, 1.0])
        return dataclasses.replace(
            self, name=name or self.name, hardpoints={n: v * flip for n, v in self.hardpoints.items()},
            side="right" if self.side == "left" else "left", other=None,
            envelopes=None if self.envelopes is None else self.envelopes.mirrored(),
            compliance=None if self.compliance is None else self.compliance.mirrored())
