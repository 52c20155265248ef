"""Analysis of the whole car: its quantities at the design attitude, and every wheel at car
states of heave, pitch, roll and steer, alone or combined.

A car state moves the body over a flat ground.  In the car frame (the front axle's) the ground
is the plane Z = Z_g + z − X·tan φ − (Y − a)·tan θ: z the heave (the body's travel towards the
ground, bump positive), φ the roll (positive with the left side up, as in a left turn), θ the
pitch (positive nose down, as under braking) about the sprung centre of gravity's station a, and
Z_g the design ground.  Each wheel's stroke puts its contact point on that plane: Newton on the
stroke with the exact slope dZ_R/ds + tan φ·dX_R/ds + tan θ·dY_R/ds, from the plane's height
at the design contact point.  The front wheels steer with the rack; the rear ones with
``rear_steer`` times it (0: a toe link that does not move).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..characteristics.axle import roll_centre
from ..characteristics.car import CAR_INPUTS, CAR_PARAMETERS, car_exprs
from ..characteristics.catalogue import CAR_QUANTITY_NAMES, car_unavailable
from ..model.axle import axle_of
from ..model.car import CAR_AXLES, Car, ground_height
from ..model.layout import Layout
from .analyze import MAX_NEWTON, Analysis, analyze_points, require_assembled
from .compliance import compliance_values

#: The wheels: (axle, side) and the short name of each in car.csv's columns.
WHEELS: tuple[tuple[str, str, str], ...] = (
    ("front", "left", "fl"), ("front", "right", "fr"), ("rear", "left", "rl"),
    ("rear", "right", "rr"))
CAR_STATES = ("heave", "pitch", "roll", "rack")
#: The car states' columns in car.csv, with units.
STATE_COLUMNS = {"heave": "heave_mm", "pitch": "pitch_deg", "roll": "roll_deg", "rack": "rack_mm"}
#: Each wheel's columns in car.csv (name, unit suffix).
WHEEL_COLUMNS = (("wheel_stroke", "mm"), ("steer_angle", "deg"), ("toe", "deg"),
                 ("camber", "deg"), ("ground_camber", "deg"), ("contact_point_x", "mm"),
                 ("contact_point_y", "mm"), ("contact_point_z", "mm"))
#: Each axle's columns at a car state.
AXLE_COLUMNS = (("roll_centre_height", "mm"), ("roll_centre_x", "mm"), ("steer_angle", "deg"))
GROUND_TOL = 1e-9      # mm: how far from the plane a contact point may be left


@lru_cache(maxsize=1)
def car_function() -> ca.Function:
    """(front inputs, rear inputs, car parameters) → the car quantities in catalogue order."""
    front = {n: ca.SX.sym(f"front_{n}") for n in CAR_INPUTS}
    rear = {n: ca.SX.sym(f"rear_{n}") for n in CAR_INPUTS}
    params = {n: ca.SX.sym(n) for n in CAR_PARAMETERS}
    exprs = car_exprs(front, rear, params)
    return ca.Function("car", [ca.vertcat(*front.values()), ca.vertcat(*rear.values()),
                               ca.vertcat(*params.values())],
                       [ca.vertcat(*[exprs[n] for n in CAR_QUANTITY_NAMES])])


def car_parameters(car: Car, rates: dict[str, float] | None = None) -> dict[str, float]:
    """The :data:`CAR_PARAMETERS` of ``car``; ``rates`` (``front.spring_rate`` …) override the
    layouts' spring and bar rates."""
    rates = rates or {}
    out: dict[str, float] = {}
    for axle in CAR_AXLES:
        layout = car.axle(axle)
        act = layout.actuation
        dy, dz = car.placement(axle)
        out |= {f"{axle}_spring_rate": rates.get(f"{axle}.spring_rate", act.spring_rate),
                f"{axle}_bar_rate": rates.get(f"{axle}.bar_rate", act.bar_rate or 0.0),
                f"{axle}_tyre_rate": car.tyre_rate(axle),
                f"{axle}_unsprung_mass": car.masses.unsprung(axle),
                f"{axle}_unsprung_height": car.unsprung_height(axle),
                f"{axle}_offset_y": dy, f"{axle}_offset_z": dz,
                f"{axle}_axle_load": car.axle_load(axle),
                # Stand-ins without tyre data: what needs them is absent (car_unavailable).
                **{f"{axle}_{key}": (getattr(car, key)[CAR_AXLES.index(axle)] if car.has_tyres
                                     else 1.0)
                   for key in ("cornering_stiffness", "camber_stiffness")}}
    m = car.masses
    return out | {"wheelbase": car.wheelbase, "sprung_mass": m.sprung, "cg_height": m.cg_height,
                  "cg_to_front_axle": m.cg_to_front_axle, "ground_z": ground_height(car.front)}


