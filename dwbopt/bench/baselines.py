"""Reference methods that dwbopt is checked and benchmarked against; not used by the product.

Both are independent of :mod:`dwbopt.model.kinematics` (they share only the layout's numbers):

* :class:`PaperNewton`: the paper's own method B as a MATLAB user would write it, in plain
  numpy, one state at a time: Euler-angle arm and upright frames (eqs. 3-31) and
  Newton-Raphson on θ_U and θ_P (eqs. 21-25, 33-34).
* :func:`root_solve_state`: a generic full-system root solve over all unknown point
  coordinates (B_L, B_U, K, W', W: 15 unknowns, rigid-link distances as equations), the
  approach of general-purpose open-source suspension solvers.  Needs scipy.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.layout import Layout


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _d_ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[-s, 0, c], [0, 0, 0], [-c, 0, -s]])


def _d_rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[-s, -c, 0], [c, -s, 0], [0, 0, 0]])


def wheel_centre0(layout: Layout) -> np.ndarray:
    """Eq. 42."""
    d, g = math.radians(layout.static_toe), math.radians(layout.static_camber)
    return layout.hardpoints["spindle_point"] + layout.spindle_length * np.array(
        [math.cos(g) * math.cos(d), -math.cos(g) * math.sin(d), -math.sin(g)])


class _Arm:
    """An arm's Euler frame (eqs. 3-15): α about z', β about x1, γ' = γ + θ about y2."""

    def __init__(self, front: np.ndarray, rear: np.ndarray, joint: np.ndarray):
        self.front = front
        axis = rear - front
        length = np.linalg.norm(axis)
        self.beta = math.asin(axis[2] / length)                              # eq. 5
        self.alpha = math.atan2(-axis[0] / (length * math.cos(self.beta)),
                                axis[1] / (length * math.cos(self.beta)))
        self.rab = _rz(self.alpha) @ _rx(self.beta)
        local = self.rab.T @ (joint - front)                                 # eq. 8
        self.h = math.hypot(local[0], local[2])                              # eq. 11
        self.y = local[1]
        self.gamma = math.atan2(-local[2] / self.h, local[0] / self.h)

    def point(self, theta: float) -> np.ndarray:
        """Eq. 15: the ball joint at arm rotation θ."""
        return self.front + self.rab @ _ry(self.gamma + theta) @ np.array([self.h, self.y, 0.0])

    def d_point(self, theta: float) -> np.ndarray:
        return self.rab @ _d_ry(self.gamma + theta) @ np.array([self.h, self.y, 0.0])

    def carry(self, theta: float, design_point: np.ndarray) -> np.ndarray:
        """Eq. 69: a point fixed to the arm (e.g. E_L), carried from design to θ."""
        e = self.rab @ _ry(self.gamma + theta)
        e0 = self.rab @ _ry(self.gamma)
        return self.front + e @ e0.T @ (design_point - self.front)


def _upright_frame(b_l: np.ndarray, b_u: np.ndarray) -> np.ndarray:
    """R_αP R_βP of eq. 26: z_2P along the kingpin B_L→B_U."""
    kp = b_u - b_l
    length = np.linalg.norm(kp)
    beta = math.asin(kp[0] / length)
    alpha = math.atan2(-kp[1] / (length * math.cos(beta)), kp[2] / (length * math.cos(beta)))
    return _rx(alpha) @ _ry(beta)


