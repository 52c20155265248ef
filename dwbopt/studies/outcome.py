"""A design problem solved as ``dwbopt solve`` solves it, as one call that the command line,
the web app, the study and explore all make; its result is complete, so a report only renders
it, and :meth:`SolveOutcome.summary` is its plain-data (JSON) form.

* :func:`solve_problem`: the transcription, IPOPT, and for a robust problem the check of
  :func:`dwbopt.studies.tolerance.robustness` (the problem solved again without tolerances,
  both solutions' Monte Carlo), then :func:`complete`;
* :func:`complete`: what the report shows beside the solution itself: the start layout's
  analysis on the grid (its loads too), and for the figures the steering sweeps of start and
  solution, their axles' sweeps where an axle quantity is a target or limit, and their roll
  sweeps where one is asked at roll points.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..analysis.analyze import Analysis, steering_racks, steering_sweep
from ..analysis.axle import analyze_at, analyze_with_axle, steer_axle
from ..analysis.clearance import DenseResult, Scene, dense_check, refined_grid, worst_scene
from ..characteristics.catalogue import AXLE_QUANTITY_NAMES, ROLL_AXLE_QUANTITIES
from ..model.axle import axle_of
from ..nlp.derived import with_problem_quantities
from ..nlp.expanded import transcribe_expanded
from ..nlp.solution import Solution, solve_transcription
from ..nlp.structured import transcribe
from ..problem.grid import Grid
from ..problem.problem import Problem
from .tolerance import Robustness, robustness

Values = dict[str, np.ndarray]


@dataclass
class Sweeps:
    """The figures' data beyond the grid, each a list of (label, values) for the start and,
    where the solution assembles, the solution: the rack swept at zero stroke; both wheels
    steered (axle quantities, over ``axle_racks``); body roll (over ``rolls``)."""

    steering: list[tuple[str, Values]]
    axle_racks: np.ndarray | None = None
    axles: list[tuple[str, Values]] = field(default_factory=list)
    axle_quantities: tuple[str, ...] = ()
    rolls: np.ndarray | None = None
    rolled: list[tuple[str, Values]] = field(default_factory=list)
    roll_quantities: tuple[str, ...] = ()


@dataclass
class SolveOutcome:
    """A solve's whole result: the solution, the start's analysis on the grid, the figures'
    sweeps (None when no figures are wanted) and a robust problem's check (else None)."""

    solution: Solution
    start: Analysis
    sweeps: Sweeps | None = None
    robustness: Robustness | None = None
    #: Each packaging limit re-checked between the grid points (:func:`dense_check`).
    dense: list[DenseResult] = field(default_factory=list)
    #: The grid points a refinement added, one text per round ("stroke 25, rack -30").
    refined: list[str] = field(default_factory=list)
    #: (label, layout, its least clearance's scene) of the start and the solution, with envelopes.
    scenes: list[tuple[str, object, Scene]] = field(default_factory=list)

    @property
    def layouts(self) -> list[tuple[str, object]]:
        """(label, layout) of the start and, where it assembles, the solution."""
        s = self.solution
        return [("start", s.problem.start)] + ([] if s.reanalysis.failures
                                               else [("solution", s.layout)])

    def summary(self, quantities: tuple[str, ...] = ()) -> dict:
        """Plain data: the outcome, what binds with the prices, each hard limit's state, a
        robust check's shares within every limit, and ``quantities`` of start and solution on
        the grid (None where a state does not assemble or the quantity is undefined)."""
        s = self.solution

        def values(v: Values) -> dict:
            return {q: [None if not np.isfinite(x) else float(x) for x in v[q]]
                    for q in quantities if q in v}

        checks = self.robustness
        return {
            "status": s.status, "message": s.message, "verified": bool(s.verified),
            "objective": float(s.objective), "iterations": int(s.iterations),
            "solver_seconds": float(s.solver_seconds),
            "closure_residual_mm": float(s.closure_residual),
            "recheck_difference": float(s.recheck_difference),
            "free": s.free_values(),
            "binding": [{"label": b.label, "detail": b.detail} for b in s.binding],
            "limits": [{"label": lim.label, "state": lim.state, "side": lim.side,
                        "value": float(lim.value), "price": float(lim.price), "unit": lim.unit}
                       for lim in s.limits],
            "within_limits": None if checks is None else {
                label: None if c is None else float(c.within)
                for label, c in (("robust", checks.robust_check), ("nominal", checks.nominal_check))},
            "start_values": values(self.start.values),
            "solution_values": {} if s.reanalysis.failures else values(s.reanalysis.values),
            "between_grid_points": [{
                "quantity": d.quantity, "at_grid": d.grid_extreme, "between": d.dense_extreme,
                "where": d.where, "missed_between": d.missed_between} for d in self.dense],
            "refined": list(self.refined),
        }


