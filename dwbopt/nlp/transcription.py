"""The design problem as one nonlinear program (simultaneous formulation).

Decision variables ``x = [free hardpoint coordinates; q_1; …; q_N; q'_1; …; q'_K]``,
``q_j`` the mechanism's states at grid point j (:func:`nlp_mechanism`: for the double wishbone
``[θ_L, θ_U, θ_P]``, with a rocker ``[θ_L, θ_U, θ_P, φ_R]``, the rocker's angle one more state)
and ``q'_k`` those of the opposite corner (the design corner's mirror image) at the K points
where an axle quantity is asked for (:attr:`dwbopt.problem.problem.Problem.axle_points`).  At
every grid point (wheel stroke s_j, rack x_j):

* the mechanism's named loop closures g(p, q_j, x_j) = 0
  (:meth:`dwbopt.model.mechanisms.Mechanism.residuals`), their link lengths functions of the
  free hardpoints at the design position;
* the position: stroke definition Z_W(p, q_j, x_j) − Z_W0(p) = s_j, or at a roll point the
  roll towards the corner, roll_angle(p, q_j) = φ_j;
* at the axle points the same for the opposite corner, with the mirrored parameters.

Characteristics, including the stroke derivatives obtained by implicit differentiation of
the closures, come from :func:`dwbopt.characteristics.corner.characteristic_exprs` — the same
expressions as ``analyze``; the axle quantities from
:func:`dwbopt.characteristics.axle.axle_exprs` of both corners.  Objective: Σ weight·Σ
(value − target)² (or the mean over the target's points, with ``normalise: mean``).  Hard
constraints: bounds on characteristics at their grid points.  Packaging: box bounds on the
free coordinates.

The rows of g come in named blocks (:attr:`Transcription.blocks`), one per row of
:meth:`~dwbopt.model.mechanisms.Mechanism.rows` (for the double wishbone ``kingpin_loop``,
``tie_rod_loop``, ``stroke`` and with a rocker ``rod_loop``; one row per grid point each, in
grid order), then the opposite corner's ``mirror_kingpin_loop`` … (one row per axle point),
then ``constraints.K`` (one row per selected point of hard constraint K).  Rows of the
per-point function are known by name (:class:`PointRows`), never by position.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from ..analysis.analyze import analyze, analyze_points, analyze_rolls
from ..analysis.axle import analyze_at
from ..analysis.functions import characteristics_function, output_names
from ..characteristics.axle import AXLE_INPUTS, axle_exprs
from ..characteristics.catalogue import AXLE_QUANTITY_NAMES, QUANTITY_NAMES
from ..characteristics.corner import characteristic_exprs
from ..errors import GeometryError
from ..model import kinematics as km
from ..model.mechanisms import Mechanism, mechanism
from ..model.parameters import CORNER
from ..problem.problem import LayoutReference, Problem
from .robust import sides

#: Half-width (rad) of the box kept around each initial state angle: wide enough for the
#: design to move (about 29°), narrow enough to keep the assembly branch.
STATE_BOX = 0.5


def mirror_signs() -> np.ndarray:
    """The parameter vector's signs for the mirror image in X = 0: every point's X and the
    side flip; the rack axis (one body), wheel data and vehicle stay."""
    signs = np.ones(CORNER.size)
    for name in CORNER.points():
        signs[CORNER.index(f"{name}.x")] = -1.0
    signs[CORNER.index("side")] = -1.0
    return signs


def axle_quantity_exprs(p: ca.SX | ca.MX, mine: dict, theirs: dict, rack: ca.SX | ca.MX,
                        side: str, conventions: tuple[float, float]) -> dict:
    """The axle quantities from the design corner's characteristics (``mine``, parameters
    ``p``) and its mirror image's (``theirs``) at the same states; ``side`` is the design
    corner's.  Scalars (one state, SX) or rows (many, MX) alike."""
    p_mirror = p * ca.DM(mirror_signs())
    left, right = (mine, theirs) if side == "left" else (theirs, mine)
    track = (km.side(p) * km.design_contact_point(p)[0]
             + km.side(p_mirror) * km.design_contact_point(p_mirror)[0])
    mean_steer, axle_centre = conventions
    return axle_exprs(left, right, rack, {
        "track": track, "wheelbase": km.setting(p, "wheelbase"),
        "rack_travel_per_revolution": km.setting(p, "rack_travel_per_revolution"),
        "ackermann_mean_steer": mean_steer, "turning_radius_axle_centre": axle_centre,
        "bar_axes": bar_axes(p)})


