"""``dwbopt bench``: dwbopt's speed side by side with the methods users would otherwise use.

Everything is measured in one run, on the same machine, and reported as ratios:

1. forward analysis over the same states: dwbopt's closed-form path (one CasADi model,
   layout folded in, JIT-compiled when a compiler is present, mapped over the states), the
   paper's own per-state Newton-Raphson in numpy, and a generic full-system root solve;
2. the design solve of the flagship problem: IPOPT with exact derivatives against scipy's
   differential evolution and Nelder-Mead on the same objective and constraints, each
   calling dwbopt's closed-form analysis;
3. scaling of build and solve time with the number of wheel-stroke grid points, dwbopt's
   structured construction beside the expanded baseline; multistart throughput with one
   built solver;
4. CasADi options (SX/MX, expand, JIT, exact Hessian/limited memory) on the flagship.

Benchmarks are not tests: numbers vary with the machine and its load.  Median of repeats.
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import platform
import shutil
import time

import casadi as ca
import numpy as np

from ..analysis.forward import FORWARD_POINTS, compiler_available, forward_function
from ..analysis.functions import mapped, on_numpy
from ..compiled import wait_for_background
from ..compiled import wanted as compiler
from ..io.examples import example
from ..io.layout_file import read_layout
from ..io.problem_file import read_problem
from ..io.result_folder import OutputFolder
from ..nlp.expanded import transcribe_expanded
from ..nlp.ipopt import make_solver
from ..nlp.solution import solve_transcription
from ..nlp.structured import transcribe
from ..problem.problem import Problem
from .baselines import PaperNewton, root_solve_state
from .blackbox import BlackBoxObjective
from .car import bench_car, car_markdown
from .compliance import bench_compliance, compliance_markdown
from .timing import median_time

FLAGSHIP = "mori2014_offset_redesign.yaml"
LAYOUT = "mori2014_offset.yaml"


def machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "casadi": ca.__version__, "numpy": np.__version__,
            "compiler": "gcc" if compiler_available() else "none"}


def bench_forward(n_states: int, n_newton: int, n_root: int, repeats: int = 5) -> dict:
    layout = read_layout(example(LAYOUT))
    rng = np.random.default_rng(1)
    theta = rng.uniform(-0.15, 0.15, n_states)     # about ±60 mm of wheel stroke
    rack = rng.uniform(-40.0, 40.0, n_states)
    t0 = time.perf_counter()
    fwd = forward_function(layout, n_states)
    build = time.perf_counter() - t0
    points = np.asarray(fwd(theta[None, :], rack[None, :]))
    t_dwbopt = median_time(lambda: fwd(theta[None, :], rack[None, :]), repeats)

    # The same model through the plain CasADi VM, no folding, no JIT: what analyze uses.
    vm = mapped(layout.mechanism, "closed_form", n_states)
    params = layout.params()
    t_vm = median_time(lambda: vm(params, theta[None, :], rack[None, :]), repeats)

    newton = PaperNewton(layout)
    n_newton = min(n_newton, n_states)

    def run_newton():
        out = np.empty((15, n_newton))
        for i in range(n_newton):
            pts, _, _ = newton.solve(theta[i], rack[i])
            out[:, i] = np.concatenate([pts[k] for k in FORWARD_POINTS])
        return out

    t0 = time.perf_counter()
    newton_points = run_newton()
    t_newton = time.perf_counter() - t0

    n_root = min(n_root, n_states)
    root_points = np.empty((15, n_root))
    t0 = time.perf_counter()
    for i in range(n_root):
        sol = root_solve_state(layout, None, rack[i],
                               lower_ball_joint=newton.lower.point(theta[i]))
        root_points[:, i] = np.concatenate([sol[k] for k in FORWARD_POINTS])
    t_root = time.perf_counter() - t0

    agree_newton = float(np.abs(points[:, :n_newton] - newton_points).max())
    agree_root = float(np.abs(points[:, :n_root] - root_points).max())
    rates = {"dwbopt": n_states / t_dwbopt, "vm": n_states / t_vm,
             "newton": n_newton / t_newton, "root": n_root / t_root}
    return {
        "states": n_states, "newton_states": n_newton, "rootsolve_states": n_root,
        "dwbopt_states_per_s": rates["dwbopt"], "dwbopt_vm_states_per_s": rates["vm"],
        "newton_states_per_s": rates["newton"], "rootsolve_states_per_s": rates["root"],
        "dwbopt_build_s": build, "jit": compiler_available(),
        "ratio_vs_newton": rates["dwbopt"] / rates["newton"],
        "ratio_vs_rootsolve": rates["dwbopt"] / rates["root"],
        "max_point_difference_newton_mm": agree_newton,
        "max_point_difference_rootsolve_mm": agree_root,
    }


#: The corners without a closed form, and the sweeps the bench times on each.
MECHANISM_LAYOUTS = (("five_link", "five_link_rear.yaml"), ("macpherson", "macpherson_front.yaml"))


def bench_mechanisms(n_sweeps: int, repeats: int = 5) -> dict:
    """The corners analysed by Newton's method: the compiled sweep itself (``n_sweeps`` sweeps
    of :data:`~dwbopt.analysis.newton.SWEEP_CHUNK` states, 1 mm apart from a random rack's
    zero-stroke state, two threads), and the whole analysis of a 161 × 5 grid by sweeps against
    the continuation from the design position at every state, with the largest difference of
    their states."""
    from ..analysis.newton import (
        SWEEP_CHUNK,
        solve_states,
        sweep_function,
        sweep_states,
        tangent_function,
    )

    out = {}
    rng = np.random.default_rng(2)
    for kind, file in MECHANISM_LAYOUTS:
        layout = read_layout(example(file))
        mech, params = layout.mechanism, layout.params()
        racks = rng.uniform(-20.0, 20.0, n_sweeps)
        bases = solve_states(mech, params, np.zeros(n_sweeps), racks)
        tangent = tangent_function(mech)
        tangents = np.hstack([np.asarray(tangent(params, bases.q[:, k], racks[k]))
                              for k in range(n_sweeps)])
        acc = np.vstack([bases.q, tangents, np.zeros((1, n_sweeps))])
        kernel = sweep_function(mech, compile=compiler() is not None, wait=True).map(
            n_sweeps, "thread", 2)
        strokes = np.tile(np.arange(1.0, SWEEP_CHUNK + 1.0), n_sweeps)[None, :]
        rack_row = np.repeat(racks, SWEEP_CHUNK)[None, :]
        args = (acc, params, rack_row, strokes)
        result = kernel(*args)
        t_kernel = median_time(functools.partial(kernel, *args), repeats)
        converged = float(np.mean(np.abs(np.asarray(result[1])) < 1e-6))
        grid_s = np.tile(np.arange(-80.0, 81.0, 1.0), 5)
        grid_r = np.repeat([-20.0, -10.0, 0.0, 10.0, 20.0], 161)
        t0 = time.perf_counter()
        swept = sweep_states(mech, params, grid_s, grid_r)
        t_sweep = time.perf_counter() - t0
        t0 = time.perf_counter()
        continued = solve_states(mech, params, grid_s, grid_r)
        t_cont = time.perf_counter() - t0
        out[kind] = {"kernel_states": n_sweeps * SWEEP_CHUNK,
                     "kernel_states_per_s": n_sweeps * SWEEP_CHUNK / t_kernel,
                     "kernel_converged": converged, "grid_states": len(grid_s),
                     "sweep_states_per_s": len(grid_s) / t_sweep,
                     "continuation_states_per_s": len(grid_s) / t_cont,
                     "max_state_difference": float(np.abs(swept.q - continued.q).max())}
    return out


#: The corners whose member loads the bench times: the paper's (its damper on the lower arm, a
#: body), the pushrod corner (a rocker) and the MacPherson (no closed form).
LOAD_LAYOUTS = (("double_wishbone", LAYOUT), ("pushrod", "fs_pushrod_corner.yaml"),
                ("macpherson", "macpherson_front.yaml"))


def bench_loads(n_states: int, repeats: int = 5) -> dict:
    """Member loads (every member, joint and pickup, the rack and jacking forces) at
    ``n_states`` analysed states of random stroke and rack under one combined case: the load
    function in CasADi's VM (what ``dwbopt loads`` runs), and folded and JIT-compiled on two
    threads (:func:`~dwbopt.analysis.loads.folded_load_function`), and the largest difference
    between the two; each called on numpy's memory (:func:`~dwbopt.analysis.functions.on_numpy`),
    as ``dwbopt loads`` calls it."""
    from ..analysis.analyze import analyze_points
    from ..analysis.loads import carriers, folded_load_function, load_function
    from ..problem.load_cases import LoadCase

    out = {}
    rng = np.random.default_rng(4)
    case = LoadCase("combined", force=(-1500.0, 800.0, 4000.0), centre_force=(0.0, -300.0, 0.0),
                    moment=(0.0, 0.0, 2.0e4))
    force, centre, moment = (v[:, None] for v in case.vectors())
    for kind, file in LOAD_LAYOUTS:
        layout = read_layout(example(file))
        names, _, f = load_function(layout.mechanism, carriers(layout))
        a = analyze_points(layout, rng.uniform(-15.0, 15.0, n_states),
                           strokes=rng.uniform(-25.0, 25.0, n_states))
        n = a.q.shape[1]
        args = (layout.params(), a.q, a.rack[None, :], force, centre, moment, 0.0)
        vm = f.map(n)
        t_vm = median_time(functools.partial(on_numpy, vm, *args), repeats)
        row = {"states": n, "rows": len(names), "vm_states_per_s": n / t_vm}
        if compiler_available():
            fast = folded_load_function(layout, case, n)
            t_fast = median_time(functools.partial(on_numpy, fast, a.q, a.rack[None, :]), repeats)
            row |= {"compiled_states_per_s": n / t_fast,
                    "max_difference_N": float(np.abs(on_numpy(fast, a.q, a.rack[None, :])
                                                     - on_numpy(vm, *args)).max())}
        out[kind] = row
    return out


def bench_web(edits: int) -> dict:
    """The web app's answer to an edit (``dwbopt serve``), in headless Chromium: ``edits`` edits
    of the shipped Formula Student axle's inner tie-rod joint, each timed from the change to the
    page redrawn with curves of 61 strokes × 3 racks and both corners in 3-D
    (:func:`dwbopt.web.browser.latency`); skipped without Debian's chromium and Playwright."""
    from ..io.examples import examples_folder
    from ..web.browser import chromium, latency

    if chromium() is None:
        return {"skipped": "no chromium, or no playwright"}
    return latency(examples_folder(), "fs_front_axle.yaml", "tie_rod_inner", "z", edits)