def _asked(problem: Problem) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(the axle quantities asked at stroke × rack points, the quantities asked at roll points)."""
    items = (*problem.targets, *problem.constraints)
    axle = sorted({i.quantity for i in items if i.quantity in AXLE_QUANTITY_NAMES
                   and i.quantity not in ROLL_AXLE_QUANTITIES})
    rolled = sorted({i.quantity for i in items if i.selection.roll is not None})
    return tuple(axle), tuple(rolled)


def complete(solution: Solution, checked: Robustness | None = None,
             figures: bool = True, dense: list[DenseResult] | None = None) -> SolveOutcome:
    """``solution`` with what its report shows (see the module's text); the figures' sweeps
    only with ``figures``; ``dense``: its check between the grid points, when already made."""
    problem = solution.problem
    start = with_problem_quantities(problem, problem.start, analyze_with_axle(
        problem.start, problem.grid, bool(problem.axle_points.size)))
    outcome = SolveOutcome(solution, start, None, checked)
    if dense is not None:
        outcome.dense = dense
    elif not solution.reanalysis.failures:
        outcome.dense = dense_check(problem, solution.layout, solution.reanalysis.values)
    if problem.start.envelopes is not None:
        for label, layout, analysis in (("start", problem.start, start),
                                        ("solution", solution.layout, solution.reanalysis)):
            scene = None if analysis.failures and label == "solution" else worst_scene(layout, analysis)
            if scene is not None:
                outcome.scenes.append((label, layout, scene))
    if not figures:
        return outcome
    racks = problem.grid.racks.tolist()
    layouts = outcome.layouts
    sweeps = Sweeps([(label, steering_sweep(lay, racks, False).values) for label, lay in layouts])
    axle, rolled = _asked(problem)
    if axle:
        sweeps.axle_racks = steering_racks(
            racks, problem.start if problem.start.vehicle.rack_travel else None)
        sweeps.axles = [(label, steer_axle(axle_of(lay), sweeps.axle_racks).values)
                        for label, lay in layouts]
        sweeps.axle_quantities = axle
    if rolled:
        reach = 1.5 * float(np.max(np.abs(problem.grid.rolls)))
        sweeps.rolls = np.linspace(-reach, reach, 31)
        # The axle's roll quantities need the opposite wheel at the opposite roll.
        roll_grid = Grid([0.0], [0.0], rolls=sweeps.rolls)
        with_axle = any(q in ROLL_AXLE_QUANTITIES for q in rolled)
        for label, lay in layouts:
            a = analyze_at(lay, roll_grid, np.arange(1, roll_grid.size), with_axle)
            sweeps.rolled.append((label, a.values | {"roll": sweeps.rolls[a.assembled]}))
        sweeps.roll_quantities = rolled
    outcome.sweeps = sweeps
    return outcome


def solve_problem(problem: Problem, compile: bool, construction: str = "structured",
                  started: Callable[[str], None] | None = None,
                  progress: Callable[[int, float, float], None] | None = None,
                  robust_started: Callable[[], None] | None = None,
                  figures: bool = True) -> SolveOutcome:
    """``problem`` solved (``construction``: ``structured``, compiled when ``compile``, or the
    ``expanded`` baseline) and :func:`complete`.  ``started`` is told the NLP's size before
    IPOPT starts, ``progress`` each iteration, ``robust_started`` when a robust problem's check
    begins."""
    tr = _transcription(problem, construction, compile)
    if started is not None:
        started(f"{len(problem.free)} free coordinates, {problem.n_points} grid points, "
                f"{tr.n_variables} variables, {tr.n_constraints} constraints, {tr.compilation}")
    solution = solve_transcription(tr, progress=progress)
    solution, refined, dense = _refined(solution, problem, compile, construction, progress)
    checked = None
    if problem.tolerances is not None:
        if robust_started is not None:
            robust_started()
        checked = robustness(problem, solution, compile=compile)
    outcome = complete(solution, checked, figures, dense)
    outcome.refined = refined
    return outcome


def _transcription(problem: Problem, construction: str, compile: bool):
    """The NLP of ``problem`` in ``construction``: ``structured`` (compiled when ``compile``)
    or the ``expanded`` baseline."""
    return (transcribe_expanded(problem) if construction == "expanded"
            else transcribe(problem, compile=compile))


def _refined(solution: Solution, problem: Problem, compile: bool, construction: str,
             progress: Callable | None
             ) -> tuple[Solution, list[str], list[DenseResult] | None]:
    """With ``refine_grid`` rounds: while a packaging limit holds at the grid points and fails
    between them, the dense state where it fails worst joins the grid and the problem is
    solved again; the last solution, each round's added states and the last solution's check
    between the grid points (None when none was made)."""
    added: list[str] = []
    dense = None
    for _ in range(problem.refine_grid):
        if solution.reanalysis.failures:
            break
        dense = dense_check(solution.problem, solution.layout, solution.reanalysis.values)
        misses = [d for d in dense if d.missed_between]
        if not misses:
            break
        current = solution.problem
        added.append("; ".join(m.where for m in misses))
        solution = solve_transcription(_transcription(
            current.replace(grid=refined_grid(current, misses)), construction, compile),
            progress=progress)
        dense = None          # the new solution is not checked yet
    return solution, added, dense
