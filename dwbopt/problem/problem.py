"""The design problem as plain data: what may move, within which box, over which grid, to
what end.

A :class:`Problem` is built, copied and varied in Python (``problem.regrid(...)``,
``dataclasses.replace``) and validated when it is made; it does no numerics.  A target
given by a reference layout (:class:`LayoutReference`) stays declarative until the problem is
transcribed (:mod:`dwbopt.nlp.transcription`).  Reading problem files is the io layer's
business (:mod:`dwbopt.io.problem_file`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import PurePath
from types import MappingProxyType

import numpy as np

from ..characteristics.catalogue import (
    AXLE_QUANTITY_NAMES,
    COMPLIANCE_NAMES,
    QUANTITY_NAMES,
    parse_load_name,
    unavailable,
    wrong_states,
)
from ..errors import LinkageError, ProblemError, did_you_mean
from ..model.checks import check_linkage
from ..model.envelopes import is_packaging_name
from ..model.layout import Layout
from ..model.parameters import AXES, BUSHED_PICKUPS, CORNER, POINT_NAMES, is_rate
from ..model.points import allowed_points
from .grid import Grid, SelectionError
from .load_cases import LoadSet
from .tolerances import STACKS, Tolerances

#: How a target's squared deviations are summed over its points (see Target).
NORMALISE = ("sum", "mean")

#: Start values may sit this far outside their bounds (mm) and still count as inside.
BOUND_SLACK = 1e-9

#: IPOPT options a problem may set, with their types.
SOLVER_OPTIONS = {"tol": float, "max_iter": int, "acceptable_tol": float, "constr_viol_tol": float,
                  "hessian_approximation": str, "mu_strategy": str, "linear_solver": str,
                  "print_level": int, "max_cpu_time": float, "nlp_scaling_method": str,
                  "bound_push": float, "bound_frac": float}
#: IPOPT's own limits on those options (checked before anything is built): the allowed texts,
#: or (lowest, highest, lowest included) for numbers.
SOLVER_LIMITS: dict[str, tuple | frozenset] = {
    "tol": (0.0, float("inf"), False), "acceptable_tol": (0.0, float("inf"), False),
    "constr_viol_tol": (0.0, float("inf"), False), "max_cpu_time": (0.0, float("inf"), False),
    "bound_push": (0.0, float("inf"), False), "bound_frac": (0.0, 0.5, False),
    "max_iter": (0, 2**31 - 1, True), "print_level": (0, 12, True),
    "hessian_approximation": frozenset({"exact", "limited-memory"}),
    "mu_strategy": frozenset({"monotone", "adaptive"}),
    "nlp_scaling_method": frozenset({"none", "user-scaling", "gradient-based", "equilibration-based"}),
    # CasADi's IPOPT ships MUMPS; the HSL solvers (ma27, ma57, ...) need a library it lacks.
    "linear_solver": frozenset({"mumps"}),
}


def solver_option_error(key: str, value: object) -> str | None:
    """Why ``value`` is not a valid IPOPT ``key``, or None."""
    kind, limit = SOLVER_OPTIONS[key], SOLVER_LIMITS[key]
    if kind is str:
        if not isinstance(value, str) or value not in limit:
            extra = " (the HSL solvers are not installed)" if key == "linear_solver" else ""
            return f"{value!r} is not one of {', '.join(sorted(limit))}{extra}"
        return None
    if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
        return f"expected a whole number, got {value!r}"
    if kind is float and (isinstance(value, bool) or not isinstance(value, (int, float))):
        return f"expected a number, got {value!r}"
    lo, hi, closed = limit
    if not ((lo <= value if closed else lo < value) and value <= hi):
        left = "[" if closed else "("
        return f"{value:g} is outside IPOPT's range {left}{lo:g}, {hi:g}]"
    return None


def coordinate_error(name: str) -> str | None:
    """Why ``name`` is not a hardpoint coordinate ``point.axis`` (or a bushing's rate,
    ``bushings.PICKUP.radial`` or ``.axial``), or None when it is one."""
    if is_rate(name):
        return None
    if isinstance(name, str) and name.startswith("bushings."):
        return ("expected a bushing's rate 'bushings.PICKUP.radial' or '.axial', PICKUP one of "
                + ", ".join(BUSHED_PICKUPS))
    if not isinstance(name, str) or name.count(".") != 1:
        return "expected a coordinate 'point.x', 'point.y' or 'point.z'"
    point, axis = name.split(".")
    if point not in POINT_NAMES:
        hint = did_you_mean(point, POINT_NAMES).replace("'?", f".{axis}'?")
        return f"'{point}' is not a hardpoint{hint}"
    if axis not in AXES:
        return f"'{axis}' is not an axis (x, y or z)"
    return None


@dataclass(frozen=True)
class FreeCoordinate:
    """A hardpoint coordinate ``point.axis`` that the solver may move within [lower, upper] mm,
    starting from ``start`` (None: its value in the start layout)."""

    name: str
    lower: float
    upper: float
    start: float | None = None

    @classmethod
    def around(cls, name: str, start: float, within: float) -> FreeCoordinate:
        """Free within ±``within`` mm of ``start``, starting there."""
        return cls(name, start - within, start + within, start)

    @property
    def index(self) -> int:
        """Its index in the model's parameter vector."""
        return CORNER.index(self.name)

    @property
    def unit(self) -> str:
        """mm, or N/mm for a bushing's rate."""
        return "N/mm" if is_rate(self.name) else "mm"

    @property
    def label(self) -> str:
        """Its name, with the unit where it is no length (for tables in mm)."""
        return f"{self.name} [N/mm]" if is_rate(self.name) else self.name