def bar_axes(p: ca.SX | ca.MX) -> ca.SX | ca.MX:
    """The dot product of the bar's axis u and its mirror image's (the opposite corner's)."""
    bar = km.hardpoint(p, "arb_axis_b") - km.hardpoint(p, "arb_axis_a")
    return (ca.dot(bar, bar) - 2 * bar[0] ** 2) / ca.dot(bar, bar)


def nlp_mechanism(problem: Problem) -> Mechanism:
    """The mechanism whose states the problem's NLP carries: the start layout's, with the
    rocker's angle a state (closed by its rod's loop) when it has one."""
    start = problem.start
    return mechanism(start.corner_type, rocker_state=start.actuation.rocker,
                     lower_links=start.lower_links)


def state_size(problem: Problem) -> int:
    """The states per corner state in the problem's NLP."""
    return nlp_mechanism(problem).n_states


#: What the axle quantities need of each wheel beyond the catalogue's quantities.
POINT_EXTRAS = ("contact_x_rate", "contact_z_rate")


@dataclass(frozen=True)
class PointRows:
    """The rows of :func:`point_function`'s output, by name: each closure of the mechanism,
    the wheel stroke, every characteristic and the axle's extras."""

    names: tuple[str, ...]

    def __getitem__(self, name: str) -> int:
        return self.names.index(name)

    @classmethod
    def of(cls, mechanism: Mechanism) -> PointRows:
        return cls((*mechanism.closure_names, "wheel_stroke", *QUANTITY_NAMES, *POINT_EXTRAS))


@lru_cache(maxsize=4)
def point_function(mechanism: Mechanism) -> ca.Function:
    """(p, q, x_rs) → the rows of :class:`PointRows` (closures, stroke, every characteristic,
    the axle's extras).  Of a mechanism with a closed form, the rows of the analysis' own
    function (built once per process)."""
    rows = PointRows.of(mechanism).names
    if mechanism.has_closed_form:
        names = output_names(mechanism)
        columns = {c.name: c.column for c in mechanism.closures}
        picked = [names.index(columns.get(n) or n) for n in rows]
        p, q = ca.MX.sym("p", CORNER.size), ca.MX.sym("q", mechanism.n_states)
        rack = ca.MX.sym("rack")
        out = characteristics_function(mechanism)(p, q, rack)[picked]
    else:
        p, q, rack = mechanism.symbols()
        exprs = characteristic_exprs(mechanism, p, q, rack) | mechanism.residuals(p, q, rack)
        out = ca.vertcat(*[exprs[name] for name in rows])
    return ca.Function("grid_point", [p, q, rack], [out], ["p", "q", "rack"], ["out"])


@dataclass
class ConstraintRow:
    """One row of g: what it is, for reports."""

    kind: str          # "closure", "stroke" or "characteristic"
    label: str


