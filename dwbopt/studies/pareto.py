"""Pareto fronts between two target groups by the ε-constraint method (``dwbopt pareto``).

Minimise the targets of group A subject to those of group B ≤ ε, for ε from B's own minimum to
B at A's minimum (:func:`epsilon_values`).  One NLP is built, with structured derivatives
(:func:`dwbopt.nlp.structured.transcribe` with its ``epsilon`` row, its point functions from
the compile cache where a compiler is installed); ε is that row's upper bound, so every point
reuses the built solver.  The points run in chains of :data:`CHAIN` neighbours on Dask (in this
process for a front of at most :data:`IN_PROCESS_POINTS` points when no cluster is asked for),
each point warm-started from its neighbour and each chain from the nearer of the two end
solutions, so the front does not depend on how many workers trace it, or on whether any do.  Every point is
re-verified by the closed-form re-analysis; dominated and failed points are dropped and
reported.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from .. import compiled
from ..analysis.axle import analyze_with_axle
from ..characteristics.catalogue import quantity_info
from ..errors import GeometryError
from ..model.layout import Layout
from ..nlp.derived import with_problem_quantities
from ..nlp.ipopt import make_solver
from ..nlp.solution import Solution, solve, solve_transcription
from ..nlp.structured import transcribe
from ..problem.problem import LayoutReference, Problem
from .engine import built_once, default_workers, run_tasks
from .explore import start_from

#: Points per task: neighbours warm-start each other within a chain.
CHAIN = 4
#: Up to this many points (and no ``workers`` or ``scheduler`` asked for), the chains run in
#: this process: a local cluster's start and its workers' builds cost more than the points.
IN_PROCESS_POINTS = 16
#: A point is dominated when another is at least this much better in one goal and no worse in
#: the other (relative to max(1, |goal|)).
DOMINANCE_RTOL = 1e-9


def goal(problem: Problem, values: dict[str, np.ndarray], target_values: list[np.ndarray],
         group: str) -> float:
    """The part of the objective from the targets of ``group``, at the grid values ``values``."""
    total = 0.0
    for t, wanted in zip(problem.targets, target_values, strict=True):
        if t.group != group:
            continue
        idx = t.selection.indices(problem.grid)
        dev = np.asarray(values[t.quantity])[idx] - np.asarray(wanted)
        total += t.factor(len(idx), problem.normalise) * float(np.sum(dev**2))
    return total


def goal_unit(problem: Problem, group: str) -> str | None:
    """The one unit of the targets of ``group``, or None when they mix units."""
    units = {quantity_info(t.quantity).unit for t in problem.targets if t.group == group}
    return units.pop() if len(units) == 1 else None


def goal_rms(problem: Problem, values: dict[str, np.ndarray], target_values: list[np.ndarray],
             group: str) -> float:
    """The RMS deviation from their targets over every selected point of the targets of
    ``group``, in their unit (NaN when they mix units): a goal as an engineer reads it."""
    if goal_unit(problem, group) is None:
        return float("nan")
    devs = [np.asarray(values[t.quantity])[t.selection.indices(problem.grid)] - np.asarray(wanted)
            for t, wanted in zip(problem.targets, target_values, strict=True) if t.group == group]
    return float(np.sqrt(np.mean(np.concatenate(devs) ** 2)))


def _built(problem: Problem, between: tuple[str, str]):
    """The ε-constraint transcription and its solver, built once per process."""
    def build():
        tr = transcribe(problem, compile=compiled.wanted(), between=between)
        return tr, make_solver(tr)

    return built_once(("pareto", problem, between), build)


def solve_point(problem: Problem, between: tuple[str, str], epsilon: float,
                warm: np.ndarray | None) -> tuple[Solution | None, str]:
    """Minimise group A with group B ≤ ``epsilon``: the state boxes around the closed-form
    states of the layout of ``warm`` (a neighbour's NLP variables; None: the problem's start),
    and ``warm`` itself as the first guess."""
    tr, solver = _built(problem, between)
    free = warm[:len(problem.free)] if warm is not None else problem.start_values()
    start = start_from(problem, free)
    if isinstance(start, str):
        return None, start
    x0, lbx, ubx = start
    if warm is not None:
        x0 = np.clip(warm, lbx, ubx)
    ubg = tr.ubg.copy()
    ubg[tr.blocks["epsilon"]] = epsilon
    return solve_transcription(dataclasses.replace(tr, x0=x0, lbx=lbx, ubx=ubx, ubg=ubg), solver,
                               elastic=False), ""


@dataclass
class FrontPoint:
    index: int
    epsilon: float
    status: str
    verified: bool
    iterations: int
    goal_a: float            # from the closed-form re-analysis of the point's layout
    goal_b: float
    free: np.ndarray
    message: str = ""
    dominated: bool = False
    price: float = float("nan")     # −d goal_a / d ε: what one more unit of goal B buys in A
    binding: tuple[str, ...] = ()   # the point's active limits, ranked by price
    rms_a: float = float("nan")     # each goal as its targets' RMS deviation (goal_rms)
    rms_b: float = float("nan")

    @property
    def kept(self) -> bool:
        return self.verified and not self.dominated


def _point(problem: Problem, between: tuple[str, str], index: int, epsilon: float,
           solution: Solution | None, why: str) -> FrontPoint:
    nf = len(problem.free)
    if solution is None:
        return FrontPoint(index, epsilon, "Cannot_Assemble", False, 0, np.nan, np.nan,
                          np.full(nf, np.nan), why)
    values = solution.values
    tr = solution.transcription
    tv = tr.target_values
    # IPOPT's multiplier of the ε row: the front's slope there (the price of ε).
    price = float(solution.lam_g[tr.blocks["epsilon"]][0]) if solution.lam_g.size else float("nan")
    binding = tuple(f"{b.label}: {b.detail}" for b in solution.binding
                    if not b.label.startswith("targets of group"))[:3]
    return FrontPoint(index, epsilon, solution.status, solution.verified, solution.iterations,
                      goal(problem, values, tv, between[0]), goal(problem, values, tv, between[1]),
                      solution.x[:nf].copy(), solution.message, price=price, binding=binding,
                      rms_a=goal_rms(problem, values, tv, between[0]),
                      rms_b=goal_rms(problem, values, tv, between[1]))


def chain_task(shared: tuple, task: tuple) -> list[FrontPoint]:
    """A chain of neighbouring points on a worker: each warm-started from the one before."""
    problem, between, anchors = shared
    indices, epsilons, anchor = task
    warm = anchors[anchor]
    out = []
    for index, epsilon in zip(indices, epsilons, strict=True):
        solution, why = solve_point(problem, between, epsilon, warm)
        out.append(_point(problem, between, index, epsilon, solution, why))
        if solution is not None and solution.success:
            warm = solution.x
    return out


@dataclass
class Mark:
    """A layout drawn on the front: the start, a given layout, another problem's solution."""

    label: str
    goal_a: float
    goal_b: float
    dominated_by: int | None     # a front point that beats it in both goals, if any
    note: str = ""
    rms_a: float = float("nan")
    rms_b: float = float("nan")