def _values(value: float | Sequence[float] | None) -> list[float] | None:
    if value is None:
        return None
    if isinstance(value, (int, float)):
        return [float(value)]
    return [float(v) for v in value]


@dataclass(frozen=True)
class Selection:
    """Grid points chosen by stroke and rack values; None means all.  A single number or a
    list, as in a problem file."""

    stroke: float | tuple[float, ...] | None = None
    rack: float | tuple[float, ...] | None = None
    roll: float | tuple[float, ...] | None = None   # roll points instead (deg)

    def __post_init__(self) -> None:
        for key in ("stroke", "rack", "roll"):
            v = getattr(self, key)
            if v is not None and not isinstance(v, (int, float)):
                object.__setattr__(self, key, tuple(float(x) for x in v))

    def indices(self, grid: Grid) -> np.ndarray:
        """Point indices on ``grid``, rack by rack, strokes in the given order; or the roll
        points named by ``roll``."""
        return grid.select(_values(self.stroke), _values(self.rack), _values(self.roll))

    @property
    def label(self) -> str:
        def text(v):
            return f"{v:g}" if isinstance(v, (int, float)) else "[" + ", ".join(f"{x:g}" for x in v) + "]"

        if self.roll is not None:
            return f"roll {text(self.roll)}"
        label_s = "all strokes" if self.stroke is None else f"stroke {text(self.stroke)}"
        label_r = "all racks" if self.rack is None else f"rack {text(self.rack)}"
        return f"{label_s}, {label_r}"


@dataclass(frozen=True)
class LayoutReference:
    """A target given as another layout's values at the same grid points."""

    layout: Layout
    label: str = ""     # how it was named (a file name), for reports

    @property
    def source(self) -> str:
        return f"layout {self.label or self.layout.name}"


@dataclass(frozen=True)
class Target:
    """A least-squares term over the selected points: weight · Σ (value − target)² with
    ``normalise="sum"``, weight · mean (value − target)² with ``"mean"`` (so that the balance
    between targets does not move with the grid spacing); None takes the problem's."""

    quantity: str
    target: float | tuple[float, ...] | LayoutReference
    selection: Selection = field(default_factory=Selection)
    weight: float = 1.0
    normalise: str | None = None
    group: str = "main"     # the goal it belongs to, for Pareto fronts between two goals

    def __post_init__(self) -> None:
        if not isinstance(self.target, (int, float, LayoutReference)):
            object.__setattr__(self, "target", tuple(float(v) for v in self.target))

    def factor(self, n_points: int, default: str) -> float:
        """What multiplies Σ (value − target)² in the objective."""
        mode = self.normalise or default
        return self.weight / n_points if mode == "mean" else self.weight

    @property
    def source(self) -> str:
        """How the target was given, for the report."""
        if isinstance(self.target, LayoutReference):
            return self.target.source
        if isinstance(self.target, tuple):
            return "list"
        return f"{self.target:g}"


