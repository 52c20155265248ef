"""A car problem solved as ``dwbopt solve`` solves it: the car's NLP, IPOPT, each axle's answer
re-checked as an axle solve's is (:func:`dwbopt.nlp.solution.solution_from`, completed as
:func:`dwbopt.studies.outcome.complete`), and the car quantities of the solved car recomputed
by the analysis path (:func:`dwbopt.analysis.car.car_values`) against the NLP's own."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import compiled, interrupts
from ..analysis.car import car_values
from ..characteristics.catalogue import CAR_QUANTITY_NAMES, car_unavailable
from ..errors import GeometryError
from ..model.car import CAR_AXLES, Car
from ..model.layout import Layout
from ..nlp.car import CarTranscription, transcribe_car
from ..nlp.ipopt import DEFAULT_OPTIONS, STATUS_TEXT, SUCCESS, make_solver
from ..nlp.limits import limit, objective_scale
from ..nlp.solution import RECHECK_TOL, Solution, active_set, solution_from
from ..problem.car_problem import CarProblem
from .engine import built_once, run_tasks
from .explore import (
    Optimum,
    Outcome,
    cluster,
    failure_counts,
    sobol_box,
    start_from,
    verified_first,
)
from .outcome import SolveOutcome, complete
from .pareto import dominates, epsilon_values, goal


@dataclass
class CarOutcome:
    """A car solve's whole result."""

    problem: CarProblem
    transcription: CarTranscription
    status: str
    message: str
    success: bool
    iterations: int
    solver_seconds: float
    wall_seconds: float
    objective: float
    rates: dict[str, float]
    car: Car                                  # the solved car (its layouts and rates)
    axles: dict[str, SolveOutcome]            # front, rear: each axle's solve, completed
    start_values: dict[str, float]            # the car quantities of the start (analysis)
    nlp_values: dict[str, float]              # of the solution, from the NLP's own states
    values: dict[str, float] = field(default_factory=dict)   # of the solved car (analysis)
    recheck_difference: float = float("nan")
    recheck_failure: str = ""
    x: np.ndarray = field(default_factory=lambda: np.zeros(0))       # IPOPT's answer
    lam_g: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def verified(self) -> bool:
        """Solved, both axles confirmed by their re-analysis, and the car quantities of the
        solved car those the NLP found."""
        return (self.success and all(o.solution.verified for o in self.axles.values())
                and not self.recheck_failure and self.recheck_difference <= RECHECK_TOL)

    def constraint_state(self, i: int) -> tuple[float, bool]:
        """(the solved car's value of car constraint ``i``, whether it holds)."""
        c = self.problem.constraints[i]
        v = self.values.get(c.quantity, self.nlp_values[c.quantity])
        tol = 1e-6 * max(1.0, abs(v))
        ok = ((c.lower is None or v >= c.lower - tol) and (c.upper is None or v <= c.upper + tol))
        return v, ok


def with_car_rates(layout: Layout, spring: float | None, bar: float | None) -> Layout:
    """``layout`` with its spring and bar rates replaced where given."""
    changes = {k: v for k, v in (("spring_rate", spring), ("bar_rate", bar)) if v is not None}
    return layout.replace(actuation=dataclasses.replace(layout.actuation, **changes))


def _recheck(nlp: dict[str, float], analysed: dict[str, float], asked: set[str]) -> float:
    """The largest relative difference of the asked car quantities (all, without any)."""
    names = asked or set(nlp)
    out = 0.0
    for n in names:
        a, b = nlp[n], analysed[n]
        if np.isfinite(a) != np.isfinite(b):
            return float("inf")        # one a number and the other not: no agreement
        if np.isfinite(a):
            out = max(out, abs(a - b) / max(1.0, abs(b)))
    return out


