"""Hard constraints as rows of g, nominal or robust.

A nominal constraint lower ≤ c ≤ upper is one row per selected grid point.  With tolerances
(:attr:`dwbopt.problem.problem.Problem.tolerances`) each of its bounds becomes its own row at
the linear tolerance stack w (:func:`dwbopt.analysis.sensitivity.stack_function`, exact
derivatives through the loop closures): c − w ≥ lower and c + w ≤ upper, so the limit holds
for every part within its tolerance to first order (``worst_case``), or for three standard
deviations of the linear stack (``rss``).  A row's *key* says which: the quantity's name, or
the name with ``-`` (c − w) or ``+`` (c + w).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..analysis.sensitivity import stack_function
from ..model.clearance import packaging
from ..model.mechanisms import Mechanism
from ..problem.problem import Constraint, Problem
from ..problem.tolerances import Tolerances


@dataclass(frozen=True)
class ConstraintSide:
    """One row of a hard constraint at one grid point."""

    key: str                 # "toe_change", or "toe_change-" / "toe_change+" (robust)
    lower: float | None
    upper: float | None

    @property
    def quantity(self) -> str:
        return self.key.rstrip("+-")

    @property
    def sign(self) -> int:
        """+1: value + stack, −1: value − stack, 0: the nominal value."""
        return {"+": 1, "-": -1}.get(self.key[-1], 0)


def sides(problem: Problem, c: Constraint) -> list[ConstraintSide]:
    """The rows constraint ``c`` takes at each of its points: one nominal row, or with
    tolerances one robust row per bound (the lower first)."""
    if c.quantity == "clearance.min":     # one smooth row for each pair, not their minimum
        return [ConstraintSide(name, c.lower, c.upper) for name in packaging(problem.start).quantities
                if name.startswith("clearance.") and name != "clearance.min"]
    if problem.tolerances is None:
        return [ConstraintSide(c.quantity, c.lower, c.upper)]
    out = []
    if c.lower is not None:
        out.append(ConstraintSide(c.quantity + "-", c.lower, None))
    if c.upper is not None:
        out.append(ConstraintSide(c.quantity + "+", None, c.upper))
    return out


@lru_cache(maxsize=32)
def _stacks(mechanism: Mechanism, quantities: tuple[str, ...], tol: Tolerances,
            stack: str) -> ca.Function:
    return stack_function(mechanism, quantities, tuple(int(i) for i in tol.indices),
                          tuple(float(t) for t in tol.plus_minus), tuple(float(s) for s in tol.sigma),
                          stack)


def stacks_function(problem: Problem, quantities: tuple[str, ...],
                    mechanism: Mechanism) -> ca.Function:
    """(p, q, x_rs) → the tolerance stack of each of ``quantities`` under the problem's
    tolerances (see the module's text), ``q`` the states of ``mechanism`` (the NLP's, or the
    analysis')."""
    return _stacks(mechanism, tuple(quantities), problem.tolerances, problem.robust)


def robust_exprs(problem: Problem, mechanism: Mechanism, keys: tuple[str, ...], p, q, rack,
                 exprs: dict) -> dict:
    """``exprs`` with every robust key of ``keys`` added: the quantity's value ± its stack at
    the state (p, q, rack) of ``mechanism``; SX or MX alike."""
    robust = [ConstraintSide(k, None, None) for k in keys if k[-1] in "+-"]
    if not robust:
        return exprs
    names = tuple(dict.fromkeys(s.quantity for s in robust))
    w = stacks_function(problem, names, mechanism)(p, q, rack)
    out = dict(exprs)
    for s in robust:
        out[s.key] = exprs[s.quantity] + s.sign * w[names.index(s.quantity)]
    return out


def stack_values(problem: Problem, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
                 racks: np.ndarray, quantity: str) -> np.ndarray:
    """The tolerance stack of ``quantity`` at states ``q`` (``mechanism``'s states × n) and
    ``racks`` of the layout with parameter vector ``params``: for reports."""
    f = stacks_function(problem, (quantity,), mechanism).map(q.shape[1])
    return np.asarray(f(params, q, np.asarray(racks, float)[None, :])).ravel()


@dataclass(frozen=True)
class RowValue:
    """A hard-constraint row's value at a solution: the nominal value and its stack (0 for a
    nominal row); the row holds ``nominal + sign·stack`` within its side's bound."""

    constraint: int
    side: ConstraintSide
    point: int
    nominal: float
    stack: float

    @property
    def value(self) -> float:
        return self.nominal + self.side.sign * self.stack


def row_values(problem: Problem, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
               values: dict[str, np.ndarray]) -> list[RowValue]:
    """Every hard-constraint row in the order of g, for the layout with parameter vector
    ``params`` at states ``q`` (``mechanism``'s states × grid points) with characteristics
    ``values``."""
    grid, out = problem.grid, []
    for i, c in enumerate(problem.constraints):
        idx = c.selection.indices(grid)
        stack = (stack_values(problem, mechanism, params, q[:, idx], grid.point_racks[idx], c.quantity)
                 if problem.tolerances is not None else np.zeros(len(idx)))
        rows_of = sides(problem, c)      # the same at every point
        for k, j in enumerate(idx):
            for side in rows_of:
                out.append(RowValue(i, side, int(j), float(values[side.quantity][j]),
                                    float(stack[k]) if side.sign else 0.0))
    return out