@dataclass(frozen=True)
class ProblemReference:
    """A layout given as the solution of another problem (solved when it is needed)."""

    problem: Problem
    label: str = ""


@dataclass(frozen=True)
class Pareto:
    """A Pareto front between two target groups: minimise the targets of ``between[0]`` with
    those of ``between[1]`` held at or below ε, over ``points`` values of ε; ``show`` marks
    other layouts (given, or as another problem's solution) on the front's figure."""

    between: tuple[str, str]
    points: int = 11
    show: tuple[LayoutReference | ProblemReference, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "between", tuple(self.between))
        object.__setattr__(self, "show", tuple(self.show))


def check_pareto(pareto: Pareto, groups: set[str], whose: str = "",
                 shows: bool = True) -> None:
    """A Pareto block against the target ``groups`` of its problem (``whose``: which targets
    those are, for the messages, " of the axles or the car"): two different groups that name
    targets and hold every target, other layouts shown only where ``shows``, 2–200 points."""
    if len(pareto.between) != 2 or pareto.between[0] == pareto.between[1]:
        raise ProblemError(("pareto", "between"), "names two different target groups")
    for i, name in enumerate(pareto.between):
        if name not in groups:
            raise ProblemError(("pareto", "between", i), f"no target{whose} is in group '{name}'"
                               f"{did_you_mean(name, sorted(groups))}")
    others = sorted(groups - set(pareto.between))
    if others:
        every = whose.replace(" or ", " and ")
        raise ProblemError(("pareto", "between"), f"the targets of group '{others[0]}' would "
                           f"belong to neither side of the front: put every target{every} in "
                           "one of the two groups")
    if pareto.show and not shows:
        raise ProblemError(("pareto", "show"), "a car's front shows no other layouts")
    if not 2 <= pareto.points <= 200:
        raise ProblemError(("pareto", "points"), f"between 2 and 200 points, got {pareto.points}")


@dataclass(frozen=True)
class Constraint:
    """A hard bound lower ≤ value ≤ upper at every selected point (None: no bound there)."""

    quantity: str
    selection: Selection = field(default_factory=Selection)
    lower: float | None = None
    upper: float | None = None


def _rebuild(cls: type, fields: dict):
    return cls(**fields)


