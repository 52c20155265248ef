"""IPOPT: default options, its return statuses in words, and building the solver."""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca

from .transcription import Transcription

DEFAULT_OPTIONS = {"tol": 1e-8, "max_iter": 500, "print_level": 0, "sb": "yes"}

#: IPOPT's return statuses as a user would want them said.
STATUS_TEXT = {
    "Solve_Succeeded": "solved: optimal to the requested tolerance",
    "Solved_To_Acceptable_Level": "solved to IPOPT's acceptable (looser) tolerance",
    "Feasible_Point_Found": "a feasible layout was found, not proven optimal",
    "Infeasible_Problem_Detected": "infeasible: no layout inside the packaging box meets every "
                                   "hard constraint and loop closure",
    "Search_Direction_Becomes_Too_Small": "stopped: the solver can make no further progress "
                                          "(often a problem that is nearly infeasible)",
    "Diverging_Iterates": "failed: the iterates diverged (unbounded or badly scaled problem)",
    "User_Requested_Stop": "stopped on request",
    "Maximum_Iterations_Exceeded": "not converged: the iteration limit (solver.max_iter) was reached",
    "Maximum_CpuTime_Exceeded": "not converged: the time limit (solver.max_cpu_time) was reached",
    "Maximum_WallTime_Exceeded": "not converged: the wall-time limit was reached",
    "Restoration_Failed": "failed: IPOPT could not restore feasibility (the constraints are "
                          "probably contradictory inside the box)",
    "Error_In_Step_Computation": "failed: singular step computation (a degenerate linkage or "
                                 "redundant constraints)",
    "Not_Enough_Degrees_Of_Freedom": "failed: more equality constraints than free variables",
    "Invalid_Problem_Definition": "failed: the problem is ill-posed",
    "Invalid_Option": "failed: an IPOPT option in the solver block is invalid",
    "Invalid_Number_Detected": "failed: the model produced NaN or infinity at some iterate "
                               "(a linkage driven to a singular position)",
    "Unrecoverable_Exception": "failed: IPOPT raised an internal exception",
    "NonIpopt_Exception_Thrown": "failed: an exception was raised during evaluation",
    "Insufficient_Memory": "failed: out of memory",
    "Internal_Error": "failed: IPOPT internal error",
}
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def ipopt_options(user: Mapping[str, object]) -> dict:
    """dwbopt's defaults overridden by a problem's ``solver`` options, for ``nlpsol``."""
    opts = dict(DEFAULT_OPTIONS)
    opts.update(user)
    return {f"ipopt.{k}": v for k, v in opts.items()}


def make_solver(tr: Transcription, expand: bool = True) -> ca.Function:
    """IPOPT with exact derivatives for ``tr``'s NLP."""
    opts = {"expand": expand, "print_time": False, "error_on_fail": False}
    opts.update(ipopt_options(tr.problem.solver))
    return ca.nlpsol("dwbopt", "ipopt", tr.nlp, opts)