class PaperNewton:
    """The paper's method B for one layout: Euler frames and Newton-Raphson, one state at a time."""

    def __init__(self, layout: Layout, tol: float = 1e-13, max_iter: int = 50):
        hp = {k: np.asarray(v, float) for k, v in layout.hardpoints.items()}
        self.hp = hp
        self.tol, self.max_iter = tol, max_iter
        self.lower = _Arm(hp["lower_front_pivot"], hp["lower_rear_pivot"], hp["lower_ball_joint"])
        self.upper = _Arm(hp["upper_front_pivot"], hp["upper_rear_pivot"], hp["upper_ball_joint"])
        self.kingpin = np.linalg.norm(hp["upper_ball_joint"] - hp["lower_ball_joint"])   # eq. 23
        self.tie_rod = np.linalg.norm(hp["tie_rod_outer"] - hp["tie_rod_inner"])          # eq. 32
        f0 = _upright_frame(hp["lower_ball_joint"], hp["upper_ball_joint"])
        local = f0.T @ (hp["tie_rod_outer"] - hp["lower_ball_joint"])                     # eq. 27
        self.h_p = math.hypot(local[0], local[1])                                        # eq. 29
        self.z_k = local[2]
        self.gamma_p = math.atan2(-local[0] / self.h_p, local[1] / self.h_p)
        self.e_p0 = f0 @ _rz(self.gamma_p)
        self.w0 = wheel_centre0(layout)

    def _newton(self, f, df, x0: float) -> float:
        x = x0
        for _ in range(self.max_iter):
            step = f(x) / df(x)
            x -= step
            if abs(step) < self.tol:
                return x
        raise RuntimeError("Newton-Raphson did not converge")

    def solve(self, theta_l: float, rack: float, guess: tuple[float, float] = (0.0, 0.0)):
        """Points at lower-arm angle θ_L (rad) and rack stroke (mm); returns (points, θ_U, θ_P)."""
        b_l = self.lower.point(theta_l)

        def f(t):  # eq. 25
            return np.linalg.norm(self.upper.point(t) - b_l) - self.kingpin

        def df(t):
            d = self.upper.point(t) - b_l
            return d @ self.upper.d_point(t) / np.linalg.norm(d)

        theta_u = self._newton(f, df, guess[0])
        b_u = self.upper.point(theta_u)
        frame = _upright_frame(b_l, b_u)
        s_b = self.hp["tie_rod_inner"] + np.array([rack, 0.0, 0.0])                     # eq. 35
        k_local = np.array([0.0, self.h_p, self.z_k])

        def g(t):  # eq. 34
            return np.linalg.norm(b_l + frame @ _rz(self.gamma_p + t) @ k_local - s_b) - self.tie_rod

        def dg(t):
            d = b_l + frame @ _rz(self.gamma_p + t) @ k_local - s_b
            return d @ (frame @ _d_rz(self.gamma_p + t) @ k_local) / np.linalg.norm(d)

        theta_p = self._newton(g, dg, guess[1])
        e_p = frame @ _rz(self.gamma_p + theta_p)
        carry = e_p @ self.e_p0.T                                                       # eqs. 39-40
        b_l0 = self.hp["lower_ball_joint"]
        points = {
            "lower_ball_joint": b_l, "upper_ball_joint": b_u,
            "tie_rod_outer": b_l + e_p @ k_local,
            "spindle_point": b_l + carry @ (self.hp["spindle_point"] - b_l0),
            "wheel_centre": b_l + carry @ (self.w0 - b_l0),
            "damper_arm": self.lower.carry(theta_l, self.hp["damper_arm"]),
        }
        return points, theta_u, theta_p


def root_solve_state(layout: Layout, stroke: float | None, rack: float,
                     guess: np.ndarray | None = None,
                     lower_ball_joint: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Solve all 15 unknown coordinates (B_L, B_U, K, W', W) for a wheel stroke and rack.

    Equations: B_L keeps its distances to A_L and C_L, B_U to A_U and C_U, the kingpin its
    length, K, W' and W their distances to B_L, B_U and each other (rigid upright), K its
    distance to the moved S_B, and Z_W − Z_W0 = stroke.  With ``lower_ball_joint`` given
    instead of a stroke (a state set by the lower-arm angle), B_L = that point replaces the
    two lower-arm equations and the stroke.  The design position (or ``guess``) starts the
    solve, which selects the assembly branch.
    """
    from scipy.optimize import fsolve

    hp = {k: np.asarray(v, float) for k, v in layout.hardpoints.items()}
    w0 = wheel_centre0(layout)
    names = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "spindle_point")
    design = [hp[n] for n in names] + [w0]
    s_b = hp["tie_rod_inner"] + np.array([rack, 0.0, 0.0])
    links = [(0, hp["lower_rear_pivot"]), (0, hp["lower_front_pivot"]),
             (1, hp["upper_rear_pivot"]), (1, hp["upper_front_pivot"]), (2, s_b)]
    pairs = [(0, 1), (0, 2), (1, 2), (0, 3), (1, 3), (2, 3), (0, 4), (1, 4), (2, 4)]
    link_len = [np.linalg.norm(design[i] - p) for i, p in links[:4]] + [
        np.linalg.norm(hp["tie_rod_outer"] - hp["tie_rod_inner"])]
    pair_len = [np.linalg.norm(design[i] - design[j]) for i, j in pairs]

    def residual(x: np.ndarray) -> np.ndarray:
        pts = x.reshape(5, 3)
        if lower_ball_joint is None:
            r = [np.linalg.norm(pts[i] - p) - ell for (i, p), ell in zip(links, link_len, strict=True)]
        else:
            r = list(pts[0] - lower_ball_joint)
            r += [np.linalg.norm(pts[i] - p) - ell
                  for (i, p), ell in zip(links[2:], link_len[2:], strict=True)]
        r += [np.linalg.norm(pts[i] - pts[j]) - ell for (i, j), ell in zip(pairs, pair_len, strict=True)]
        if lower_ball_joint is None:
            r.append(pts[4][2] - w0[2] - stroke)
        return np.array(r)

    x0 = np.concatenate(design) if guess is None else guess
    x, info, ier, msg = fsolve(residual, x0, full_output=True, xtol=1e-14)
    if ier != 1 and np.abs(residual(x)).max() > 1e-9:
        raise RuntimeError(f"root solve failed: {msg}")
    pts = x.reshape(5, 3)
    return {n: pts[i] for i, n in enumerate(names + ("wheel_centre",))} | {"_x": x}