@dataclass(frozen=True)
class Problem:
    """A design problem.  ``start`` is the start layout with any held changes (``fixed``,
    reported as "set and held") already applied."""

    name: str
    start: Layout
    free: tuple[FreeCoordinate, ...]
    grid: Grid
    targets: tuple[Target, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    solver: Mapping[str, object] = field(default_factory=dict)
    fixed: Mapping[str, float] = field(default_factory=dict)
    description: str = ""
    source: str = ""    # the problem file, if it came from one
    normalise: str = "sum"   # the targets' default: "sum" or "mean" (see Target)
    pareto: Pareto | None = None
    #: With tolerances, every hard constraint holds at its linear tolerance stack (``robust``).
    tolerances: Tolerances | None = None
    robust: str = "worst_case"
    #: Among equally good layouts, the one nearest the start: the objective gains
    #: ``minimise_movement × (the start's objective, or 1 without one) × the mean over the free
    #: coordinates of (move / box width)²`` (:func:`dwbopt.nlp.transcription.movement_term`).
    minimise_movement: float = 0.0
    #: The load cases (and members' sections) that load quantities
    #: (``MEMBER.KIND@CASE``, :func:`dwbopt.characteristics.catalogue.parse_load_name`) refer to.
    loads: LoadSet | None = None
    #: Rounds of grid refinement: while a packaging limit holds at the grid points and fails
    #: between them (the dense sweep after a solve), its worst state joins the grid and the
    #: problem is solved again (0: the report only says so).
    refine_grid: int = 0

    def __post_init__(self) -> None:
        for key in ("free", "targets", "constraints"):
            object.__setattr__(self, key, tuple(getattr(self, key)))
        # A free coordinate's own start value moves the start layout (it is not "set and held").
        starts = {f.name: f.start for f in self.free
                  if f.start is not None and coordinate_error(f.name) is None}
        if starts:
            object.__setattr__(self, "start", self.start.with_coordinates(starts))
        if isinstance(self.refine_grid, bool) or not (isinstance(self.refine_grid, int)
                                                      and 0 <= self.refine_grid <= 10):
            raise ProblemError(("refine_grid",), f"{self.refine_grid!r} is not a number of rounds "
                               "(a whole number from 0 to 10)")
        if self.normalise not in NORMALISE:
            raise ProblemError(("normalise",), f"'{self.normalise}' is not one of {', '.join(NORMALISE)}")
        if not (np.isfinite(self.minimise_movement) and self.minimise_movement >= 0):
            raise ProblemError(("minimise_movement",), f"{self.minimise_movement:g} is not a weight "
                               "(a number ≥ 0, or true for 1e-4)")
        object.__setattr__(self, "solver", MappingProxyType(dict(self.solver)))
        object.__setattr__(self, "fixed", MappingProxyType(dict(self.fixed)))
        self._check_start()
        self._check_free()
        for i, t in enumerate(self.targets):
            self._check_target(("targets", i), t)
        for i, c in enumerate(self.constraints):
            self._check_constraint(("constraints", i), c)
        if not self.targets and not self.constraints:
            raise ProblemError((), "has neither targets nor constraints; nothing to design for")
        if self.pareto is not None:
            self._check_pareto(self.pareto)
        self._check_robust()
        self._check_solver()

    # -- validation: every fault a ProblemError naming the field as a problem file would ----

    def _check_robust(self) -> None:
        if self.robust not in STACKS:
            raise ProblemError(("robust",), f"'{self.robust}' is not one of {', '.join(STACKS)}")
        if self.tolerances is None:
            return
        if not self.constraints:
            raise ProblemError(("tolerances",), "a robust design holds hard constraints at their "
                               "tolerance stack, and the problem has no constraints")
        for i, c in enumerate(self.constraints):
            # Each side of the car is built to its own tolerances: an axle quantity's stack
            # would need both corners' deviations, which the robust rows do not model.
            if c.quantity in AXLE_QUANTITY_NAMES:
                raise ProblemError(("constraints", i, "quantity"), f"'{c.quantity}' is an axle "
                                   "quantity; robust constraints are on corner quantities")
            if np.any(c.selection.indices(self.grid) >= self.grid.block_size):
                raise ProblemError(("constraints", i), "selects roll points; robust constraints "
                                   "are at stroke × rack points (give stroke or rack)")
        missing = [n for n in self.tolerances.names if n.split(".")[0] not in self.start.hardpoints]
        if missing:
            raise ProblemError(("tolerances", missing[0]), f"the layout has no "
                               f"{missing[0].split('.')[0]}")

    @property
    def robust_rows(self) -> bool:
        """Whether the hard constraints hold at their tolerance stacks."""
        return self.tolerances is not None

    def _check_start(self) -> None:
        try:
            check_linkage(self.start)
        except LinkageError as exc:
            raise ProblemError(("start (after set)", exc.point), exc.reason) from None

    def _check_free(self) -> None:
        if not self.free:
            raise ProblemError(("design",), "frees no coordinate; nothing to design")
        seen: set[str] = set()
        for f in self.free:
            kp = ("design", f.name)
            why = coordinate_error(f.name)
            if why:
                raise ProblemError(kp, why)
            point = f.name.split(".")[0]
            if is_rate(f.name):
                if f.name not in self.start.bushing_rates:
                    raise ProblemError(kp, "the start layout has no such bushing given by radial "
                                       "and axial rates (its compliance: block)")
                if not f.lower > 0:
                    raise ProblemError(kp, f"a rate's lower bound must be positive, got {f.lower:g}")
            elif point not in self.start.hardpoints:
                kind = self.start.corner_type.replace("_", "-")
                why = (f"a {kind} corner has no such point" if point not in
                       allowed_points(self.start.corner_type) else "its part's points are left out")
                raise ProblemError(kp, f"the layout has no {point} ({why})")
            if self.start.other is not None:
                raise ProblemError(kp, "the start layout is an asymmetric axle (corners: left, "
                                   "right); a design moves one corner and its mirror image, so "
                                   "start from a layout with one 'corner:'")
            if f.name in self.fixed:
                raise ProblemError(kp, f"{f.name} is both set (held fixed) and free")
            if f.name in seen:
                raise ProblemError(kp, f"{f.name} is freed twice")
            seen.add(f.name)
            if not (np.isfinite(f.lower) and np.isfinite(f.upper)):
                raise ProblemError(kp, "packaging bounds must be finite numbers")
            if f.lower > f.upper:
                raise ProblemError(kp, f"min {f.lower:g} is greater than max {f.upper:g}")
            value0 = self.start.coordinate(f.name)
            if not f.lower - BOUND_SLACK <= value0 <= f.upper + BOUND_SLACK:
                raise ProblemError(kp, f"the start value {value0:g} {f.unit} lies outside the bounds "
                                   f"[{f.lower:g}, {f.upper:g}]")

    def _indices(self, keypath: tuple, selection: Selection) -> np.ndarray:
        for axis in ("stroke", "rack", "roll"):
            if getattr(selection, axis) == ():
                raise ProblemError(keypath + (axis,), "an empty list selects no grid point; leave "
                                   "the key out to select every one")
        if selection.roll is not None and (selection.stroke is not None or selection.rack is not None):
            raise ProblemError(keypath + ("roll",), "selects roll points, which have no stroke or "
                               "rack of their own: give either roll or stroke/rack")
        try:
            return selection.indices(self.grid)
        except SelectionError as exc:
            given = getattr(selection, exc.axis)
            where = keypath + (exc.axis,)
            if isinstance(given, tuple):
                where += (given.index(exc.value),)
            raise ProblemError(where, str(exc)) from None

    def _check_load_quantity(self, keypath: tuple, name: str, selection: Selection) -> None:
        member, kind, case = parse_load_name(name)
        where = keypath + ("quantity",)
        if self.loads is None:
            raise ProblemError(where, f"{name} is a load: the problem needs a 'loads:' block "
                               "with its cases")
        if case not in self.loads.case_names:
            raise ProblemError(where, f"'{case}' is not a load case of the problem"
                               f"{did_you_mean(case, self.loads.case_names)}")
        if kind.endswith("_utilisation") and member not in dict(self.loads.sections):
            raise ProblemError(where, f"{kind} needs a section for {member} (the loads' "
                               "'members:' block)")
        if (selection.roll is not None and self.start.has("anti_roll_bar")
                and self.start.actuation.bar_rate is None):
            raise ProblemError(keypath + ("roll",), "a load at roll points needs the anti-roll "
                               "bar's rate (the start layout's anti_roll_bar.rate, N·mm/deg): "
                               "in roll the bar carries load")
        if self.tolerances is not None:
            raise ProblemError(where, "a robust (toleranced) limit on a load is not built: "
                               "loads take nominal limits only")

    def _check_packaging_quantity(self, keypath: tuple, name: str) -> None:
        # The members come from the mechanism's load path (CasADi): imported only when asked.
        from ..model.clearance import packaging

        where = keypath + ("quantity",)
        if self.start.envelopes is None:
            raise ProblemError(where, f"{name} is a packaging quantity: the start layout needs "
                               "an 'envelopes:' block (its corner's members, rim, chassis ...)")
        try:
            pack = packaging(self.start)
        except ValueError as exc:
            raise ProblemError(("start", "envelopes"), str(exc)) from None
        known = pack.quantities
        if pack.canonical(name) not in known:
            raise ProblemError(where, f"'{name}' is not a packaging quantity of this corner"
                               f"{did_you_mean(name, known)}")
        if self.tolerances is not None:
            raise ProblemError(where, "a robust (toleranced) packaging limit is not built: "
                               "packaging takes nominal limits only")

    def _check_quantity(self, keypath: tuple, name: str, selection: Selection) -> None:
        if parse_load_name(name) is not None:
            self._check_load_quantity(keypath, name, selection)
            return
        if is_packaging_name(name):
            self._check_packaging_quantity(keypath, name)
            return
        if name in COMPLIANCE_NAMES:
            if self.start.compliance is None:
                raise ProblemError(keypath + ("quantity",), f"{name} is a compliance: the start "
                                   "layout needs a 'compliance:' block (its bushings and "
                                   "compliant members)")
            if self.tolerances is not None:
                raise ProblemError(keypath + ("quantity",), "a robust (toleranced) limit on a "
                                   "compliance is not built: compliances take nominal limits")
            return
        names = QUANTITY_NAMES + AXLE_QUANTITY_NAMES + COMPLIANCE_NAMES
        if name not in names:
            raise ProblemError(keypath + ("quantity",), f"'{name}' is not a characteristic"
                               f"{did_you_mean(name, names)}")
        wrong = wrong_states(name, selection.roll is not None)
        if wrong:
            raise ProblemError(keypath + (wrong[0],), wrong[1])
        why = unavailable(name, self.start)
        if why:
            raise ProblemError(keypath + ("quantity",), f"{name} cannot be a target or "
                               f"constraint here: {why}")

    def _check_target(self, kp: tuple, t: Target) -> None:
        self._check_quantity(kp, t.quantity, t.selection)
        if t.quantity == "clearance.min":
            raise ProblemError(kp + ("quantity",), "the least clearance of all pairs is no smooth "
                               "target (it jumps between pairs): target a pair, or constrain "
                               "clearance.min")
        if is_packaging_name(t.quantity) and isinstance(t.target, LayoutReference):
            raise ProblemError(kp + ("target",), "a packaging target is a number (or one per "
                               "point), not another layout's")
        if parse_load_name(t.quantity) is not None and isinstance(t.target, LayoutReference):
            raise ProblemError(kp + ("target",), "a load's target is a number (or one per "
                               "point), not another layout's loads")
        if t.normalise is not None and t.normalise not in NORMALISE:
            raise ProblemError(kp + ("normalise",), f"'{t.normalise}' is not one of {', '.join(NORMALISE)}")
        n = len(self._indices(kp, t.selection))
        if not t.weight >= 0:
            raise ProblemError(kp + ("weight",), f"must not be negative, got {t.weight:g}")
        if isinstance(t.target, tuple) and len(t.target) != n:
            raise ProblemError(kp + ("target",),
                               f"lists {len(t.target)} values for {n} selected grid points")

    def _check_pareto(self, pareto: Pareto) -> None:
        check_pareto(pareto, {t.group for t in self.targets})

    def _check_constraint(self, kp: tuple, c: Constraint) -> None:
        self._check_quantity(kp, c.quantity, c.selection)
        self._indices(kp, c.selection)
        if c.lower is None and c.upper is None:
            raise ProblemError(kp, "needs 'min', 'max' or both")
        if c.lower is not None and c.upper is not None and c.lower > c.upper:
            raise ProblemError(kp, f"min {c.lower:g} is greater than max {c.upper:g}")

    def _check_solver(self) -> None:
        for key, value in self.solver.items():
            if key not in SOLVER_OPTIONS:
                raise ProblemError(("solver", key),
                                   f"unknown IPOPT option{did_you_mean(key, SOLVER_OPTIONS, True)}")
            why = solver_option_error(key, value)
            if why:
                raise ProblemError(("solver", key), why)

    # -- derived --------------------------------------------------------------------------

    @property
    def n_points(self) -> int:
        return self.grid.size

    @property
    def origin(self) -> str:
        """How reports name the problem: its file's name, or its name if built in Python."""
        return PurePath(self.source).name if self.source else self.name

    def __reduce__(self):
        """Pickled as its fields (read-only mappings do not pickle), for worker processes; the
        start is the one before the free coordinates' own start values were applied (they
        apply again)."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        fields["solver"], fields["fixed"] = dict(self.solver), dict(self.fixed)
        return (_rebuild, (type(self), fields))

    def start_values(self) -> np.ndarray:
        """The free coordinates' values in the start layout."""
        return np.array([self.start.coordinate(f.name) for f in self.free])

    def regrid(self, strokes: object | None = None, racks: object | None = None,
               rolls: object | None = None) -> Problem:
        """The same problem on other stroke, rack and/or roll values (selections must still
        hit)."""
        return dataclasses.replace(self, grid=self.grid.regrid(strokes, racks, rolls))

    @property
    def axle_points(self) -> np.ndarray:
        """The grid points where a target or constraint asks for an axle quantity, or for a
        load at a roll point of a corner with an anti-roll bar (the bar twisted between the
        wheels): there the NLP carries the opposite corner too (sorted point indices)."""
        points: set[int] = set()
        bar = self.start.has("anti_roll_bar")
        for item in (*self.targets, *self.constraints):
            rolled_load = (bar and item.selection.roll is not None
                           and parse_load_name(item.quantity) is not None)
            if item.quantity in AXLE_QUANTITY_NAMES or rolled_load:
                points.update(int(j) for j in item.selection.indices(self.grid))
        return np.array(sorted(points), dtype=int)

    def replace(self, **changes: object) -> Problem:
        return dataclasses.replace(self, **changes)