def free_vector(problem: CarProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(start, lower, upper) of the car's free values: the front's free coordinates, the
    rear's, then the car's free rates."""
    parts = [(problem.axle(a).start_values(), [f.lower for f in problem.axle(a).free],
              [f.upper for f in problem.axle(a).free]) for a in CAR_AXLES]
    parts.append(([problem.rate_start(r) for r in problem.rates],
                  [r.lower for r in problem.rates], [r.upper for r in problem.rates]))
    return tuple(np.concatenate([np.asarray(p[i], float) for p in parts]) for i in range(3))


def free_values(tr: CarTranscription, x: np.ndarray) -> np.ndarray:
    """The car's free values (:func:`free_vector`'s order) in an NLP vector ``x``."""
    parts = [x[tr.columns(a)][:len(tr.problem.axle(a).free)] for a in CAR_AXLES]
    return np.concatenate(parts + [x[tr.rates]])


def car_start(tr: CarTranscription, values: np.ndarray) -> tuple[np.ndarray, ...] | str:
    """(x0, lbx, ubx) for a solve from the car's free ``values``: each axle's closed-form
    states of its layout there, boxed, and the rates; or why an axle cannot assemble."""
    problem = tr.problem
    x0, lbx, ubx = tr.x0.copy(), tr.lbx.copy(), tr.ubx.copy()
    offset = 0
    for axle in CAR_AXLES:
        sub = problem.axle(axle)
        n = len(sub.free)
        start = start_from(sub, values[offset:offset + n])
        if isinstance(start, str):
            return f"{axle} axle: {start}"
        cols = tr.columns(axle)
        x0[cols], lbx[cols], ubx[cols] = start
        offset += n
    x0[tr.rates] = np.clip(values[offset:], lbx[tr.rates], ubx[tr.rates])
    return x0, lbx, ubx


def solve_car_problem(problem: CarProblem, compile: bool = False,
                      construction: str = "structured",
                      started: Callable[[str], None] | None = None,
                      progress: Callable[[int, float, float], None] | None = None,
                      figures: bool = True) -> CarOutcome:
    """``problem`` solved and re-checked (see the module's text)."""
    wall0 = time.perf_counter()
    tr = transcribe_car(problem, construction, compile)
    if started is not None:
        free = sum(len(problem.axle(a).free) for a in CAR_AXLES) + len(problem.rates)
        started(f"{free} free coordinates and rates, {tr.n_variables} variables, "
                f"{tr.n_constraints} constraints, {tr.compilation}")
    solver = make_solver(tr, expand=construction == "expanded", progress=progress)
    return solve_car(tr, solver, figures=figures, wall0=wall0)


def solve_car(tr: CarTranscription, solver: ca.Function, start: tuple | None = None,
              ubg: np.ndarray | None = None, figures: bool = True,
              wall0: float | None = None) -> CarOutcome:
    """One solve of the built car NLP ``tr`` with ``solver``, from ``start`` ((x0, lbx, ubx),
    default the problem's own) with the rows' upper bounds ``ubg`` (default ``tr``'s), and its
    re-check."""
    wall0 = time.perf_counter() if wall0 is None else wall0
    problem = tr.problem
    x0, lbx, ubx = start if start is not None else (tr.x0, tr.lbx, tr.ubx)
    t0 = time.perf_counter()
    with interrupts.deferred():
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=tr.lbg, ubg=tr.ubg if ubg is None else ubg,
                     **({"p": tr.p0} if tr.p0 is not None else {}))
    solver_seconds = time.perf_counter() - t0
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    if status == "User_Requested_Stop":
        raise KeyboardInterrupt
    answer = {k: np.asarray(sol[k]).ravel() for k in ("x", "g", "lam_x", "lam_g")}
    iterations = int(stats.get("iter_count", -1))
    x = answer["x"]
    rates = {r.name: float(x[tr.rates][k]) for k, r in enumerate(problem.rates)}
    axles: dict[str, SolveOutcome] = {}
    layouts = {}
    for axle in CAR_AXLES:
        part = tr.axle(axle)
        cols, rows = tr.columns(axle), tr.rows(axle)
        # The axle's own rows (its ε row its own share), the car's multipliers of them.
        own = {"x": x[cols], "lam_x": answer["lam_x"][cols], "g": tr.axle_g(axle, x),
               "lam_g": answer["lam_g"][rows]}
        solution: Solution = solution_from(part, own, part.objective(own["x"]), status,
                                           iterations, solver_seconds, wall0, None, False)
        solved = with_car_rates(solution.layout, rates.get(f"{axle}.spring_rate"),
                            rates.get(f"{axle}.bar_rate"))
        solution.layout = solved
        layouts[axle] = solved
        axles[axle] = complete(solution, figures=figures)
    car = problem.car.replace(front=layouts["front"], rear=layouts["rear"])
    nlp_raw = np.asarray(tr.values(x, tr.p0 if tr.p0 is not None else ca.DM(0, 1))).ravel()
    outcome = CarOutcome(problem, tr, status, STATUS_TEXT.get(status, status), status in SUCCESS,
                         iterations, solver_seconds, 0.0, float(sol["f"]), rates, car, axles,
                         tr.start_values,
                         {n: v for n, v in zip(CAR_QUANTITY_NAMES, nlp_raw.tolist(), strict=True)
                          if car_unavailable(n, problem.car) is None})
    outcome.x, outcome.lam_g = x, answer["lam_g"]
    try:
        outcome.values = car_values(car)
        asked = {i.quantity for i in (*problem.targets, *problem.constraints)}
        outcome.recheck_difference = _recheck(outcome.nlp_values, outcome.values, asked)
    except GeometryError as exc:
        outcome.recheck_failure = str(exc)
    outcome.wall_seconds = time.perf_counter() - wall0
    return outcome


