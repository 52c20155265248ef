"""Plain-language checks that a layout describes a linkage at all (before any solve)."""

from __future__ import annotations

import numpy as np

from .errors import InputError
from .layout import Layout
from .yamlio import Document

MIN_LENGTH = 1.0  # mm; shorter links are typos, not designs


def check_layout(layout: Layout, path: str | None = None, prefix: str = "corner.hardpoints",
                 doc: Document | None = None) -> None:
    """Raise an InputError for a degenerate arm axis, kingpin, tie rod or upright.

    With ``doc`` (the file the layout was read from) the message carries the point's line.
    """
    hp = layout.hardpoints
    where = path or layout.path or layout.name

    def fail(field: str, message: str) -> None:
        if doc is not None:
            raise doc.error(tuple(prefix.split(".")) + (field,), message)
        raise InputError(where, f"{prefix}.{field}", message)

    for arm, front, rear, joint in (
        ("lower arm", "lower_front_pivot", "lower_rear_pivot", "lower_ball_joint"),
        ("upper arm", "upper_front_pivot", "upper_rear_pivot", "upper_ball_joint"),
    ):
        axis = hp[rear] - hp[front]
        length = np.linalg.norm(axis)
        if length < MIN_LENGTH:
            fail(rear, f"the {arm} pivots coincide ({length:.3g} mm apart): the arm has no axis")
        radius = np.linalg.norm(np.cross(hp[joint] - hp[front], axis / length))
        if radius < MIN_LENGTH:
            fail(joint, f"the ball joint lies on the {arm}'s pivot axis ({radius:.3g} mm off it): "
                 "the arm cannot lift it")
    kingpin = hp["upper_ball_joint"] - hp["lower_ball_joint"]
    if np.linalg.norm(kingpin) < MIN_LENGTH:
        fail("upper_ball_joint", "the ball joints coincide: the kingpin has no length")
    if abs(kingpin[2]) < 0.1 * np.linalg.norm(kingpin):
        fail("upper_ball_joint", "the upper ball joint must lie above the lower one "
             "(the kingpin is within 6 deg of horizontal)")
    if np.linalg.norm(hp["tie_rod_outer"] - hp["tie_rod_inner"]) < MIN_LENGTH:
        fail("tie_rod_inner", "the tie-rod ends coincide: the tie rod has no length")
    arm = np.linalg.norm(np.cross(hp["tie_rod_outer"] - hp["lower_ball_joint"],
                                  kingpin / np.linalg.norm(kingpin)))
    if arm < MIN_LENGTH:
        fail("tie_rod_outer", "the outer tie-rod joint lies on the kingpin axis: "
             "the steering arm has no length")
