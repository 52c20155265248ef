"""Packaging quantities (:mod:`dwbopt.model.clearance`) over analysed states, where each
clearance is least, and the dense sweep between a problem's grid points.

A limit met at every grid point can still be missed between them (a tie rod against the rim
between two rack strokes).  :func:`dense_check` re-evaluates every packaging limit and target of
a problem on a grid :data:`DENSITY` times as fine over the same ranges (each item over the span
of the strokes, racks or rolls it selects) and reports each one's true extreme and where it
lies; :func:`refined_grid` adds those places to the problem's grid, for the solve to hold the
limit there too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..model.clearance import Packaging, packaging
from ..model.envelopes import is_packaging_name
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..problem.grid import Grid
from ..problem.problem import Constraint, Problem
from .analyze import Analysis, analyze, analyze_rolls
from .functions import on_numpy

#: The dense sweep's points per grid interval.
DENSITY = 8


@lru_cache(maxsize=32)
def packaging_function(mechanism: Mechanism, pack: Packaging, names: tuple[str, ...]) -> ca.Function:
    """(p, q, rack) → each of ``names`` at one state of ``mechanism``."""
    p, q, rack = mechanism.symbols()
    exprs = pack.exprs(mechanism, p, q, rack, names)
    return ca.Function("packaging", [p, q, rack], [ca.vertcat(*[exprs[n] for n in names])])


@lru_cache(maxsize=32)
def nearest_function(mechanism: Mechanism, pack: Packaging) -> ca.Function:
    """(p, q, rack) → each pair's clearance and its nearest points (7 rows a pair)."""
    p, q, rack = mechanism.symbols()
    _, shapes = pack.segments(mechanism, p, q, rack)
    rows = []
    for pair in pack.pairs:
        value, a, b = pack.pair_clearance(shapes, *pair)
        rows += [value, a, b]
    return ca.Function("nearest", [p, q, rack], [ca.vertcat(*rows)])


def packaging_names(problem: Problem) -> tuple[str, ...]:
    """Every packaging quantity the problem's targets and constraints ask for (a limit on
    ``clearance.min`` asks for every pair's), in order."""
    asked = [i.quantity for i in (*problem.targets, *problem.constraints)]
    names = [n for n in asked if is_packaging_name(n)]
    if "clearance.min" in names:
        pack = packaging(problem.start)
        names += [n for n in pack.quantities if n.startswith("clearance.") and n != "clearance.min"]
    return tuple(dict.fromkeys(names))


