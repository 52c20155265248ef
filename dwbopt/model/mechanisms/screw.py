"""The steering axis of an upright located by links: the zero-pitch screw of its rack motion.

An upright whose pose has six coordinates and five closures moves, at a state, with twists
t = (ω, v_W) (angular velocity, velocity of the wheel centre W) in a plane: spanned by the
stroke twist t_s (rack held, unit heave of W) and the rack twist t_r (unit rack stroke, the
heave held).  Each closure is one row of a 6 × 6 system on t with the heave row (0, e_Z) last:

* a two-force link of direction u at the upright's joint x: u·(v_W + ω × (x − W)) = 0, the row
  ((x − W) × u, u); the tie rod's, whose rack end moves, asks u·a_rs per unit rack;
* a fixed point T on a line of the upright (a strut through its top mount): for each normal n
  to the line, n·(v_W + ω × (T − W)) = 0, the row ((T − W) × n, n).

The steering axis is the member t_r + a·t_s of that plane with zero pitch (ω·v = 0: a pure
rotation) nearest the rack twist: the root of A a² + B a + C = 0 (A = ω_s·v_s, B = ω_s·v_r +
ω_r·v_s, C = ω_r·v_r) of least |a|, about the line through W + ω × v_W / |ω|² along ω.  Where
the upright turns about two fixed points under the rack (a double wishbone's ball joints, a
MacPherson's lower ball joint and top mount) that rotation is in the plane with zero pitch, and
the axis is the line through the two points.
"""

from __future__ import annotations

import casadi as ca

Expr = ca.SX | ca.MX


def link_row(centre: Expr, joint: Expr, direction: Expr) -> Expr:
    """The twist row of a link (or a normal ``direction`` at a fixed point) at ``joint``."""
    return ca.horzcat(ca.cross(joint - centre, direction).T, direction.T)


def zero_pitch_axis(rows: list[Expr], rack_row: int, rack_rate: Expr,
                    centre: Expr) -> tuple[Expr, Expr]:
    """(a point on the steering axis, its direction upwards) from the five closures' twist
    rows (``rows``; the tie rod's at ``rack_row``, asking ``rack_rate`` per unit rack) about
    the wheel centre ``centre``."""
    matrix = ca.vertcat(*rows, ca.horzcat(ca.DM.zeros(1, 5), ca.DM.ones(1, 1)))
    rhs_s = ca.vertcat(ca.DM.zeros(5, 1), 1)
    rack = [ca.DM.zeros(1, 1)] * 6
    rack[rack_row] = rack_rate
    t_s, t_r = ca.solve(matrix, rhs_s), ca.solve(matrix, ca.vertcat(*rack))
    w_s, v_s, w_r, v_r = t_s[:3], t_s[3:], t_r[:3], t_r[3:]
    a2, a1, a0 = ca.dot(w_s, v_s), ca.dot(w_s, v_r) + ca.dot(w_r, v_s), ca.dot(w_r, v_r)
    root = ca.sqrt(ca.fmax(a1**2 - 4 * a2 * a0, 0))
    sign = ca.if_else(a1 >= 0, 1, -1)
    den = a1 + sign * root
    a = ca.if_else(den == 0, 0, -2 * a0 / ca.if_else(den == 0, 1, den))
    omega, v = a * w_s + w_r, a * v_s + v_r
    point = centre + ca.cross(omega, v) / ca.dot(omega, omega)
    return point, ca.if_else(omega[2] >= 0, 1, -1) * omega
