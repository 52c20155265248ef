"""Tolerance stacks: how far the characteristics spread when every hardpoint is only within its
tolerance (``dwbopt tolerance``).

* Linear, from the exact sensitivities (:mod:`dwbopt.analysis.sensitivity`): the worst case
  Σ |∂q/∂p_i|·t_i and the RSS standard deviation √Σ (∂q/∂p_i·σ_i)², and each coordinate's
  share of that variance.
* Monte Carlo: sampled layouts through one CasADi function of (parameters, nominal θ_L, rack,
  stroke, nominal dZ/dθ_L) that finds the arm angle reaching the stroke in
  :data:`ROOT_STEPS` unrolled steps from the nominal one (a chord step with the nominal slope,
  then secant steps: no derivative of the closed form per sample) and evaluates the
  characteristics.  Every sample-state's stroke error is checked: a sample with a state that
  did not converge (far deviations) is evaluated again with :data:`REFINE_STEPS`.  The
  function is compiled through the compile cache where a C compiler is installed, mapped over
  chunks of :data:`CHUNK` samples on two threads, and split across Dask workers for large
  sample counts.  A sample-state whose loops cannot close, or whose stroke is still not
  reached, counts as one that cannot assemble.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import casadi as ca
import numpy as np

from ..analysis.analyze import analyze, require_assembled
from ..analysis.compliance import checked_carriers, compliance_function
from ..analysis.functions import characteristics_function, closed_form_function, output_names
from ..analysis.newton import newton_step
from ..analysis.sensitivity import sensitivity
from ..characteristics.catalogue import COMPLIANCE_NAMES
from ..compiled import as_is, compiled, wanted
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..nlp.solution import Solution, solve
from ..problem.grid import Grid
from ..problem.problem import Problem
from ..problem.tolerances import Tolerances
from .engine import run_tasks

#: Steps on the way to the stroke: a chord step, then secant steps (superlinear, each one
#: evaluation of the closed form without its derivative, a third of a Newton step's work).
#: Three reach the stroke to round-off for the shipped tolerances (the same statistics as
#: five Newton steps, to 1e-12); the sample-states further out are refined.
ROOT_STEPS = 3
#: Steps of the second pass, for the samples whose stroke the first did not reach to within
#: this (mm).
REFINE_STEPS, REFINE_ABOVE = 10, 1e-10
#: Samples per mapped call: CasADi's map takes time that grows faster than its length to build
#: (0.09 s for 10,000), so one map of this length is built and called chunk by chunk.
CHUNK = 500
#: A sample-state whose stroke is off by more than this (mm) did not converge.
STROKE_TOL = 1e-7
#: Above this many sample-states, the Monte Carlo is split across Dask workers.
SPLIT_ABOVE = 2_000_000
QUANTILES = (0.00135, 0.5, 0.99865)
#: What the Monte Carlo holds per sample (bytes per toleranced coordinate: the deviations and
#: their copies) and per sample-state (bytes per quantity and its two checks: the values, the
#: masked copy the statistics take); measured on the paper's corner, 27 coordinates, 8
#: quantities (0.57 GB for 800,000 samples at one state, 0.74 GB for 200,000 at 13).
BYTES_PER_COORDINATE, BYTES_PER_VALUE = 14, 24
DEFAULT_QUANTITIES = ("toe", "camber", "caster", "kpi", "caster_trail", "scrub_radius", "track",
                      "roll_centre_height")


def monte_carlo_bytes(samples: int, states: int, coordinates: int, quantities: int) -> int:
    """About how much memory a Monte Carlo of ``samples`` layouts at ``states`` states takes
    (beyond the process itself): checked before it starts."""
    return samples * (BYTES_PER_COORDINATE * coordinates
                      + BYTES_PER_VALUE * states * (quantities + 2))


def _values(mechanism: Mechanism, quantities: tuple[str, ...], compliant: tuple | None, p, q,
            rack):
    """``quantities`` at the state: the characteristics' and, with ``compliant`` (the load
    path's carriers and the layout's compliance), the compliance quantities'."""
    names = output_names(mechanism)
    kinematic = characteristics_function(mechanism)(p, q, rack)
    extra = (compliance_function(mechanism, *compliant)(p, q, rack)[0]
             if compliant is not None else None)
    return ca.vertcat(*[kinematic[names.index(n)] if n in names
                        else extra[COMPLIANCE_NAMES.index(n)] for n in quantities])