def packaging_values(pack: Packaging, mechanism: Mechanism, params: np.ndarray, q: np.ndarray,
                     racks: np.ndarray, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Each of ``names`` at the states ``q`` (``mechanism``'s states × n) and ``racks``."""
    if not names:
        return {}
    if q.shape[1] == 0:
        return {n: np.zeros(0) for n in names}
    f = packaging_function(mechanism, pack, tuple(names)).map(q.shape[1])
    values = on_numpy(f, params, q, np.asarray(racks, float)[None, :])
    return {n: values[i] for i, n in enumerate(names)}


def with_values(layout: Layout, analysis: Analysis, names: tuple[str, ...]) -> Analysis:
    """``analysis`` of ``layout`` with the packaging quantities ``names`` added (NaN at the
    states that do not assemble)."""
    if not names:
        return analysis
    pack = packaging(layout)
    n = len(analysis.assembled) if analysis.assembled is not None else analysis.n
    ok = analysis.assembled if analysis.assembled is not None else np.ones(n, dtype=bool)
    values = packaging_values(pack, layout.mechanism, layout.params(), analysis.q, analysis.rack,
                              names)
    for name, v in values.items():
        full = np.full(n, np.nan)
        full[ok] = v
        analysis.values[name] = full
    return analysis


def with_problem_values(problem: Problem, layout: Layout, analysis: Analysis) -> Analysis:
    """``analysis`` on the problem's grid with the problem's packaging quantities added."""
    return with_values(layout, analysis, packaging_names(problem))


@dataclass
class PairClearance:
    """A pair's least clearance over some states, where, and its nearest points there."""

    pair: tuple[str, str]
    clearance: float
    state: int                 # the index of that state among those analysed
    on_first: np.ndarray
    on_second: np.ndarray


def pair_minima(layout: Layout, analysis: Analysis) -> list[PairClearance]:
    """Each pair's least clearance over the assembled states of ``analysis`` (pairs in the
    corner's order)."""
    pack = packaging(layout)
    if pack is None or not pack.pairs or analysis.q.shape[1] == 0:
        return []
    f = nearest_function(layout.mechanism, pack).map(analysis.q.shape[1])
    rows = on_numpy(f, layout.params(), analysis.q, analysis.rack[None, :])
    out = []
    for k, pair in enumerate(pack.pairs):
        block = rows[7 * k:7 * k + 7]
        i = int(np.nanargmin(block[0]))
        out.append(PairClearance(pair, float(block[0, i]), i, block[1:4, i], block[4:7, i]))
    return out


def _fine(values: np.ndarray) -> np.ndarray:
    """``values`` (sorted) with :data:`DENSITY` − 1 more between each neighbouring pair."""
    values = np.sort(np.asarray(values, float))
    if values.size < 2:
        return values
    parts = [np.linspace(a, b, DENSITY + 1)[:-1] for a, b in zip(values[:-1], values[1:], strict=True)]
    return np.concatenate(parts + [values[-1:]])


@dataclass
class DenseResult:
    """One packaging item's check between the grid points."""

    item: str                  # "constraints.3" or "targets.1"
    quantity: str
    lower: float | None
    upper: float | None
    grid_extreme: float        # its worst value at the grid points it selects
    dense_extreme: float       # and over the dense sweep
    where: str                 # the dense state of that value
    stroke: float | None       # that state's stroke and rack (None at a roll)
    rack: float | None
    roll: float | None
    met_at_grid: bool
    met_dense: bool

    @property
    def missed_between(self) -> bool:
        """The limit holds at every grid point and fails between them."""
        return self.met_at_grid and not self.met_dense


def _limit_sense(c: Constraint) -> int:
    """+1: a lower bound binds the worst value (the minimum matters), −1: an upper one."""
    return 1 if c.lower is not None else -1


def dense_check(problem: Problem, layout: Layout, grid_values: dict[str, np.ndarray]
                ) -> list[DenseResult]:
    """Every packaging constraint of ``problem`` re-evaluated for ``layout`` on a grid
    :data:`DENSITY` times as fine as the problem's over the span each selects
    (``grid_values``: its values at the problem's grid points)."""
    out = []
    grid = problem.grid
    for i, c in enumerate(problem.constraints):
        if not is_packaging_name(c.quantity):
            continue
        idx = c.selection.indices(grid)
        sel_rolls = idx[idx >= grid.block_size]
        block = idx[idx < grid.block_size]
        sense = _limit_sense(c)
        grid_v = np.asarray(grid_values[c.quantity])[idx]
        grid_extreme = float(np.nanmin(grid_v) if sense > 0 else np.nanmax(grid_v))
        candidates: list[tuple[float, str, float | None, float | None, float | None]] = []
        if block.size:
            strokes = _fine(np.unique(grid.point_strokes[block]))
            racks = _fine(np.unique(grid.point_racks[block]))
            dense = Grid(strokes, racks, grid.by)
            a = with_values(layout, analyze(layout, dense, quantities=()), (c.quantity,))
            v = a.values[c.quantity]
            ok = np.isfinite(v)
            if ok.any():
                k = int(np.nanargmin(v) if sense > 0 else np.nanargmax(v))
                candidates.append((float(v[k]), dense.label(k), float(dense.point_strokes[k]),
                                   float(dense.point_racks[k]), None))
        if sel_rolls.size:
            rolls = _fine(grid.point_rolls[sel_rolls])
            a = analyze_rolls(layout, rolls)
            a = with_values(layout, a, (c.quantity,))
            v = a.values[c.quantity]
            if np.isfinite(v).any():
                k = int(np.nanargmin(v) if sense > 0 else np.nanargmax(v))
                candidates.append((float(v[k]), f"roll {rolls[k]:g} deg", None, None,
                                   float(rolls[k])))
        if not candidates:
            continue
        worst = min(candidates, key=lambda t: sense * t[0])
        met = _within(grid_extreme, c)
        out.append(DenseResult(f"constraints.{i}", c.quantity, c.lower, c.upper, grid_extreme,
                               worst[0], worst[1], worst[2], worst[3], worst[4], met,
                               _within(worst[0], c)))
    return out


#: A limit counts as met within this much (mm or deg): the solver's own tolerance.
MET_TOL = 1e-6


def _within(value: float, c: Constraint) -> bool:
    return ((c.lower is None or value >= c.lower - MET_TOL)
            and (c.upper is None or value <= c.upper + MET_TOL))


def refined_grid(problem: Problem, misses: list[DenseResult]) -> Grid:
    """The problem's grid with each missed limit's dense state added to its axes."""
    grid = problem.grid
    strokes, racks, rolls = list(grid.strokes), list(grid.racks), list(grid.rolls)
    for m in misses:
        if m.roll is not None:
            rolls.append(m.roll)
        else:
            strokes.append(m.stroke)
            racks.append(m.rack)

    def merged(values: list[float]) -> np.ndarray:
        ordered = np.sort(np.asarray(values, float))
        return ordered[np.concatenate([[True], np.diff(ordered) > 1e-6])]

    return grid.regrid(merged(strokes), merged(racks), merged(rolls) if rolls else None)


def analysed_with_packaging(layout: Layout, grid: Grid) -> Analysis:
    """Every characteristic and every packaging quantity of ``layout`` on ``grid``."""
    pack = packaging(layout)
    a = analyze(layout, grid)
    return with_values(layout, a, pack.quantities if pack is not None else ())



@lru_cache(maxsize=32)
def shapes_function(mechanism: Mechanism, pack: Packaging) -> tuple[tuple[str, ...], ca.Function]:
    """(names, (p, q, rack) → each member's and envelope's three entries of
    :meth:`~dwbopt.model.clearance.Packaging.segments`, 7 rows each)."""
    p, q, rack = mechanism.symbols()
    _, shapes = pack.segments(mechanism, p, q, rack)
    names = tuple(shapes)
    rows = [ca.vertcat(shapes[n][0], shapes[n][1], shapes[n][2]) for n in names]
    return names, ca.Function("shapes", [p, q, rack], [ca.vertcat(*rows)])


@dataclass
class Scene:
    """What a clearance view draws: the state of a layout's least clearance, every member
    and envelope there (name → (end, end, radius); the rim's (centre, axis, radius), a
    plane's (point, normal, 0), a box's (lower, upper, 0)) and that pair."""

    stroke: float
    rack: float
    shapes: dict[str, tuple[np.ndarray, np.ndarray, float]]
    worst: PairClearance
    rim_width: float | None
    kinds: dict[str, str] = field(default_factory=dict)   # rim, tube, plane, box or segment


def worst_scene(layout: Layout, analysis: Analysis) -> Scene | None:
    """The scene of ``layout``'s least clearance over the states of ``analysis``; None without
    pairs or states."""
    minima = pair_minima(layout, analysis)
    if not minima:
        return None
    worst = min(minima, key=lambda m: m.clearance)
    pack = packaging(layout)
    names, f = shapes_function(layout.mechanism, pack)
    k = worst.state
    rows = np.asarray(f(layout.params(), analysis.q[:, k], analysis.rack[k])).ravel()
    shapes = {n: (rows[7 * i:7 * i + 3], rows[7 * i + 3:7 * i + 6], float(rows[7 * i + 6]))
              for i, n in enumerate(names)}
    rim = pack.envelopes.rim
    kinds = {n: "segment" for n in names} | {s.name: s.kind for s in pack.envelopes.chassis}
    kinds |= {"rim": "rim"} if rim is not None else {}
    return Scene(float(analysis.values["wheel_stroke"][k]), float(analysis.rack[k]), shapes, worst,
                 None if rim is None else rim.width, kinds)


@dataclass
class PackagingOver:
    """A layout's packaging over the motion envelope (``dwbopt analyze``): every packaging
    quantity at each state that assembles (``values``, with its stroke, rack and roll), each
    pair's least clearance, the states' labels and the scene of the least of all."""

    values: dict[str, np.ndarray]
    quantities: tuple[str, ...]
    minima: list[PairClearance]
    labels: list[str]
    scene: Scene | None


def packaging_over(layout: Layout, grid: Grid, rolls: np.ndarray | None = None) -> PackagingOver | None:
    """:class:`PackagingOver` of ``layout`` on ``grid`` and at body ``rolls`` (deg, rack 0;
    a wheel-stroke grid only), None when the layout gives no envelopes."""
    pack = packaging(layout)
    if pack is None:
        return None
    if rolls is not None and len(rolls) and grid.by == "wheel_stroke":
        grid = grid.regrid(rolls=np.asarray(rolls, float))
    a = with_values(layout, analyze(layout, grid, quantities=("wheel_stroke",)), pack.quantities)
    ok = a.assembled if a.assembled is not None else np.ones(grid.size, dtype=bool)
    values = {"wheel_stroke": a.values["wheel_stroke"], "rack_stroke": a.rack,
              "roll_deg": grid.point_rolls[ok]}
    values |= {n: a.values[n][ok] for n in pack.quantities}
    labels = [grid.label(int(j)) for j in np.flatnonzero(ok)]
    return PackagingOver(values, pack.quantities, pair_minima(layout, a), labels,
                         worst_scene(layout, a))


def _circle(centre: np.ndarray, axis: np.ndarray, radius: float) -> np.ndarray:
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    t = np.linspace(0, 2 * np.pi, 73)
    return centre[:, None] + radius * (np.outer(e1, np.cos(t)) + np.outer(e2, np.sin(t)))


def outlines(scene: Scene) -> list[tuple[str, np.ndarray]]:
    """(name, 3 × k polyline) of every bounded member and envelope of ``scene``, for drawing:
    a capsule's axis, the rim barrel's two edges, a box's twelve edges (a plane is unbounded:
    none)."""
    out = []
    for name, (a, b, r) in scene.shapes.items():
        kind = scene.kinds.get(name, "segment")
        if kind == "rim":
            out += [(name, _circle(a + side * scene.rim_width * b, b, r)) for side in (-0.5, 0.5)]
        elif kind == "box":
            corners = np.array([[a[0] if i & 1 else b[0], a[1] if i & 2 else b[1],
                                 a[2] if i & 4 else b[2]] for i in range(8)]).T
            out += [(name, corners[:, [i, i | bit]]) for i in range(8) for bit in (1, 2, 4)
                    if not i & bit]
        elif kind != "plane":
            out.append((name, np.stack([a, b], axis=1)))
    return out
