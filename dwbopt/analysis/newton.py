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

Many states (a grid's strokes at each rack) are found faster by :func:`sweep_states`: the
rack's state at zero stroke by the continuation above, then each stroke from its neighbour
along a path out from zero in steps of at most :data:`SWEEP_MM`, in one compiled CasADi
function (``mapaccum`` over :data:`SWEEP_CHUNK` states): a predictor along the previous state's
tangent dq/ds (from its last Jacobian), then :data:`SWEEP_STEPS` Newton steps.  A state whose
last step began farther than :data:`SWEEP_TOL` from a root (then the step's own error, squared,
is not yet round-off) is found again by the continuation.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..compiled import as_is, compiled
from ..model import kinematics as km
from ..model.mechanisms import Mechanism

#: The longest continuation step (mm of rack, then of wheel stroke).
STEP_MM = 10.0
#: Newton steps on each continuation step, and at most on the final polish.
STEPS_PER_STEP, POLISH_STEPS = 4, 30
#: Every row of h below this (mm) is a root.
TOL = 1e-11
#: A Newton step longer than this (largest entry: rad, or 100 mm of a pose's displacement)
#: leaves the branch.
MAX_STEP = 0.5


def held_rows(mechanism: Mechanism, p: ca.SX, q: ca.SX, rack: ca.SX, stroke: ca.SX,
              by_drive: bool = False) -> ca.SX:
    """h(q) of the module's text: the mechanism's closures, then the stroke held at ``stroke``
    (``by_drive``: the driving coordinate instead, rad)."""
    held = (q[mechanism.driving_index] if by_drive
            else km.stroke_of(p, mechanism.state(p, q, rack)))
    return ca.vertcat(mechanism.residual_vector(p, q, rack), held - stroke)


@lru_cache(maxsize=8)
def newton_step(mechanism: Mechanism, by_drive: bool = False) -> ca.Function:
    """(p, q, x_rs, s) → (q after one Newton step on h, h at q); ``by_drive``: the last row
    holds the driving coordinate at s (rad) instead of the stroke."""
    p, q, rack = mechanism.symbols()
    stroke = ca.SX.sym("stroke")
    h = held_rows(mechanism, p, q, rack, stroke, by_drive)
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
    for _ in range(count):
        nxt, res = (np.asarray(v) for v in f(params, q[:, idx], rack[None, idx], stroke[None, idx]))
        h[:, idx] = res
        jump = np.abs(nxt - q[:, idx]).max(axis=0)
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


#: A sweep's longest step between neighbouring states (mm of stroke), its states per compiled
#: call, its Newton steps per state after the predictor, and the largest residual (mm) at
#: which its last step may begin.
SWEEP_MM, SWEEP_CHUNK, SWEEP_STEPS, SWEEP_TOL = 5.0, 64, 2, 1e-6


def _sweep_step(mechanism: Mechanism) -> ca.Function:
    """(a = [q; dq/ds; s of q], p, x_rs, s) → (a at s, the residual where the last Newton
    step began): one state of a sweep from its neighbour (see the module's text)."""
    p, q, rack = mechanism.symbols()
    stroke = ca.SX.sym("stroke")
    n = mechanism.n_states
    h = held_rows(mechanism, p, q, rack, stroke)
    rows = ca.Function("h", [p, q, rack, stroke], [h, ca.jacobian(h, q)], {"cse": True})
    acc = ca.SX.sym("acc", 2 * n + 1)
    x = acc[:n] + acc[n:2 * n] * (stroke - acc[2 * n])     # the predictor
    for _ in range(SWEEP_STEPS):
        res, jac = rows(p, x, rack, stroke)
        x = x - ca.solve(jac, res)
    return ca.Function("sweep_step", [acc, p, rack, stroke],
                       [ca.vertcat(x, _tangent(jac), stroke), ca.mmax(ca.fabs(res))],
                       ["acc", "p", "rack", "stroke"], ["acc_next", "last_residual"], {"cse": True})


def _tangent(jac: ca.SX) -> ca.SX:
    """dq/ds from ∂h/∂q: ∂h/∂q·dq/ds = e_s (the stroke row's −s, the last of h)."""
    n = jac.size1()
    return ca.solve(jac, ca.DM.eye(n)[:, n - 1])


@lru_cache(maxsize=8)
def sweep_function(mechanism: Mechanism, compile: bool = True, wait: bool = False) -> ca.Function:
    """:data:`SWEEP_CHUNK` states of a sweep in one call: (a, p, x_rs[1×N], s[1×N]) → (a after
    each, the residual where each one's last step began); from the compile cache with
    ``compile`` (in the background on a cold one, unless ``wait``)."""
    step = _sweep_step(mechanism)
    if compile:
        step = compiled(step, as_is, [step.name()], wait=wait)[0]
    return step.mapaccum("sweep", SWEEP_CHUNK, [0], [0])


def _path(strokes: np.ndarray) -> np.ndarray:
    """The strokes to pass through from 0 to the farthest of ``strokes`` (all of one sign),
    each of them among them, at most :data:`SWEEP_MM` apart."""
    stops = np.unique(np.concatenate([[0.0], strokes]))
    if stops[-1] <= 0:
        stops = stops[::-1]
    path = [0.0]
    for target in stops[1:]:
        k = int(np.ceil(abs(target - path[-1]) / SWEEP_MM))
        path.extend(np.linspace(path[-1], target, k + 1)[1:])
    return np.asarray(path[1:])


def sweep_states(mechanism: Mechanism, params: np.ndarray, strokes: np.ndarray,
                 racks: np.ndarray, compile: bool = True) -> Roots:
    """:func:`solve_states` for many states at once, by sweeps (see the module's text)."""
    strokes, racks = np.asarray(strokes, float), np.asarray(racks, float)
    n_states = mechanism.n_states
    q = np.zeros((n_states, len(strokes)))
    done = np.zeros(len(strokes), dtype=bool)
    fn = sweep_function(mechanism, compile)
    unique = np.unique(racks)
    bases = solve_states(mechanism, params, np.zeros(len(unique)), unique)
    tangent_fn = tangent_function(mechanism)
    for r, rack in enumerate(unique):
        if not bases.converged[r]:
            continue
        at = np.flatnonzero(racks == rack)
        zero = at[strokes[at] == 0]
        q[:, zero], done[zero] = bases.q[:, [r]], True
        base = bases.q[:, r]
        tangent = np.asarray(tangent_fn(params, base, rack)).ravel()
        for sign in (1.0, -1.0):
            wanted = at[np.sign(strokes[at]) == sign]
            if not wanted.size:
                continue
            path = _path(strokes[wanted])
            acc = np.concatenate([base, tangent, [0.0]])
            states, errors = [], []
            for k in range(0, len(path), SWEEP_CHUNK):
                chunk = path[k:k + SWEEP_CHUNK]
                padded = np.concatenate([chunk, np.full(SWEEP_CHUNK - len(chunk), chunk[-1])])
                out, err = (np.asarray(v) for v in fn(acc, params, np.full((1, SWEEP_CHUNK), rack),
                                                      padded[None, :]))
                states.append(out[:, :len(chunk)])
                errors.append(err.ravel()[:len(chunk)])
                acc = out[:, len(chunk) - 1]
                if not np.all(np.abs(errors[-1]) < SWEEP_TOL):
                    break     # off the branch: the continuation takes the rest
            found = np.hstack(states)
            error = np.concatenate(errors)
            good = np.abs(error) < SWEEP_TOL
            # A sweep that failed once fails from there on: its later states are not trusted.
            good &= np.cumprod(good).astype(bool)
            index = {float(s): i for i, s in enumerate(path[:len(error)])}
            for i in wanted:
                j = index.get(float(strokes[i]))
                if j is not None and good[j]:
                    q[:, i], done[i] = found[:n_states, j], True
    rest = np.flatnonzero(~done)
    converged = done.copy()
    worst = [""] * len(strokes)
    if rest.size:
        roots = solve_states(mechanism, params, strokes[rest], racks[rest])
        q[:, rest] = roots.q
        converged[rest] = roots.converged
        for k, i in enumerate(rest):
            worst[i] = roots.worst[k]
    return Roots(q, converged, worst)


@lru_cache(maxsize=8)
def tangent_function(mechanism: Mechanism) -> ca.Function:
    """(p, q, x_rs) → dq/ds at a root, rack held."""
    p, q, rack = mechanism.symbols()
    h = held_rows(mechanism, p, q, rack, ca.SX.sym("stroke"))
    return ca.Function("tangent", [p, q, rack], [_tangent(ca.jacobian(h, q))])
