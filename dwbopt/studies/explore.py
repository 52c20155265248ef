"""Multistart: the design space of one problem from many starts (``dwbopt explore``).

The starts are the problem's own start and N scrambled-Sobol points inside the packaging box
of the free coordinates, reproducible from the seed.  Each start gets the closed-form analysis
of its layout for the initial states (a start that cannot assemble is reported and skipped)
and one solve with the one solver its worker built (the bare IPOPT call: status, iterations,
objective and coordinates come back).  The converged starts are clustered into distinct optima
by objective and coordinates; each optimum is then solved again here from its best start, as
``dwbopt solve`` would, and re-verified by the closed-form re-analysis of its layout.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import interrupts
from ..compiled import wanted
from ..errors import GeometryError
from ..model.layout import Layout
from ..nlp.ipopt import DEFAULT_OPTIONS, STATUS_TEXT, SUCCESS, make_solver
from ..nlp.solution import Solution, active_set, solve_transcription
from ..nlp.structured import transcribe
from ..nlp.transcription import start_and_bounds
from ..problem.problem import Problem
from .engine import built_once, run_tasks
from .outcome import SolveOutcome, complete

#: Two converged starts reach the same optimum when the same limits are active at both
#: (:func:`dwbopt.nlp.solution.active_set`) and either their objectives agree within the
#: solver's reach (OPTIMUM_RTOL of the objective, or OPTIMUM_TOLS times IPOPT's ``tol``,
#: absolute) or no free coordinate differs by more than OPTIMUM_MM (a tenth of a typical
#: hardpoint tolerance: no engineer could build the two apart).  IPOPT stops anywhere within
#: its tolerance inside an active bound, so a closer test on the coordinates invents optima.
OPTIMUM_RTOL = 1e-6
OPTIMUM_TOLS = 100
OPTIMUM_MM = 0.05


def sobol_starts(problem: Problem, n: int, seed: int) -> np.ndarray:
    """(n + 1) × free: the problem's own start, then n scrambled-Sobol points in the box."""
    return sobol_box(problem.start_values(), np.array([f.lower for f in problem.free]),
                     np.array([f.upper for f in problem.free]), n, seed)


def sobol_box(own: np.ndarray, lower: np.ndarray, upper: np.ndarray, n: int, seed: int
              ) -> np.ndarray:
    """``own`` as the first row, then n scrambled-Sobol points in the box [lower, upper]."""
    from scipy.stats import qmc

    if n == 0:
        return np.asarray(own, float)[None, :]
    with warnings.catch_warnings():   # any n: the first n points of the sequence
        warnings.simplefilter("ignore", UserWarning)
        points = qmc.Sobol(len(own), scramble=True, seed=seed).random(n)
    return np.vstack([np.asarray(own, float)[None, :], qmc.scale(points, lower, upper)])


def starting_at(problem: Problem, values: np.ndarray) -> Problem:
    """The problem with its free coordinates starting at ``values`` (their own start values
    dropped; a value IPOPT left a hair outside its box is put back on the bound)."""
    free = tuple(dataclasses.replace(f, start=None) for f in problem.free)
    layout = problem.start.with_coordinates({f.name: float(np.clip(v, f.lower, f.upper))
                                             for f, v in zip(free, values, strict=True)})
    return dataclasses.replace(problem, start=layout, free=free)


def start_from(problem: Problem, values: np.ndarray) -> tuple[np.ndarray, ...] | str:
    """(x0, lbx, ubx) for a solve from the free coordinates ``values`` (the closed-form
    states of that layout, boxed), or why that layout cannot assemble."""
    try:
        return start_and_bounds(starting_at(problem, values))
    except GeometryError as exc:
        return str(exc).split(": ", 1)[-1]


@dataclass(frozen=True)
class Outcome:
    """One start's solve."""

    index: int
    start: np.ndarray           # the free coordinates' start values
    status: str                 # IPOPT's status, or "Cannot_Assemble"
    success: bool               # IPOPT converged
    iterations: int
    objective: float
    solution: np.ndarray        # the free coordinates at the end
    reason: str = ""
    seconds: float = 0.0        # on its worker: the start's analysis and solve (no build)
    active: frozenset[str] = frozenset()   # the limits active at its end (label and side)

    @property
    def assembled(self) -> bool:
        return self.status != "Cannot_Assemble"


def _built(problem: Problem):
    """The transcription and solver of ``problem``, built once per process."""
    def build():
        tr = transcribe(problem, compile=wanted())
        # No iteration callback on a worker: the scheduler stops it, and it costs 12 % a solve.
        return tr, make_solver(tr, monitor=False)

    return built_once(("explore", problem), build)


def solve_start(problem: Problem, values: np.ndarray, elastic: bool = False) -> tuple[Solution | None, str]:
    """The solve from one start with the process' built solver: (solution, why not)."""
    tr, solver = _built(problem)
    start = start_from(problem, values)
    if isinstance(start, str):
        return None, start
    x0, lbx, ubx = start
    return solve_transcription(dataclasses.replace(tr, x0=x0, lbx=lbx, ubx=ubx), solver,
                               elastic=elastic), ""


