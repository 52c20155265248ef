"""Plain-language checks that a layout describes a linkage at all (before any solve).

They know nothing of files: a fault is a :class:`~dwbopt.errors.LinkageError` naming the
hardpoint, which the file readers turn into a message with the file and its line.
"""

from __future__ import annotations

import numpy as np

from ..errors import LinkageError
from .layout import Layout
from .points import FIVE_LINK_LINKS

MIN_LENGTH = 1.0  # mm; shorter links are typos, not designs
#: Points that may lie on either side of the centre plane.
CENTRE_POINTS = ("arb_axis_a", "arb_axis_b")


def check_side(layout: Layout) -> None:
    """Raise a LinkageError for a point on the wrong side of the centre plane X = 0, or a wheel
    centre inboard of the lower ball joint: the usual slip is a right corner entered without
    ``side: right`` (or the left one with its X mirrored)."""
    hp, sign = layout.hardpoints, layout.sign
    for name, point in hp.items():
        if name in CENTRE_POINTS:     # the bar spans the car
            continue
        if sign * point[0] < 0:
            if layout.side == "left":
                raise LinkageError(name, f"points at X < 0 (X = {point[0]:g} mm) on a left corner: "
                                   "is this a right corner? set side: right")
            raise LinkageError(name, f"points at X > 0 (X = {point[0]:g} mm) on a right corner: "
                               "is this a left corner? set side: left")
    # A five-link's virtual joint may lie outboard of the wheel: its lower links' joints.
    joint = (layout.point("lower_ball_joint") if "lower_front_outer" not in hp else
             (hp["lower_front_outer"] + hp["lower_rear_outer"]) / 2)
    if sign * (layout.wheel_centre[0] - joint[0]) < 0:
        raise LinkageError(_joint_name(layout, "lower"), "the wheel centre lies inboard of the "
                           f"lower ball joint (X {layout.wheel_centre[0]:g} against {joint[0]:g} "
                           f"mm): is the corner mirrored, or is side: {layout.side} wrong?")


def _joint_name(layout: Layout, arm: str) -> str:
    """The point a message about an arm's ball joint names: the joint, or a five-link's front
    link's outer joint (its virtual joint is no point of the file)."""
    if f"{arm}_front_outer" in layout.hardpoints:
        return f"{arm}_front_outer"
    if layout.corner_type == "macpherson" and arm == "upper":
        return "strut_top"
    return f"{arm}_ball_joint"


def _check_links(layout: Layout, links: tuple[tuple[str, str], ...] = FIVE_LINK_LINKS) -> None:
    """A five-link's links (a MacPherson's two lower ones): each with a length."""
    hp = layout.hardpoints
    for pivot, outer in links:
        if np.linalg.norm(hp[outer] - hp[pivot]) < MIN_LENGTH:
            raise LinkageError(outer, "the link's ends coincide: it has no length")


def _check_strut(layout: Layout) -> None:
    """A MacPherson's strut: a length, and an axis that stands (within 60 deg of vertical)."""
    hp = layout.hardpoints
    axis = hp["strut_top"] - hp["strut_lower"]
    length = float(np.linalg.norm(axis))
    if length < MIN_LENGTH:
        raise LinkageError("strut_lower", "the strut's points coincide: it has no axis")
    if axis[2] < 0.5 * length:
        raise LinkageError("strut_lower", "the strut's axis must stand within 60 deg of "
                           "vertical, strut_top above strut_lower")


def _check_arms(layout: Layout, arms: tuple[str, ...] = ("lower", "upper")) -> None:
    """A double wishbone's arms (a MacPherson's lower one): each with an axis, its ball joint
    off it."""
    hp = layout.hardpoints
    for arm, front, rear, joint in (
        (f"{arm} arm", f"{arm}_front_pivot", f"{arm}_rear_pivot", f"{arm}_ball_joint")
        for arm in arms
    ):
        axis = hp[rear] - hp[front]
        length = np.linalg.norm(axis)
        if length < MIN_LENGTH:
            raise LinkageError(rear, f"the {arm} pivots coincide ({length:.3g} mm apart): "
                               "the arm has no axis")
        radius = np.linalg.norm(np.cross(hp[joint] - hp[front], axis / length))
        if radius < MIN_LENGTH:
            raise LinkageError(joint, f"the ball joint lies on the {arm}'s pivot axis "
                               f"({radius:.3g} mm off it): the arm cannot lift it")