# -- multistart over the whole car (dwbopt explore CAR_PROBLEM) ------------------------------

def _built(problem: CarProblem):
    """The car's structured NLP and its solver, built once per process."""
    def build():
        tr = transcribe_car(problem, "structured", compiled.wanted())
        # No iteration callback on a worker: the scheduler stops it.
        return tr, make_solver(tr, monitor=False)

    return built_once(("car-explore", problem), build)


def car_active_set(tr: CarTranscription, answer: dict[str, np.ndarray], objective: float
                   ) -> frozenset[str]:
    """The limits active at an answer: each axle's (:func:`active_set`, prefixed by the axle),
    the car's rates at their bounds and the car's limits, by the limits' one rule."""
    out: set[str] = set()
    for axle in CAR_AXLES:
        part, cols, rows = tr.axle(axle), tr.columns(axle), tr.rows(axle)
        out |= {f"{axle} {a}" for a in active_set(part, answer["x"][cols], tr.axle_g(axle, answer["x"]),
                                                  answer["lam_x"][cols], answer["lam_g"][rows],
                                                  objective, part.start_objective)}
    scale_f = objective_scale(objective, tr.front.start_objective + tr.rear.start_objective)
    for k, rate in enumerate(tr.problem.rates):
        j = tr.rates.start + k
        lim = limit(rate.name, "bound", answer["x"][j], rate.lower, rate.upper,
                    answer["lam_x"][j], scale_f, rate.unit)
        if lim.state != "met":
            out.add(f"{lim.label} {lim.side}")
    for k, c in enumerate(tr.problem.constraints):
        i = tr.car_rows.start + k
        lim = limit(c.quantity, "constraint", answer["g"][i], c.lower, c.upper,
                    answer["lam_g"][i], scale_f, "")
        if lim.state != "met":
            out.add(f"{lim.label} {lim.side}")
    return frozenset(out)