@dataclass
class Transcription:
    problem: Problem
    nlp: dict
    x0: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    rows: list[ConstraintRow]
    blocks: dict[str, slice]            # named row blocks of g
    target_values: list[np.ndarray]     # each target's values at its selected points
    n_free: int
    values: ca.Function     # x → (n_outputs × N) per-point outputs at x
    params: ca.Function     # x → full parameter vector p
    p0: np.ndarray | None = None          # the NLP's parameter values, if it has parameters
    derivatives: dict | None = None       # custom grad_f, jac_g, hess_lag for nlpsol
    axle_values: ca.Function | None = None   # x → (axle quantities × K) at the axle points
    mechanism: Mechanism | None = None     # whose states the NLP carries (:func:`nlp_mechanism`)
    compilation: str = "uncompiled"        # what the compile cache did (:mod:`.compiled`)
    #: The objective at the problem's own start, evaluated once when built (the scale of
    #: "what binds"; kept by every copy with another start).
    start_objective: float = float("nan")

    @property
    def n_states(self) -> int:
        """The states per corner state."""
        return self.mechanism.n_states

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(free coordinates, q as n_states × N) — the design corner's states."""
        x = np.asarray(x, float).ravel()
        n, ns = self.problem.grid.size, self.n_states
        return x[:self.n_free], x[self.n_free:self.n_free + ns * n].reshape(-1, ns).T

    def mirror_states(self, x: np.ndarray) -> np.ndarray:
        """The opposite corner's states at the axle points (n_states × their number)."""
        x = np.asarray(x, float).ravel()
        n, ns = self.problem.grid.size, self.n_states
        return x[self.n_free + ns * n:].reshape(-1, ns).T

    @cached_property
    def _objective(self) -> ca.Function:
        inputs = [self.nlp["x"]] + ([self.nlp["p"]] if "p" in self.nlp else [])
        return ca.Function("objective", inputs, [self.nlp["f"]])

    def objective(self, x: np.ndarray) -> float:
        """The objective at ``x`` (the problem's own parameter values)."""
        return float(self._objective(x, *([self.p0] if "p" in self.nlp else [])))

    @property
    def n_variables(self) -> int:
        return len(self.x0)

    @property
    def n_constraints(self) -> int:
        return len(self.lbg)


def _where(problem: Problem) -> str:
    return problem.source or problem.name


def _require(problem: Problem, result) -> None:
    failures = result.failures + result.part_failures   # the NLP starts every part's state
    if failures:
        raise GeometryError(f"{_where(problem)}: the start layout cannot assemble at "
                            f"{failures[0].describe()}"
                            + (f" (and {len(failures) - 1} more states)" if len(failures) > 1 else ""))


def _states(problem: Problem, result) -> np.ndarray:
    """An analysis' states as the NLP holds them, by name: a state the analysis solves in
    closed form (the rocker's angle) from its reported value."""
    _require(problem, result)
    analysed = problem.start.mechanism.state_names
    rows = [result.q[analysed.index(name)] if name in analysed else np.radians(result[name])
            for name in nlp_mechanism(problem).state_names]
    return np.vstack(rows) if rows else result.q


def initial_states(problem: Problem) -> np.ndarray:
    """Closed-form analysis of the start layout at every grid point (n_states × N), then of
    its mirror image at the axle points (n_states × K): the states alone at the stroke × rack
    points, which may be many."""
    grid = problem.grid
    parts = [_states(problem, analyze(problem.start, grid, quantities=()))]
    axle = problem.axle_points
    if not axle.size:
        return parts[0]
    block, rolls = axle[axle < grid.block_size], axle[axle >= grid.block_size]
    mirrored = problem.start.mirrored()
    if block.size:
        parts.append(_states(problem, analyze_points(mirrored, grid.point_racks[block],
                                                     strokes=grid.point_strokes[block],
                                                     quantities=())))
    if rolls.size:   # the opposite wheel at the opposite roll
        parts.append(_states(problem, analyze_rolls(mirrored, -grid.point_rolls[rolls])))
    return np.hstack(parts)