#: The design problems the black boxes race IPOPT on: the flagship (6 coordinates) and every
#: hardpoint coordinate of the paper's corner free within ±5 mm (33).
DESIGN_PROBLEMS = (("flagship", FLAGSHIP), ("all_free", "mori2014_all_free.yaml"))
#: The black boxes, in the tables' order.
BLACK_BOXES = ("cma_es", "ga", "de", "nelder_mead")


class _Budget(Exception):
    """A black box's time budget is spent."""


def run_black_box(name: str, box: BlackBoxObjective, bounds: list[tuple[float, float]],
                  x0: np.ndarray, budget_s: float, seed: int = 0) -> None:
    """Minimise ``box`` by the black box ``name`` until ``budget_s`` is spent (or it stops):
    CMA-ES (the ``cma`` package, bounds by its own handling, σ0 a quarter of the mean box),
    pymoo's genetic algorithm (population 50), scipy's differential evolution and
    Nelder–Mead.  Every method sees the same penalised objective (:class:`BlackBoxObjective`)."""
    def limited(x):
        if box.log and box.log[-1][0] > budget_s:
            raise _Budget()
        return box(x)

    lower, upper = (np.array(v, float) for v in zip(*bounds, strict=True))
    try:
        if name == "cma_es":
            import cma
            sigma = 0.25 * float(np.mean(upper - lower))
            es = cma.CMAEvolutionStrategy(list(x0), sigma, {
                "bounds": [list(lower), list(upper)], "seed": seed + 1, "verbose": -9,
                "maxfevals": 10**9, "tolfun": 0, "tolx": 0, "tolfunhist": 0, "tolstagnation": 10**9})
            while not es.stop():
                xs = es.ask()
                es.tell(xs, [limited(np.asarray(x)) for x in xs])
        elif name == "ga":
            from pymoo.algorithms.soo.nonconvex.ga import GA
            from pymoo.core.problem import ElementwiseProblem
            from pymoo.optimize import minimize as pymoo_minimize

            class Wrapped(ElementwiseProblem):
                def __init__(self):
                    super().__init__(n_var=len(x0), n_obj=1, xl=lower, xu=upper)

                def _evaluate(self, x, out, *args, **kwargs):
                    out["F"] = limited(np.asarray(x))

            pymoo_minimize(Wrapped(), GA(pop_size=50), ("n_gen", 10**9), seed=seed, verbose=False)
        elif name == "de":
            from scipy.optimize import differential_evolution
            differential_evolution(limited, bounds, seed=seed, maxiter=10**6, tol=0, polish=False,
                                   x0=x0)
        elif name == "nelder_mead":
            from scipy.optimize import minimize
            minimize(limited, x0, method="Nelder-Mead", bounds=bounds,
                     options={"maxfev": 10**9, "xatol": 1e-10, "fatol": 1e-14})
        else:
            raise ValueError(f"no black box {name!r}")
    except _Budget:
        pass


def bench_design(budget_s: float, problems: tuple[tuple[str, str], ...] = DESIGN_PROBLEMS,
                 compiled: bool = True) -> dict:
    """IPOPT (as a user's second solve runs it: compiled, warm cache; and in CasADi's virtual
    machine) against every black box of :data:`BLACK_BOXES`, each given ``budget_s`` on the
    same model, targets and limits: the time to come within 1 % of IPOPT's objective with
    every hard limit met (violation ≤ 1e-4; penalty 1e4 × violation²), per problem.  Without
    ``compiled`` (the quick mode), IPOPT in the virtual machine only."""
    out: dict = {"budget_s": budget_s, "problems": {}}
    for key, file in problems:
        problem = read_problem(example(file))
        t0 = time.perf_counter()
        tr = transcribe(problem)
        solver = make_solver(tr)
        build = time.perf_counter() - t0
        result = solve_transcription(tr, solver)
        vm_s = float(np.median([result.solver_seconds] + [
            solve_transcription(tr, solver).solver_seconds for _ in range(2)]))
        row = {"free": len(problem.free), "ipopt_build_s": build, "ipopt_s": vm_s,
               "ipopt_objective": result.objective, "ipopt_violation": result.violation,
               "ipopt_iterations": result.iterations, "ipopt_status": result.status,
               "target_objective": 1.01 * result.objective}
        if compiled and compiler():
            transcribe(problem, compile=True, wait=True)        # the cache, once
            fast = transcribe(problem, compile=True)
            fast_solver = make_solver(fast)
            row["ipopt_compiled_s"] = float(np.median(
                [solve_transcription(fast, fast_solver).solver_seconds for _ in range(3)]))
        best = row.get("ipopt_compiled_s") or vm_s
        bounds = [(f.lower, f.upper) for f in problem.free]
        x0 = problem.start_values()
        for name in BLACK_BOXES:
            box = BlackBoxObjective(problem)
            run_black_box(name, box, bounds, x0, budget_s)
            objective, violation = box.best()
            reach = box.time_to_reach(row["target_objective"])
            row[name] = {"objective": objective, "violation": violation,
                         "evaluations": len(box.log), "reached": reach is not None,
                         "seconds": reach if reach is not None else box.log[-1][0],
                         "ratio": reach / best if reach is not None else None,
                         "ratio_lower_bound": box.log[-1][0] / best}
        out["problems"][key] = row
    return out


