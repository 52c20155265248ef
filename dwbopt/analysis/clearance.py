"""Packaging quantities (:mod:`dwbopt.model.clearance`) over analysed states, where each
clearance is least, and the dense sweep between a problem's grid points.

A limit met at every grid point can still be missed between them (a tie rod against the rim
between two rack strokes).  :func:`dense_check` re-evaluates every packaging limit of a problem
on a grid :data:`DENSITY` times as fine over the same ranges (each limit over the span of the
strokes, racks or rolls it selects) and reports each bound's true extreme and where it lies;
:func:`refined_grid` adds those places to the problem's grid, for the solve to hold the limit
there too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..model.clearance import Packaging, packaging
from ..model.envelopes import is_packaging_name
from ..model.geometry_numeric import unit_circle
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
    analysis.put(packaging_values(packaging(layout), layout.mechanism, layout.params(),
                                  analysis.q, analysis.rack, names))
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

    item: str                  # "constraints.3"
    quantity: str
    lower: float | None
    upper: float | None
    grid_extreme: float        # its worst value for one bound at the grid points it selects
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


@dataclass
class _Dense:
    """A dense sweep's analysed states, each one's label and its stroke, rack or roll."""

    analysis: Analysis
    labels: list[str]
    strokes: list[float | None]
    racks: list[float | None]
    rolls: list[float | None]


def _sweeps(layout: Layout, grid: Grid, idx: np.ndarray, done: dict) -> list[_Dense]:
    """The dense sweeps over the span of the grid points ``idx``: their strokes × racks, and
    their rolls; each analysed once per call of :func:`dense_check` (``done``, by its axes)."""
    out = []
    block, rolled = idx[idx < grid.block_size], idx[idx >= grid.block_size]
    if block.size:
        dense = Grid(_fine(np.unique(grid.point_strokes[block])),
                     _fine(np.unique(grid.point_racks[block])), grid.by)
        key = ("block", dense.strokes.tobytes(), dense.racks.tobytes())
        if key not in done:
            done[key] = _Dense(analyze(layout, dense, quantities=()),
                               [dense.label(k) for k in range(dense.size)],
                               list(dense.point_strokes), list(dense.point_racks),
                               [None] * dense.size)
        out.append(done[key])
    if rolled.size:
        rolls = _fine(grid.point_rolls[rolled])
        key = ("roll", rolls.tobytes())
        if key not in done:
            done[key] = _Dense(analyze_rolls(layout, rolls), [f"roll {r:g} deg" for r in rolls],
                               [None] * len(rolls), [None] * len(rolls), list(rolls))
        out.append(done[key])
    return out


def dense_check(problem: Problem, layout: Layout, grid_values: dict[str, np.ndarray]
                ) -> list[DenseResult]:
    """Every packaging constraint of ``problem`` re-evaluated for ``layout`` on a grid
    :data:`DENSITY` times as fine as the problem's over the span each selects
    (``grid_values``: its values at the problem's grid points): one result for each of its
    bounds, the least value against a lower one, the largest against an upper one."""
    out = []
    grid = problem.grid
    done: dict = {}
    for i, c in enumerate(problem.constraints):
        if not is_packaging_name(c.quantity):
            continue
        idx = c.selection.indices(grid)
        grid_v = np.asarray(grid_values[c.quantity])[idx]
        sweeps = _sweeps(layout, grid, idx, done)
        values = [with_values(layout, d.analysis, (c.quantity,)).values[c.quantity]
                  for d in sweeps]
        for sense in (1,) * (c.lower is not None) + (-1,) * (c.upper is not None):
            worst = None           # (value, sweep, state)
            for d, v in zip(sweeps, values, strict=True):
                if np.isfinite(v).any():
                    k = int(np.nanargmin(v) if sense > 0 else np.nanargmax(v))
                    if worst is None or sense * v[k] < sense * worst[0]:
                        worst = (float(v[k]), d, k)
            if worst is None:
                continue
            value, d, k = worst
            grid_extreme = float(np.nanmin(grid_v) if sense > 0 else np.nanmax(grid_v))
            out.append(DenseResult(f"constraints.{i}", c.quantity, c.lower, c.upper,
                                   grid_extreme, value, d.labels[k], d.strokes[k], d.racks[k],
                                   d.rolls[k], _within(grid_extreme, c), _within(value, c)))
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
    kinds: dict[str, str] = field(default_factory=dict)   # :meth:`Packaging.kind` of each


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
    kinds = {n: pack.kind(n) for n in names}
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


def outlines(scene: Scene) -> list[tuple[str, np.ndarray]]:
    """(name, 3 × k polyline) of every bounded member and envelope of ``scene``, for drawing:
    a capsule's axis, the rim barrel's two edges, a box's twelve edges (a plane is unbounded:
    none)."""
    out = []
    for name, (a, b, r) in scene.shapes.items():
        kind = scene.kinds.get(name, "segment")
        if kind == "rim":
            out += [(name, (a + side * scene.rim_width * b)[:, None] + r * unit_circle(b))
                    for side in (-0.5, 0.5)]
        elif kind == "box":
            corners = np.array([[a[0] if i & 1 else b[0], a[1] if i & 2 else b[1],
                                 a[2] if i & 4 else b[2]] for i in range(8)]).T
            out += [(name, corners[:, [i, i | bit]]) for i in range(8) for bit in (1, 2, 4)
                    if not i & bit]
        elif kind != "plane":
            out.append((name, np.stack([a, b], axis=1)))
    return out