def check_linkage(layout: Layout) -> None:
    """Raise a LinkageError for a degenerate arm axis or link, kingpin, tie rod or upright, or a
    corner on the wrong side (:func:`check_side`)."""
    if layout.corner_type == "five_link":
        _check_links(layout)
    elif layout.corner_type == "macpherson":
        if layout.lower_links:
            _check_links(layout, FIVE_LINK_LINKS[2:])
        else:
            _check_arms(layout, ("lower",))
        _check_strut(layout)
    else:
        _check_arms(layout)
    hp = layout.hardpoints
    upper, lower = layout.point("upper_ball_joint"), layout.point("lower_ball_joint")
    upper_name = _joint_name(layout, "upper")
    kingpin = upper - lower
    if np.linalg.norm(kingpin) < MIN_LENGTH:
        raise LinkageError(upper_name, "the ball joints coincide: the kingpin has no length")
    if abs(kingpin[2]) < 0.1 * np.linalg.norm(kingpin):
        raise LinkageError(upper_name, "the upper ball joint must lie above the lower one "
                           "(the kingpin is within 6 deg of horizontal)")
    if np.linalg.norm(hp["tie_rod_outer"] - hp["tie_rod_inner"]) < MIN_LENGTH:
        raise LinkageError("tie_rod_inner", "the tie-rod ends coincide: the tie rod has no length")
    arm = np.linalg.norm(np.cross(hp["tie_rod_outer"] - lower, kingpin / np.linalg.norm(kingpin)))
    if arm < MIN_LENGTH:
        raise LinkageError("tie_rod_outer", "the outer tie-rod joint lies on the kingpin axis: "
                           "the steering arm has no length")
    _check_parts(layout)
    check_side(layout)


def _check_parts(layout: Layout) -> None:
    """The damper, the spring, the rocker and the bar: each with a length and an axis."""
    hp = layout.hardpoints
    if "damper_body" in hp and np.linalg.norm(hp["damper_body"] - hp["damper_arm"]) < MIN_LENGTH:
        raise LinkageError("damper_arm", "the damper's ends coincide: it has no length")
    if layout.has("spring") and np.linalg.norm(hp["spring_body"] - hp["spring_arm"]) < MIN_LENGTH:
        raise LinkageError("spring_arm", "the spring's ends coincide: it has no length")
    for group, what, a, b, levers, link in (
            ("rocker", "rocker", "rocker_axis_a", "rocker_axis_b",
             ("rod_inboard",) + (("damper_arm",) if layout.actuation.rocker else ()),
             ("rod_inboard", "rod_outboard", "pushrod")),
            ("anti_roll_bar", "anti-roll bar", "arb_axis_a", "arb_axis_b", ("arb_lever",),
             ("droplink_end", "arb_lever", "drop link"))):
        if not layout.has(group):
            continue
        axis = hp[b] - hp[a]
        length = float(np.linalg.norm(axis))
        if length < MIN_LENGTH:
            raise LinkageError(b, f"the {what}'s axis points coincide ({length:.3g} mm apart): "
                               "it has no axis")
        for lever in levers:
            radius = float(np.linalg.norm(np.cross(hp[lever] - hp[a], axis / length)))
            if radius < MIN_LENGTH:
                raise LinkageError(lever, f"lies on the {what}'s axis ({radius:.3g} mm off it): "
                                   f"the {what} cannot move it")
        end, start, name = link
        if np.linalg.norm(hp[end] - hp[start]) < MIN_LENGTH:
            raise LinkageError(end, f"the {name}'s ends coincide: it has no length")