PARETO_PROBLEM = "mori2014_pareto.yaml"


def hypervolume(points: np.ndarray, reference: np.ndarray) -> float:
    """The area the two-goal ``points`` dominate up to ``reference`` (both goals minimised)."""
    inside = points[np.all(points < reference, axis=1)]
    if not len(inside):
        return 0.0
    inside = inside[np.argsort(inside[:, 0])]
    area, best_b = 0.0, reference[1]
    for a, b in inside:
        if b < best_b:
            right = reference[0]
            area += (right - a) * (best_b - b)
            best_b = b
    return float(area)


def bench_pareto(budget_factor: float = 100.0, max_budget_s: float = 600.0) -> dict:
    """``dwbopt pareto`` of the shipped two-goal problem against pymoo's NSGA-II on the same
    goals and limits (infeasible layouts by pymoo's own constraint handling, the violation as
    its inequality): the hypervolume of dwbopt's verified front (reference point 1.1 × the
    front's worst goals), the time NSGA-II takes to dominate as much, or its hypervolume when
    ``budget_factor`` × dwbopt's time (at most ``max_budget_s``) is spent."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import ElementwiseProblem
    from pymoo.optimize import minimize as pymoo_minimize

    from ..studies.pareto import trace

    problem = read_problem(example(PARETO_PROBLEM))
    t0 = time.perf_counter()
    front = trace(problem, progress=False)
    dwbopt_s = time.perf_counter() - t0
    between = front.between
    ours = np.array([[p.goal_a, p.goal_b] for p in front.kept])
    reference = 1.1 * ours.max(axis=0)
    hv_ours = hypervolume(ours, reference)
    budget = min(budget_factor * dwbopt_s, max_budget_s)
    box = BlackBoxObjective(problem)
    found: list[tuple[float, float, float]] = []   # (seconds, goal a, goal b) of feasible ones
    start = time.perf_counter()
    reached: list[float] = []
    calls = [0]
    lower = np.array([f.lower for f in problem.free])
    upper = np.array([f.upper for f in problem.free])

    class Wrapped(ElementwiseProblem):
        def __init__(self):
            super().__init__(n_var=len(lower), n_obj=2, n_ieq_constr=1, xl=lower, xu=upper)

        def _evaluate(self, x, out, *args, **kwargs):
            elapsed = time.perf_counter() - start
            if elapsed > budget:
                raise _Budget()
            calls[0] += 1
            (a, b), violation = box.goals(x, between)
            out["F"] = [min(a, 1e12), min(b, 1e12)]
            out["G"] = [min(violation, 1e12) - 1e-4]
            if violation <= 1e-4 and np.isfinite(a) and np.isfinite(b):
                found.append((elapsed, a, b))
                if not reached and len(found) % 20 == 0:
                    pts = np.array([[fa, fb] for _, fa, fb in found])
                    if hypervolume(pts, reference) >= hv_ours:
                        reached.append(elapsed)

    with contextlib.suppress(_Budget):
        pymoo_minimize(Wrapped(), NSGA2(pop_size=40), ("n_gen", 10**9), seed=0, verbose=False)
    pts = np.array([[a, b] for _, a, b in found]) if found else np.zeros((0, 2))
    hv_theirs = hypervolume(pts, reference) if len(pts) else 0.0
    return {"dwbopt_s": dwbopt_s, "dwbopt_where": front.workers, "dwbopt_points": len(ours),
            "dwbopt_hypervolume": hv_ours,
            "reference": reference.tolist(), "nsga2_budget_s": budget,
            "nsga2_evaluations": calls[0], "nsga2_feasible": len(found),
            "nsga2_hypervolume": hv_theirs, "nsga2_reached": bool(reached),
            "nsga2_seconds": reached[0] if reached else budget,
            "ratio": (reached[0] / dwbopt_s) if reached else None,
            "hypervolume_share": hv_theirs / hv_ours if hv_ours else None}


def regridded_problem(problem: Problem, n_strokes: int) -> Problem:
    """The problem on ``n_strokes`` wheel strokes evenly over ±60 mm."""
    return problem.regrid(strokes=np.linspace(-60.0, 60.0, n_strokes))


def _timed_solve(construct, problem: Problem) -> tuple[float, object]:
    t0 = time.perf_counter()
    tr = construct(problem)
    solver = make_solver(tr)
    build = time.perf_counter() - t0
    return build, solve_transcription(tr, solver)


def bench_scaling(sizes: list[int], expanded_up_to: int = 800, compiled: bool = True) -> dict:
    """Build and solve time per grid size of the structured construction, compiled (from a
    cold and then a warm cache) and in CasADi's virtual machine, and of the expanded baseline
    (up to ``expanded_up_to`` wheel strokes, beyond which it takes minutes); without
    ``compiled`` (the quick mode), no compiled columns and no cold compile."""
    import tempfile

    flagship = read_problem(example(FLAGSHIP))
    rows = []
    cache = tempfile.mkdtemp(prefix="dwbopt-bench-cache-")
    previous = os.environ.get("DWBOPT_CACHE")
    os.environ["DWBOPT_CACHE"] = cache   # cold: a cache of its own, made empty
    try:
        for i, n in enumerate(sizes):
            problem = regridded_problem(flagship, n)
            build, result = _timed_solve(transcribe, problem)
            row = {"points": n, "grid_points": problem.n_points, "seconds": result.solver_seconds,
                   "iterations": result.iterations, "build_s": build, "status": result.status,
                   "objective": result.objective}
            if compiled and compiler():
                compiled_transcribe = functools.partial(transcribe, compile=True)
                if i == 0:   # compiling it now, as a cache made empty must
                    row["cold_build_s"], _ = _timed_solve(
                        functools.partial(compiled_transcribe, wait=True), problem)
                else:        # the user's first solve: uncompiled, compiled in the background
                    _timed_solve(compiled_transcribe, problem)
                    wait_for_background()
                warm_build, warm = _timed_solve(compiled_transcribe, problem)
                row.update({"compiled_build_s": warm_build, "compiled_seconds": warm.solver_seconds,
                            "compiled_objective": warm.objective})
            if n <= expanded_up_to:
                build_e, result_e = _timed_solve(transcribe_expanded, problem)
                row.update({"expanded_build_s": build_e, "expanded_seconds": result_e.solver_seconds,
                            "expanded_objective": result_e.objective,
                            "expanded_iterations": result_e.iterations})
            rows.append(row)
    finally:
        shutil.rmtree(cache, ignore_errors=True)
        if previous is None:
            os.environ.pop("DWBOPT_CACHE", None)
        else:
            os.environ["DWBOPT_CACHE"] = previous
    pts = np.array([r["points"] for r in rows], float)
    secs = np.array([r["seconds"] for r in rows])
    per_iter = secs / np.array([max(1, r["iterations"]) for r in rows])
    exponent = float(np.polyfit(np.log(pts), np.log(secs), 1)[0]) if len(rows) > 1 else math.nan
    exponent_iter = float(np.polyfit(np.log(pts), np.log(per_iter), 1)[0]) if len(rows) > 1 else math.nan
    return {"points": pts.astype(int).tolist(), "seconds": secs.tolist(),
            "iterations": [r["iterations"] for r in rows], "build_s": [r["build_s"] for r in rows],
            "status": [r["status"] for r in rows], "objective": [r["objective"] for r in rows],
            "expanded_build_s": [r.get("expanded_build_s") for r in rows],
            "expanded_seconds": [r.get("expanded_seconds") for r in rows],
            "expanded_objective": [r.get("expanded_objective") for r in rows],
            "expanded_iterations": [r.get("expanded_iterations") for r in rows],
            "compiled_build_s": [r.get("compiled_build_s") for r in rows],
            "compiled_seconds": [r.get("compiled_seconds") for r in rows],
            "compiled_objective": [r.get("compiled_objective") for r in rows],
            "cold_build_s": rows[0].get("cold_build_s") if rows else None,
            "exponent": exponent, "exponent_per_iteration": exponent_iter}


#: The code as it was when the whole-process goal was set (issue 10: "about 2 s"), from this
#: repository's history: today's ``dwbopt solve`` of the flagship is measured against it.
FILED_AT = "5b3e54e2b9ffb97f5a16fab4c0a224f0c16369bc"
FILED_LABEL = "dwbopt when the goal was set (5b3e54e)"


def _code_at(commit: str, into: str) -> bool:
    """The package and problems of ``commit``, from the git history of this checkout (or of the
    working directory), into ``into``; False where there is no such history."""
    import io
    import subprocess
    import tarfile

    package = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    for where in (package, os.getcwd()):
        try:
            archive = subprocess.run(["git", "-C", where, "archive", "--format=tar", commit,
                                      "dwbopt", "problems"], capture_output=True, check=True)
        except (OSError, subprocess.CalledProcessError):
            continue
        with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
            # Plain files only (the filter where this Python has it).
            tar.extractall(into, **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
        return True
    return False


def bench_process(repeats: int = 3, quick: bool = False) -> dict:
    """``dwbopt solve`` of the flagship as whole processes, side by side: the code when the goal
    was set (:data:`FILED_AT`, where the git history is at hand), the expanded construction
    in CasADi's VM with today's reports, the structured one compiled from a warm cache, and the
    same without figures.  Median seconds of ``repeats``, after a run that warms the cache and
    the disk (and writes the old code's bytecode, as an installation would).  ``quick``: without
    the old code's and the figure-less rows."""
    import subprocess
    import sys
    import tempfile

    flagship = str(example(FLAGSHIP))
    runs = {"expanded construction": ([flagship, "--construction", "expanded", "--no-compile",
                                       "--quiet"], None),
            "structured, compiled, warm cache": ([flagship, "--quiet"], None),
            "structured, compiled, warm cache, --no-plots": ([flagship, "--quiet", "--no-plots"], None),
            "structured, --no-compile": ([flagship, "--quiet", "--no-compile"], None),
            FIRST_SOLVE: ([flagship, "--quiet"], None)}
    if quick:
        del runs["structured, compiled, warm cache, --no-plots"]
    out = {}
    with tempfile.TemporaryDirectory(prefix="dwbopt-bench-") as work:
        old = os.path.join(work, "filed")
        if not quick and _code_at(FILED_AT, old):
            runs = {FILED_LABEL: ([os.path.join("problems", os.path.basename(flagship))], old)} | runs
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["MPLBACKEND"] = "Agg"
        for label, (args, cwd) in runs.items():
            run_env = env if cwd is None else {**env, "PYTHONPATH": cwd}
            times = []
            cold = label == FIRST_SOLVE
            # A cold run needs no warm-up (its cache is its own, empty each time); it comes last,
            # so that its last background compile may run on after the runs that are timed.
            for k in range(1 if cold else 0, repeats + 1):
                if cold:
                    run_env = {**env, "DWBOPT_CACHE": os.path.join(work, f"cold-{k}")}
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "dwbopt", "solve", *args,
                                "--out", os.path.join(work, "out"), "--force"],
                               check=True, capture_output=True, env=run_env, cwd=cwd)
                if k:
                    times.append(time.perf_counter() - t0)
                if not cold or k < repeats:
                    # The warm-up's background compile done before the runs that are timed
                    # (and a cold run's before the next).
                    with _cache(run_env.get("DWBOPT_CACHE")):
                        wait_for_background()
            out[label] = float(np.median(times))
    return out