def design_inputs(layout: Layout) -> dict[str, float]:
    """An axle's :data:`CAR_INPUTS`: its design corner's values at design (a corner without a
    compliance block is rigid: no compliance steer; one without a bar twists none)."""
    design = analyze_points(layout, np.zeros(1), strokes=np.zeros(1))
    require_assembled(design)
    values = dict(design.values)
    values["lateral_compliance_steer"] = np.zeros(1)
    if not layout.has("anti_roll_bar"):       # no bar: nothing twists
        values["arb_ratio"] = np.zeros(1)
    if layout.compliance is not None:
        values |= compliance_values(layout, layout.mechanism, layout.params(), design.q,
                                    design.rack, ("lateral_compliance_steer",))
    return {n: float(values[n][0]) if n in values else float("nan") for n in CAR_INPUTS}


def car_values(car: Car, rates: dict[str, float] | None = None) -> dict[str, float]:
    """Every car quantity at the design attitude (:mod:`dwbopt.characteristics.car`) that the
    car's data give (:func:`~dwbopt.characteristics.catalogue.car_unavailable`)."""
    params = car_parameters(car, rates)
    out = car_function()(*(list(design_inputs(car.axle(a)).values()) for a in CAR_AXLES),
                         [params[n] for n in CAR_PARAMETERS])
    values = dict(zip(CAR_QUANTITY_NAMES, np.asarray(out).ravel().tolist(), strict=True))
    return {n: v for n, v in values.items() if car_unavailable(n, car) is None}


