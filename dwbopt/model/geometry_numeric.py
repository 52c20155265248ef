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
