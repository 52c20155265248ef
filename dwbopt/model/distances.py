"""Distances between a segment (a member's axis) and the shapes it must keep clear of, as
CasADi expressions: another segment, the inside of a cylinder's barrel, a plane, a box.

Each is the exact minimum over the segment (and the other shape) in closed form, so that it is
smooth wherever the nearest points are unique (the minimum of smooth functions with a unique
minimiser is differentiable, with the derivative of the function at the minimiser): what a
gradient solver needs of a clearance limit.  A capsule's clearance is the distance less its
radius.
"""

from __future__ import annotations

import itertools

import casadi as ca

Expr = ca.SX | ca.MX

#: Added under a square root so that the distance of touching shapes has a finite derivative
#: (a change of 1e-12 mm in the distance).
_TINY = 1e-24


def _clamp(x: Expr) -> Expr:
    return ca.fmin(ca.fmax(x, 0), 1)


def _norm(v: Expr) -> Expr:
    return ca.sqrt(ca.dot(v, v) + _TINY)


def segment_segment(a0: Expr, a1: Expr, b0: Expr, b1: Expr) -> tuple[Expr, Expr, Expr]:
    """(distance, the nearest point on a0–a1, the nearest point on b0–b1).

    The nearest parameters minimise |a0 + s·d1 − b0 − t·d2|² over [0, 1]²: the unconstrained
    s for the two lines, clamped; t for that s, and if t leaves [0, 1], t clamped and s again
    for it (the minimiser of a convex quadratic over a square lies on the edge its free
    minimum is beyond).  Parallel segments take s = 0 (then any s of the overlap is nearest)."""
    d1, d2, r = a1 - a0, b1 - b0, a0 - b0
    a, e, f = ca.dot(d1, d1), ca.dot(d2, d2), ca.dot(d2, r)
    c, b = ca.dot(d1, r), ca.dot(d1, d2)
    denom = a * e - b * b
    parallel = denom <= 1e-12 * a * e
    s0 = ca.if_else(parallel, 0, _clamp((b * f - c * e) / ca.if_else(parallel, 1, denom)))
    t0 = (b * s0 + f) / e
    s = ca.if_else(t0 < 0, _clamp(-c / a), ca.if_else(t0 > 1, _clamp((b - c) / a), s0))
    t = _clamp(t0)
    pa, pb = a0 + s * d1, b0 + t * d2
    return _norm(pa - pb), pa, pb


def segment_plane(a0: Expr, a1: Expr, point: Expr, normal: Expr) -> tuple[Expr, Expr]:
    """(signed distance of the segment from the plane, positive on the side ``normal``
    (unit) points to, negative when it crosses; the segment's nearest end)."""
    ha, hb = ca.dot(a0 - point, normal), ca.dot(a1 - point, normal)
    return ca.fmin(ha, hb), ca.if_else(ha <= hb, a0, a1)


def segment_box(a0: Expr, a1: Expr, lower: Expr, upper: Expr) -> tuple[Expr, Expr]:
    """(distance of the segment from the axis-aligned box [lower, upper], 0 where it enters;
    the segment's nearest point).

    f(t) = |p(t) − clamp(p(t), lower, upper)|² is convex and quadratic between the parameters
    where a coordinate crosses a face, so its minimum over [0, 1] lies at an end, at a crossing,
    or at the free minimum of one piece's quadratic: every candidate is evaluated and the
    least kept (exact, no search)."""
    d = a1 - a0

    def excess(t: Expr) -> Expr:
        p = a0 + t * d
        return ca.fmax(lower - p, 0) + ca.fmax(p - upper, 0)

    candidates: list[Expr] = [0.0, 1.0]
    safe = [ca.if_else(ca.fabs(d[i]) > 1e-12, d[i], 1) for i in range(3)]
    for i in range(3):
        for bound in (lower[i], upper[i]):
            candidates.append(_clamp((bound - a0[i]) / safe[i]))
    # The free minimum of each piece: the coordinates outside the box, each below or above.
    for pattern in itertools.product((None, "lower", "upper"), repeat=3):
        outside = [(i, lower[i] if k == "lower" else upper[i]) for i, k in enumerate(pattern) if k]
        if not outside:
            continue
        num = sum(d[i] * (a0[i] - bound) for i, bound in outside)
        den = sum(d[i] * d[i] for i, _ in outside)
        candidates.append(_clamp(-num / ca.if_else(den > 1e-12, den, 1)))
    values = [ca.dot(excess(t), excess(t)) for t in candidates]
    best, at = values[0], candidates[0]
    for v, t in zip(values[1:], candidates[1:], strict=True):
        at = ca.if_else(v < best, t, at)
        best = ca.fmin(best, v)
    return ca.sqrt(best + _TINY), a0 + at * d


def segment_in_barrel(a0: Expr, a1: Expr, centre: Expr, axis: Expr, radius: Expr,
                      width: Expr) -> tuple[Expr, Expr]:
    """(clearance of the segment inside a cylinder's barrel, the segment's point where it is
    least).

    The barrel is the cylinder of ``radius`` about ``axis`` (unit) through ``centre``, between
    the planes ``width``/2 either side of it.  For the part of the segment between those planes
    the clearance is radius − the largest distance from the axis, which is the Euclidean
    distance to the barrel's surface; the distance from the axis is convex along the segment,
    so its largest value is at one of that part's ends (exact).  A segment with no part between
    the planes cannot reach the barrel; it reads the clearance of its end nearest them plus its
    distance from their span along the axis (continuous where the segment enters the span, not
    a Euclidean distance there)."""
    d = a1 - a0
    ha, hb = ca.dot(a0 - centre, axis), ca.dot(a1 - centre, axis)
    half = width / 2
    dh = hb - ha
    moving = ca.fabs(dh) > 1e-12
    safe = ca.if_else(moving, dh, 1)
    t_in, t_out = (-half - ha) / safe, (half - ha) / safe
    t_lo = ca.if_else(moving, ca.fmax(0, ca.fmin(t_in, t_out)), ca.if_else(ca.fabs(ha) <= half, 0, 2))
    t_hi = ca.if_else(moving, ca.fmin(1, ca.fmax(t_in, t_out)), ca.if_else(ca.fabs(ha) <= half, 1, -1))

    def radial(t: Expr) -> Expr:
        v = a0 + t * d - centre
        return _norm(v - ca.dot(v, axis) * axis)

    r_lo, r_hi = radial(t_lo), radial(t_hi)
    inside = radius - ca.fmax(r_lo, r_hi)
    at_inside = a0 + ca.if_else(r_lo >= r_hi, t_lo, t_hi) * d
    near_a = ca.fabs(ha) <= ca.fabs(hb)
    gap = ca.fmin(ca.fabs(ha), ca.fabs(hb)) - half
    outside = gap + radius - ca.if_else(near_a, radial(0), radial(1))
    entered = t_lo <= t_hi
    return (ca.if_else(entered, inside, outside),
            ca.if_else(entered, at_inside, ca.if_else(near_a, a0, a1)))