#: The first solve of a problem the compile cache has not seen (the default options).
FIRST_SOLVE = "structured, a new problem's first solve (cold cache)"


@contextlib.contextmanager
def _cache(folder: str | None):
    """``DWBOPT_CACHE`` set to ``folder`` (when given) in this process, for a while."""
    previous = os.environ.get("DWBOPT_CACHE")
    if folder:
        os.environ["DWBOPT_CACHE"] = folder
    try:
        yield
    finally:
        if previous is None:
            os.environ.pop("DWBOPT_CACHE", None)
        else:
            os.environ["DWBOPT_CACHE"] = previous


MEMORY_SCRIPT = """
import sys, numpy as np
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe
from dwbopt.nlp.expanded import transcribe_expanded
problem = read_problem(example(sys.argv[1])).regrid(strokes=np.linspace(-60, 60, int(sys.argv[2])))
construct = transcribe_expanded if sys.argv[3] == "expanded" else transcribe
result = solve_transcription(construct(problem, **({"compile": True} if sys.argv[3] == "compiled" else {})))
assert result.success
# VmHWM: this process's own peak (ru_maxrss would carry the parent's over the exec)
print(next(line.split()[1] for line in open("/proc/self/status") if line.startswith("VmHWM")))
"""


def bench_memory(sizes: list[int], expanded_up_to: int = 200) -> dict:
    """Peak memory (resident, MB) of one whole solve per grid size and construction, each in a
    process of its own."""
    import subprocess
    import sys

    out: dict[str, list] = {"points": list(sizes), "structured": [], "expanded": []}
    kind = "compiled" if compiler() else "structured"
    for n in sizes:
        for label, construct in (("structured", kind), ("expanded", "expanded")):
            if label == "expanded" and n > expanded_up_to:
                out[label].append(None)
                continue
            run = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, FLAGSHIP, str(n), construct],
                                 capture_output=True, text=True)
            out[label].append(int(run.stdout.split()[-1]) / 1024 if run.returncode == 0 else None)
    return out


def bench_multistart(n_starts: int, seed: int = 0) -> dict:
    """Flagship solves per second from scrambled-Sobol starts inside the packaging box, with
    one built solver (the structured construction's parameters make that possible), each a
    whole solve: IPOPT, then the closed-form re-analysis that verifies it."""
    import dataclasses

    from scipy.stats import qmc

    problem = read_problem(example(FLAGSHIP))
    t0 = time.perf_counter()
    tr = transcribe(problem, compile=compiler() is not None, wait=True)
    solver = make_solver(tr, monitor=False)   # as a study's worker builds it
    build = time.perf_counter() - t0
    lo, hi = tr.lbx[:tr.n_free], tr.ubx[:tr.n_free]
    starts = qmc.scale(qmc.Sobol(tr.n_free, scramble=True, seed=seed).random(n_starts), lo, hi)
    objectives, converged = [], 0
    t0 = time.perf_counter()
    for start in starts:
        x0 = tr.x0.copy()
        x0[:tr.n_free] = start
        # As a study's worker solves: no re-solves to confirm what binds.
        result = solve_transcription(dataclasses.replace(tr, x0=x0), solver, confirm=False)
        objectives.append(result.objective)
        converged += result.success
    seconds = time.perf_counter() - t0
    return {"starts": n_starts, "seconds": seconds, "solves_per_s": n_starts / seconds,
            "compiled": compiler() is not None,
            "build_s": build, "converged": converged,
            "best_objective": float(min(objectives)), "worst_objective": float(max(objectives))}


