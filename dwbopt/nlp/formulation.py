"""The design NLP's one formulation: each grid point's named rows of g and share of the
objective, from which both constructions are assembled.

A grid point couples only the free coordinates ``pf`` and its own states ``q_j`` (at an axle
point with the opposite corner's ``q'_k`` too).  Its rows, in the shared row layout
(:func:`dwbopt.nlp.transcription.row_layout`), are the mechanism's
:meth:`~dwbopt.model.mechanisms.Mechanism.rows` (its closures by name and the position row:
the wheel stroke, or at a roll point the roll), the opposite corner's at an axle point, then
the point's hard-constraint rows (nominal or robust).  Its share of the objective is
Σ factor·(value − target)² over the targets selecting it; with a Pareto pair of groups
``between = (A, B)`` the targets of B are a second share, the point's part of the ``epsilon``
row (targets of B ≤ ε).

Points are grouped by what they need (the same rows, targets, position kind and opposite
corner): one SX function :func:`point_model` per group, ``(pf, q, base, d) → (g, f[, f_B])``,
``base`` the base layout's parameter vector and ``d`` the point's data (rack, stroke or roll,
target values, weight factors, :func:`point_data`).  The expanded construction maps it and
lets CasADi differentiate the whole (:func:`dwbopt.nlp.transcription.transcribe_expanded`);
the structured one differentiates it once per group and assembles the sparse derivatives
(:mod:`dwbopt.nlp.structured`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..characteristics.axle import AXLE_INPUTS
from ..characteristics.catalogue import COMPLIANCE_NAMES, parse_load_name
from ..characteristics.corner import characteristic_exprs
from ..model.clearance import packaging
from ..model.envelopes import is_packaging_name
from ..model.mechanisms import Mechanism
from ..model.parameters import CORNER
from ..problem.problem import Problem
from .compliance import compliance_exprs
from .loads import bar_torque, check_loads, load_exprs
from .robust import robust_exprs
from .transcription import (
    POSITION,
    RowLayout,
    axle_quantity_exprs,
    free_map,
    loops,
    mirror_signs,
    nlp_mechanism,
    row_layout,
)


@dataclass
class Point:
    """One grid point's part of the NLP."""

    rows: list[int]          # global rows of g: its states' rows (and the opposite corner's),
    #                          then its constraints
    constrained: list[str]   # the keys of its constraint rows (:class:`.robust.ConstraintSide`)
    targets: list[tuple[str, float, float, bool]] = field(default_factory=list)
    #                          (quantity, target value, weight factor, in the ε group)
    roll: bool = False       # a roll point: its position row is the roll angle
    mirror: int = -1         # its index among the axle points (−1: none)

    @property
    def key(self) -> tuple:
        """What its point model depends on: points with the same key share one."""
        return (tuple(self.constrained), tuple(t[0] for t in self.targets),
                tuple(t[3] for t in self.targets), self.roll, self.mirror >= 0)


def points(problem: Problem, targets: list[np.ndarray],
           between: tuple[str, str] | None = None) -> tuple[list[Point], RowLayout]:
    """Every point's rows of g (in the shared row layout) and its targets (``targets``: each
    target's values, :func:`~dwbopt.nlp.transcription.target_values`); with ``between``, the
    targets of its second group marked as the ε share."""
    check_loads(problem)
    layout = row_layout(problem)
    grid = problem.grid
    n, blocks = grid.size, len(loops(problem))
    out = [Point([b * n + j for b in range(blocks)], [], roll=bool(j >= grid.block_size))
           for j in range(n)]
    axle = problem.axle_points
    k = len(axle)
    for i, j in enumerate(axle):
        out[j].mirror = i
        out[j].rows += [blocks * n + b * k + i for b in range(blocks)]
    for row, j, quantity in layout.constrained:
        out[j].rows.append(row)
        out[j].constrained.append(quantity)
    for t, values in zip(problem.targets, targets, strict=True):
        idx = t.selection.indices(grid)
        factor = t.factor(len(idx), problem.normalise)
        epsilon = between is not None and t.group == between[1]
        for m, j in enumerate(idx):
            out[j].targets.append((t.quantity, float(values[m]), factor, epsilon))
    return out, layout


def groups(pts: list[Point]) -> dict[tuple, list[int]]:
    """The points by :attr:`Point.key`, in order of first appearance."""
    keys: dict[tuple, list[int]] = {}
    for j, pt in enumerate(pts):
        keys.setdefault(pt.key, []).append(j)
    return keys


