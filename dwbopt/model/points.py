"""Which hardpoints each corner type is made of, and the body each point is fixed in.

Plain data (no CasADi), so that reading and checking a layout file does no numerics; the
mechanisms (:mod:`dwbopt.model.mechanisms`) declare these same tuples as their ``points``.

Every type shares the wheel (``spindle_point``), the steering (``tie_rod_outer`` on the upright,
``tie_rod_inner`` on the rack) and the optional parts (damper, rocker, separate spring,
anti-roll bar), each part's points given whole or not at all.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The bodies a point may belong to; ``member``: whichever the actuation names for it.
BODIES = ("body", "rack", "upright", "lower_arm", "upper_arm", "rocker", "bar", "member")


@dataclass(frozen=True)
class Point:
    """A hardpoint of a mechanism: its name, the body it is fixed in, whether a layout may
    leave it out (then with the whole of its ``group``)."""

    name: str
    body: str
    required: bool = True
    group: str = ""


#: The parts every corner type may carry.
PART_POINTS: tuple[Point, ...] = (
    Point("damper_body", "body", False, "damper"), Point("damper_arm", "member", False, "damper"),
    Point("rod_outboard", "member", False, "rocker"), Point("rod_inboard", "rocker", False, "rocker"),
    Point("rocker_axis_a", "body", False, "rocker"), Point("rocker_axis_b", "body", False, "rocker"),
    Point("spring_body", "body", False, "spring"), Point("spring_arm", "member", False, "spring"),
    Point("arb_axis_a", "body", False, "anti_roll_bar"),
    Point("arb_axis_b", "body", False, "anti_roll_bar"),
    Point("arb_lever", "bar", False, "anti_roll_bar"),
    Point("droplink_end", "member", False, "anti_roll_bar"),
)
_STEERING = (Point("tie_rod_outer", "upright"), Point("tie_rod_inner", "rack"),
             Point("spindle_point", "upright"))

DOUBLE_WISHBONE_POINTS: tuple[Point, ...] = (
    Point("lower_rear_pivot", "body"), Point("lower_ball_joint", "lower_arm"),
    Point("lower_front_pivot", "body"), Point("upper_rear_pivot", "body"),
    Point("upper_ball_joint", "upper_arm"), Point("upper_front_pivot", "body"),
    *_STEERING, *PART_POINTS)

#: Five two-force links, each from a body pivot to a ball joint on the upright (the tie rod the
#: fifth, from the rack).
FIVE_LINK_LINKS: tuple[tuple[str, str], ...] = (
    ("upper_front_pivot", "upper_front_outer"), ("upper_rear_pivot", "upper_rear_outer"),
    ("lower_front_pivot", "lower_front_outer"), ("lower_rear_pivot", "lower_rear_outer"),
)
FIVE_LINK_POINTS: tuple[Point, ...] = (
    Point("lower_rear_pivot", "body"), Point("lower_rear_outer", "upright"),
    Point("lower_front_pivot", "body"), Point("lower_front_outer", "upright"),
    Point("upper_rear_pivot", "body"), Point("upper_rear_outer", "upright"),
    Point("upper_front_pivot", "body"), Point("upper_front_outer", "upright"),
    *_STEERING, *PART_POINTS)

#: A lower A-arm, and a strut fixed in the upright that slides through its top mount on the
#: body.  The strut is the damper (a separate spring may ride on it); there is no rocker.
#: Its lower arm is an A-arm to ``lower_ball_joint`` or two links to ``lower_front_outer`` and
#: ``lower_rear_outer`` on the upright (:data:`LOWER_LINKS`): one of the two, whole.
MACPHERSON_POINTS: tuple[Point, ...] = (
    Point("lower_rear_pivot", "body"), Point("lower_ball_joint", "lower_arm", False, "lower_arm"),
    Point("lower_front_pivot", "body"),
    Point("lower_front_outer", "upright", False, "lower_links"),
    Point("lower_rear_outer", "upright", False, "lower_links"),
    Point("strut_top", "body"), Point("strut_lower", "upright"), *_STEERING,
    *(p for p in PART_POINTS if p.group in ("spring", "anti_roll_bar")))
LOWER_LINKS = ("lower_front_outer", "lower_rear_outer")

#: ``corner.type`` → its points.
CORNER_POINTS: dict[str, tuple[Point, ...]] = {
    "double_wishbone": DOUBLE_WISHBONE_POINTS,
    "five_link": FIVE_LINK_POINTS,
    "macpherson": MACPHERSON_POINTS,
}
CORNER_TYPES: tuple[str, ...] = tuple(CORNER_POINTS)
#: The types whose driving coordinate is a lower arm's angle (``lower_arm_angle`` sweeps).
ARM_ANGLE_TYPES: tuple[str, ...] = tuple(
    t for t, points in CORNER_POINTS.items() if any(p.body == "lower_arm" for p in points))
#: The members an actuation may name on each type (a five-link has no arms: its parts ride on
#: the upright, or the damper on the rocker).
ACTUATION_MEMBERS: dict[str, tuple[str, ...]] = {
    "double_wishbone": ("lower_arm", "upper_arm", "upright"),
    "five_link": ("upright",),
    "macpherson": ("lower_arm", "upright"),
}


def lower_links(corner_type: str, points: object) -> bool:
    """Whether a MacPherson given by ``points`` (names) has two lower links, not an A-arm."""
    return corner_type == "macpherson" and all(n in points for n in LOWER_LINKS)


def actuation_members(corner_type: str, points: object) -> tuple[str, ...]:
    """The members the parts of a corner given by ``points`` may ride on."""
    if lower_links(corner_type, points):
        return ("upright",)
    return ACTUATION_MEMBERS[corner_type]


def has_arm_angle(corner_type: str, points: object) -> bool:
    """Whether the corner's driving coordinate is a lower arm's angle (a lower-arm sweep)."""
    return corner_type in ARM_ANGLE_TYPES and "lower_ball_joint" in points


def required_points(corner_type: str) -> tuple[str, ...]:
    return tuple(p.name for p in CORNER_POINTS[corner_type] if p.required)


def allowed_points(corner_type: str) -> tuple[str, ...]:
    """Every point a layout of ``corner_type`` may give, required ones first, in file order."""
    return tuple(p.name for p in CORNER_POINTS[corner_type])