def car_grid(states: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Every combination of the given heaves, pitches, rolls and racks (a missing one 0)."""
    axes = [np.atleast_1d(np.asarray(states.get(k, [0.0]), float)) for k in CAR_STATES]
    combos = np.array(list(itertools.product(*axes))).T
    return {k: combos[i] for i, k in enumerate(CAR_STATES)}


def describe_state(states: dict[str, np.ndarray], i: int) -> str:
    return (f"heave {states['heave'][i]:g} mm, pitch {states['pitch'][i]:g} deg, roll "
            f"{states['roll'][i]:g} deg, rack {states['rack'][i]:g} mm")


@dataclass
class CarStates:
    """Every wheel at every car state (NaN where a wheel cannot reach the ground)."""

    car: Car
    states: dict[str, np.ndarray]
    wheels: dict[str, dict[str, np.ndarray]]       # fl, fr, rl, rr → values over the states
    axles: dict[str, dict[str, np.ndarray]]        # front, rear → their columns
    failures: list[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return len(self.states["heave"])

    def table(self) -> dict[str, np.ndarray]:
        """car.csv's columns."""
        out = {STATE_COLUMNS[k]: self.states[k] for k in CAR_STATES}
        for _, _, short in WHEELS:
            for name, unit in WHEEL_COLUMNS:
                out[f"{short}_{name}_{unit}"] = self.wheels[short][name]
        for axle in CAR_AXLES:
            for name, unit in AXLE_COLUMNS:
                out[f"{axle}_{name}_{unit}"] = self.axles[axle][name]
        return out


def _ground(car: Car, states: dict[str, np.ndarray], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The ground plane's height (car frame) under (x, y) at each state."""
    tan_roll, tan_pitch = np.tan(np.radians(states["roll"])), np.tan(np.radians(states["pitch"]))
    return (ground_height(car.front) + states["heave"] - x * tan_roll
            - (y - car.masses.cg_to_front_axle) * tan_pitch)


def wheel_on_ground(car: Car, corner: Layout, axle: str, states: dict[str, np.ndarray]
                    ) -> tuple[Analysis, np.ndarray, dict[int, str]]:
    """One wheel at the car states: its analysis at the states where it reaches the ground,
    which states those are, and why the others do not."""
    dy, dz = car.placement(axle)
    rack = states["rack"] * (1.0 if axle == "front" else car.rear_steer)
    design = analyze_points(corner, np.zeros(1), strokes=np.zeros(1))
    require_assembled(design)
    x0, y0, z0 = (design[f"contact_point_{a}"][0] for a in "xyz")
    strokes = _ground(car, states, np.full(len(rack), x0), np.full(len(rack), y0 + dy)) - (z0 + dz)
    tan_roll, tan_pitch = np.tan(np.radians(states["roll"])), np.tan(np.radians(states["pitch"]))
    failed: dict[int, str] = {}
    active = np.arange(len(rack))
    result = design
    for _ in range(MAX_NEWTON):
        result = analyze_points(corner, rack[active], strokes=strokes[active])
        for k, f in zip(np.flatnonzero(~result.assembled), result.failures, strict=True):
            failed[int(active[k])] = f.reason
        active = active[result.assembled]
        sub = {k: v[active] for k, v in states.items()}
        v = result.values
        gap = (v["contact_point_z"] + dz
               - _ground(car, sub, v["contact_point_x"], v["contact_point_y"] + dy))
        if np.all(np.abs(gap) < GROUND_TOL):
            break
        slope = (v["contact_z_rate"] + tan_roll[active] * v["contact_x_rate"]
                 + tan_pitch[active] * v["contact_y_rate"])
        strokes[active] -= np.clip(gap / slope, -20.0, 20.0)
    else:
        for k in active[np.abs(gap) >= GROUND_TOL]:
            failed[int(k)] = "the wheel cannot reach the ground (no convergence)"
    ok = np.array([i not in failed for i in range(len(rack))], dtype=bool)
    if not np.all(ok[active]):
        result = analyze_points(corner, rack[ok], strokes=strokes[ok])
    return result, ok, failed


def _wheel_columns(car: Car, result: Analysis, axle: str, sub: dict[str, np.ndarray],
                   corner_sign: float) -> dict[str, np.ndarray]:
    """A wheel's car.csv columns at the states where it stands (car frame)."""
    v = result.values
    dy, dz = car.placement(axle)
    # The ground's front-view tilt towards the wheel is −σ·φ: the axle roll analysis'
    # γ + ψ (ground_camber_left = γ − φ), which pitch does not change.
    return {"wheel_stroke": v["wheel_stroke"], "steer_angle": v["heading_angle"],
            "toe": v["toe"], "camber": v["camber"],
            "ground_camber": v["camber"] - corner_sign * sub["roll"],
            "contact_point_x": v["contact_point_x"], "contact_point_y": v["contact_point_y"] + dy,
            "contact_point_z": v["contact_point_z"] + dz,
            "contact_x_rate": v["contact_x_rate"], "contact_z_rate": v["contact_z_rate"]}


def analyze_car_states(car: Car, states: dict[str, np.ndarray]) -> CarStates:
    """Every wheel at every car state (``states``: heave, pitch, roll, rack, equal lengths)."""
    n = len(states["heave"])
    wheels: dict[str, dict[str, np.ndarray]] = {}
    failures: dict[int, list[str]] = {}
    for axle, side, short in WHEELS:
        corner = axle_of(car.axle(axle)).corner(side)
        result, ok, failed = wheel_on_ground(car, corner, axle, states)
        sub = {k: v[ok] for k, v in states.items()}
        columns = _wheel_columns(car, result, axle, sub, corner.sign)
        wheels[short] = {}
        for name, values in columns.items():
            full = np.full(n, np.nan)
            full[ok] = values
            wheels[short][name] = full
        for i, reason in failed.items():
            failures.setdefault(i, []).append(f"{axle} {side}: {reason}")
    axles = {}
    for axle in CAR_AXLES:
        left, right = (wheels[s] for s in (("fl", "fr") if axle == "front" else ("rl", "rr")))
        centre = roll_centre(left, right)
        axles[axle] = {"roll_centre_height": centre["axle_roll_centre_height"],
                       "roll_centre_x": centre["axle_roll_centre_x"],
                       "steer_angle": (left["steer_angle"] + right["steer_angle"]) / 2}
    described = [f"{describe_state(states, i)}: {'; '.join(failures[i])}" for i in sorted(failures)]
    return CarStates(car, states, wheels, axles, described)