def bench_explore(n_starts: int, workers: int = 2) -> dict:
    """``dwbopt explore`` of the flagship on a local Dask cluster: the problem's start and
    ``n_starts`` Sobol starts, each with the closed-form states of its layout, on ``workers``
    processes that build (or load) the solver once each."""
    from ..studies.explore import explore

    problem = read_problem(example(FLAGSHIP))
    e = explore(problem, n_starts, seed=0, workers=workers, progress=False)
    n = len(e.outcomes)
    return {"starts": n, "workers": workers, "seconds": e.seconds, "startup_s": e.startup_seconds,
            "solves_per_s": n / e.seconds, "optima": len(e.optima),
            "per_start_ms": 1000 * e.per_start_seconds,
            "best_objective": e.optima[0].objective if e.optima else None,
            "converged": sum(o.success for o in e.outcomes)}


#: The problem with two optima that ``explore`` and the genetic algorithm race to find.
TWO_OPTIMA = "fs_fvsa_two_ways.yaml"


def bench_two_optima(n_starts: int, budget_s: float, generations: int = 20) -> dict:
    """Time to find both optima of :data:`TWO_OPTIMA`: ``dwbopt explore`` (the problem's start
    and ``n_starts`` Sobol starts on a local 2-worker Dask cluster, its wall time from the call
    to the verified optima, the cluster's start included) against pymoo's genetic algorithm
    (population 50, restarted with a new seed every ``generations`` generations until
    ``budget_s``), given the same penalised model.  The GA has found an optimum when one of its
    evaluations lies in that optimum's basin (nearer it than any other optimum, in units of the
    box) with an objective within 1 % of it."""
    import dataclasses

    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import ElementwiseProblem
    from pymoo.optimize import minimize as pymoo_minimize

    from ..studies.explore import explore, sobol_starts, solve_start

    problem = read_problem(example(TWO_OPTIMA))
    t0 = time.perf_counter()
    e = explore(problem, n_starts, seed=0, workers=2, progress=False)
    wall = time.perf_counter() - t0
    optima = [o for o in e.optima if o.verified]
    lower = np.array([f.lower for f in problem.free])
    upper = np.array([f.upper for f in problem.free])
    centres = np.array([(o.solution - lower) / (upper - lower) for o in optima])

    def basin(x: np.ndarray) -> int:
        return int(np.argmin(np.linalg.norm(centres - (x - lower) / (upper - lower), axis=1)))

    # The same starts in one process, in order, until both optima are reached: a copy of the
    # problem, so that its solver is built (once) inside the timing.
    own = dataclasses.replace(problem, name=f"{problem.name}-in-process")
    t0 = time.perf_counter()
    in_process: list[float | None] = [None] * len(optima)
    for start in sobol_starts(own, n_starts, 0):
        solution, _ = solve_start(own, start)
        if solution is not None and solution.verified:
            k = basin(solution.x[:len(lower)])
            if in_process[k] is None and solution.objective <= optima[k].objective * 1.01:
                in_process[k] = time.perf_counter() - t0
        if all(f is not None for f in in_process):
            break
    box = BlackBoxObjective(problem)

    class Wrapped(ElementwiseProblem):
        def __init__(self):
            super().__init__(n_var=len(lower), n_obj=1, xl=lower, xu=upper)

        def _evaluate(self, x, out, *args, **kwargs):
            if box.log and box.log[-1][0] > budget_s:
                raise _Budget()
            out["F"] = box(np.asarray(x))

    restarts = 0
    try:
        while not box.log or box.log[-1][0] <= budget_s:
            pymoo_minimize(Wrapped(), GA(pop_size=50), ("n_gen", generations), seed=restarts,
                           verbose=False)
            restarts += 1
    except _Budget:
        pass
    found: list[float | None] = [None] * len(optima)
    for (t, objective, violation), x in zip(box.log, box.points, strict=True):
        if violation > 1e-4:
            continue
        k = basin(x)
        if found[k] is None and objective <= optima[k].objective * 1.01:
            found[k] = t
    return {"starts": len(e.outcomes), "optima": [o.objective for o in optima],
            "coordinates": [o.solution.tolist() for o in optima], "explore_s": wall,
            "explore_cluster_s": e.startup_seconds, "in_process_found_s": in_process,
            "in_process_both_s": (None if any(f is None for f in in_process)
                                  else max(in_process)), "ga_budget_s": budget_s,
            "ga_restarts": restarts, "ga_evaluations": len(box.log), "ga_found_s": found,
            "ga_both_s": None if any(f is None for f in found) else max(found)}


def bench_tolerance(samples: int, repeats: int = 3) -> dict:
    """Monte Carlo throughput of ``dwbopt tolerance``: the paper's offset layout with the shipped
    tolerances over 13 wheel strokes, compiled where a compiler is installed; the median of
    ``repeats`` runs after one that compiles and warms up (a noisy 2-core machine)."""
    import numpy as np

    from ..io.tolerance_file import read_tolerances
    from ..problem.grid import Grid
    from ..studies.tolerance import tolerance_study

    layout = read_layout(example(LAYOUT))
    tol = read_tolerances(example("mori2014_tolerances.yaml"), tuple(layout.hardpoints))
    grid = Grid(np.arange(-60.0, 61.0, 10.0), [0.0])
    runs = [tolerance_study(layout, grid, tol, samples=samples, linearity=())
            for _ in range(repeats + 1)]
    seconds = float(np.median([r.seconds for r in runs[1:]]))
    n = samples * grid.size
    return {"samples": samples, "states": grid.size, "seconds": seconds, "repeats": repeats,
            "sample_states_per_s": n / seconds, "compiled": compiler() is not None,
            "quantities": len(runs[0].quantities)}


OPTION_SETS = {
    "SX, expand, exact Hessian (default)": {"expand": True, "opts": {}},
    "MX, no expand, exact Hessian": {"expand": False, "opts": {}},
    "SX, expand, limited-memory Hessian": {"expand": True,
                                           "opts": {"ipopt.hessian_approximation": "limited-memory"}},
    "SX, expand, JIT-compiled (gcc -O1)": {"expand": True, "jit": True, "opts": {}},
}


def bench_options(repeats: int = 3, jit: bool = True) -> dict:
    problem = read_problem(example(FLAGSHIP))
    tr = transcribe_expanded(problem)
    out = {}
    for name, spec in OPTION_SETS.items():
        if spec.get("jit") and not compiler_available():
            out[name] = {"skipped": "no C compiler"}
            continue
        if spec.get("jit") and not jit:
            out[name] = {"skipped": "quick mode (compiling takes minutes)"}
            continue
        opts = {"expand": spec["expand"], "print_time": False, "error_on_fail": False,
                "ipopt.tol": 1e-9, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.max_iter": 3000}
        opts.update(spec["opts"])
        if spec.get("jit"):
            opts.update({"jit": True, "compiler": "shell",
                         "jit_options": {"flags": ["-O1"], "verbose": False}})
        t0 = time.perf_counter()
        solver = ca.nlpsol("bench", "ipopt", tr.nlp, opts)
        build = time.perf_counter() - t0
        times, objective, iterations, status = [], math.nan, 0, ""
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol = solver(x0=tr.x0, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg)
            times.append(time.perf_counter() - t0)
            stats = solver.stats()
            objective, iterations, status = float(sol["f"]), stats["iter_count"], stats["return_status"]
        out[name] = {"build_s": build, "solve_s": float(np.median(times)), "iterations": iterations,
                     "objective": objective, "status": status}
    return out


def _fmt(v, digits: int = 3) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        if v == 0 or not math.isfinite(v):
            return str(v)
        return f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:,.0f}"
    return str(v)


