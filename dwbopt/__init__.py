"""dwbopt: double-wishbone suspension kinematics and hardpoint design with CasADi and IPOPT.

The method is that of Mori, "Consideration on Geometry Calculation Method of Automotive
Suspension and Steering Systems" (method B: closed-form mechanism kinematics), turned into
one symbolic CasADi model that serves both analysis and optimisation.

The public API, for scripts::

    import dwbopt
    layout = dwbopt.read_layout("problems/mori2014_offset.yaml")
    analysis = dwbopt.analyze(layout, dwbopt.Grid([-30, 0, 30], [0, 25]))
    problem = dwbopt.Problem(...)          # or dwbopt.read_problem(FILE)
    solution = dwbopt.solve(problem)

Names are imported on first use, so that ``import dwbopt`` (and the command line) stays fast.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: Public name → the module that defines it.
_API = {
    "Layout": "dwbopt.model.layout",
    "Axle": "dwbopt.model.axle",
    "axle_of": "dwbopt.model.axle",
    "Vehicle": "dwbopt.model.vehicle",
    "Actuation": "dwbopt.model.actuation",
    "Conventions": "dwbopt.model.vehicle",
    "CORNER": "dwbopt.model.parameters",
    "POINT_NAMES": "dwbopt.model.parameters",
    "QUANTITIES": "dwbopt.characteristics.catalogue",
    "AXLE_QUANTITIES": "dwbopt.characteristics.catalogue",
    "Grid": "dwbopt.problem.grid",
    "Problem": "dwbopt.problem.problem",
    "FreeCoordinate": "dwbopt.problem.problem",
    "Selection": "dwbopt.problem.problem",
    "Target": "dwbopt.problem.problem",
    "Constraint": "dwbopt.problem.problem",
    "LayoutReference": "dwbopt.problem.problem",
    "Analysis": "dwbopt.analysis.analyze",
    "analyze": "dwbopt.analysis.analyze",
    "analyze_points": "dwbopt.analysis.analyze",
    "analyze_rolls": "dwbopt.analysis.analyze",
    "steer_axle": "dwbopt.analysis.axle",
    "roll_axle": "dwbopt.analysis.axle",
    "analyze_layout": "dwbopt.analysis.summary",
    "design_values": "dwbopt.analysis.analyze",
    "steering_sweep": "dwbopt.analysis.analyze",
    "compare": "dwbopt.analysis.compare",
    "sensitivity": "dwbopt.analysis.sensitivity",
    "Comparison": "dwbopt.analysis.compare",
    "loads": "dwbopt.analysis.loads",
    "Loads": "dwbopt.analysis.loads",
    "LoadCase": "dwbopt.problem.load_cases",
    "CarLoads": "dwbopt.problem.load_cases",
    "read_load_cases": "dwbopt.io.load_cases_file",
    "transcribe": "dwbopt.nlp.structured",
    "solve": "dwbopt.nlp.solution",
    "Solution": "dwbopt.nlp.solution",
    "Study": "dwbopt.studies.study",
    "Figure": "dwbopt.studies.study",
    "run_study": "dwbopt.studies.study",
    "read_layout": "dwbopt.io.layout_file",
    "layout_yaml": "dwbopt.io.layout_file",
    "read_problem": "dwbopt.io.problem_file",
    "read_study": "dwbopt.io.study_file",
    "Car": "dwbopt.model.car",
    "Masses": "dwbopt.model.car",
    "CarProblem": "dwbopt.problem.car_problem",
    "FreeRate": "dwbopt.problem.car_problem",
    "CAR_QUANTITIES": "dwbopt.characteristics.catalogue",
    "car_values": "dwbopt.analysis.car",
    "analyze_car_states": "dwbopt.analysis.car",
    "car_grid": "dwbopt.analysis.car",
    "solve_car_problem": "dwbopt.studies.car",
    "explore_car": "dwbopt.studies.car",
    "trace_car": "dwbopt.studies.car",
    "read_car": "dwbopt.io.car_file",
    "read_car_problem": "dwbopt.io.car_file",
    "example": "dwbopt.io.examples",
    "DwboptError": "dwbopt.errors",
    "InputError": "dwbopt.errors",
    "GeometryError": "dwbopt.errors",
    "ProblemError": "dwbopt.errors",
}

__all__ = sorted(_API)


def __getattr__(name: str):
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'dwbopt' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
