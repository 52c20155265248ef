"""Numerical analysis of a fixed layout: the closed-form path of the kinematic model.

A wheel stroke is reached by Newton's method on θ_L, vectorised over all states, with the
closed-form θ_U(θ_L) and θ_P(θ_L, x_rs) inside and the exact dZ_W/dθ_L from the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..characteristics.catalogue import (
    LOOP_REACHES,
    QUANTITY_NAMES,
    STATE_POINT_GROUPS,
    STATE_POINT_TYPES,
    available,
)
from ..errors import GeometryError
from ..model.kinematics import PART_FAILURES as LINK_FAILURES
from ..model.layout import Layout
from ..model.mechanisms import Mechanism
from ..problem.grid import Grid
from .functions import closed_form_function, mapped, part_outputs, state_function, upright_function
from .newton import failure as newton_failure
from .newton import solve_states, sweep_states

STROKE_TOL = 1e-10  # mm; well inside the 1e-9 mm promised for the points
MAX_NEWTON = 40


@dataclass
class Failure:
    """A requested state at which the linkage cannot be assembled."""

    wheel_stroke: float | None
    lower_arm_angle: float | None
    rack: float
    reason: str
    roll: float | None = None
    part: str | None = None     # an optional part alone (its columns blank), not the state

    def describe(self) -> str:
        if self.roll is not None:
            return f"roll {self.roll:g} deg: {self.reason}"
        if self.wheel_stroke is not None:
            where = f"wheel stroke {self.wheel_stroke:g} mm"
        else:
            where = f"lower-arm angle {self.lower_arm_angle:g} deg"
        blank = f" (its {self.part.replace('_', '-')} columns left blank)" if self.part else ""
        return f"{where}, rack {self.rack:g} mm: {self.reason}{blank}"


@dataclass
class Analysis:
    """States of one layout: ``values[name]`` arrays over the assembled states."""

    layout: Layout
    values: dict[str, np.ndarray]
    q: np.ndarray
    rack: np.ndarray
    failures: list[Failure] = field(default_factory=list)
    assembled: np.ndarray | None = None   # which requested states assembled (in request order)
    #: States kept whose rocker or drop link alone cannot close: that part's columns are NaN.
    part_failures: list[Failure] = field(default_factory=list)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    def put(self, values: dict[str, np.ndarray], ok: np.ndarray | None = None) -> None:
        """Store ``values`` given at the assembled states over every requested state, NaN
        where one does not assemble (``ok``: which requested states assembled; default
        :attr:`assembled`, all when it is None)."""
        if ok is None:
            ok = self.assembled if self.assembled is not None else np.ones(self.n, dtype=bool)
        for name, v in values.items():
            full = np.full(len(ok), np.nan)
            full[ok] = v
            self.values[name] = full

    @property
    def n(self) -> int:
        return len(self.rack)

    def not_a_number(self) -> list[str]:
        """Every characteristic that is NaN at some state, as "quantity at <state>"."""
        out = []
        for q in self.quantities:
            for i in np.flatnonzero(np.isnan(self.values[q])):
                out.append(f"{q} at wheel stroke {round(self.values['wheel_stroke'][i], 6) + 0.0:g} mm, "
                           f"rack {self.rack[i]:g} mm")
        return out

    @property
    def quantities(self) -> tuple[str, ...]:
        """The characteristics this layout has (catalogue order): without damper points no
        spring quantities, without vehicle data no anti-features."""
        return tuple(q for q in QUANTITY_NAMES if q in self.values)

    def at_rack(self, rack: float) -> dict[str, np.ndarray]:
        """Every value at the states of one rack stroke."""
        sel = np.isclose(self.rack, rack)
        return {k: v[sel] for k, v in self.values.items()}


def _closed_form(mechanism: Mechanism, params: np.ndarray, theta_l: np.ndarray, rack: np.ndarray):
    n = len(theta_l)
    q, reach, stroke, dstroke = mapped(mechanism, "closed_form", n)(params, theta_l[None, :],
                                                                     rack[None, :])
    return (np.asarray(q), np.asarray(reach), np.asarray(stroke).ravel(),
            np.asarray(dstroke).ravel())


def arm_angles_for_strokes(mechanism: Mechanism, params: np.ndarray, strokes: np.ndarray,
                           rack: np.ndarray):
    """The driving coordinate (θ_L) that puts the wheel centre at each stroke, by vectorised
    Newton.

    Returns ``(theta, converged)``; where not converged ``theta`` is the last finite iterate.
    """
    # The first step from the design angle, θ_L = 0, is the same for every state of a rack:
    # taken once per rack, not once per state.
    racks, which = np.unique(rack, return_inverse=True)
    _, _, stroke0, dstroke0 = _closed_form(mechanism, params, np.zeros(len(racks)), racks)
    with np.errstate(divide="ignore", invalid="ignore"):
        first = (stroke0[which] - strokes) / dstroke0[which]
    theta = np.where(np.isfinite(first), -np.clip(first, -0.5, 0.5), 0.0)
    active = np.ones(len(strokes), dtype=bool)
    converged = np.zeros(len(strokes), dtype=bool)
    for _ in range(MAX_NEWTON):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        _, _, stroke, dstroke = _closed_form(mechanism, params, theta[idx], rack[idx])
        err = stroke - strokes[idx]
        done = np.abs(err) < STROKE_TOL
        converged[idx[done]] = True
        active[idx[done]] = False
        step = np.where(np.abs(dstroke) > 1e-12, err / np.where(dstroke == 0, 1, dstroke), np.nan)
        # A step larger than ~30 deg means the stroke is beyond the arm's travel.
        step = np.clip(step, -0.5, 0.5)
        # Converged states take the step too: one more Newton step puts them at machine
        # precision, so that the derivative quantities do not carry the tolerance.
        trial = theta[idx] - np.where(done, np.nan_to_num(step), step)
        bad = ~np.isfinite(trial) | (np.abs(trial) > np.pi / 2)
        theta[idx[~bad]] = trial[~bad]
        active[idx[bad]] = False
    return theta, converged


def _loop_failure(mechanism: Mechanism, reach: np.ndarray) -> str | None:
    """Why a state fails: the first of the mechanism's closures (in its order) whose reach
    (the rows of :func:`closed_form_function`, named) is beyond 1."""
    names = closed_form_function(mechanism)[0]
    for name, value in zip(names, reach, strict=True):
        if abs(value) > 1:
            return mechanism.closure(name).failure
    return None


def _drop_absent(layout: Layout, values: dict[str, np.ndarray]) -> None:
    """Remove what ``layout`` cannot give: quantities it lacks the points or data for, and the
    moving points of optional groups it leaves out (their stand-ins are no one's)."""
    for name in set(QUANTITY_NAMES) - set(available(layout)):
        values.pop(name, None)
    absent = [point for point, group in STATE_POINT_GROUPS.items() if not layout.has(group)]
    absent += [point for point in STATE_POINT_TYPES if point not in layout.hardpoints]
    for point in absent:
        for axis in "xyz":
            values.pop(f"{point}_{axis}", None)


def _closed_form_states(layout: Layout, rack: np.ndarray, strokes: np.ndarray | None,
                        arm_angles_deg: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, dict]:
    """(states, which assembled, why each other failed) by the mechanism's closed form, the
    stroke reached by Newton on the driving coordinate."""
    params, mechanism = layout.params(), layout.mechanism
    if strokes is not None:
        theta, converged = arm_angles_for_strokes(mechanism, params, strokes, rack)
    else:
        theta = np.radians(np.asarray(arm_angles_deg, dtype=float))
        converged = np.ones(len(rack), dtype=bool)
    q, reach, _, _ = _closed_form(mechanism, params, theta, rack)
    open_loop = np.any(np.abs(reach) > 1, axis=0)
    ok = converged & ~open_loop
    reasons: dict[int, str] = {}
    bad = np.flatnonzero(~ok)
    if bad.size:
        # Where Newton failed, a loop that cannot close even at θ_L = 0 is the cause; otherwise
        # the stroke is beyond the arm's travel (or a loop opens on the way there).
        _, reach_design, _, _ = _closed_form(mechanism, params, np.zeros(bad.size), rack[bad])
        for j, i in enumerate(bad):
            if converged[i]:
                reason = _loop_failure(mechanism, reach[:, i])
            else:
                reason = _loop_failure(mechanism, reach_design[:, j])
                if reason is None:
                    on_the_way = _loop_failure(mechanism, reach[:, i])
                    reason = "the wheel cannot reach this stroke " + (
                        f"(on the way {on_the_way})" if on_the_way else "(beyond the lower arm's travel)")
            reasons[int(i)] = reason
    return q, ok, reasons


def _newton_states(layout: Layout, rack: np.ndarray, strokes: np.ndarray | None,
                   arm_angles_deg: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, dict]:
    """(states, which assembled, why each other failed) by Newton on the mechanism's named
    closures, along the stroke from the design position (:mod:`.newton`)."""
    mechanism = layout.mechanism
    by_drive = strokes is None
    held = np.radians(np.asarray(arm_angles_deg, dtype=float)) if by_drive else strokes
    roots = (solve_states(mechanism, layout.params(), held, rack, by_drive) if by_drive
             else sweep_states(mechanism, layout.params(), held, rack))
    reasons = {int(i): newton_failure(mechanism, roots.worst[i])
               for i in np.flatnonzero(~roots.converged)}
    return roots.q, roots.converged, reasons


def analyze_points(layout: Layout, rack: np.ndarray, strokes: np.ndarray | None = None,
                   arm_angles_deg: np.ndarray | None = None,
                   quantities: tuple[str, ...] | None = None) -> Analysis:
    """Characteristics at states given pairwise: rack strokes with wheel strokes (mm) or with
    lower-arm angles θ_L (deg).  With ``quantities``, only those characteristics (a target's
    reference layout); an empty tuple: only the states, the failures and the rocker's angle
    (the start of a design NLP)."""
    params, mechanism = layout.params(), layout.mechanism
    rack = np.asarray(rack, dtype=float)
    if rack.size == 0:
        none = np.zeros((mechanism.n_states, 0))
        values = evaluate(mechanism, params, none, rack, quantities)
        _drop_absent(layout, values)
        return Analysis(layout, values, none, rack, [], np.zeros(0, dtype=bool))
    if strokes is not None:
        strokes = np.asarray(strokes, dtype=float)
    if mechanism.has_closed_form:
        q, ok, reasons = _closed_form_states(layout, rack, strokes, arm_angles_deg)
    else:
        q, ok, reasons = _newton_states(layout, rack, strokes, arm_angles_deg)
    failed = {i: Failure(None if strokes is None else float(strokes[i]),
                         None if arm_angles_deg is None else float(arm_angles_deg[i]),
                         float(rack[i]), reason) for i, reason in reasons.items()}
    values = evaluate(mechanism, params, q[:, ok], rack[ok], quantities)
    # The rocker's and the drop link's loops, where the layout has them (closed form too): a
    # part that cannot close blanks its own columns at that state, and the state stays.
    parts: list[Failure] = []
    for group, key in LOOP_REACHES.items():
        if layout.has(group):
            open_link = np.abs(values[key]) > 1
            for k in np.flatnonzero(open_link):
                i = int(np.flatnonzero(ok)[k])
                parts.append(Failure(None if strokes is None else float(strokes[i]),
                                     None if arm_angles_deg is None else float(arm_angles_deg[i]),
                                     float(rack[i]), LINK_FAILURES[group], part=group))
            if open_link.any():
                for name in part_outputs(mechanism, quantities, group):
                    values[name] = np.where(open_link, np.nan, values[name])
    failures = [failed[i] for i in sorted(failed)]      # in state order, as ``ok``
    _drop_absent(layout, values)
    return Analysis(layout, values, q[:, ok], rack[ok], failures, ok, parts)


def analyze(layout: Layout, grid: Grid, quantities: tuple[str, ...] | None = None) -> Analysis:
    """Every characteristic of ``layout`` at every point of ``grid`` that assembles (the roll
    points last, :func:`analyze_rolls`); at the stroke × rack points only ``quantities`` when
    given (:func:`analyze_points`)."""
    n = grid.block_size
    along = "arm_angles_deg" if grid.by == "lower_arm_angle" else "strokes"
    block = analyze_points(layout, grid.point_racks[:n], quantities=quantities,
                           **{along: grid.point_strokes[:n]})
    if not len(grid.rolls):
        return block
    rolls = analyze_rolls(layout, grid.rolls)
    values = {k: np.concatenate([v, rolls.values[k]]) for k, v in block.values.items()}
    return Analysis(layout, values, np.hstack([block.q, rolls.q]),
                    np.concatenate([block.rack, rolls.rack]), block.failures + rolls.failures,
                    np.concatenate([block.assembled, rolls.assembled]),
                    block.part_failures + rolls.part_failures)


ROLL_TOL = 1e-10      # deg: the roll each wheel's stroke is solved to


def analyze_rolls(layout: Layout, roll_deg: np.ndarray, rack: float = 0.0) -> Analysis:
    """The states whose contact point lies on the ground line rolled by ``roll_deg`` towards
    the corner (its ``roll_angle``): Newton on the wheel stroke with the exact slope of the
    roll angle, from the first-order stroke half track × tan φ."""
    target = np.asarray(roll_deg, dtype=float)
    design = analyze_points(layout, np.array([rack]), strokes=np.zeros(1))
    require_assembled(design)
    strokes = design["half_track"][0] * np.tan(np.radians(target))
    failed: dict[int, str] = {}
    active = np.arange(len(target))
    for _ in range(MAX_NEWTON):
        a = analyze_points(layout, np.full(len(active), rack), strokes=strokes[active])
        for k, f in zip(np.flatnonzero(~a.assembled), a.failures, strict=True):
            failed[int(active[k])] = f.reason
        active = active[a.assembled]
        err = a["roll_angle"] - target[active]
        if np.all(np.abs(err) < ROLL_TOL):
            converged = True
            break
        # d roll_angle / ds from the exact contact-point rates (the model's roll_rate).
        strokes[active] = strokes[active] - np.clip(err / a["roll_rate"], -20.0, 20.0)
    else:
        converged = False
        for k in active[np.abs(err) >= ROLL_TOL]:
            failed[int(k)] = "the wheel cannot reach the rolled ground (no convergence)"
    ok = np.array([i not in failed for i in range(len(target))], dtype=bool)
    # Converged: the last iterate is every state that assembles, already evaluated.
    result = a if converged else analyze_points(layout, np.full(int(ok.sum()), rack),
                                                strokes=strokes[ok])
    result.failures = [Failure(None, None, rack, failed[i], float(target[i])) for i in sorted(failed)]
    result.assembled = ok
    return result


def evaluate(mechanism: Mechanism, params: np.ndarray, q: np.ndarray, rack: np.ndarray,
             quantities: tuple[str, ...] | None = None) -> dict[str, np.ndarray]:
    """Every output of :func:`dwbopt.analysis.functions.state_function` of ``quantities``
    (None: every characteristic) for solved states ``q`` (the mechanism's states × n)."""
    quantities = None if quantities is None else tuple(quantities)
    names = state_function(mechanism, quantities)[0]
    n = q.shape[1]
    angle = mechanism.driving_angle_column
    if n == 0:
        return {name: np.zeros(0) for name in (*names, *([angle] if angle else []), "rack_stroke")}
    raw = np.asarray(mapped(mechanism, quantities, n)(params, q, rack[None, :]))
    values = {name: raw[i] for i, name in enumerate(names)}
    if angle:    # the driving coordinate where it is an angle, in degrees (the DW's θ_L)
        values[angle] = np.degrees(q[mechanism.driving_index])
    values["rack_stroke"] = np.asarray(rack, dtype=float)
    return values


#: Where a layout's own steering travel ends, when nothing else says: at this steer angle, at
#: the rack stroke where the tie rod can no longer reach, or at the search's end.
LOCK_ANGLE_DEG = 40.0
TRAVEL_SEARCH_MM = 150.0


def steering_travel(layout: Layout) -> tuple[float, float]:
    """The rack strokes (mm, 1 mm steps) on either side of 0, at zero wheel stroke, over which
    the linkage assembles and the wheel steers at most :data:`LOCK_ANGLE_DEG`."""
    racks = np.arange(-TRAVEL_SEARCH_MM, TRAVEL_SEARCH_MM + 0.5, 1.0)
    a = analyze(layout, Grid.steering(racks))
    ok = np.zeros(len(racks), dtype=bool)
    ok[np.searchsorted(racks, a.rack)] = np.abs(a["steer_angle"]) <= LOCK_ANGLE_DEG
    centre = int(np.flatnonzero(racks == 0)[0])
    lo = hi = centre
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < len(racks) - 1 and ok[hi + 1]:
        hi += 1
    return float(racks[lo]), float(racks[hi])


def steering_racks(racks: list[float], layout: Layout | None = None) -> np.ndarray:
    """Rack strokes in 1 mm steps over the car's rack travel (``vehicle.rack_travel``, ± from
    centre) when the layout gives it; else over ±max|rack| of the grid; with every rack 0, over
    the layout's own travel (:func:`steering_travel`, ±50 mm when no layout is given)."""
    travel = layout.vehicle.rack_travel if layout is not None else None
    if travel:
        return np.unique(np.concatenate([np.arange(-np.floor(travel), np.floor(travel) + 0.5, 1.0),
                                         [-travel, travel]]))
    reach = max(abs(r) for r in racks)
    if reach:
        return np.arange(-reach, reach + 0.5, 1.0)
    lo, hi = steering_travel(layout) if layout is not None else (-50.0, 50.0)
    return np.arange(lo, hi + 0.5, 1.0)


def steering_count(racks: list[float], layout: Layout | None = None) -> int | None:
    """How many rack strokes :func:`steering_racks` gives, counted without making them (a rack
    of 1e9 mm asked for is refused before its sweep fills the memory); None where the sweep is
    the layout's own travel (at most 2 × :data:`TRAVEL_SEARCH_MM` + 1)."""
    travel = layout.vehicle.rack_travel if layout is not None else None
    if travel:
        return 2 * math.floor(travel) + 1 + (0 if float(travel).is_integer() else 2)
    reach = max(abs(r) for r in racks)
    return math.ceil(2 * reach + 0.5) if reach else None


def steering_sweep(layout: Layout, racks: list[float], arm_mode: bool) -> Analysis:
    """The rack swept over :func:`steering_racks` at zero wheel stroke, or at θ_L = 0 with
    ``arm_mode``, as for the paper's Fig. 16."""
    return analyze(layout, Grid.steering(steering_racks(racks, layout), arm_mode))


def design_values(layout: Layout) -> dict[str, float]:
    """Every output at the design position (wheel stroke 0, rack 0)."""
    a = analyze(layout, Grid([0.0], [0.0]))
    require_assembled(a)
    return {k: float(v[0]) for k, v in a.values.items()}


#: A lever arm shorter than this (a point's distance from the axis it turns about) is a part
#: near dead centre: it assembles, but its ratios run away with the smallest movement.
MIN_LEVER_MM = 5.0
#: The damper's motion ratio (its travel per wheel travel) a real corner keeps within.
MOTION_RATIO_BOUNDS = (0.2, 3.0)


def _arm(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The distance of ``point`` from the line through ``a`` and ``b``."""
    axis = (b - a) / np.linalg.norm(b - a)
    offset = point - a
    return float(np.linalg.norm(offset - np.dot(offset, axis) * axis))


def design_warnings(layout: Layout, design: dict[str, float]) -> list[str]:
    """Parts that assemble but are near singular at the design position (``design``: its
    values, :func:`design_values`): a lever within :data:`MIN_LEVER_MM` of its axis, a motion
    ratio outside :data:`MOTION_RATIO_BOUNDS`, or a part that cannot assemble there at all."""
    hp, out = layout.hardpoints, []
    levers = []
    if layout.has("rocker"):
        levers.append(("rod_inboard", "rocker_axis_a", "rocker_axis_b", "the rocker"))
        if layout.has("anti_roll_bar") and layout.actuation.droplink_on == "rocker":
            levers.append(("droplink_end", "rocker_axis_a", "rocker_axis_b", "the rocker"))
    if layout.has("anti_roll_bar"):
        levers.append(("arb_lever", "arb_axis_a", "arb_axis_b", "the anti-roll bar"))
    for point, a, b, part in levers:
        arm = _arm(hp[point], hp[a], hp[b])
        if arm < MIN_LEVER_MM:
            out.append(f"{point} is {arm:.3g} mm from the axis of {part} ({a}–{b}): a lever "
                       f"shorter than {MIN_LEVER_MM:g} mm is near dead centre")
    for group, key in LOOP_REACHES.items():
        if layout.has(group) and not abs(design.get(key, 0.0)) <= 1:   # NaN: blanked, open
            out.append(f"{LINK_FAILURES[group]}: at the design position")
    ratio = design.get("motion_ratio")
    lo, hi = MOTION_RATIO_BOUNDS
    if ratio is not None and np.isfinite(ratio) and not lo <= abs(ratio) <= hi:
        out.append(f"motion_ratio is {ratio:.4g} at the design position, outside {lo:g}–{hi:g}: "
                   "a damper this far from the wheel's travel is a part near a singular position")
    return out


def steer_at_zero_arm_angle(layout: Layout, racks: list[float]) -> dict[float, float]:
    """The tyre's actual steer angle at θ_L = 0 for each rack stroke (the paper's ch. 4.2);
    none for a mechanism whose driving coordinate is no arm's angle (a five-link's heave held
    is the stroke held, as in ``steering.csv``)."""
    if not layout.mechanism.driving_angle_column:
        return {}
    a = analyze(layout, Grid.steering(np.asarray(racks, float), arm_angle=True))
    return {float(r): round(float(s), 9) + 0.0 for r, s in zip(a.rack, a["steer_angle"], strict=True)}


def require_assembled(analysis: Analysis) -> None:
    """Raise a GeometryError naming every state that could not be assembled."""
    if analysis.failures:
        first = analysis.failures[0].describe()
        more = len(analysis.failures) - 1
        tail = f" (and {more} more state{'s' if more > 1 else ''})" if more else ""
        raise GeometryError(f"{analysis.layout.name}: cannot assemble at {first}{tail}")


def upright_table(layout: Layout) -> dict[str, float]:
    """The upright dimensions in the spindle frame (ch. 3.4.3)."""
    names, function = upright_function()
    vals = np.asarray(function(layout.params())).ravel()
    return dict(zip(names, vals.tolist(), strict=True))