def start_and_bounds(problem: Problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x0, lbx, ubx): the start layout's free coordinates and closed-form states, the
    packaging box, and each state angle boxed to ±STATE_BOX around its start."""
    q0 = initial_states(problem)
    x0 = np.concatenate([problem.start_values(), q0.T.ravel()])
    lbx = np.concatenate([[f.lower for f in problem.free], (q0 - STATE_BOX).T.ravel()])
    ubx = np.concatenate([[f.upper for f in problem.free], (q0 + STATE_BOX).T.ravel()])
    return x0, lbx, ubx


def target_values(problem: Problem) -> list[np.ndarray]:
    """Each target's values at its selected grid points; a reference layout is analysed here."""
    out = []
    for i, t in enumerate(problem.targets):
        idx = t.selection.indices(problem.grid)
        if isinstance(t.target, LayoutReference):
            axle = t.quantity in AXLE_QUANTITY_NAMES
            ref = analyze_at(t.target.layout, problem.grid, idx, axle,
                             None if axle else (t.quantity,))
            if ref.failures:
                raise GeometryError(f"{_where(problem)}: targets.{i}.target.layout: layout "
                                    f"{t.target.label or t.target.layout.name} cannot assemble at "
                                    f"{ref.failures[0].describe()}")
            out.append(ref[t.quantity])
        elif isinstance(t.target, tuple):
            out.append(np.array(t.target, dtype=float))
        else:
            out.append(np.full(len(idx), float(t.target)))
    return out


