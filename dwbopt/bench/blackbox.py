"""A design problem as a black box for derivative-free optimisers, in the bench.

This is not an independent check of dwbopt: every call is dwbopt's own closed-form analysis
(the same CasADi model as the NLP) of the layout on the problem's grid.  What the bench
compares with it is the *search* — IPOPT with exact derivatives against derivative-free
methods on the same model, targets and constraints.
"""

from __future__ import annotations

import time

import numpy as np

from ..analysis.analyze import analyze
from ..nlp.transcription import target_values
from ..problem.problem import Problem


class BlackBoxObjective:
    """Objective and constraint violation over the free coordinates; the penalised value
    ``objective + penalty · violation²`` is what a derivative-free method minimises.
    Every call is logged as (seconds since creation, objective, violation).
    """

    def __init__(self, problem: Problem, penalty: float = 1e4):
        self.problem = problem
        self.penalty = penalty
        self.base = problem.start.params()
        self.index = [f.index for f in problem.free]
        self.targets = target_values(problem)
        # Only what the targets and limits ask for is computed (the rest costs time, not data).
        self.quantities = tuple(dict.fromkeys(
            [t.quantity for t in problem.targets] + [c.quantity for c in problem.constraints]))
        self.log: list[tuple[float, float, float]] = []
        self.points: list[np.ndarray] = []    # each call's free coordinates, in log order
        self.t0 = time.perf_counter()

    def _analysis(self, x: np.ndarray):
        """dwbopt's analysis of the layout at ``x`` on the problem's grid (None where it cannot
        assemble)."""
        p = self.base.copy()
        p[self.index] = np.asarray(x, float)
        pr = self.problem
        result = analyze(pr.start.with_params(p), pr.grid, self.quantities)
        return None if result.failures else result

    def _violation(self, result) -> float:
        """The largest miss of a hard limit (0 when every one is met)."""
        violation = 0.0
        for c in self.problem.constraints:
            v = result[c.quantity][c.selection.indices(self.problem.grid)]
            if c.lower is not None:
                violation = max(violation, float(np.max(c.lower - v, initial=0.0)))
            if c.upper is not None:
                violation = max(violation, float(np.max(v - c.upper, initial=0.0)))
        return violation

    def evaluate(self, x: np.ndarray) -> tuple[float, float]:
        result = self._analysis(x)
        if result is None:
            return float("inf"), float("inf")
        pr = self.problem
        objective = 0.0
        for t, values in zip(pr.targets, self.targets, strict=True):
            idx = t.selection.indices(pr.grid)
            deviation = result[t.quantity][idx] - values
            objective += t.factor(len(idx), pr.normalise) * float(np.sum(deviation**2))
        return objective, self._violation(result)

    def goals(self, x: np.ndarray, groups: tuple[str, str]) -> tuple[tuple[float, float], float]:
        """(each group's share of the objective, the constraint violation) at ``x``: what a
        multi-objective search sees (infinite where the layout cannot assemble)."""
        from ..studies.pareto import goal

        result = self._analysis(x)
        if result is None:
            return (float("inf"), float("inf")), float("inf")
        shares = tuple(goal(self.problem, result.values, self.targets, g) for g in groups)
        return shares, self._violation(result)

    def __call__(self, x: np.ndarray) -> float:
        objective, violation = self.evaluate(np.asarray(x, float))
        self.log.append((time.perf_counter() - self.t0, objective, violation))
        self.points.append(np.array(x, float))
        if not np.isfinite(objective):
            return 1e12
        return objective + self.penalty * violation**2

    def time_to_reach(self, target: float, tol_violation: float = 1e-4) -> float | None:
        """Seconds until a call first had objective ≤ target with violation ≤ tol."""
        for t, objective, violation in self.log:
            if objective <= target and violation <= tol_violation:
                return t
        return None

    def best(self, tol_violation: float = 1e-4) -> tuple[float, float]:
        """(objective, violation) of the best call: feasible if any was, else least violating."""
        feasible = [(o, v) for _, o, v in self.log if v <= tol_violation]
        if feasible:
            return min(feasible)
        if not self.log:
            return float("inf"), float("inf")
        return min(((o, v) for _, o, v in self.log), key=lambda ov: (ov[1], ov[0]))
