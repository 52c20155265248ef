"""Numerical analysis of a fixed layout: the closed-form path of the kinematic model.

The symbolic model of :mod:`dwbopt.kinematics` and :mod:`dwbopt.characteristics` is turned
into ``casadi.Function`` objects once and evaluated over many states with ``map``.  A wheel
stroke is reached by Newton's method on θ_L, vectorised over all states, with the closed-form
θ_U(θ_L) and θ_P(θ_L, x_rs) inside and the exact dZ_W/dθ_L from the model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from . import characteristics as ch
from . import kinematics as km
from .errors import GeometryError
from .layout import Layout

STROKE_TOL = 1e-10  # mm; well inside the 1e-9 mm promised for the points
MAX_NEWTON = 40


@lru_cache(maxsize=1)
def closed_form_function() -> ca.Function:
    """(p, θ_L, x_rs) → (q, reach, s, ds/dθ_L) on the closed-form branch."""
    p, _, rack = km.symbols()
    theta_l = ca.SX.sym("theta_l")
    q, reach = km.closed_form_angles(p, theta_l, rack)
    stroke = km.wheel_stroke(p, q, rack)
    dstroke = ca.jacobian(stroke, theta_l)
    return ca.Function("closed_form", [p, theta_l, rack], [q, reach, stroke, dstroke],
                       ["p", "theta_l", "rack"], ["q", "reach", "stroke", "dstroke"])


@lru_cache(maxsize=1)
def output_names() -> tuple[str, ...]:
    p, q, rack = km.symbols()
    return tuple(ch.characteristic_exprs(p, q, rack))


@lru_cache(maxsize=1)
def characteristics_function() -> ca.Function:
    """(p, q, x_rs) → every characteristic, state point and closure, in ``output_names()`` order."""
    p, q, rack = km.symbols()
    exprs = ch.characteristic_exprs(p, q, rack)
    return ca.Function("characteristics", [p, q, rack], [ca.vertcat(*exprs.values())],
                       ["p", "q", "rack"], ["values"])


@lru_cache(maxsize=1)
def upright_function() -> ca.Function:
    p, _, _ = km.symbols()
    exprs = ch.upright_dimensions(p)
    return ca.Function("upright", [p], [ca.vertcat(*exprs.values())])


@lru_cache(maxsize=64)
def _mapped(which: str, n: int) -> ca.Function:
    base = closed_form_function() if which == "closed_form" else characteristics_function()
    return base.map(n)


@dataclass
class Failure:
    """A requested state at which the linkage cannot be assembled."""

    wheel_stroke: float | None
    lower_arm_angle: float | None
    rack: float
    reason: str

    def describe(self) -> str:
        if self.wheel_stroke is not None:
            where = f"wheel stroke {self.wheel_stroke:g} mm"
        else:
            where = f"lower-arm angle {self.lower_arm_angle:g} deg"
        return f"{where}, rack {self.rack:g} mm: {self.reason}"


@dataclass
class Analysis:
    """States of one layout: ``values[name]`` arrays over the assembled states."""

    layout: Layout
    values: dict[str, np.ndarray]
    q: np.ndarray
    rack: np.ndarray
    failures: list[Failure] = field(default_factory=list)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    @property
    def n(self) -> int:
        return len(self.rack)


def _closed_form(params: np.ndarray, theta_l: np.ndarray, rack: np.ndarray):
    n = len(theta_l)
    q, reach, stroke, dstroke = _mapped("closed_form", n)(params, theta_l[None, :], rack[None, :])
    return (np.asarray(q), np.asarray(reach), np.asarray(stroke).ravel(),
            np.asarray(dstroke).ravel())


def arm_angles_for_strokes(params: np.ndarray, strokes: np.ndarray, rack: np.ndarray):
    """θ_L that puts the wheel centre at each stroke, by vectorised Newton.

    Returns ``(theta, converged)``; where not converged ``theta`` is the last finite iterate.
    """
    theta = np.zeros_like(strokes, dtype=float)
    active = np.ones(len(strokes), dtype=bool)
    converged = np.zeros(len(strokes), dtype=bool)
    for _ in range(MAX_NEWTON):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        _, _, stroke, dstroke = _closed_form(params, theta[idx], rack[idx])
        err = stroke - strokes[idx]
        done = np.abs(err) < STROKE_TOL
        converged[idx[done]] = True
        active[idx[done]] = False
        step = np.where(np.abs(dstroke) > 1e-12, err / np.where(dstroke == 0, 1, dstroke), np.nan)
        # A step larger than ~30 deg means the stroke is beyond the arm's travel.
        step = np.clip(step, -0.5, 0.5)
        trial = theta[idx] - np.where(done, 0.0, step)
        bad = ~np.isfinite(trial) | (np.abs(trial) > np.pi / 2)
        theta[idx[~bad]] = trial[~bad]
        active[idx[bad]] = False
    return theta, converged


def _loop_failure(reach: np.ndarray) -> str | None:
    if abs(reach[0]) > 1:
        return "the upper arm cannot reach the lower ball joint (kingpin loop |B_U − B_L| = L)"
    if abs(reach[1]) > 1:
        return "the tie rod cannot reach the rack end (tie-rod loop |K − S_B| = l_T)"
    return None


def analyze_states(layout: Layout, rack: np.ndarray, strokes: np.ndarray | None = None,
                   arm_angles_deg: np.ndarray | None = None) -> Analysis:
    """Characteristics at states given by wheel stroke (mm) or lower-arm angle θ_L (deg)."""
    params = layout.params()
    rack = np.asarray(rack, dtype=float)
    if strokes is not None:
        strokes = np.asarray(strokes, dtype=float)
        theta, converged = arm_angles_for_strokes(params, strokes, rack)
    else:
        theta = np.radians(np.asarray(arm_angles_deg, dtype=float))
        converged = np.ones(len(rack), dtype=bool)
    q, reach, _, _ = _closed_form(params, theta, rack)
    open_loop = np.any(np.abs(reach) > 1, axis=0)
    ok = converged & ~open_loop
    failures: list[Failure] = []
    bad = np.flatnonzero(~ok)
    if bad.size:
        # Where Newton failed, a loop that cannot close even at θ_L = 0 is the cause; otherwise
        # the stroke is beyond the arm's travel (or a loop opens on the way there).
        _, reach_design, _, _ = _closed_form(params, np.zeros(bad.size), rack[bad])
        for j, i in enumerate(bad):
            if converged[i]:
                reason = _loop_failure(reach[:, i])
            else:
                reason = _loop_failure(reach_design[:, j])
                if reason is None:
                    on_the_way = _loop_failure(reach[:, i])
                    reason = "the wheel cannot reach this stroke " + (
                        f"(on the way {on_the_way})" if on_the_way else "(beyond the lower arm's travel)")
            failures.append(_failure(strokes, arm_angles_deg, rack, i, reason))
    values = evaluate(params, q[:, ok], rack[ok])
    failures.sort(key=lambda f: (f.rack, f.wheel_stroke or 0, f.lower_arm_angle or 0))
    return Analysis(layout, values, q[:, ok], rack[ok], failures)


def _failure(strokes, arm_angles, rack, i, reason) -> Failure:
    return Failure(None if strokes is None else float(strokes[i]),
                   None if arm_angles is None else float(arm_angles[i]), float(rack[i]), reason)


def evaluate(params: np.ndarray, q: np.ndarray, rack: np.ndarray) -> dict[str, np.ndarray]:
    """Every output of :func:`characteristics_function` for solved states ``q`` (3 × n)."""
    names = output_names()
    n = q.shape[1]
    if n == 0:
        return {name: np.zeros(0) for name in names}
    raw = np.asarray(_mapped("characteristics", n)(params, q, rack[None, :]))
    values = {name: raw[i] for i, name in enumerate(names)}
    values["lower_arm_angle"] = np.degrees(q[0])
    values["rack_stroke"] = np.asarray(rack, dtype=float)
    return values


def steering_sweep(layout: Layout, racks: list[float], arm_mode: bool) -> Analysis:
    """Rack swept in 1 mm steps over ±max|rack| (±50 mm if all are 0) at zero wheel stroke,
    or at θ_L = 0 with ``arm_mode``, as for the paper's Fig. 16."""
    reach = max(abs(r) for r in racks) or 50.0
    rack = np.arange(-reach, reach + 0.5, 1.0)
    if arm_mode:
        return analyze_states(layout, rack, arm_angles_deg=np.zeros_like(rack))
    return analyze_states(layout, rack, strokes=np.zeros_like(rack))


