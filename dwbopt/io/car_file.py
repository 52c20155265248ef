"""Car files and car problem files.

A car file: ``name``, ``description`` and a ``car:`` block naming the two axles' layout files
with the car's wheelbase, masses, tyre rates and brake and drive split; an optional ``states:``
block gives ``dwbopt analyze``'s default grid of car states (heave, pitch, roll, rack).

A car problem: ``car: FILE`` (a car file), ``front: FILE`` and ``rear: FILE`` (each a design
problem whose start is that axle's layout, free coordinates apart), ``design:`` the car's free
rates (``front.spring_rate: [min, max]`` …), ``targets:`` and ``constraints:`` on car quantities,
and optional ``solver:`` options and a ``pareto:`` block (between two groups of the axles' and
the car's targets).

The axle layouts are in their own axle frames (:mod:`dwbopt.model.car`); each must be
mirror-symmetric, with a spring rate, and an anti-roll bar's rate where it has a bar.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError, ProblemError
from ..model.axle import axle_of
from ..model.car import CAR_AXLES, Car, Masses
from ..model.layout import Layout
from ..problem.car_problem import CarProblem, FreeRate
from ..problem.problem import Constraint, Problem, Target
from . import schema
from .layout_file import yaml_text
from .problem_file import (
    listed,
    parse_pareto,
    parse_values,
    read_layout_reference,
    read_problem_reference,
    resolve,
    solver_options,
)
from .yamlio import Document, load_yaml

CAR_REQUIRED = ("front", "rear", "wheelbase", "masses", "tyre_rate")
CAR_OPTIONAL = ("front_brake_fraction", "front_drive_fraction", "rear_steer", "tyres")
TYRE_KEYS = ("cornering_stiffness", "camber_stiffness")
MASS_REQUIRED = ("sprung", "cg_height", "cg_to_front_axle", "unsprung_front", "unsprung_rear")
MASS_OPTIONAL = ("unsprung_height_front", "unsprung_height_rear")
#: The car states' names, their units, and the range each may span.
STATE_KEYS = {"heave": ("mm", 150.0), "pitch": ("deg", 10.0), "roll": ("deg", 10.0),
              "rack": ("mm", 200.0)}


def car_kind(path: str | Path) -> str | None:
    """What ``path`` reads as, from one reading: ``"car"`` (a top-level ``car:`` block),
    ``"car_problem"`` (``car: FILE``, a car file's name) or None (neither, or unreadable: the
    command's own reader says why)."""
    try:
        data = load_yaml(path).data
    except InputError:
        return None
    key = data.get("car") if isinstance(data, dict) else None
    return "car" if isinstance(key, dict) else "car_problem" if isinstance(key, str) else None


def _axle(doc: Document, keypath: tuple, value: object, axle: str) -> Layout:
    layout = read_layout_reference(doc, keypath, value)
    if layout.other is not None and not axle_of(layout).symmetric:
        raise doc.error(keypath, "the car needs a mirror-symmetric axle: give one corner "
                        "('corner:'), its mirror image is the other")
    if layout.actuation.spring_rate is None or not layout.has_damper:
        raise doc.error(keypath, f"the {axle} axle's layout needs a spring: damper points "
                        "(damper_body, damper_arm) and 'actuation.spring_rate' (N/mm)")
    if layout.has("anti_roll_bar") and layout.actuation.bar_rate is None:
        raise doc.error(keypath, f"the {axle} axle's anti-roll bar needs its rate "
                        "('anti_roll_bar.rate', N·mm per degree of twist)")
    return layout


def parse_car(doc: Document, keypath: tuple, block: object, name: str, description: str) -> Car:
    data = schema.check_keys(doc, keypath, block, CAR_REQUIRED, CAR_OPTIONAL)
    axles = {a: _axle(doc, keypath + (a,), data[a], a) for a in CAR_AXLES}
    mk = keypath + ("masses",)
    masses = schema.check_keys(doc, mk, data["masses"], MASS_REQUIRED, MASS_OPTIONAL)
    mass_values = {k: schema.number(doc, mk + (k,), v, positive=k != "cg_to_front_axle")
                   for k, v in masses.items()}
    tk = keypath + ("tyre_rate",)
    tyres = schema.check_keys(doc, tk, data["tyre_rate"], CAR_AXLES)
    values: dict = {k: schema.number(doc, keypath + (k,), data[k]) for k in CAR_OPTIONAL
                    if k in data and k != "tyres"}
    if "tyres" in data:
        yk = keypath + ("tyres",)
        tyres_block = schema.check_keys(doc, yk, data["tyres"], TYRE_KEYS)
        for key in TYRE_KEYS:
            per_axle = schema.check_keys(doc, yk + (key,), tyres_block[key], CAR_AXLES)
            values[key] = tuple(schema.number(doc, yk + (key, a), per_axle[a], positive=True)
                                for a in CAR_AXLES)
    try:
        car = Car(name, axles["front"], axles["rear"],
                  schema.number(doc, keypath + ("wheelbase",), data["wheelbase"], positive=True),
                  Masses(**mass_values),
                  *(schema.number(doc, tk + (a,), tyres[a], positive=True) for a in CAR_AXLES),
                  **values, description=description, source=str(doc.path))
    except ValueError as exc:
        field, _, why = str(exc).partition(": ")
        raise doc.error(keypath + tuple(field.split(".")), why) from None
    return car.with_axles(car.front, car.rear)


def parse_states(doc: Document, keypath: tuple, block: object) -> dict[str, np.ndarray]:
    """``states: {heave, pitch, roll, rack}``, each a list or a range; a missing one is 0."""
    states = schema.check_keys(doc, keypath, block, (), tuple(STATE_KEYS))
    out = {}
    for key, (unit, span) in STATE_KEYS.items():
        values = (parse_values(doc, keypath + (key,), states[key], f"{key} ({unit})")
                  if key in states else np.zeros(1))
        if np.max(np.abs(values)) > span:
            raise doc.error(keypath + (key,), f"{key} beyond ±{span:g} {unit}")
        out[key] = values
    return out


def read_car(path: str | Path, text: str | None = None) -> tuple[Car, dict[str, np.ndarray]]:
    """Read and validate a car file: the car, and its default car states."""
    doc = load_yaml(path, text)
    if "car" not in doc.data:
        raise doc.error((), "is not a car file: it has no 'car:' block")
    data = schema.check_keys(doc, (), doc.data, ("car",), ("name", "description", "states"))
    name = schema.text(doc, ("name",), data["name"]) if "name" in data else Path(path).stem
    car = parse_car(doc, ("car",), data["car"], name, str(data.get("description", "")))
    states = parse_states(doc, ("states",), data.get("states") or {})
    return car, states


CAR_PROBLEM_OPTIONAL = ("description", "design", "targets", "constraints", "solver", "pareto")


def _axle_problem(doc: Document, keypath: tuple, value: object, car: Car, axle: str) -> Problem:
    """An axle's design problem, its start checked against the car's axle and given the car's
    vehicle data."""
    problem = read_problem_reference(doc, keypath, value)
    layout, start = car.axle(axle), problem.start
    if start.corner_type != layout.corner_type or set(start.hardpoints) != set(layout.hardpoints):
        raise doc.error(keypath, f"its start is not the car's {axle} layout (another kind of "
                        "corner or other points)")
    moved = {f.name for f in problem.free} | set(problem.fixed)
    for point, xyz in layout.hardpoints.items():
        for i, axis in enumerate("xyz"):
            name = f"{point}.{axis}"
            if name not in moved and abs(start.hardpoints[point][i] - xyz[i]) > 1e-9:
                raise doc.error(keypath, f"its start is not the car's {axle} layout: {name} is "
                                f"{start.hardpoints[point][i]:g} there and {xyz[i]:g} in the car")
    return problem.replace(start=start.replace(vehicle=car.vehicle(axle, start.vehicle),
                                               actuation=layout.actuation))


def read_car_problem(path: str | Path, text: str | None = None) -> CarProblem:
    """Read and validate a car problem file (every fault an InputError naming its line)."""
    doc = load_yaml(path, text)
    data = schema.check_keys(doc, (), doc.data, ("name", "car", "front", "rear"),
                             CAR_PROBLEM_OPTIONAL)
    name = schema.text(doc, ("name",), data["name"])
    ref = resolve(doc, ("car",), data["car"])
    try:
        car, _ = read_car(ref)
    except InputError as exc:
        raise doc.error(("car",), f"is not a valid car file: {exc}") from None
    front, rear = (_axle_problem(doc, (a,), data[a], car, a) for a in CAR_AXLES)
    car = car.replace(front=front.start, rear=rear.start)
    design = data.get("design") or {}
    if not isinstance(design, dict):
        raise doc.error(("design",), f"expected a mapping of car rates, got "
                        f"{schema.describe(design)}")
    rates = []
    for key, value in design.items():
        kp = ("design", key)
        if not isinstance(value, list) or len(value) != 2:
            raise doc.error(kp, f"expected [min, max], got {schema.describe(value)}")
        rates.append(FreeRate(str(key), *(schema.number(doc, kp + (i,), v)
                                          for i, v in enumerate(value))))
    targets = []
    for i, item in enumerate(listed(doc, ("targets",), data.get("targets"))):
        kp = ("targets", i)
        schema.check_keys(doc, kp, item, ("quantity", "target"), ("weight", "group"))
        targets.append(Target(schema.text(doc, kp + ("quantity",), item["quantity"]),
                              schema.number(doc, kp + ("target",), item["target"]),
                              weight=schema.number(doc, kp + ("weight",), item.get("weight", 1.0)),
                              group=schema.text(doc, kp + ("group",), item.get("group", "main"))))
    constraints = []
    for i, item in enumerate(listed(doc, ("constraints",), data.get("constraints"))):
        kp = ("constraints", i)
        schema.check_keys(doc, kp, item, ("quantity",), ("min", "max"))
        constraints.append(Constraint(
            schema.text(doc, kp + ("quantity",), item["quantity"]),
            lower=schema.number(doc, kp + ("min",), item["min"]) if "min" in item else None,
            upper=schema.number(doc, kp + ("max",), item["max"]) if "max" in item else None))
    try:
        return CarProblem(name, car, front, rear, tuple(rates), tuple(targets),
                          tuple(constraints), str(data.get("description", "")), str(path),
                          solver_options(doc, data.get("solver") or {}),
                          parse_pareto(doc, data["pareto"]) if "pareto" in data else None)
    except ProblemError as exc:
        raise doc.error(exc.keypath, exc.message) from None


def car_yaml(car: Car, front: str, rear: str, header: str = "") -> str:
    """A car file's text for ``car`` whose axles are the layout files ``front`` and ``rear``
    (names relative to it)."""
    m = car.masses
    masses = {k: schema.tidy(getattr(m, k)) for k in MASS_REQUIRED + MASS_OPTIONAL
              if getattr(m, k) is not None}
    block = {"front": front, "rear": rear, "wheelbase": schema.tidy(car.wheelbase),
             "masses": masses, "tyre_rate": {a: schema.tidy(car.tyre_rate(a)) for a in CAR_AXLES},
             "front_brake_fraction": schema.tidy(car.front_brake_fraction),
             "front_drive_fraction": schema.tidy(car.front_drive_fraction)}
    if car.rear_steer:
        block["rear_steer"] = schema.tidy(car.rear_steer)
    if car.has_tyres:
        block["tyres"] = {key: {a: schema.tidy(v) for a, v in zip(CAR_AXLES, getattr(car, key),
                                                                  strict=True)}
                          for key in TYRE_KEYS}
    data = {"name": car.name, **({"description": car.description} if car.description else {}),
            "car": block}
    return header + yaml_text(data)