#: The black boxes' names in the tables.
BLACK_BOX_LABELS = {"cma_es": "CMA-ES (`cma`, bounded, σ0 = ¼ of the mean box)",
                    "ga": "genetic algorithm (pymoo GA, population 50)",
                    "de": "scipy differential_evolution", "nelder_mead": "scipy Nelder-Mead"}
DESIGN_TITLES = {"flagship": f"the flagship, problems/{FLAGSHIP}",
                 "all_free": "all 33 hardpoint coordinates free within ±5 mm, "
                             "problems/mori2014_all_free.yaml"}


def design_markdown(d: dict) -> list[str]:
    """The design race's tables: IPOPT and every black box, per problem."""
    lines = ["", "## Design solve: IPOPT against black-box searches", "",
             f"Each black box minimises the same penalised objective (objective + 1e4 × "
             f"violation², dwbopt's analysis of the layout on the problem's grid) for at most "
             f"{d['budget_s']:g} s; its time is the first evaluation within 1 % of IPOPT's "
             "objective with every hard limit met (violation ≤ 1e-4). The ratio is to IPOPT's "
             "solve as a user's second solve runs it (compiled, warm cache)."]
    for key, row in d.get("problems", {}).items():
        fast = row.get("ipopt_compiled_s") or row["ipopt_s"]
        lines += ["", f"### {row['free']} free coordinates: {DESIGN_TITLES.get(key, key)}", "",
                  "| method | time [s] | objective | violation | evaluations | time ratio to IPOPT |",
                  "|---|---:|---:|---:|---:|---:|"]
        if row.get("ipopt_compiled_s") is not None:
            lines.append(f"| IPOPT, exact derivatives, compiled (warm cache) | {fast:.3f} | "
                         f"{_fmt(row['ipopt_objective'], 5)} | {_fmt(row['ipopt_violation'])} | "
                         f"{row['ipopt_iterations']} iterations | 1 |")
        lines.append(f"| IPOPT, exact derivatives, CasADi VM (model build {row['ipopt_build_s']:.2f} s) | "
                     f"{row['ipopt_s']:.3f} | {_fmt(row['ipopt_objective'], 5)} | "
                     f"{_fmt(row['ipopt_violation'])} | {row['ipopt_iterations']} iterations | "
                     f"{_fmt(row['ipopt_s'] / fast)} |")
        for name in BLACK_BOXES:
            b = row[name]
            ratio = _fmt(b["ratio"]) if b["reached"] else \
                f"never reached (> {_fmt(b['ratio_lower_bound'])})"
            lines.append(f"| {BLACK_BOX_LABELS[name]} | {b['seconds']:.2f} | "
                         f"{_fmt(b['objective'], 5)} | {_fmt(b['violation'])} | "
                         f"{b['evaluations']} | {ratio} |")
    return lines


def pareto_markdown(p: dict) -> list[str]:
    """The two-goal race: dwbopt pareto's verified front against NSGA-II's."""
    if p["nsga2_reached"]:
        outcome = (f"reached the front's hypervolume after {p['nsga2_seconds']:.1f} s: "
                   f"**{_fmt(p['ratio'])}×** dwbopt's time")
    else:
        outcome = (f"did not reach it in its budget of {p['nsga2_budget_s']:.0f} s "
                   f"({_fmt(p['nsga2_budget_s'] / p['dwbopt_s'])}× dwbopt's time): "
                   f"**{100 * p['hypervolume_share']:.1f} %** of the front's hypervolume")
    return ["", f"## Two goals: `dwbopt pareto` against NSGA-II (problems/{PARETO_PROBLEM})", "",
            f"dwbopt's ε-constraint front ({p['dwbopt_points']} verified points, each point "
            f"IPOPT's optimum re-checked by the closed form) took {p['dwbopt_s']:.1f} s on "
            f"{p.get('dwbopt_where', 'its Dask cluster')}; its hypervolume is "
            f"{_fmt(p['dwbopt_hypervolume'], 4)} (reference "
            f"point 1.1 × its worst goals, {_fmt(p['reference'][0], 4)}, "
            f"{_fmt(p['reference'][1], 4)}). pymoo's NSGA-II (population 40, the same goals and "
            f"limits through the same analysis, the violation as its constraint) made "
            f"{p['nsga2_evaluations']} evaluations ({p['nsga2_feasible']} feasible) and "
            f"{outcome}."]


def two_optima_markdown(t: dict) -> list[str]:
    """The two-optimum race's table (:func:`bench_two_optima`), each time against dwbopt's
    multistart in one process."""
    def cell(v: float | None) -> str:
        return "never" if v is None else f"{v:.2f}"

    base = t["in_process_both_s"]

    def ratio(v: float | None, budget: float) -> str:
        if base is None:
            return "—"
        return f"{v / base:.0f}" if v is not None else f"never (> {budget / base:.0f})"

    coords = ", ".join(f"{c[0]:.2f} mm" for c in t["coordinates"])
    return ["", f"## Both optima of a two-optimum problem (problems/{TWO_OPTIMA})", "",
            f"The problem has {len(t['optima'])} verified optima (objectives "
            f"{', '.join(_fmt(o, 6) for o in t['optima'])}; its free coordinate at {coords}). "
            "An optimum is found when a solve or an evaluation lies in its basin within 1 % of its "
            "objective. dwbopt's multistart: explore's Sobol starts solved one after another in "
            "one process (its solver built once, inside the timing) until both are found; "
            f"`dwbopt explore` on a local 2-worker Dask cluster ({t['starts']} starts), from the "
            "call to its verified optima, the cluster's start and the workers' builds included; "
            "pymoo's genetic algorithm (population 50, restarted with a new seed every 20 "
            f"generations, {t['ga_restarts']} runs, {t['ga_evaluations']} evaluations) on the "
            f"same penalised model for up to {t['ga_budget_s']:.0f} s.", "",
            "| method | optimum 1 [s] | optimum 2 [s] | both [s] | ratio to the multistart |",
            "|---|---:|---:|---:|---:|",
            f"| dwbopt multistart, one process | {' | '.join(map(cell, t['in_process_found_s']))} | "
            f"{cell(base)} | 1 |",
            f"| dwbopt explore, 2 Dask workers | — | — | {t['explore_s']:.2f} | "
            f"{ratio(t['explore_s'], t['explore_s'])} |",
            f"| genetic algorithm | {' | '.join(map(cell, t['ga_found_s']))} | "
            f"{cell(t['ga_both_s'])} | {ratio(t['ga_both_s'], t['ga_budget_s'])} |"]


