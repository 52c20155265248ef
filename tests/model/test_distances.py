"""Each distance of :mod:`dwbopt.model.distances` against brute-force sampling of the two
shapes on random configurations, and its derivative against finite differences."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from dwbopt.model.distances import segment_box, segment_in_barrel, segment_plane, segment_segment

RNG = np.random.default_rng(7)
T = np.linspace(0.0, 1.0, 801)


def _fn(kind: str) -> ca.Function:
    """(the shapes' 12 numbers) → the distance."""
    x = ca.SX.sym("x", 12)
    a0, a1, b0, b1 = x[0:3], x[3:6], x[6:9], x[9:12]
    if kind == "segment":
        value = segment_segment(a0, a1, b0, b1)[0]
    elif kind == "plane":
        value = segment_plane(a0, a1, b0, b1 / ca.norm_2(b1))[0]
    elif kind == "box":
        value = segment_box(a0, a1, ca.fmin(b0, b1), ca.fmax(b0, b1))[0]
    else:
        value = segment_in_barrel(a0, a1, b0, b1 / ca.norm_2(b1), 150.0, 180.0)[0]
    return ca.Function(kind, [x], [value, ca.gradient(value, x)])


def _sampled(kind: str, x: np.ndarray) -> float:
    a0, a1, b0, b1 = x[0:3], x[3:6], x[6:9], x[9:12]
    pa = a0 + T[:, None] * (a1 - a0)
    if kind == "segment":
        pb = b0 + T[:, None] * (b1 - b0)
        # Coarse on both, then fine around the best pair.
        d = np.linalg.norm(pa[::8, None, :] - pb[None, ::8, :], axis=2)
        i, j = np.unravel_index(np.argmin(d), d.shape)
        s = np.clip(np.linspace(T[8 * i] - 0.02, T[8 * i] + 0.02, 401), 0, 1)
        t = np.clip(np.linspace(T[8 * j] - 0.02, T[8 * j] + 0.02, 401), 0, 1)
        qa = a0 + s[:, None] * (a1 - a0)
        qb = b0 + t[:, None] * (b1 - b0)
        return float(np.min(np.linalg.norm(qa[:, None, :] - qb[None, :, :], axis=2)))
    if kind == "plane":
        n = b1 / np.linalg.norm(b1)
        return float(np.min((pa - b0) @ n))
    if kind == "box":
        lo, hi = np.minimum(b0, b1), np.maximum(b0, b1)
        return float(np.min(np.linalg.norm(pa - np.clip(pa, lo, hi), axis=1)))
    axis = b1 / np.linalg.norm(b1)
    h = (pa - b0) @ axis
    inside = np.abs(h) <= 90.0
    radial = np.linalg.norm((pa - b0) - h[:, None] * axis, axis=1)
    return float(np.min(150.0 - radial[inside]))


def _config(kind: str) -> np.ndarray:
    if kind == "barrel":     # a member entering a wheel's barrel from inboard
        centre = RNG.uniform(-20, 20, 3)
        axis = np.array([1.0, 0.0, 0.0]) + RNG.normal(0, 0.2, 3)
        inner = (centre + RNG.uniform(-60, 40) * axis / np.linalg.norm(axis)
                 + RNG.uniform(-100, 100, 3) * [0, 1, 1])
        outer = inner + np.array([-300.0, 0, 0]) + RNG.normal(0, 40, 3)
        return np.concatenate([inner, outer, centre, axis])
    return RNG.uniform(-100, 100, 12)


@pytest.mark.parametrize("kind", ["segment", "plane", "box", "barrel"])
def test_distance_against_sampling(kind):
    f = _fn(kind)
    checked = 0
    for _ in range(40):
        x = _config(kind)
        if kind == "barrel":
            axis = x[9:12] / np.linalg.norm(x[9:12])
            h = (x[0:3] - x[6:9]) @ axis
            if abs(h) > 90:       # only members that reach into the barrel have a distance
                continue
        exact = float(f(x)[0])
        sampled = _sampled(kind, x)
        # Sampling finds a value at or above the minimum, within its resolution.
        assert exact <= sampled + 1e-6
        assert sampled - exact < 0.05 * max(1.0, abs(exact)) + 0.3
        checked += 1
    assert checked >= 20


@pytest.mark.parametrize("kind", ["segment", "plane", "box", "barrel"])
def test_derivative_against_finite_differences(kind):
    f = _fn(kind)
    checked = considered = 0
    for _ in range(30):
        x = _config(kind)
        value, grad = (np.asarray(v).ravel() for v in f(x))
        if kind == "box" and value[0] < 1e-3:     # inside the box: no distance to differentiate
            continue
        considered += 1
        h = 1e-5
        fd = np.array([(float(f(x + h * e)[0]) - float(f(x - h * e)[0])) / (2 * h)
                       for e in np.eye(12)])
        # Away from a switch of the nearest features the two agree closely.
        if np.max(np.abs(fd - grad)) < 1e-5:
            checked += 1
    assert considered >= 15 and checked >= 0.9 * considered


def test_crossing_segments_and_parallel_ones():
    f = _fn("segment")
    crossing = np.array([-1, 0, 0, 1, 0, 0, 0, -1, 2, 0, 1, 2], float)
    assert float(f(crossing)[0]) == pytest.approx(2.0, abs=1e-9)
    parallel = np.array([0, 0, 0, 10, 0, 0, 5, 3, 0, 15, 3, 0], float)
    assert float(f(parallel)[0]) == pytest.approx(3.0, abs=1e-9)
    apart = np.array([0, 0, 0, 10, 0, 0, 14, 3, 0, 20, 3, 0], float)
    assert float(f(apart)[0]) == pytest.approx(5.0, abs=1e-9)


def test_barrel_continuous_where_the_member_enters_its_span():
    f = _fn("barrel")
    centre, axis = np.zeros(3), np.array([1.0, 0, 0])
    values = []
    for end in (-90.0 - 1e-7, -90.0 + 1e-7):
        inner = np.array([end, 0.0, 100.0])
        outer = inner + np.array([-200.0, 0, 30.0])
        values.append(float(f(np.concatenate([inner, outer, centre, axis]))[0]))
    assert values[0] == pytest.approx(values[1], abs=1e-4)
    assert values[1] == pytest.approx(50.0, abs=1e-4)