def start_task(problem: Problem, task: tuple[int, np.ndarray]) -> Outcome:
    """One start on a worker (``engine.run_tasks``): the bare IPOPT call with the worker's
    built solver, from the closed-form states of the start's layout."""
    index, values = task
    nf = len(problem.free)
    tr, solver = _built(problem)
    t0 = time.perf_counter()
    start = start_from(problem, values)
    if isinstance(start, str):
        return Outcome(index, values, "Cannot_Assemble", False, 0, float("nan"),
                       np.full(nf, np.nan), start, time.perf_counter() - t0)
    x0, lbx, ubx = start
    with interrupts.deferred():
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=tr.lbg, ubg=tr.ubg, p=tr.p0)
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    x = np.asarray(sol["x"]).ravel()
    f = float(sol["f"])
    active = active_set(tr, x, np.asarray(sol["g"]).ravel(), np.asarray(sol["lam_x"]).ravel(),
                        np.asarray(sol["lam_g"]).ravel(), f, tr.start_objective)
    return Outcome(index, values, status, status in SUCCESS, int(stats.get("iter_count", -1)),
                   f, x[:nf].copy(), STATUS_TEXT.get(status, status),
                   time.perf_counter() - t0, active)


@dataclass
class Optimum:
    """A distinct optimum: the best member's objective and coordinates, and its basin."""

    objective: float
    solution: np.ndarray
    members: list[int]          # start indices that reached it
    representative: int         # the start that reached it with the lowest objective
    verified: bool = False      # its solve again, confirmed by the closed-form re-analysis
    check: str = ""             # that solve's message


@dataclass
class Exploration:
    problem: Problem
    seed: int
    starts: np.ndarray
    outcomes: list[Outcome]
    optima: list[Optimum]       # the verified ones, best first; then any that did not verify
    seconds: float              # running the starts (each worker's build included)
    startup_seconds: float      # starting the cluster (or connecting to it)
    workers: str                # "2 local workers" or the scheduler's address
    which: dict[int, int] = field(default_factory=dict)   # start index → optimum index

    best_solution: Solution | None = None    # the best optimum's full solve
    best_outcome: SolveOutcome | None = None  # and what its report shows (outcome.complete)

    @property
    def best(self) -> Optimum | None:
        return self.optima[0] if self.optima and self.optima[0].verified else None

    def layout(self, optimum: Optimum, name: str) -> Layout:
        values = {f.name: float(v) for f, v in zip(self.problem.free, optimum.solution, strict=True)}
        return self.problem.start.with_coordinates(values).replace(name=name, source="")

    @property
    def per_start_seconds(self) -> float:
        """The median time of one start on its worker, its analysis and solve (no build)."""
        return float(np.median([o.seconds for o in self.outcomes]))

    def failures(self) -> dict[str, int]:
        """Starts whose solve did not converge, counted by status."""
        return failure_counts(self.outcomes)


def failure_counts(outcomes: list[Outcome]) -> dict[str, int]:
    """The outcomes whose solve did not converge, counted by status."""
    out: dict[str, int] = {}
    for o in outcomes:
        if not o.success:
            out[o.status] = out.get(o.status, 0) + 1
    return out


def cluster(outcomes: list[Outcome], tol: float = DEFAULT_OPTIONS["tol"]
            ) -> tuple[list[Optimum], dict[int, int]]:
    """The distinct optima among the converged outcomes, best first, and each start's optimum
    (the rule above :data:`OPTIMUM_RTOL`; ``tol``: IPOPT's)."""
    good = sorted((o for o in outcomes if o.success), key=lambda o: (o.objective, o.index))
    optima: list[Optimum] = []
    active: list[frozenset[str]] = []
    which: dict[int, int] = {}
    for o in good:
        for k, opt in enumerate(optima):
            reach = max(OPTIMUM_RTOL * abs(opt.objective), OPTIMUM_TOLS * tol)
            close = np.max(np.abs(o.solution - opt.solution), initial=0.0) <= OPTIMUM_MM
            if o.active == active[k] and (close or abs(o.objective - opt.objective) <= reach):
                opt.members.append(o.index)
                which[o.index] = k
                break
        else:
            which[o.index] = len(optima)
            optima.append(Optimum(o.objective, o.solution, [o.index], o.index))
            active.append(o.active)
    for opt in optima:
        opt.members.sort()
    return optima, which


def verified_first(optima: list[Optimum], which: dict[int, int]
                   ) -> tuple[list[Optimum], dict[int, int]]:
    """The optima renumbered: the verified ones first, each kind by objective; and each start's
    optimum by the new numbers."""
    order = sorted(range(len(optima)), key=lambda k: (not optima[k].verified, optima[k].objective))
    renumber = {old: new for new, old in enumerate(order)}
    return [optima[k] for k in order], {i: renumber[k] for i, k in which.items()}


def explore(problem: Problem, n_starts: int = 64, seed: int = 0, workers: int | None = None,
            scheduler: str | None = None, progress: bool | None = None) -> Exploration:
    """Solve ``problem`` from its own start and ``n_starts`` Sobol starts, on Dask."""
    from .engine import default_workers

    starts = sobol_starts(problem, n_starts, seed)
    run = run_tasks(start_task, list(enumerate(starts)), shared=problem, workers=workers,
                    scheduler=scheduler, label="starts", progress=progress)
    optima, which = cluster(run.results, float(problem.solver.get("tol", DEFAULT_OPTIONS["tol"])))
    best_solution = None
    for opt in optima:      # each distinct optimum solved again here, and re-verified
        solution, why = solve_start(problem, starts[opt.representative], elastic=False)
        opt.verified = solution is not None and solution.verified
        opt.check = why if solution is None else solution.message
        if opt.verified and best_solution is None:
            best_solution = solution
    optima, which = verified_first(optima, which)
    where = scheduler or f"{workers or default_workers()} local workers"
    return Exploration(problem, seed, starts, run.results, optima, run.run_seconds,
                       run.startup_seconds, where, which, best_solution,
                       complete(best_solution) if best_solution is not None else None)