def free_map(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """(keep, select): p = base·keep + select·pf puts the free coordinates pf into the base
    layout's parameter vector."""
    keep = np.ones(CORNER.size)
    select = np.zeros((CORNER.size, len(problem.free)))
    for j, f in enumerate(problem.free):
        keep[f.index] = 0.0
        select[f.index, j] = 1.0
    return keep, select


def _grid_outputs(problem: Problem, x: ca.MX) -> tuple[ca.MX, ca.MX, ca.MX | None]:
    """(every point's outputs of :func:`point_function`, the model's parameter vector, the
    axle quantities at the axle points or None) at x."""
    mech = nlp_mechanism(problem)
    n_free, n, ns = len(problem.free), problem.grid.size, mech.n_states
    keep, select = free_map(problem)
    p = ca.DM(problem.start.params() * keep) + ca.DM(select) @ x[:n_free]
    q = ca.reshape(x[n_free:n_free + ns * n], ns, n)
    racks = problem.grid.point_racks
    out = point_function(mech).map(n)(p, q, ca.DM(racks).T)
    axle = problem.axle_points
    if not axle.size:
        return out, p, None, None
    # The opposite corner at the axle points, once: its closures and the axle quantities.
    q_mirror = ca.reshape(x[n_free + ns * n:], ns, len(axle))
    mirrored = point_function(mech).map(len(axle))(p * ca.DM(mirror_signs()), q_mirror,
                                                   ca.DM(racks[axle]).T)
    row = PointRows.of(mech)

    def rows(outputs: ca.MX, columns: list[int] | slice) -> dict[str, ca.MX]:
        return {name: outputs[row[name], columns] for name in AXLE_INPUTS}

    exprs = axle_quantity_exprs(p, rows(out, axle.tolist()), rows(mirrored, slice(None)),
                                ca.DM(racks[axle]).T, problem.start.side,
                                problem.start.conventions.axle_settings())
    return out, p, ca.vertcat(*[exprs[name] for name in AXLE_QUANTITY_NAMES]), mirrored


#: Row of the axle values (:func:`grid_values_function`) for each axle quantity.
AXLE_ROW = {name: i for i, name in enumerate(AXLE_QUANTITY_NAMES)}


def grid_values_function(problem: Problem, x: ca.MX) -> tuple[ca.Function, ca.Function,
                                                                ca.Function | None]:
    """x → every point's outputs, x → the model's parameter vector, and x → the axle
    quantities at the axle points (None without any)."""
    out, p, axle, _ = _grid_outputs(problem, x)
    return (ca.Function("grid_values", [x], [out]), ca.Function("params", [x], [p]),
            None if axle is None else ca.Function("axle_values", [x], [axle]))


def n_variables(problem: Problem) -> int:
    return len(problem.free) + state_size(problem) * (problem.grid.size + len(problem.axle_points))


@dataclass
class RowLayout:
    """The rows of g, shared by both constructions: per grid point one row of each of the
    mechanism's :meth:`~dwbopt.model.mechanisms.Mechanism.rows` (one block each), then each
    hard constraint's rows."""

    rows: list[ConstraintRow]
    blocks: dict[str, slice]
    lbg: np.ndarray
    ubg: np.ndarray
    constrained: list[tuple[int, int, str]]   # (row, grid point, key) of every constraint row
    #                                           (the key: :class:`.robust.ConstraintSide`)


#: The per-state row that places the state: the wheel stroke (or at a roll point the roll).
POSITION = "stroke"


def loops(problem: Problem) -> tuple[tuple[str, str, str], ...]:
    """The per-state row blocks of the problem's NLP: (block, kind, label), in the mechanism's
    row order."""
    mech = nlp_mechanism(problem)
    return tuple((name, "stroke", "wheel stroke") if name == POSITION
                 else (name, "closure", mech.closure(name).label) for name in mech.rows(POSITION))


def row_layout(problem: Problem) -> RowLayout:
    grid = problem.grid
    n = grid.size
    axle = problem.axle_points
    rows, blocks, constrained = [], {}, []
    for prefix, points, whose in (("", range(n), ""), ("mirror_", axle, "opposite corner's ")):
        if not len(points):
            continue
        for block, kind, what in loops(problem):
            start = len(rows)
            for j in points:
                label = what if block != POSITION or j < grid.block_size else "roll"
                rows.append(ConstraintRow(kind, f"{whose}{label} at {grid.label(int(j))}"))
            blocks[prefix + block] = slice(start, len(rows))
    lbg, ubg = [0.0] * len(rows), [0.0] * len(rows)
    for i, c in enumerate(problem.constraints):
        start = len(rows)
        rows_of = sides(problem, c)      # the same at every point
        for j in c.selection.indices(grid):
            for side in rows_of:
                constrained.append((len(rows), int(j), side.key))
                what = side.quantity + {1: " + tolerance stack", -1: " − tolerance stack"}.get(side.sign, "")
                rows.append(ConstraintRow("characteristic", f"{what} at {grid.label(int(j))}"))
                lbg.append(-np.inf if side.lower is None else side.lower)
                ubg.append(np.inf if side.upper is None else side.upper)
        blocks[f"constraints.{i}"] = slice(start, len(rows))
    return RowLayout(rows, blocks, np.array(lbg), np.array(ubg), constrained)


def movement_term(problem: Problem, pf: ca.MX, start_objective: float) -> tuple[ca.MX, ca.MX, ca.DM]:
    """``minimise_movement``'s share of the objective at free coordinates ``pf``, its gradient
    and its (constant, diagonal) Hessian: w·F0/n · Σ ((pf − pf0)/width)², F0 the start's
    objective (1 without one), so that among equally good layouts the one nearest the start,
    each coordinate measured against its box, wins."""
    width = np.array([max(f.upper - f.lower, 1e-9) for f in problem.free])
    scale = start_objective if start_objective > 0 else 1.0
    c = problem.minimise_movement * scale / len(problem.free)
    move = (pf - ca.DM(problem.start_values())) / ca.DM(width)
    return c * ca.sumsqr(move), 2 * c * move / ca.DM(width), ca.diag(ca.DM(2 * c / width**2))


def epsilon_rows(layout: RowLayout, between: tuple[str, str] | None
                 ) -> tuple[list[ConstraintRow], dict[str, slice], np.ndarray, np.ndarray]:
    """(rows, blocks, lbg, ubg) of g: the row layout's, and with a Pareto pair ``between =
    (A, B)`` one more row, block ``epsilon``: the targets of group B ≤ ε (+inf as built)."""
    if between is None:
        return layout.rows, layout.blocks, layout.lbg, layout.ubg
    m = len(layout.rows)
    return ([*layout.rows, ConstraintRow("characteristic", f"targets of group {between[1]} ≤ ε")],
            {**layout.blocks, "epsilon": slice(m, m + 1)}, np.append(layout.lbg, -np.inf),
            np.append(layout.ubg, np.inf))