def design_values(layout: Layout) -> dict[str, float]:
    """Every output at the design position (wheel stroke 0, rack 0)."""
    a = analyze_states(layout, np.zeros(1), strokes=np.zeros(1))
    require_assembled(a)
    return {k: float(v[0]) for k, v in a.values.items()}


def grid(strokes: np.ndarray, racks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All (stroke, rack) pairs, rack-major (one block of strokes per rack stroke)."""
    s, r = np.meshgrid(np.asarray(strokes, float), np.asarray(racks, float))
    return s.ravel(), r.ravel()


def require_assembled(analysis: Analysis) -> None:
    """Raise a GeometryError naming every state that could not be assembled."""
    if analysis.failures:
        first = analysis.failures[0].describe()
        more = len(analysis.failures) - 1
        tail = f" (and {more} more state{'s' if more > 1 else ''})" if more else ""
        raise GeometryError(f"{analysis.layout.name}: cannot assemble at {first}{tail}")


def upright_table(layout: Layout) -> dict[str, float]:
    p, _, _ = km.symbols()
    names = list(ch.upright_dimensions(p))
    vals = np.asarray(upright_function()(layout.params())).ravel()
    return dict(zip(names, vals.tolist(), strict=True))


FORWARD_POINTS = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "spindle_point",
                  "wheel_centre")


def compiler_available() -> bool:
    import shutil

    return shutil.which("gcc") is not None


def forward_function(layout: Layout, n: int, jit: bool = True, threads: int = 2) -> ca.Function:
    """The closed-form path for one layout, fastest form: (θ_L, x_rs) rows → the moving points.

    The layout's numbers are folded into the model's expressions (so the hardpoint-only part is
    computed once, not per state), the result is JIT-compiled when a C compiler is present,
    and mapped over ``n`` states on ``threads`` threads.  Output: 15 × n, the points of
    ``FORWARD_POINTS`` stacked.
    """
    p, _, rack = km.symbols()
    theta_l = ca.SX.sym("theta_l")
    q, _ = km.closed_form_angles(p, theta_l, rack)
    st = km.corner_state(p, q, rack)
    points = ca.vertcat(*[getattr(st, name) for name in FORWARD_POINTS])
    folded = ca.substitute(points, p, ca.DM(layout.params()))
    opts = {}
    if jit and compiler_available():
        opts = {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O3"], "verbose": False}}
    base = ca.Function("forward", [theta_l, rack], [folded], opts)
    return base.map(n, "thread", threads) if threads > 1 else base.map(n)