@lru_cache(maxsize=8)
def sample_function(mechanism: Mechanism, quantities: tuple[str, ...], compile: bool,
                    steps: int = ROOT_STEPS, compliant: tuple | None = None) -> ca.Function:
    """(p, nominal start, rack, stroke, nominal slope) → [quantities; stroke error; worst
    |reach|] for one sample-state, in ``steps`` root steps (see the module's text): from the
    nominal θ_L and dZ/dθ_L by the closed form, or, for a mechanism without one, by Newton's
    method on its closures and the stroke from the nominal states (the slope unused, the
    largest row of h the error, the reach 0)."""
    fn = (_closed_form_sample(mechanism, quantities, steps, compliant)
          if mechanism.has_closed_form else _newton_sample(mechanism, quantities, steps, compliant))
    if compile:   # millions of evaluations: worth waiting for the compiler once
        return compiled(fn, as_is, [fn.name()], wait=True)[0]
    return fn


def _newton_sample(mechanism: Mechanism, quantities: tuple[str, ...], steps: int,
                   compliant: tuple | None = None) -> ca.Function:
    p, q0, rack = mechanism.symbols()
    stroke, slope = ca.SX.sym("stroke"), ca.SX.sym("slope")
    step = newton_step(mechanism)
    state = q0
    for _ in range(steps):
        state = step(p, state, rack, stroke)[0]
    values = _values(mechanism, quantities, compliant, p, state, rack)
    error = ca.mmax(ca.fabs(step(p, state, rack, stroke)[1]))
    out = ca.vertcat(values, error, 0)
    return ca.Function("tolerance_sample", [p, q0, rack, stroke, slope], [out],
                       ["p", "start", "rack", "stroke", "slope"], ["out"], {"cse": True})


def _closed_form_sample(mechanism: Mechanism, quantities: tuple[str, ...],
                        steps: int, compliant: tuple | None = None) -> ca.Function:
    p, _, rack = mechanism.symbols()
    theta0, stroke, slope = ca.SX.sym("theta0"), ca.SX.sym("stroke"), ca.SX.sym("slope")
    closed = closed_form_function(mechanism)[1]

    def miss(theta: ca.SX) -> ca.SX:
        return closed(p, theta, rack)[2] - stroke

    before, f_before = theta0, miss(theta0)
    theta = theta0 - f_before / slope                  # the chord step
    for _ in range(steps - 1):
        f = miss(theta)
        change = f - f_before     # zero once converged to round-off: then stay
        step = ca.if_else(change == 0, 0, f * (theta - before) / ca.if_else(change == 0, 1, change))
        before, f_before, theta = theta, f, theta - step
    q, reach, s, _ = closed(p, theta, rack)
    values = _values(mechanism, quantities, compliant, p, q, rack)
    out = ca.vertcat(values, s - stroke, ca.mmax(ca.fabs(reach)))
    # Common subexpressions merged: the root steps repeat every hardpoint-only expression
    # (arm circles, lengths, branches), and merging them removes 40 % of the instructions.
    return ca.Function("tolerance_sample", [p, theta0, rack, stroke, slope], [out],
                       ["p", "start", "rack", "stroke", "slope"], ["out"], {"cse": True})


class Shared(NamedTuple):
    """What every chunk of samples shares (scattered once to Dask's workers)."""

    mechanism: Mechanism
    base: np.ndarray          # the nominal layout's parameter vector
    indices: np.ndarray       # the toleranced entries of it
    start: np.ndarray         # the nominal states' driving coordinate (closed form), or the
    # nominal states themselves (Newton), one column per state
    racks: np.ndarray
    strokes: np.ndarray
    slopes: np.ndarray        # the nominal dZ/dθ at each state
    quantities: tuple[str, ...]
    compile: bool
    compliant: tuple | None = None   # (carriers, compliance) with compliance quantities


