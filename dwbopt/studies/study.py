"""Studies: layouts as given and layouts solved from design problems, compared on the figures
a study file names, and judged against an optional reference layout to beat.

A :class:`Figure` is one number per layout: a quantity at chosen states, reduced by a
:data:`MEASURES` statistic, optionally as the difference from another layout's values at the
same states, with a sense of better (smaller, larger, or nearer a target).  A :class:`Spread`
is one number for the whole study: how far the layouts' curves of a quantity part at equal
values of another (the paper's Fig. 16 finding is one).  Nothing here knows of any car.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..analysis.analyze import Analysis, analyze, require_assembled
from ..analysis.axle import analyze_at
from ..analysis.compare import Comparison, compare
from ..characteristics.catalogue import AXLE_QUANTITY_NAMES, BY_NAME
from ..model.layout import Layout
from ..nlp.solution import Solution, solve
from ..problem.grid import Grid
from ..problem.problem import Problem
from .outcome import SolveOutcome, complete

#: How a figure reduces a quantity's values over its states to one number.
MEASURES = {
    "value": ("", lambda v: float(v[0])),
    "max": ("max", lambda v: float(np.max(v))),
    "min": ("min", lambda v: float(np.min(v))),
    "max_abs": ("max abs", lambda v: float(np.max(np.abs(v)))),
    "mean": ("mean", lambda v: float(np.mean(v))),
    "rms": ("RMS", lambda v: float(np.sqrt(np.mean(v**2)))),
    "range": ("range", lambda v: float(np.ptp(v))),
}
#: What ``better`` may say besides a target value.
SENSES = ("smaller", "larger")
#: The state variables a spread may be taken along, besides a catalogue quantity.
STATE_AXES = ("wheel_stroke", "rack_stroke")
SPREAD_SAMPLES = 200


@dataclass(frozen=True)
class States:
    """Where a figure is evaluated: a stroke (or θ_L) × rack grid, or roll points."""

    strokes: tuple[float, ...] = (0.0,)
    racks: tuple[float, ...] = (0.0,)
    by: str = "wheel_stroke"            # or "lower_arm_angle": ``strokes`` are θ_L in degrees
    rolls: tuple[float, ...] = ()       # degrees of body roll, at rack 0; instead of the grid

    @property
    def grid(self) -> Grid:
        if self.rolls:
            return Grid([0.0], [0.0], rolls=self.rolls)
        return Grid(self.strokes, self.racks, self.by)

    @property
    def size(self) -> int:
        return len(self.rolls) or len(self.strokes) * len(self.racks)

    def describe(self) -> str:
        """E.g. "stroke -60…60 mm, rack 0 mm", "lower-arm angle 0 deg, rack -50…50 mm"."""
        def axis(values: tuple[float, ...], unit: str) -> str:
            if len(values) == 1:
                return f"{values[0]:g} {unit}"
            return f"{min(values):g}…{max(values):g} {unit}"
        if self.rolls:
            return f"roll {axis(self.rolls, 'deg')}"
        what = ("lower-arm angle", "deg") if self.by == "lower_arm_angle" else ("stroke", "mm")
        return f"{what[0]} {axis(self.strokes, what[1])}, rack {axis(self.racks, 'mm')}"


def values_at(layout: Layout, quantity: str, states: States) -> np.ndarray:
    """``quantity`` of ``layout`` at every state, in grid order; raises GeometryError naming
    the first state that cannot be assembled."""
    grid = states.grid
    if states.rolls:
        a = analyze_at(layout, grid, np.arange(grid.block_size, grid.size),
                       quantity in AXLE_QUANTITY_NAMES)
    elif quantity in AXLE_QUANTITY_NAMES:
        a = analyze_at(layout, grid, np.arange(grid.size), axle=True)
    else:
        a = analyze(layout, grid)
    require_assembled(a)
    return np.asarray(a[quantity], dtype=float)


@dataclass(frozen=True)
class Figure:
    """One number per layout: ``measure`` of ``quantity`` over ``states``, of its difference
    from layout ``versus`` when given; ``better`` is "smaller", "larger", a target value, or
    None for a figure that is reported but not judged."""

    key: str
    quantity: str
    states: States = field(default_factory=States)
    measure: str = "value"
    versus: str | None = None
    better: str | float | None = "smaller"
    label: str = ""

    def __post_init__(self) -> None:
        if self.quantity not in BY_NAME:
            raise ValueError(f"unknown quantity {self.quantity!r}")
        if self.measure not in MEASURES:
            raise ValueError(f"measure must be one of {', '.join(MEASURES)}, got {self.measure!r}")
        if self.measure == "value" and self.states.size != 1:
            raise ValueError("measure 'value' needs exactly one state; over several states say "
                             "which statistic (" + ", ".join(m for m in MEASURES if m != "value") + ")")
        if isinstance(self.better, str) and self.better not in SENSES:
            raise ValueError(f"better must be smaller, larger or a target value, got {self.better!r}")

    @property
    def unit(self) -> str:
        return BY_NAME[self.quantity].unit_text

    @property
    def title(self) -> str:
        """The figure's row label: the file's, or one made from its definition."""
        if self.label:
            return self.label
        what = self.quantity.replace("_", " ")
        if self.versus:
            what = f"{what} − {self.versus}'s"
        word = MEASURES[self.measure][0]
        head = f"max |{what}|" if self.measure == "max_abs" else f"{word} of {what}" if word else what
        unit = f" [{self.unit}]" if self.unit else ""
        return f"{head}, {self.states.describe()}{unit}"

    @property
    def sense(self) -> str:
        """How the report says what is better."""
        if self.better is None:
            return "reported"
        if isinstance(self.better, str):
            return self.better
        return f"nearer {self.better:g}"

    def value(self, values: np.ndarray, versus: np.ndarray | None = None) -> float:
        return MEASURES[self.measure][1](values if versus is None else values - versus)

    def at_least_as_good(self, mine: float, theirs: float) -> bool:
        """Whether ``mine`` is no worse than ``theirs`` (1e-9 of slack for round-off)."""
        if self.better == "smaller":
            return mine <= theirs + 1e-9
        if self.better == "larger":
            return mine >= theirs - 1e-9
        return abs(mine - float(self.better)) <= abs(theirs - float(self.better)) + 1e-9


@dataclass(frozen=True)
class Spread:
    """How far the layouts' ``quantity`` differs at equal ``along`` (a quantity, or the state
    variable ``wheel_stroke`` / ``rack_stroke``), over the range of ``along`` all layouts reach
    at ``states``."""

    key: str
    quantity: str
    along: str
    states: States

    @property
    def title(self) -> str:
        unit = BY_NAME[self.quantity].unit_text
        return (f"largest difference of {self.quantity.replace('_', ' ')} between the layouts at "
                f"equal {self.along.replace('_', ' ')}, {self.states.describe()}"
                + (f" [{unit}]" if unit else ""))


@dataclass
class Entry:
    """A layout of the study: given, or the solution of a design problem."""

    label: str
    layout: Layout
    problem: Problem | None = None
    folder: str = ""                  # where the solve is written, for a solved layout
    solution: Solution | None = None
    outcome: SolveOutcome | None = None   # the solve with what its report shows


@dataclass(frozen=True)
class Study:
    """Layouts (``layouts``: label → layout) and design problems (``problems``: label →
    (problem, folder)) compared on ``figures``; each solved layout (or, with no problems,
    each other layout) is judged against ``reference`` when it is given."""

    name: str
    layouts: dict[str, Layout]
    problems: dict[str, tuple[Problem, str]]
    figures: tuple[Figure, ...]
    spreads: tuple[Spread, ...] = ()
    reference: str | None = None
    states: Grid | None = None         # the comparison's states; None: compare's default
    title: str = ""
    description: str = ""
    source: str = ""

    @property
    def labels(self) -> list[str]:
        return list(self.layouts) + list(self.problems)

    def __post_init__(self) -> None:
        labels = self.labels
        if len(set(labels)) != len(labels):
            raise ValueError("a layout and a problem share a label")
        if not labels:
            raise ValueError("a study needs at least one layout or problem")
        if self.reference is not None and self.reference not in labels:
            raise ValueError(f"reference {self.reference!r} is none of the study's layouts")
        for f in self.figures:
            if f.versus is not None and f.versus not in labels:
                raise ValueError(f"figure {f.key}: versus {f.versus!r} is none of the study's layouts")


@dataclass
class StudyResult:
    study: Study
    entries: list[Entry]
    comparison: Comparison
    figures: dict[str, dict[str, float]]        # figure key → label → value
    spreads: dict[str, float]                   # spread key → value
    verdicts: dict[str, dict[str, bool]]        # judged label → figure key → at least as good

    @property
    def judged(self) -> list[str]:
        return list(self.verdicts)

    @property
    def solutions(self) -> list[Entry]:
        return [e for e in self.entries if e.solution is not None]

    def worse(self, label: str) -> list[str]:
        """Titles of the figures on which layout ``label`` is worse than the reference."""
        by_key = {f.key: f for f in self.study.figures}
        return [by_key[k].title for k, ok in self.verdicts.get(label, {}).items() if not ok]

    @property
    def failures(self) -> list[str]:
        """What makes the study fail: a solve that did not verify, a judged layout worse than
        the reference.  Empty when the study met its aim."""
        out = [f"{e.label}: {e.solution.message}" for e in self.solutions if not e.solution.verified]
        for label in self.judged:
            if self.worse(label):
                out.append(f"{label} is worse than {self.study.reference} on "
                           + "; ".join(self.worse(label)))
        return out


def spread(layouts: list[Layout], s: Spread) -> float:
    """:class:`Spread` ``s`` over ``layouts``: each curve of ``quantity`` against ``along``
    interpolated onto the common range, and the largest difference between any two."""
    curves = []
    for layout in layouts:
        a = analyze(layout, s.states.grid)
        require_assembled(a)
        x = _along(a, s.along)
        order = np.argsort(x)
        curves.append((x[order], np.asarray(a[s.quantity], float)[order]))
    lo, hi = max(c[0][0] for c in curves), min(c[0][-1] for c in curves)
    if not lo < hi:
        raise ValueError(f"spread {s.key}: the layouts share no range of {s.along}")
    x = np.linspace(lo, hi, SPREAD_SAMPLES)
    return float(np.max(np.ptp([np.interp(x, cx, cy) for cx, cy in curves], axis=0)))


def _along(a: Analysis, along: str) -> np.ndarray:
    return np.asarray(a.rack if along == "rack_stroke" else a[along], dtype=float)


def evaluate(study: Study, entries: list[Entry]) -> StudyResult:
    """The study's figures, spreads and verdicts for layouts already at hand (a solved entry
    carries its solution's layout)."""
    layouts = {e.label: e.layout for e in entries}
    comparison = compare(list(layouts.values()), list(layouts),
                         **({"grid": study.states} if study.states is not None else {}))
    figures: dict[str, dict[str, float]] = {}
    for f in study.figures:
        raw = {label: values_at(layout, f.quantity, f.states) for label, layout in layouts.items()}
        versus = raw[f.versus] if f.versus else None
        figures[f.key] = {label: f.value(v, versus) for label, v in raw.items()}
    spreads = {s.key: spread(list(layouts.values()), s) for s in study.spreads}
    verdicts: dict[str, dict[str, bool]] = {}
    if study.reference is not None:
        solved = [e.label for e in entries if e.problem is not None]
        judged = solved or [label for label in layouts if label != study.reference]
        for label in judged:
            verdicts[label] = {f.key: f.at_least_as_good(figures[f.key][label],
                                                         figures[f.key][study.reference])
                               for f in study.figures if f.better is not None}
    return StudyResult(study, entries, comparison, figures, spreads, verdicts)


def solve_entries(study: Study, compile: bool = False,
                  told: Callable[[str, Problem, Solution | None], None] | None = None) -> list[Entry]:
    """The given layouts, and each design problem solved (in the file's order); ``told`` hears
    of each problem before its solve (with None) and after it (with the solution)."""
    entries = [Entry(label, layout) for label, layout in study.layouts.items()]
    for label, (problem, folder) in study.problems.items():
        if told:
            told(label, problem, None)
        solution = solve(problem, compile=compile)
        if told:
            told(label, problem, solution)
        entries.append(Entry(label, solution.layout.replace(source=f"{folder}/solution.yaml"),
                             problem, folder, solution, complete(solution)))
    return entries


def run_study(study: Study, compile: bool = False) -> StudyResult:
    """Solve the study's problems and compare every layout on its figures."""
    return evaluate(study, solve_entries(study, compile))
