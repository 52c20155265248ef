"""Rotations and circle-sphere intersections, written once for CasADi SX/MX expressions.

The paper builds each rotation from Euler angles (eqs. 3-15); a rotation by angle θ about a
unit axis is the same map, written here with Rodrigues' formula so that one expression works
for any arm orientation (the Euler construction is singular for a vertical axis).
"""

from __future__ import annotations

import casadi as ca

Expr = ca.SX | ca.MX | ca.DM


def unit(v: Expr) -> Expr:
    return v / ca.norm_2(v)


def skew(v: Expr) -> Expr:
    """Cross-product matrix [v]×."""
    return ca.vertcat(
        ca.horzcat(0, -v[2], v[1]),
        ca.horzcat(v[2], 0, -v[0]),
        ca.horzcat(-v[1], v[0], 0),
    )


def axis_rotation(axis: Expr, angle: Expr) -> Expr:
    """Rotation matrix for a right-handed turn by ``angle`` about the unit vector ``axis``."""
    k = skew(axis)
    return ca.DM.eye(3) + ca.sin(angle) * k + (1 - ca.cos(angle)) * (k @ k)


def aligning_rotation(a: Expr, b: Expr) -> Expr:
    """The smallest rotation taking unit vector ``a`` onto unit vector ``b``.

    Smooth everywhere except for b = -a, which a kingpin never reaches.
    """
    v = ca.cross(a, b)
    k = skew(v)
    return ca.DM.eye(3) + k + (k @ k) / (1 + ca.dot(a, b))


def circle_about_axis(point0: Expr, axis_start: Expr, axis_end: Expr):
    """The circle that ``point0`` sweeps about the axis ``axis_start``→``axis_end``.

    Returns ``(centre, u, v)`` with ``point(θ) = centre + cos θ·u + sin θ·v``, a right-handed
    rotation by θ about the axis; θ = 0 gives ``point0``.  ``centre`` is the foot of the
    perpendicular from the point to the axis (the paper's B'_L, B'_U, eqs. 9-10).
    """
    a = unit(axis_end - axis_start)
    centre = axis_start + ca.dot(point0 - axis_start, a) * a
    u = point0 - centre
    return centre, u, ca.cross(a, u)


def point_on_circle(centre: Expr, u: Expr, v: Expr, angle: Expr) -> Expr:
    return centre + ca.cos(angle) * u + ca.sin(angle) * v


def circle_sphere_angle(centre: Expr, u: Expr, v: Expr, sphere_centre: Expr, radius: Expr,
                        branch: Expr):
    """Closed-form angle θ at which the circle point meets a sphere.

    |centre + cos θ·u + sin θ·v − S|² = r² reduces to a·cos θ + b·sin θ = c with
    a = 2 d·u, b = 2 d·v, c = r² − |d|² − |u|², d = centre − S.  Its two roots are
    θ = atan2(b, a) ± acos(c / √(a² + b²)); ``branch`` (±1) picks one.  Returns θ and
    the cosine argument c/√(a²+b²), whose magnitude above 1 means the loop cannot close.
    """
    d = centre - sphere_centre
    a = 2 * ca.dot(d, u)
    b = 2 * ca.dot(d, v)
    c = radius**2 - ca.dot(d, d) - ca.dot(u, u)
    reach = c / ca.sqrt(a**2 + b**2)
    clipped = ca.fmin(ca.fmax(reach, -1), 1)
    return ca.atan2(b, a) + branch * ca.acos(clipped), reach


def design_branch(centre: Expr, u: Expr, v: Expr, sphere_centre: Expr, radius: Expr) -> Expr:
    """The root sign (±1) of :func:`circle_sphere_angle` that gives θ = 0 at the design position."""
    d = centre - sphere_centre
    phase = ca.atan2(2 * ca.dot(d, v), 2 * ca.dot(d, u))
    return -ca.sign(phase) + (phase == 0)