def car_start_task(problem: CarProblem, task: tuple[int, np.ndarray]) -> Outcome:
    """One start of a car multistart on a worker: the bare IPOPT call with the worker's built
    solver, from the closed-form states of both axles' layouts at the start."""
    index, values = task
    tr, solver = _built(problem)
    t0 = time.perf_counter()
    start = car_start(tr, values)
    if isinstance(start, str):
        return Outcome(index, values, "Cannot_Assemble", False, 0, float("nan"),
                       np.full(len(values), np.nan), start, time.perf_counter() - t0)
    x0, lbx, ubx = start
    with interrupts.deferred():
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=tr.lbg, ubg=tr.ubg, p=tr.p0)
    status = solver.stats().get("return_status", "unknown")
    answer = {k: np.asarray(sol[k]).ravel() for k in ("x", "g", "lam_x", "lam_g")}
    f = float(sol["f"])
    return Outcome(index, values, status, status in SUCCESS,
                   int(solver.stats().get("iter_count", -1)), f, free_values(tr, answer["x"]),
                   STATUS_TEXT.get(status, status), time.perf_counter() - t0,
                   car_active_set(tr, answer, f))


@dataclass
class CarExploration:
    problem: CarProblem
    seed: int
    starts: np.ndarray
    outcomes: list[Outcome]
    optima: list[Optimum]         # the verified ones, best first; then any that did not verify
    seconds: float
    startup_seconds: float
    workers: str
    which: dict[int, int] = field(default_factory=dict)
    best: CarOutcome | None = None    # the best optimum solved again, completed and re-checked

    def failures(self) -> dict[str, int]:
        """Starts whose solve did not converge, counted by status."""
        return failure_counts(self.outcomes)


def free_names(problem: CarProblem) -> list[str]:
    """The car's free values' names (:func:`free_vector`'s order)."""
    return ([f"{a}.{f.name}" for a in CAR_AXLES for f in problem.axle(a).free]
            + [r.name for r in problem.rates])


def explore_car(problem: CarProblem, n_starts: int = 16, seed: int = 0,
                workers: int | None = None, scheduler: str | None = None,
                progress: bool | None = None, figures: bool = True) -> CarExploration:
    """Solve ``problem`` from its own start and ``n_starts`` scrambled-Sobol starts in the box
    of every free coordinate and rate, on Dask; the converged starts clustered into distinct
    optima (:func:`dwbopt.studies.explore.cluster`), each solved again here and re-checked."""
    from .engine import default_workers

    starts = sobol_box(*free_vector(problem), n_starts, seed)
    run = run_tasks(car_start_task, list(enumerate(starts)), shared=problem, workers=workers,
                    scheduler=scheduler, label="starts", progress=progress)
    tol = float(problem.front.solver.get("tol", DEFAULT_OPTIONS["tol"]))
    optima, which = cluster(run.results, tol)
    tr, solver = _built(problem)
    best = None
    for opt in optima:
        start = car_start(tr, starts[opt.representative])
        outcome = None if isinstance(start, str) else solve_car(tr, solver, start, figures=figures)
        opt.verified = outcome is not None and outcome.verified
        opt.check = start if outcome is None else outcome.message
        if opt.verified and best is None:
            best = outcome
    optima, which = verified_first(optima, which)
    where = scheduler or f"{workers or default_workers()} local workers"
    return CarExploration(problem, seed, starts, run.results, optima, run.run_seconds,
                          run.startup_seconds, where, which, best)


# -- the Pareto front of a car problem (dwbopt pareto CAR_PROBLEM) ----------------------------

def car_goal(outcome: CarOutcome, group: str, start: bool = False) -> float:
    """The part of the objective from the targets of ``group`` (either axle's and the car's),
    from the re-analysis of the outcome's layouts (``start``: of the problem's start)."""
    total = 0.0
    for axle in CAR_AXLES:
        done = outcome.axles[axle]
        s = done.solution
        values = done.start.values if start else s.values
        total += goal(s.problem, values, s.transcription.target_values, group)
    car = outcome.start_values if start else (outcome.values or outcome.nlp_values)
    return total + sum(t.weight * (car[t.quantity] - t.target) ** 2
                       for t in outcome.problem.targets if t.group == group)


