"""Analysis without a closed form: Newton's method on a mechanism's named closures.

A state of a mechanism at wheel stroke s and rack x is a root q of

    h(q) = [closures(p, q, x); s(p, q, x) − s],

as many rows as the mechanism has states (its closures and the stroke row).  Each requested
state is reached by continuation from the design position (q = 0 at stroke 0, rack 0): the rack
from 0 to x at zero stroke, then the stroke from 0 to s, in steps of at most :data:`STEP_MM`,
each step's start the previous step's root, so that every state stays on the branch the design
position is on (the one the closed forms pick).  All states march together through one mapped
CasADi function of a Newton step, q ← q − (∂h/∂q)⁻¹ h, and the last root is polished until
every row is below :data:`TOL`.

A state that does not converge fails with its mechanism's own words: the closure with the
largest residual, or, with every closure closed, a stroke beyond the linkage's travel.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..model import kinematics as km
from ..model.mechanisms import Mechanism

#: The longest continuation step (mm of rack, then of wheel stroke).
STEP_MM = 10.0
#: Newton steps on each continuation step, and at most on the final polish.
STEPS_PER_STEP, POLISH_STEPS = 4, 30
#: Every row of h below this (mm) is a root.
TOL = 1e-11
#: A Newton step longer than this (largest entry, in each state's scale: rad, or 100 mm of a
#: displacement) leaves the branch.
MAX_STEP = 0.5


@lru_cache(maxsize=8)
def newton_step(mechanism: Mechanism, by_drive: bool = False) -> ca.Function:
    """(p, q, x_rs, s) → (q after one Newton step on h, h at q); ``by_drive``: the last row
    holds the driving coordinate at s (rad) instead of the stroke."""
    p, q, rack = mechanism.symbols()
    stroke = ca.SX.sym("stroke")
    held = (q[mechanism.driving_index] if by_drive
            else km.stroke_of(p, mechanism.state(p, q, rack)))
    h = ca.vertcat(mechanism.residual_vector(p, q, rack), held - stroke)
    step = ca.solve(ca.jacobian(h, q), h)
    return ca.Function("newton_step", [p, q, rack, stroke], [q - step, h],
                       ["p", "q", "rack", "stroke"], ["q_next", "h"])


@lru_cache(maxsize=32)
def _mapped(mechanism: Mechanism, by_drive: bool, n: int) -> ca.Function:
    return newton_step(mechanism, by_drive).map(n)


@dataclass
class Roots:
    """The states found, and for each requested state whether it converged and, where not,
    the name of the row of h that stayed largest (a closure's, or ``stroke``)."""

    q: np.ndarray            # states × n (the last iterate where not converged)
    converged: np.ndarray
    worst: list[str]


def _steps(mechanism: Mechanism, by_drive: bool, params: np.ndarray, q: np.ndarray,
           rack: np.ndarray, stroke: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` Newton steps of every state; returns (q, h at the last q)."""
    h = np.full((mechanism.n_states, q.shape[1]), np.nan)
    idx = np.arange(q.shape[1])
    if idx.size == 0:
        return q, h
    f = _mapped(mechanism, by_drive, idx.size)
    scales = np.asarray(mechanism.state_scales)[:, None]
    for _ in range(count):
        nxt, res = (np.asarray(v) for v in f(params, q[:, idx], rack[None, idx], stroke[None, idx]))
        h[:, idx] = res
        jump = (np.abs(nxt - q[:, idx]) / scales).max(axis=0)
        ok = np.all(np.isfinite(nxt), axis=0) & (jump <= MAX_STEP)
        q[:, idx[ok]] = nxt[:, ok]
        if np.all(np.abs(res) < TOL):     # every state a root already: this step polished it
            break
    _, res = (np.asarray(v) for v in f(params, q[:, idx], rack[None, idx], stroke[None, idx]))
    h[:, idx] = res
    return q, h


def solve_states(mechanism: Mechanism, params: np.ndarray, strokes: np.ndarray,
                 racks: np.ndarray, by_drive: bool = False) -> Roots:
    """The states of ``mechanism`` (parameter vector ``params``) at each (stroke, rack) pair,
    by continuation from the design position (see the module's text); ``by_drive``: at each
    value of the driving coordinate (rad) instead of each stroke (the driving coordinate's
    path is taken in steps of :data:`STEP_MM` / 100 rad)."""
    strokes, racks = np.asarray(strokes, float), np.asarray(racks, float)
    n = len(strokes)
    q = np.zeros((mechanism.n_states, n))
    step = STEP_MM / 100 if by_drive else STEP_MM
    for along_rack in (True, False):
        span = np.abs(racks).max(initial=0.0) / STEP_MM if along_rack else (
            np.abs(strokes).max(initial=0.0) / step)
        for t in np.linspace(0, 1, int(np.ceil(span)) + 1)[1:]:
            rack, stroke = (t * racks, np.zeros(n)) if along_rack else (racks, t * strokes)
            q, _ = _steps(mechanism, by_drive, params, q, rack, stroke, STEPS_PER_STEP)
    q, h = _steps(mechanism, by_drive, params, q, racks, strokes, POLISH_STEPS)
    converged = np.all(np.abs(h) < TOL, axis=0)
    rows = (*mechanism.closure_names, "stroke")
    worst = [rows[int(np.nanargmax(np.abs(np.nan_to_num(h[:, i], nan=np.inf))))]
             for i in range(n)]
    return Roots(q, converged, worst)


def failure(mechanism: Mechanism, worst: str) -> str:
    """Why a state that did not converge fails, in the mechanism's words."""
    if worst == "stroke":
        return "the wheel cannot reach this stroke (beyond the linkage's travel)"
    return mechanism.closure(worst).failure