def evaluate_samples(shared: Shared, deltas: np.ndarray) -> np.ndarray:
    """Samples × states × (quantities + 2): the sample-states of ``deltas`` (samples × the
    toleranced coordinates), as mapped calls (a Dask task, or local); the samples with a state
    that did not converge, again with :data:`REFINE_STEPS`."""
    raw = _evaluate(shared, deltas, ROOT_STEPS)
    k = len(shared.quantities)
    error, reach = raw[..., k], raw[..., k + 1]
    # Loops that close but a stroke not reached to round-off (or NaN): more steps reach it.
    again = np.any((reach <= 1.0) & ~(np.abs(error) < REFINE_ABOVE), axis=1)
    if again.any():
        raw[again] = _evaluate(shared, deltas[again], REFINE_STEPS)
    return raw


def _evaluate(shared: Shared, deltas: np.ndarray, steps: int) -> np.ndarray:
    """:func:`evaluate_samples` in ``steps`` root steps, without the second pass."""
    mechanism, base, indices, start, racks, strokes, slopes, quantities, compile, compliant = shared
    n_samples, n_states = len(deltas), len(strokes)
    # One sample: its deviations scattered into the layout's parameters, its states sharing
    # them; the states' data are constants of the function, not inputs repeated per sample.
    delta = ca.MX.sym("delta", len(indices))
    scatter = np.zeros((len(base), len(indices)))
    scatter[indices, np.arange(len(indices))] = 1.0
    p = ca.DM(base) + ca.mtimes(ca.DM(ca.sparsify(ca.DM(scatter))), delta)
    states = sample_function(mechanism, quantities, compile, steps, compliant).map(
        "states", "serial", n_states, [0], [])
    one = ca.Function("sample", [delta], [states(p, ca.DM(np.atleast_2d(start)), ca.DM(racks).T,
                                                 ca.DM(strokes).T, ca.DM(slopes).T)])
    chunk = min(CHUNK, n_samples)
    n_chunks = -(-n_samples // chunk)
    fn = one.map(chunk, "thread", 2)
    # Evaluated on numpy's own memory: converting 10⁶ values to and from CasADi's matrices
    # costs more than the kinematics.  The last chunk is padded with the nominal layout.
    arg = np.zeros((n_chunks * chunk, len(indices)))
    arg[:n_samples] = deltas
    arg = arg.ravel()
    width = n_states * (len(quantities) + 2)
    out = np.empty(n_chunks * chunk * width)
    buffer, evaluate = fn.buffer()
    for k in range(n_chunks):
        buffer.set_arg(0, memoryview(arg[k * chunk * len(indices):(k + 1) * chunk * len(indices)]))
        buffer.set_res(0, memoryview(out[k * chunk * width:(k + 1) * chunk * width]))
        evaluate()
        if buffer.ret() != 0:
            raise RuntimeError("the Monte Carlo evaluation failed")
    return out[:n_samples * width].reshape(n_samples, n_states, -1)


@dataclass
class ToleranceStudy:
    layout: Layout
    grid: Grid
    tolerances: Tolerances
    quantities: tuple[str, ...]
    nominal: np.ndarray            # quantity × state
    worst: np.ndarray              # linear worst case, ± (quantity × state)
    rss: np.ndarray                # linear standard deviation
    contributions: np.ndarray      # quantity × state × coordinate: share of the linear variance
    samples: int
    seed: int
    mean: np.ndarray
    std: np.ndarray
    quantiles: np.ndarray          # quantity × state × 3 (0.135 %, 50 %, 99.865 %)
    failed: np.ndarray             # per state: share of samples that cannot assemble
    seconds: float
    linearity: list[tuple[float, np.ndarray]]   # (tolerance scale, MC std / RSS at the first state)

    def top(self, k: int, i: int, n: int = 3) -> list[tuple[str, float]]:
        shares = self.contributions[k, i]
        order = np.argsort(-shares)[:n]
        return [(self.tolerances.names[j], float(shares[j])) for j in order if shares[j] > 0]


def _monte_carlo(layout: Layout, grid: Grid, tol: Tolerances, quantities: tuple[str, ...],
                 n: int, seed: int, compile: bool, workers: int | None, scheduler: str | None,
                 nominal_q: np.ndarray, points: np.ndarray | None = None) -> np.ndarray:
    """Samples × states × (quantities + 2) at the grid's points (or at ``points`` of it;
    ``nominal_q`` at the same states)."""
    deltas = tol.sample(n, seed)
    points = np.arange(grid.size) if points is None else np.asarray(points, dtype=int)
    mechanism = layout.mechanism
    params, racks = layout.params(), grid.point_racks[points]
    if mechanism.has_closed_form:
        start = nominal_q[mechanism.driving_index] * layout.sign
        slopes = np.array([float(closed_form_function(mechanism)[1](params, t, r)[3])
                           for t, r in zip(start, racks, strict=True)])
    else:        # Newton from the nominal states, which need no slope
        start, slopes = np.asarray(nominal_q, dtype=float), np.zeros(len(points))
    compliant = ((checked_carriers(layout), layout.compliance)
                 if any(q in COMPLIANCE_NAMES for q in quantities) else None)
    shared = Shared(mechanism, params, tol.indices, start, racks, grid.point_strokes[points],
                    slopes, quantities, compile, compliant)
    if n * len(points) <= SPLIT_ABOVE and workers is None and scheduler is None:
        return evaluate_samples(shared, deltas)
    chunks = np.array_split(deltas, max(1, min(64, n * len(points) // 200_000)))
    run = run_tasks(evaluate_samples, chunks, shared=shared, workers=workers, scheduler=scheduler,
                    label="samples", progress=None)
    return np.concatenate(run.results, axis=0)


def _assembled(raw: np.ndarray, k: int) -> np.ndarray:
    """Samples × states: whether each sample-state assembles (loops close, stroke reached)."""
    values, error, reach = raw[..., :k], raw[..., k], raw[..., k + 1]
    return (np.abs(error) < STROKE_TOL) & (reach <= 1.0) & np.all(np.isfinite(values), axis=-1)


def _statistics(raw: np.ndarray, k: int):
    values = raw[..., :k]
    ok = _assembled(raw, k)
    masked = np.where(ok[..., None], values, np.nan)
    mean = np.nanmean(masked, axis=0).T
    std = np.nanstd(masked, axis=0, ddof=1).T
    quantiles = np.moveaxis(np.nanquantile(masked, QUANTILES, axis=0), 0, -1).transpose(1, 0, 2)
    return mean, std, quantiles, 1.0 - ok.mean(axis=0)


def tolerance_study(layout: Layout, grid: Grid, tol: Tolerances, samples: int = 10_000,
                    seed: int = 0, quantities: tuple[str, ...] = DEFAULT_QUANTITIES,
                    compile: bool | None = None, workers: int | None = None,
                    scheduler: str | None = None, linearity: tuple[float, ...] = (1, 10, 40, 100)
                    ) -> ToleranceStudy:
    """The linear stack and the Monte Carlo of ``layout`` on ``grid`` (see the module's text);
    ``linearity``: tolerance scales at which the Monte Carlo is repeated (with fewer samples)
    to show where the linear stack stops describing the spread."""
    import time

    compile = wanted() if compile is None else compile
    quantities = tuple(quantities)
    analysis = analyze(layout, grid)
    require_assembled(analysis)
    sens = sensitivity(layout, grid, list(quantities))
    columns = [sens.parameters.index(n) for n in tol.names]
    # Per mm, and a rate's per N/mm (the sensitivity gives it per 1 % of the rate).
    per = np.array([100.0 / layout.coordinate(n) if sens.units[j] == "%" else 1.0
                    for n, j in zip(tol.names, columns, strict=True)])
    d = sens.d[:, :, columns] * per                             # quantity × state × coordinate
    worst = np.sum(np.abs(d) * tol.plus_minus, axis=-1)
    var = (d * tol.sigma) ** 2
    rss = np.sqrt(np.sum(var, axis=-1))
    contributions = var / np.where(rss[..., None] > 0, rss[..., None] ** 2, 1.0)
    t0 = time.perf_counter()
    raw = _monte_carlo(layout, grid, tol, quantities, samples, seed, compile, workers, scheduler,
                       analysis.q)
    seconds = time.perf_counter() - t0
    mean, std, quantiles, failed = _statistics(raw, len(quantities))
    checks = []
    for scale in linearity:
        small = _monte_carlo(layout, grid.regrid(strokes=grid.strokes[:1], racks=grid.racks[:1]),
                             tol.scaled(scale), quantities, min(samples, 4000), seed + 1, compile,
                             None, None, analysis.q[:, :1])
        _, s_std, _, _ = _statistics(small, len(quantities))
        checks.append((scale, s_std[:, 0] / np.where(rss[:, 0] > 0, scale * rss[:, 0], np.nan)))
    return ToleranceStudy(layout, grid, tol, quantities, sens.values, worst, rss, contributions,
                          samples, seed, mean, std, quantiles, failed, seconds, checks)


@dataclass
class LimitCheck:
    """A Monte Carlo of a layout against a problem's hard limits under its tolerances."""

    samples: int
    seed: int
    within: float                 # share of samples within every hard limit (and assembled)
    per_constraint: list[float]   # share within each constraint, at all its points
    failed: float                 # share of samples that cannot assemble at some state


def limit_check(layout: Layout, problem: Problem, tol: Tolerances, samples: int = 10_000,
                seed: int = 0, compile: bool | None = None) -> LimitCheck:
    """Sample layouts around ``layout`` within ``tol``, evaluate every hard constraint of
    ``problem`` at its grid points through the compiled forward path, and count the samples
    that keep every limit (with round-off slack of 1e-9)."""
    compile = wanted() if compile is None else compile
    grid = problem.grid
    indices = [c.selection.indices(grid) for c in problem.constraints]
    points = np.unique(np.concatenate(indices)) if indices else np.zeros(0, int)
    quantities = tuple(dict.fromkeys(c.quantity for c in problem.constraints))
    nominal = analyze(layout, grid)
    require_assembled(nominal)
    raw = _monte_carlo(layout, grid, tol, quantities, samples, seed, compile, None, None,
                       nominal.q[:, points], points)
    assembled = np.all(_assembled(raw, len(quantities)), axis=1)
    where = {int(j): i for i, j in enumerate(points)}
    per = []
    all_ok = assembled.copy()
    for c, idx in zip(problem.constraints, indices, strict=True):
        v = raw[:, [where[int(j)] for j in idx], quantities.index(c.quantity)]
        ok = assembled.copy()
        if c.lower is not None:
            ok &= np.all(v >= c.lower - 1e-9, axis=1)
        if c.upper is not None:
            ok &= np.all(v <= c.upper + 1e-9, axis=1)
        per.append(float(ok.mean()))
        all_ok &= ok
    return LimitCheck(samples, seed, float(all_ok.mean()), per, float(1.0 - assembled.mean()))


@dataclass
class Robustness:
    """A robust solve checked: the same problem solved without tolerances, and both
    solutions' Monte Carlo against the hard limits."""

    nominal: Solution              # the problem solved without its tolerances
    robust_check: LimitCheck | None    # the robust solution's Monte Carlo (None: not solved)
    nominal_check: LimitCheck | None   # the nominal solution's (None: it did not solve)


def robustness(problem: Problem, solution: Solution, samples: int = 10_000, seed: int = 0,
               compile: bool | None = None) -> Robustness:
    """Check a robust ``solution`` of ``problem``: solve the problem again without its
    tolerances, and count for both solutions the Monte Carlo samples within every hard limit
    (the same samples for both)."""
    tol = problem.tolerances
    compile = wanted() if compile is None else compile
    nominal = solve(problem.replace(tolerances=None), compile=compile)
    checks = [limit_check(s.layout, problem, tol, samples, seed, compile) if s.verified else None
              for s in (solution, nominal)]
    return Robustness(nominal, *checks)