@dataclass
class CarFrontPoint:
    index: int
    epsilon: float
    status: str
    verified: bool
    iterations: int
    goal_a: float
    goal_b: float
    free: np.ndarray            # the car's free values (free_vector's order)
    message: str = ""
    dominated: bool = False
    price: float = float("nan")     # −d goal_a / d ε

    @property
    def kept(self) -> bool:
        return self.verified and not self.dominated


@dataclass
class CarFront:
    problem: CarProblem
    between: tuple[str, str]
    points: list[CarFrontPoint]
    start: tuple[float, float]      # the start's goals (A, B)
    seconds: float

    @property
    def kept(self) -> list[CarFrontPoint]:
        return sorted((p for p in self.points if p.kept), key=lambda p: p.goal_b)


def trace_car(problem: CarProblem, points: int | None = None) -> CarFront:
    """The front of ``problem.pareto`` by the ε-constraint method: minimise the targets of
    group A (of either axle and the car) with those of group B ≤ ε, ε from B's own minimum to
    B at A's minimum (:func:`dwbopt.studies.pareto.epsilon_values`).  One NLP with its ε row,
    built once; the points in one chain from A's end, each warm-started from the one before
    (a car's point takes a tenth of a second: no cluster is started for it), each re-checked
    as a car solve."""
    if problem.pareto is None:
        raise ValueError(f"{problem.source or problem.name}: the problem has no 'pareto:' block")
    between = problem.pareto.between
    n = points or problem.pareto.points
    t0 = time.perf_counter()
    built = {}
    for pair in (between, between[::-1]):
        tr = transcribe_car(problem, "structured", compiled.wanted(), pair)
        built[pair] = (tr, make_solver(tr))
    ends = {}
    for name, pair in (("A", between), ("B", between[::-1])):
        outcome = solve_car(*built[pair], figures=False)
        if not outcome.verified:
            raise GeometryError(f"{problem.source or problem.name}: the front's end at the "
                                f"minimum of group {pair[0]} cannot be solved: {outcome.message}")
        ends[name] = outcome
    b_lo, b_hi = car_goal(ends["B"], between[1]), car_goal(ends["A"], between[1])
    # B met exactly at its own end (a round-off zero): even steps, no decades of round-off.
    epsilons = (np.linspace(b_lo, b_hi, n) if b_lo <= 1e-9 * b_hi
                else epsilon_values(b_lo, b_hi, n))
    tr, solver = built[between]
    warm = ends["A"].x
    found = []
    for index in range(n - 1, -1, -1):       # from A's end towards B's
        start = car_start(tr, free_values(tr, warm))
        if isinstance(start, str):
            found.append(CarFrontPoint(index, float(epsilons[index]), "Cannot_Assemble", False,
                                       0, np.nan, np.nan, free_values(tr, warm), start))
            continue
        x0, lbx, ubx = start
        ubg = tr.ubg.copy()
        ubg[tr.epsilon_row] = epsilons[index]
        outcome = solve_car(tr, solver, (np.clip(warm, lbx, ubx), lbx, ubx), ubg, figures=False)
        found.append(CarFrontPoint(
            index, float(epsilons[index]), outcome.status, outcome.verified, outcome.iterations,
            car_goal(outcome, between[0]), car_goal(outcome, between[1]),
            free_values(tr, outcome.x), outcome.message,
            price=float(outcome.lam_g[tr.epsilon_row])))
        if outcome.success:
            warm = outcome.x
    found.sort(key=lambda p: p.index)
    good = [p for p in found if p.verified]
    for p in good:
        p.dominated = any(dominates((q.goal_a, q.goal_b), (p.goal_a, p.goal_b))
                          for q in good if q is not p)
    start_goals = (car_goal(ends["A"], between[0], start=True),
                   car_goal(ends["A"], between[1], start=True))
    return CarFront(problem, between, found, start_goals, time.perf_counter() - t0)