def bench_markdown(data: dict) -> str:
    m, f, d, s, o = (data[k] for k in ("machine", "forward", "design", "scaling", "options"))
    lines = ["# dwbopt benchmark", "",
             f"Machine: {m['cpu']}, {m['cores']} cores; Python {m['python']}, CasADi {m['casadi']}, "
             f"numpy {m['numpy']}, C compiler: {m['compiler']}. Mode: {data['mode']}. "
             f"Written by `dwbopt bench{' --quick' if data['mode'] == 'quick' else ''}`.", "",
             "## Forward analysis (the paper's offset layout, random θ_L and rack states)", "",
             "| method | states | states/s | dwbopt's speed-up | max point difference from dwbopt [mm] |",
             "|---|---:|---:|---:|---:|",
             f"| dwbopt closed form (CasADi, layout folded in, {'JIT' if f['jit'] else 'no JIT'}, "
             f"2 threads) | {f['states']} | {_fmt(f['dwbopt_states_per_s'])} | 1 | — |",
             f"| dwbopt closed form, plain CasADi VM (what `analyze` runs) | {f['states']} | "
             f"{_fmt(f['dwbopt_vm_states_per_s'])} | "
             f"{_fmt(f['dwbopt_states_per_s'] / f['dwbopt_vm_states_per_s'])} | 0 |",
             f"| paper's method: Euler frames + Newton-Raphson per state (numpy) | {f['newton_states']} | "
             f"{_fmt(f['newton_states_per_s'])} | {_fmt(f['ratio_vs_newton'])} | "
             f"{f['max_point_difference_newton_mm']:.2g} |",
             f"| generic root solve of all 15 point coordinates (scipy fsolve) | {f['rootsolve_states']} | "
             f"{_fmt(f['rootsolve_states_per_s'])} | {_fmt(f['ratio_vs_rootsolve'])} | "
             f"{f['max_point_difference_rootsolve_mm']:.2g} |", "",
             f"dwbopt's compiled path took {f['dwbopt_build_s']:.2f} s to build (once per layout). "
             "The slower methods are timed on a subset of the same states.", "",
             ]
    if "mechanisms" in data:
        lines += [
             "## Corners without a closed form (Newton on the named closures)", "",
             "The compiled sweep: each state from its neighbour 1 mm away (a predictor along the "
             "tangent, two Newton steps), sweeps of 64 states from random racks' zero-stroke "
             "states, 2 threads; then a whole 161 × 5 stroke × rack grid by sweeps, against the "
             "continuation from the design position at every state.", "",
             "| corner | sweep kernel: states/s | converged | grid by sweeps: states/s | "
             "grid by continuation: states/s | speed-up | largest state difference |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for kind, label in (("five_link", "five-link rear (problems/five_link_rear.yaml)"),
                        ("macpherson", "MacPherson front (problems/macpherson_front.yaml)")):
        if kind not in data.get("mechanisms", {}):
            continue
        k = data["mechanisms"][kind]
        lines.append(f"| {label} | {_fmt(k['kernel_states_per_s'])} | "
                     f"{100 * k['kernel_converged']:.1f} % | {_fmt(k['sweep_states_per_s'])} | "
                     f"{_fmt(k['continuation_states_per_s'])} | "
                     f"×{k['sweep_states_per_s'] / k['continuation_states_per_s']:.1f} | "
                     f"{k['max_state_difference']:.2g} |")
    if "loads" in data:
        lines += ["", "## Member loads (`dwbopt loads`: every member, joint and pickup at a state)",
                  "", "One combined case at random analysed states (stroke ±25 mm, rack ±15 mm): "
                  "the statics of each corner's load path, one linear solve per state, in CasADi's "
                  "VM (what `dwbopt loads` runs) and with the layout and the case folded in, "
                  "JIT-compiled (-O3) on 2 threads.", "",
                  "| corner | states | rows per state | VM: states/s | compiled: states/s | "
                  "speed-up | largest difference [N] |", "|---|---:|---:|---:|---:|---:|---:|"]
        for kind, k in data["loads"].items():
            fast = k.get("compiled_states_per_s")
            lines.append(f"| {kind.replace('_', ' ')} | {k['states']} | {k['rows']} | "
                         f"{_fmt(k['vm_states_per_s'])} | {_fmt(fast) if fast else '—'} | "
                         f"{'×' + format(fast / k['vm_states_per_s'], '.1f') if fast else '—'} | "
                         f"{k['max_difference_N']:.2g} |" if fast else
                         f"| {kind.replace('_', ' ')} | {k['states']} | {k['rows']} | "
                         f"{_fmt(k['vm_states_per_s'])} | — | — | — |")
    if "compliance" in data:
        lines += compliance_markdown(data["compliance"])
    if "web" in data:
        lines += web_markdown(data["web"])
    lines += design_markdown(d)
    if "pareto" in data:
        lines += pareto_markdown(data["pareto"])
    lines += ["", "## Scaling with the grid (flagship problem, × 3 rack strokes)", "",
              "Structured construction (dwbopt's: per-point derivative blocks assembled by index "
              "gathers) beside the expanded baseline (the whole NLP expanded and differentiated by "
              "CasADi), in one run.", "",
              "| wheel strokes | compiled, warm: build [s] | solve [s] | VM: build [s] | solve [s] | "
              "iterations | baseline: build [s] | solve [s] | build speed-up (compiled) | "
              "same optimum |", "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]

    def cell(v, digits):
        return "—" if v is None else f"{v:.{digits}f}"

    for i, n in enumerate(s["points"]):
        eb, eo = s["expanded_build_s"][i], s["expanded_objective"][i]
        cb = s["compiled_build_s"][i]
        same = all(abs(v - s["objective"][i]) <= 1e-9 * max(1, abs(v))
                   for v in (eo, s["compiled_objective"][i]) if v is not None)
        speed = f"×{eb / cb:.0f}" if eb is not None and cb else "—"
        lines.append(f"| {n} | {cell(cb, 2)} | {cell(s['compiled_seconds'][i], 3)} | "
                     f"{s['build_s'][i]:.2f} | {s['seconds'][i]:.3f} | {s['iterations'][i]} | "
                     f"{cell(eb, 2)} | {cell(s['expanded_seconds'][i], 3)} | {speed} | "
                     f"{'yes' if same else 'no'} |")
    if s.get("cold_build_s") is not None:
        lines += ["", f"A cold compile cache (the first solve of this problem structure) adds "
                  f"{s['cold_build_s'] - (s['compiled_build_s'][0] or 0):.1f} s once; every grid size "
                  "after it loads the same libraries."]
    ms = data["multistart"]
    lines += ["", f"Fitted exponent of solver time versus grid size: **{s['exponent']:.2f}** "
              f"(per iteration: {s['exponent_per_iteration']:.2f}).", "",
              "## Multistart with one built solver (flagship problem)", "",
              f"{ms['starts']} scrambled-Sobol starts inside the packaging box: "
              f"**{ms['solves_per_s']:.1f} solves per second** on one core ({ms['seconds']:.2f} s, "
              f"solver built once in {ms['build_s']:.2f} s); {ms['converged']} converged, objectives "
              f"{ms['best_objective']:.6g} to {ms['worst_objective']:.6g}.", ""]
    ex = data.get("explore")
    if ex:
        lines += ["## `dwbopt explore` on a local Dask cluster (flagship problem)", "",
                  f"{ex['starts']} starts (the problem's own and scrambled-Sobol ones), each from "
                  f"the closed-form states of its layout, on {ex['workers']} worker processes: "
                  f"**{ex['solves_per_s']:.1f} solves per second** ({ex['seconds']:.2f} s, each "
                  f"worker's build included, after {ex['startup_s']:.2f} s to start the cluster; "
                  f"a start takes {ex.get('per_start_ms', float('nan')):.1f} ms on its worker); "
                  f"{ex['converged']} converged, {ex['optima']} distinct optim"
                  f"{'um' if ex['optima'] == 1 else 'a'}, the best {_fmt(ex['best_objective'], 9)}.",
                  ""]
    if "two_optima" in data:
        lines += two_optima_markdown(data["two_optima"])
    tl = data.get("tolerance")
    if tl:
        lines += ["## Tolerance Monte Carlo (`dwbopt tolerance`, the paper's offset layout)", "",
                  f"{tl['samples']:,} sampled layouts × {tl['states']} wheel strokes, "
                  f"{tl['quantities']} characteristics each, "
                  f"{'compiled' if tl['compiled'] else 'in CasADi VM'}: "
                  f"**{tl['sample_states_per_s']:,.0f} sample-states per second** "
                  f"({tl['seconds']:.2f} s, the median of {tl.get('repeats', 3)} runs after a "
                  "warm-up).", ""]
    pr = data["process"]
    base = FILED_LABEL if FILED_LABEL in pr else "expanded construction"
    against = "the code when the goal was set" if base == FILED_LABEL else "the expanded construction"
    lines += ["## `dwbopt solve` of the flagship, whole processes side by side", "",
              f"| run | seconds | ratio to {against} |", "|---|---:|---:|"]
    lines += [f"| {label} | {sec:.2f} | {sec / pr[base]:.2f} |" for label, sec in pr.items()]
    if base != FILED_LABEL:
        lines += ["", f"(No git history beside the package: {FILED_LABEL} not measured.)"]
    if FIRST_SOLVE in pr:
        lines += ["", "A new problem's first solve (its own empty compile cache each time, the "
                  "default options) against the same solve with `--no-compile`: "
                  f"**{pr[FIRST_SOLVE] / pr['structured, --no-compile']:.2f}×**. It is solved "
                  "uncompiled while the compiler builds the cache in the background for the next "
                  "solve: no solve waits for a compiler."]
    if "car" in data:
        lines += [""] + car_markdown(data["car"])
    mem = data["memory"]
    lines += ["", "## Peak memory of one solve (a process each, flagship problem × 3 rack strokes)", "",
              "| wheel strokes | grid points | structured [MB] | expanded baseline [MB] |",
              "|---:|---:|---:|---:|"]

    def mb(v):
        return "—" if v is None else f"{v:.0f}"

    lines += [f"| {n} | {3 * n} | {mb(a)} | {mb(b)} |"
              for n, a, b in zip(mem["points"], mem["structured"], mem["expanded"], strict=True)]
    lines += ["",
              "## CasADi options (flagship problem)", "",
              "| option set | build [s] | solve [s] | iterations | objective | status |",
              "|---|---:|---:|---:|---:|---|"]
    for name, r in o.items():
        if "skipped" in r:
            lines.append(f"| {name} | skipped: {r['skipped']} | | | | |")
        else:
            lines.append(f"| {name} | {r['build_s']:.2f} | {r['solve_s']:.3f} | {r['iterations']} | "
                         f"{_fmt(r['objective'], 6)} | {r['status']} |")
    lines.append("")
    return "\n".join(lines)


def web_markdown(w: dict) -> list[str]:
    head = ["", "## Web app: an edit's answer (`dwbopt serve`, headless Chromium)", ""]
    if "skipped" in w:
        return head + [f"Not measured: {w['skipped']}."]
    return head + [
        f"{w['edits']} edits of the Formula Student axle's inner tie-rod joint typed into the "
        "page's table, each timed in the page from the change to the redrawn page: the curves "
        "of 5 characteristics over 61 strokes × 3 racks and both corners in 3-D, from one "
        "request. Goals: ≤ 150 ms in the browser and ≤ 20 ms on the server (95th percentile).",
        "", "| measured | median [ms] | 95th percentile [ms] | goal [ms] | met |",
        "|---|---:|---:|---:|---|",
        f"| browser: edit → page redrawn | {w['browser_median_ms']:.1f} | {w['browser_p95_ms']:.1f} "
        f"| 150 | {'yes' if w['browser_p95_ms'] <= 150 else 'no'} |",
        f"| server: the curves | {w['curves_median_ms']:.1f} | {w['curves_p95_ms']:.1f} | 20 | "
        f"{'yes' if w['curves_p95_ms'] <= 20 else 'no'} |",
        f"| server: curves and 3-D scene | {w['server_median_ms']:.1f} | {w['server_p95_ms']:.1f} "
        "| | |"]


def run_bench(output: OutputFolder, quick: bool, states: int | None = None,
              budget: float | None = None, sizes: list[int] | None = None) -> int:
    """Every measurement, into the reserved ``output`` folder."""
    folder = output.given
    states = states or 10000
    budget = budget if budget is not None else (2.0 if quick else 60.0)
    sizes = sizes or ([13, 25] if quick else [13, 25, 49, 97, 193, 385, 769])
    with output.writing() as tmp:
        print(f"dwbopt bench ({'quick' if quick else 'full'}): forward analysis ...", flush=True)
        forward = bench_forward(states, n_newton=min(states, 2000 if quick else 10000),
                                n_root=min(states, 100 if quick else 500))
        print(f"  dwbopt {forward['dwbopt_states_per_s']:,.0f} states/s; ×{forward['ratio_vs_newton']:.0f} "
              f"the paper's Newton, ×{forward['ratio_vs_rootsolve']:.0f} a generic root solve", flush=True)
        print("dwbopt bench: the five-link and the MacPherson by Newton sweeps ...", flush=True)
        mechanisms = bench_mechanisms(50 if quick else 400)
        print("  " + "; ".join(f"{k}: {v['kernel_states_per_s']:,.0f} states/s (sweep kernel)"
                               for k, v in mechanisms.items()), flush=True)
        print("dwbopt bench: member loads ...", flush=True)
        member_loads = bench_loads(2000 if quick else 20000)
        print("  " + "; ".join(f"{k}: {v.get('compiled_states_per_s', v['vm_states_per_s']):,.0f} "
                               "states/s" for k, v in member_loads.items()), flush=True)
        print("dwbopt bench: compliance ...", flush=True)
        compliance = bench_compliance(2000 if quick else 20000)
        print(f"  {compliance.get('compiled_states_per_s', compliance['vm_states_per_s']):,.0f} "
              "compliant states/s", flush=True)
        print("dwbopt bench: the web app's answer to an edit, in headless Chromium ...", flush=True)
        web = bench_web(10 if quick else 40)
        print("  " + (web["skipped"] if "skipped" in web else
                      f"{web['browser_p95_ms']:.0f} ms in the browser (95th percentile), "
                      f"{web['curves_p95_ms']:.1f} ms on the server for the curves"), flush=True)
        print("dwbopt bench: design solve, IPOPT versus black-box search ...", flush=True)
        design = bench_design(budget, compiled=not quick)
        print("dwbopt bench: dwbopt pareto against NSGA-II ...", flush=True)
        pareto = bench_pareto(budget_factor=1 if quick else 100, max_budget_s=5 if quick else 600)
        print(f"dwbopt bench: scaling over {sizes} wheel strokes ...", flush=True)
        scaling = bench_scaling(sizes, compiled=not quick)
        print("dwbopt bench: multistart with one built solver ...", flush=True)
        multistart = bench_multistart(16 if quick else 128)
        # Before the Dask cluster: its shutdown lingers on the two cores for a while.
        print("dwbopt bench: tolerance Monte Carlo ...", flush=True)
        tolerance = bench_tolerance(1000 if quick else 10_000, repeats=5)
        print("dwbopt bench: explore on a local Dask cluster ...", flush=True)
        explored = bench_explore(31 if quick else 255)
        print("dwbopt bench: both optima of a two-optimum problem, explore against the GA ...",
              flush=True)
        two_optima = bench_two_optima(16 if quick else 32, budget if quick else 60.0)
        print("dwbopt bench: dwbopt solve as whole processes ...", flush=True)
        process = bench_process(1 if quick else 3, quick)
        print("dwbopt bench: the whole car's solve as whole processes ...", flush=True)
        car = bench_car(1 if quick else 3)
        print("dwbopt bench: peak memory ...", flush=True)
        memory = bench_memory([13] if quick else [13, 193, 501, 769])
        print("dwbopt bench: CasADi options ...", flush=True)
        options = bench_options(repeats=1 if quick else 3, jit=not quick)
        data = {"mode": "quick" if quick else "full", "machine": machine(), "forward": forward,
                "mechanisms": mechanisms, "loads": member_loads, "compliance": compliance,
                "web": web, "design": design,
                "pareto": pareto, "scaling": scaling, "multistart": multistart,
                "explore": explored, "two_optima": two_optima, "tolerance": tolerance,
                "process": process, "car": car,
                "memory": memory, "options": options}
        (tmp / "bench.json").write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        (tmp / "bench.md").write_text(bench_markdown(data), encoding="utf-8")
    print(bench_markdown(data))
    print(f"wrote {folder}/")
    return 0
