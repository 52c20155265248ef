"""A design problem over the whole car: each axle's own design problem, the car's spring and bar
rates as design variables beside their free coordinates, and targets and hard limits on the car
quantities (:data:`dwbopt.characteristics.catalogue.CAR_QUANTITIES`).

Plain data, validated when made (a :class:`~dwbopt.errors.ProblemError` names the field as a
car problem file would).  The axle problems are complete problems of their own (their grids,
targets and limits); the car adds its quantities at each axle's design point, which every axle's
grid must hold (wheel stroke 0 at rack 0).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from types import MappingProxyType

from ..characteristics.catalogue import CAR_QUANTITY_NAMES, car_unavailable
from ..errors import ProblemError, did_you_mean
from ..model.car import CAR_AXLES, Car
from .grid import SelectionError
from .problem import Constraint, Pareto, Problem, Target, _rebuild, check_pareto

#: The car's rates a car problem may free: each axle's spring rate (N/mm) and its bar's torsional
#: rate (N·mm per degree of twist).
CAR_RATES = ("front.spring_rate", "rear.spring_rate", "front.bar_rate", "rear.bar_rate")
RATE_UNITS = {"spring_rate": "N/mm", "bar_rate": "N·mm/deg"}
#: Axle quantities that read the layout's own spring rate: refused in an axle problem whose
#: spring rate the car frees (the car's rate is not the layout's until solved).
SPRUNG_QUANTITIES = ("wheel_rate",)


@dataclass(frozen=True)
class FreeRate:
    """A car rate free within [lower, upper]."""

    name: str
    lower: float
    upper: float

    @property
    def axle(self) -> str:
        return self.name.split(".")[0]

    @property
    def kind(self) -> str:
        return self.name.split(".")[1]

    @property
    def unit(self) -> str:
        return RATE_UNITS[self.kind]


def design_point(problem: Problem) -> int:
    """The index of an axle problem's design point (wheel stroke 0 at rack 0), or −1."""
    try:
        return int(problem.grid.select([0.0], [0.0])[0])
    except SelectionError:
        return -1


@dataclass(frozen=True)
class CarProblem:
    name: str
    car: Car
    front: Problem
    rear: Problem
    rates: tuple[FreeRate, ...] = ()
    targets: tuple[Target, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    description: str = ""
    source: str = ""
    solver: MappingProxyType = dataclasses.field(default_factory=lambda: MappingProxyType({}))
    pareto: Pareto | None = None

    def __post_init__(self) -> None:
        for key in ("rates", "targets", "constraints"):
            object.__setattr__(self, key, tuple(getattr(self, key)))
        object.__setattr__(self, "solver", MappingProxyType(dict(self.solver)))
        for axle in CAR_AXLES:
            problem = self.axle(axle)
            if design_point(problem) < 0:
                raise ProblemError((axle,), "its grid needs the design point (wheel stroke 0 at "
                                   "rack 0), where the car quantities are taken")
            if problem.pareto is not None or problem.tolerances is not None:
                raise ProblemError((axle,), "an axle problem of a car is solved with the car: "
                                   "no pareto or tolerances block of its own")
        names = [r.name for r in self.rates]
        for i, rate in enumerate(self.rates):
            kp = ("design", rate.name)
            if rate.name not in CAR_RATES:
                raise ProblemError(kp, f"is not a car rate{did_you_mean(rate.name, CAR_RATES, True)}")
            if names.index(rate.name) != i:
                raise ProblemError(kp, "is freed twice")
            if not 0 < rate.lower < rate.upper:
                raise ProblemError(kp, f"needs 0 < min < max, got [{rate.lower:g}, {rate.upper:g}]")
            layout = self.car.axle(rate.axle)
            if rate.kind == "bar_rate" and not layout.has("anti_roll_bar"):
                raise ProblemError(kp, f"the {rate.axle} axle has no anti-roll bar")
            problem = self.axle(rate.axle)
            if rate.kind == "spring_rate":
                asked = {i.quantity for i in (*problem.targets, *problem.constraints)}
                for q in SPRUNG_QUANTITIES:
                    if q in asked:
                        raise ProblemError(kp, f"the {rate.axle} axle problem asks for {q}, "
                                           "which reads the layout's own spring rate: ask for "
                                           f"{rate.axle}_wheel_rate of the car instead")
            if problem.loads is not None:
                raise ProblemError(kp, f"the {rate.axle} axle problem has loads, which read "
                                   "the layout's own rates: the car frees its rates only "
                                   "without loads")
        for key, items in (("targets", self.targets), ("constraints", self.constraints)):
            for i, item in enumerate(items):
                if item.quantity not in CAR_QUANTITY_NAMES:
                    raise ProblemError((key, i, "quantity"), f"'{item.quantity}' is not a car "
                                       f"quantity{did_you_mean(item.quantity, CAR_QUANTITY_NAMES)}")
                why = car_unavailable(item.quantity, self.car)
                if why:
                    raise ProblemError((key, i, "quantity"), f"{item.quantity}: {why}")
        for i, t in enumerate(self.targets):
            if isinstance(t.target, tuple) or not isinstance(t.target, float):
                raise ProblemError(("targets", i, "target"), "a car quantity's target is one "
                                   "number")
            if not t.weight >= 0:
                raise ProblemError(("targets", i, "weight"), f"must not be negative, got {t.weight:g}")
        if self.pareto is not None:
            self._check_pareto(self.pareto)
        for i, c in enumerate(self.constraints):
            if c.lower is None and c.upper is None:
                raise ProblemError(("constraints", i), "needs min, max or both")
            if c.lower is not None and c.upper is not None and c.lower > c.upper:
                raise ProblemError(("constraints", i), f"min {c.lower:g} is greater than max "
                                   f"{c.upper:g}")

    def _check_pareto(self, pareto: Pareto) -> None:
        """Both groups name targets (of either axle or the car), and every target is in one."""
        check_pareto(pareto, {t.group for t in self.every_target()}, " of the axles or the car",
                     shows=False)

    def every_target(self) -> tuple[Target, ...]:
        """The axles' targets and the car's."""
        return (*self.front.targets, *self.rear.targets, *self.targets)

    def axle(self, axle: str) -> Problem:
        return self.front if axle == "front" else self.rear

    def __reduce__(self):
        """Pickled as its fields (a read-only mapping does not pickle), for worker processes."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        fields["solver"] = dict(self.solver)
        return (_rebuild, (type(self), fields))

    def rate_start(self, rate: FreeRate) -> float:
        """A free rate's start: the layout's own."""
        act = self.car.axle(rate.axle).actuation
        return float(act.spring_rate if rate.kind == "spring_rate" else act.bar_rate)

    def replace(self, **changes: object) -> CarProblem:
        return dataclasses.replace(self, **changes)
