"""IPOPT: default options, its return statuses in words, and building the solver."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping

import casadi as ca
import numpy as np

from .. import interrupts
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


class IterationMonitor(ca.Callback):
    """Called by IPOPT after every iteration: reports (iteration, objective, largest
    constraint violation) to ``report``, and stops the solve once a signal was received
    (the solve runs with :func:`dwbopt.interrupts.deferred`)."""

    def __init__(self, tr: Transcription, report: Callable[[int, float, float], None] | None):
        ca.Callback.__init__(self)
        self.nx, self.ng = tr.n_variables, tr.n_constraints
        self.lbg, self.ubg = tr.lbg, tr.ubg
        self.report = report
        self.iteration = 0
        self.construct("dwbopt_iterations", {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:  # noqa: ARG002 - CasADi's signature
        return "ret"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        size = {"f": 1, "x": self.nx, "lam_x": self.nx, "g": self.ng, "lam_g": self.ng}
        n = size.get(ca.nlpsol_out(i), 0)
        return ca.Sparsity.dense(n, 1) if n else ca.Sparsity(0, 0)

    def eval(self, arg: list) -> list:
        if self.report is not None:   # the iterate's numbers only for someone to read them
            g = np.asarray(arg[ca.nlpsol_out().index("g")]).ravel()
            violation = float(max(np.max(self.lbg - g, initial=0), np.max(g - self.ubg, initial=0)))
            self.report(self.iteration, float(arg[ca.nlpsol_out().index("f")]), violation)
        self.iteration += 1
        interrupts.test_hook("ipopt-iteration")
        return [1 if interrupts.received() is not None else 0]


def nlpsol_options(expand: bool) -> dict:
    """The options of every IPOPT solver dwbopt builds.  ``show_eval_warnings``: a NaN or Inf
    that IPOPT meets on a trial step is its to handle (it shortens the step, or says so in its
    status); CasADi's own warning line would only reach the user's terminal."""
    return {"expand": expand, "print_time": False, "error_on_fail": False,
            "show_eval_warnings": bool(os.environ.get("DWBOPT_DEBUG"))}


def make_solver(tr: Transcription, expand: bool = True,
                progress: Callable[[int, float, float], None] | None = None,
                monitor: bool = True) -> ca.Function:
    """IPOPT with exact derivatives for ``tr``'s NLP; ``progress(iteration, objective,
    violation)`` is called after every iteration when given.  The iteration callback also
    lets a signal stop the solve at the next iteration; a worker of a study, which its
    scheduler stops instead, leaves it out (``monitor=False``)."""
    opts = nlpsol_options(expand)
    if tr.derivatives:  # structured: the derivatives come ready, nothing to expand
        # no_nlp_grad: nlpsol would differentiate the whole NLP once more, only to post-process
        # the parameters' multipliers, which nothing here uses.
        opts.update({"expand": False, "no_nlp_grad": True, "calc_lam_p": False, **tr.derivatives})
    opts.update(ipopt_options(tr.problem.solver))
    if not monitor:
        return ca.nlpsol("dwbopt", "ipopt", tr.nlp, opts)
    watcher = IterationMonitor(tr, progress)
    opts["iteration_callback"] = watcher
    solver = ca.nlpsol("dwbopt", "ipopt", tr.nlp, opts)
    solver.monitor = watcher  # CasADi holds no Python reference of its own: keep it alive
    return solver