def point_data(problem: Problem, pts: list[Point], members: list[int] | np.ndarray) -> np.ndarray:
    """The data ``d`` of a group's points, one column each: rack, stroke (or roll), each
    target's value, each target's weight factor."""
    grid = problem.grid
    positions = np.where(grid.is_roll, grid.point_rolls, grid.point_strokes)
    return np.array([[grid.point_racks[j], positions[j]]
                     + [t[1] for t in pts[j].targets] + [t[2] for t in pts[j].targets]
                     for j in members]).T


def _state_rows(mech: Mechanism, closures: dict, position: ca.SX) -> list[ca.SX]:
    """One corner state's rows in the mechanism's row order: its closures by name, and the
    position row."""
    return [position if name == POSITION else closures[name] for name in mech.rows(POSITION)]


def point_model(problem: Problem, key: tuple) -> ca.Function:
    """One point's rows of g and share of the objective, ``(pf, q, base, d) → (g, f)``, and
    with targets in the ε group ``f_B`` as a third output, as an SX function of the points
    of :attr:`Point.key` ``key``: everything the point's derivatives are made from, and so
    what the compile cache keys them by."""
    constrained, targets, epsilon, roll, mirror = key
    mech = nlp_mechanism(problem)
    nf, ns = len(problem.free), mech.n_states
    nq = 2 * ns if mirror else ns
    pf, q, base = ca.SX.sym("pf", nf), ca.SX.sym("q", nq), ca.SX.sym("base", CORNER.size)
    nt = len(targets)
    data = ca.SX.sym("d", 2 + 2 * nt)     # rack, stroke (or roll), target values, weight factors
    rack, position, tv, fac = data[0], data[1], data[2:2 + nt], data[2 + nt:]
    keep, select = free_map(problem)
    p = base * ca.DM(keep) + ca.DM(select) @ pf
    # Only what this point's rows and targets need (a robust row's key names its quantity).
    at_name = "roll_angle" if roll else "wheel_stroke"
    needed = {c.rstrip("+-") for c in constrained} | set(targets) | {at_name}
    loads = {n for n in needed if parse_load_name(n) is not None}
    packed = {n for n in needed if is_packaging_name(n)}
    compliant = {n for n in needed if n in COMPLIANCE_NAMES}
    axle_inputs = set(AXLE_INPUTS) if mirror else set()
    mine = q[:ns]
    exprs = characteristic_exprs(mech, p, mine, rack, (needed - loads - packed - compliant)
                                 | axle_inputs)
    g_parts = _state_rows(mech, mech.residuals(p, mine, rack), exprs[at_name] - position)
    torque = 0.0      # the anti-roll bar twists only between two wheels in roll
    if mirror:
        p_mirror = p * ca.DM(mirror_signs())
        theirs = characteristic_exprs(mech, p_mirror, q[ns:], rack, axle_inputs | {at_name})
        # At a roll point the opposite wheel is at the opposite roll.
        at_theirs = theirs["roll_angle"] + position if roll else theirs["wheel_stroke"] - position
        g_parts += _state_rows(mech, mech.residuals(p_mirror, q[ns:], rack), at_theirs)
        if roll and loads and problem.start.has("anti_roll_bar"):
            torque = bar_torque(problem, p, exprs["arb_lever_angle"], theirs["arb_lever_angle"])
        exprs = exprs | axle_quantity_exprs(p, exprs, theirs, rack, problem.start.side,
                                            problem.start.conventions.axle_settings())
    exprs |= load_exprs(problem, mech, p, mine, rack, sorted(loads), torque)
    if packed:
        exprs |= packaging(problem.start).exprs(mech, p, mine, rack, sorted(packed))
    exprs |= compliance_exprs(problem, mech, p, mine, rack, sorted(compliant))
    exprs = robust_exprs(problem, mech, constrained, p, mine, rack, exprs)
    g = ca.vertcat(*g_parts, *[exprs[c] for c in constrained])
    shares = {False: ca.SX(0), True: ca.SX(0)}
    for k, (name, in_epsilon) in enumerate(zip(targets, epsilon, strict=True)):
        shares[in_epsilon] += fac[k] * (exprs[name] - tv[k]) ** 2
    outputs, names = [g, shares[False]], ["g", "f"]
    if any(epsilon):
        outputs.append(shares[True])
        names.append("f_eps")
    return ca.Function("point_model", [pf, q, base, data], outputs, ["pf", "q", "base", "d"], names)