@dataclass
class Front:
    problem: Problem
    between: tuple[str, str]
    points: list[FrontPoint]      # every ε, in order
    marks: list[Mark]
    seconds: float
    workers: str

    @property
    def kept(self) -> list[FrontPoint]:
        return sorted((p for p in self.points if p.kept), key=lambda p: p.goal_b)

    def layout(self, point: FrontPoint, name: str) -> Layout:
        values = {f.name: float(v) for f, v in zip(self.problem.free, point.free, strict=True)}
        return self.problem.start.with_coordinates(values).replace(name=name, source="")


def dominates(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """a dominates b: no worse in both goals, better in one (beyond rounding)."""
    tol = [DOMINANCE_RTOL * max(1.0, abs(v)) for v in b]
    no_worse = a[0] <= b[0] + tol[0] and a[1] <= b[1] + tol[1]
    better = a[0] < b[0] - tol[0] or a[1] < b[1] - tol[1]
    return no_worse and better


def _mark_layout(problem: Problem, layout: Layout, label: str, target_values, between,
                 front: list[FrontPoint]) -> Mark:
    analysis = with_problem_quantities(problem, layout, analyze_with_axle(
        layout, problem.grid, bool(problem.axle_points.size)))
    if analysis.failures:
        return Mark(label, np.nan, np.nan, None, f"cannot assemble at {analysis.failures[0].describe()}")
    a = goal(problem, analysis.values, target_values, between[0])
    b = goal(problem, analysis.values, target_values, between[1])
    beaten = next((p.index for p in front if dominates((p.goal_a, p.goal_b), (a, b))), None)
    return Mark(label, a, b, beaten, rms_a=goal_rms(problem, analysis.values, target_values, between[0]),
                rms_b=goal_rms(problem, analysis.values, target_values, between[1]))


def epsilon_values(low: float, high: float, n: int) -> np.ndarray:
    """ε from B's own minimum to B at A's minimum: evenly spaced, or geometrically when the
    range spans more than two decades (a front usually bends sharply near B's minimum, and
    even steps would leave that knee empty)."""
    if low > 0 and high / low > 100:
        return np.geomspace(low, high, n)
    return np.linspace(low, high, n)


def trace(problem: Problem, points: int | None = None, workers: int | None = None,
          scheduler: str | None = None, progress: bool | None = None) -> Front:
    """The front of ``problem.pareto`` over ``points`` values of ε (default the block's)."""
    pareto = problem.pareto
    if pareto is None:
        raise ValueError(f"{problem.origin}: the problem has no 'pareto:' block")
    between = pareto.between
    n = points or pareto.points
    t0 = time.perf_counter()
    a_min, why_a = solve_point(problem, between, np.inf, None)
    b_min, why_b = solve_point(problem, (between[1], between[0]), np.inf, None)
    ends = {}
    for name, solution, why in (("A", a_min, why_a), ("B", b_min, why_b)):
        if solution is None or not solution.verified:
            raise GeometryError(f"{problem.origin}: the front's end at the minimum of group "
                                f"{between[0] if name == 'A' else between[1]} cannot be solved: "
                                f"{why or solution.message}")
        ends[name] = solution
    tv = a_min.transcription.target_values
    b_lo = goal(problem, b_min.values, tv, between[1])
    b_hi = goal(problem, a_min.values, tv, between[1])
    epsilons = epsilon_values(b_lo, b_hi, n)
    tasks = []
    for start in range(0, n, CHAIN):
        idx = list(range(start, min(n, start + CHAIN)))
        near_b = np.mean(epsilons[idx]) < 0.5 * (b_lo + b_hi)
        order = idx if near_b else idx[::-1]       # walk away from the nearer end
        tasks.append((order, [float(epsilons[i]) for i in order], "B" if near_b else "A"))
    anchors = {name: solution.x for name, solution in ends.items()}
    shared = (problem, between, anchors)
    if workers is None and scheduler is None and n <= IN_PROCESS_POINTS:
        # A few points of a few tens of ms each: the chains here, on the solver the ends were
        # solved with, rather than a cluster whose start and workers' builds take longer.
        chains = [chain_task(shared, task) for task in tasks]
        where = "one process (no cluster for so few points)"
    else:
        run = run_tasks(chain_task, tasks, shared=shared, workers=workers,
                        scheduler=scheduler, label="front points", progress=progress)
        chains = run.results
        where = scheduler or f"{workers or default_workers()} local workers"
    found = sorted((p for chain in chains for p in chain), key=lambda p: p.index)
    good = [p for p in found if p.verified]
    for p in good:
        p.dominated = any(dominates((q.goal_a, q.goal_b), (p.goal_a, p.goal_b)) for q in good if q is not p)
    kept = [p for p in good if not p.dominated]
    marks = [_mark_layout(problem, problem.start, "start", tv, between, kept)]
    referenced = {t.target.label or t.target.layout.name: t.target for t in problem.targets
                  if isinstance(t.target, LayoutReference)}
    for label, ref in referenced.items():     # the layouts targets are taken from
        marks.append(_mark_layout(problem, ref.layout, f"target layout {label}", tv, between, kept))
    for item in pareto.show:
        if isinstance(item, LayoutReference):
            marks.append(_mark_layout(problem, item.layout, item.label, tv, between, kept))
        else:
            solved = solve(item.problem)
            if not solved.verified:
                marks.append(Mark(item.label, np.nan, np.nan, None, f"not solved: {solved.message}"))
                continue
            marks.append(_mark_layout(problem, solved.layout, item.label, tv, between, kept))
    return Front(problem, between, found, marks, time.perf_counter() - t0, where)
