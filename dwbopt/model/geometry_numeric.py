"""Numeric geometry on plain arrays, for values that never enter the symbolic model."""

from __future__ import annotations

import math

import numpy as np


def rotated(point: np.ndarray, axis_a: np.ndarray, axis_b: np.ndarray, angle: float) -> np.ndarray:
    """``point`` turned by ``angle`` (rad, right-handed) about the line a → b (Rodrigues)."""
    k = (axis_b - axis_a) / np.linalg.norm(axis_b - axis_a)
    v = point - axis_a
    return (axis_a + v * math.cos(angle) + np.cross(k, v) * math.sin(angle)
            + k * float(k @ v) * (1 - math.cos(angle)))


#: Points of a drawn circle (the first and the last coincide).
CIRCLE_POINTS = 73


def unit_circle(axis: np.ndarray) -> np.ndarray:
    """3 × :data:`CIRCLE_POINTS` points of the unit circle about the unit ``axis`` (not
    vertical), starting horizontal: for drawing a wheel or a rim round its spindle."""
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    t = np.linspace(0, 2 * np.pi, CIRCLE_POINTS)
    return np.outer(e1, np.cos(t)) + np.outer(e2, np.sin(t))
