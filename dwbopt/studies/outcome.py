"""A design problem solved as ``dwbopt solve`` solves it, as one call that both the command
line and the web app make: the transcription, IPOPT, and for a robust problem the check of
:func:`dwbopt.studies.tolerance.robustness` (the problem solved again without tolerances, both
solutions' Monte Carlo).  The report writer only renders what it returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..nlp.expanded import transcribe_expanded
from ..nlp.solution import Solution, solve_transcription
from ..nlp.structured import transcribe
from ..problem.problem import Problem
from .tolerance import Robustness, robustness


@dataclass
class SolveOutcome:
    """A solve's result: the solution, and for a robust problem its check (else None)."""

    solution: Solution
    robustness: Robustness | None = None


def solve_problem(problem: Problem, compile: bool, construction: str = "structured",
                  started: Callable[[str], None] | None = None,
                  progress: Callable[[int, float, float], None] | None = None,
                  robust_started: Callable[[], None] | None = None) -> SolveOutcome:
    """``problem`` solved (``construction``: ``structured``, compiled when ``compile``, or the
    ``expanded`` baseline).  ``started`` is told the NLP's size before IPOPT starts,
    ``progress`` each iteration, ``robust_started`` when a robust problem's check begins."""
    tr = (transcribe_expanded(problem) if construction == "expanded"
          else transcribe(problem, compile=compile))
    if started is not None:
        started(f"{len(problem.free)} free coordinates, {problem.n_points} grid points, "
                f"{tr.n_variables} variables, {tr.n_constraints} constraints, {tr.compilation}")
    solution = solve_transcription(tr, progress=progress)
    checked = None
    if problem.tolerances is not None:
        if robust_started is not None:
            robust_started()
        checked = robustness(problem, solution, compile=compile)
    return SolveOutcome(solution, checked)
