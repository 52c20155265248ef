"""One thin function per command: read → compute → write → print, and the exit code.

Heavy modules (CasADi's model, matplotlib) are imported by the command that needs them.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

from ..errors import InputError, shorten
from ..io.result_folder import OutputFolder, folder_name
from ..io.schema import RangeError, range_values

#: Default limit on the states one ``analyze`` may compute (grid and steering sweep).
MAX_STATES = 100_000  # about 0.6 GB of memory


def parse_range(text: str, what: str) -> list[float]:
    """``START:STOP:STEP`` (STOP included when on the step) or a comma list."""
    try:
        if ":" in text:
            return range_values(text, "value", 10_000_000).tolist()
        values = [float(v) for v in text.split(",") if v.strip()]
        if not all(math.isfinite(v) for v in values):
            raise RangeError(f"'{text}': every value must be finite")
        return values
    except RangeError as exc:
        raise InputError("command line", what, str(exc)) from None
    except ValueError:
        raise InputError("command line", what,
                         f"'{text}' is neither START:STOP:STEP nor a comma-separated list") from None


def _grid(strokes: list[float] | None, arm_angles: list[float] | None, racks: list[float]):
    from ..problem.grid import Grid

    option = "--stroke" if strokes is not None else "--arm-angle"
    for name, axes in ((option, (strokes if strokes is not None else arm_angles, [0.0])),
                       ("--rack", ([0.0], racks))):
        try:
            Grid(*axes)
        except ValueError as exc:
            raise InputError("command line", name, str(exc)) from None
    if strokes is not None:
        return Grid(strokes, racks)
    return Grid(arm_angles, racks, "lower_arm_angle")


def _folder(out: str | None, name: str) -> Path:
    return Path(out) if out else Path("results") / folder_name(name)


def run_analyze(path: Path, strokes: list[float] | None, arm_angles: list[float] | None,
                racks: list[float], out: str | None, force: bool = False,
                max_states: int = MAX_STATES, plots: bool = True,
                rolls: list[float] | None = None, cases_path: Path | None = None) -> int:
    import numpy as np

    from ..analysis.analyze import TRAVEL_SEARCH_MM, steering_count
    from ..analysis.summary import analyze_layout
    from ..characteristics.catalogue import BY_NAME
    from ..io.layout_file import read_layout
    from ..report.analyze import STATIC_ROWS, write_analysis

    layout = read_layout(path)
    if arm_angles is not None and not layout.mechanism.driving_angle_column:
        raise InputError("command line", "--arm-angle", f"a {layout.corner_type.replace('_', '-')} "
                         "corner has no lower-arm angle to sweep; sweep the wheel stroke (--stroke)")
    grid = _grid(strokes, arm_angles, racks)
    # The steering sweep: the grid's rack range, or at most the travel search's 2 × 301 states.
    steering = steering_count(racks, layout)
    if steering is None:       # the layout's own travel, searched on both sides
        steering = 2 * (2 * int(TRAVEL_SEARCH_MM) + 1)
    states = grid.size + steering + len(racks) + 1
    if states > max_states:
        raise InputError("command line", "--stroke/--rack", f"{states:,} states to compute (grid and "
                         f"steering sweep); at most {max_states:,} (raise it with --max-states)")
    cases = _compliance_cases(path, layout, cases_path) if cases_path is not None else ()
    folder = _folder(out, layout.name)
    with OutputFolder(folder, "analyze", (path,) + ((cases_path,) if cases_path else ()),
                      force) as output:
        # The layout's compliance block was checked against its load path when read.
        result = analyze_layout(layout, grid, None if rolls is None else np.array(rolls, float),
                                cases)
        with output.writing() as tmp:
            write_analysis(result, tmp, plots)
    print(f"{layout.name}: design position")
    for key in (k for k in STATIC_ROWS if k in result.design):
        print(f"  {key:<28s} {result.design[key]:>12.4f} {BY_NAME[key].unit_text}")
    for r, s in result.steer_at_zero_arm.items():
        print(f"  steer angle at θ_L=0, rack {r:g} mm {s:>8.3f} deg")
    failures = result.analysis.failures
    print(f"wrote {folder}/ ({result.analysis.n} states)")
    for warning in result.warnings:
        print(f"dwbopt: warning: {path}: {warning}", file=sys.stderr)
    for failure in result.roll.failures if result.roll is not None else []:
        print(f"dwbopt: error: {path}: {failure}", file=sys.stderr)
    if result.roll is not None and result.roll.failures:
        return 1
    failures += result.analysis.part_failures
    if failures:
        for f in failures[:10]:
            print(f"dwbopt: error: {path}: cannot assemble at {f.describe()}", file=sys.stderr)
        if len(failures) > 10:
            print(f"dwbopt: ... and {len(failures) - 10} more states (see summary.md)", file=sys.stderr)
        return 1
    nan = result.analysis.not_a_number()
    if nan:
        more = f" (and {len(nan) - 1} more)" if len(nan) > 1 else ""
        print(f"dwbopt: error: {path}: {nan[0]} is not a number{more}", file=sys.stderr)
        return 1
    return 0


def run_analyze_car(path: Path, given: dict[str, list[float] | None], out: str | None,
                    force: bool = False, plots: bool = True, max_states: int = MAX_STATES) -> int:
    """``dwbopt analyze CAR``: the car quantities at design and every wheel at the car states
    (``given``: heave, pitch, roll, rack from the command line; None takes the file's)."""
    import numpy as np

    from ..analysis.car import analyze_car_states, car_grid, car_parameters, car_values
    from ..io.car_file import STATE_KEYS, read_car
    from ..report.car import write_car_analysis

    car, states = read_car(path)
    for key, values in given.items():
        if values is None:
            continue
        unit, span = STATE_KEYS[key]
        if not values or max(abs(v) for v in values) > span:
            raise InputError("command line", f"--{key}", f"needs {key} values ({unit}) within "
                             f"±{span:g}")
        states[key] = np.array(values, float)
    count = int(np.prod([len(v) for v in states.values()]))
    if 4 * count > max_states:
        raise InputError("command line", "--heave/--pitch/--roll/--rack", f"{count:,} car states "
                         f"of four wheels to compute; at most {max_states // 4:,} (raise it with "
                         "--max-states)")
    grid = car_grid(states)
    values = car_values(car)
    result = analyze_car_states(car, grid)
    folder = _folder(out, car.name)
    with OutputFolder(folder, "analyze", (path,), force) as output, output.writing() as tmp:
        write_car_analysis(car, values, car_parameters(car), result, tmp, plots)
    print(f"{car.name}: the car at its design attitude")
    for key in ("front_roll_centre_height", "rear_roll_centre_height", "front_ride_frequency",
                "rear_ride_frequency", "roll_gradient", "lltd_front", "understeer_roll_steer"):
        print(f"  {key:<28s} {values[key]:>12.4f} {quantity_unit(key)}")
    print(f"wrote {folder}/ ({result.n} car states)")
    for failure in result.failures[:10]:
        print(f"dwbopt: error: {path}: {failure}", file=sys.stderr)
    return 1 if result.failures else 0


def quantity_unit(name: str) -> str:
    from ..characteristics.catalogue import quantity_info
    return quantity_info(name).unit_text


def run_sensitivity(path: Path, strokes: list[float], racks: list[float],
                    quantities: list[str] | None, out: str | None, force: bool = False) -> int:
    from ..analysis.sensitivity import sensitivity
    from ..characteristics.catalogue import COMPLIANCE_NAMES, QUANTITY_NAMES
    from ..errors import did_you_mean
    from ..io.layout_file import read_layout
    from ..report.sensitivity import write_sensitivity

    layout = read_layout(path)
    known = QUANTITY_NAMES + (COMPLIANCE_NAMES if layout.compliance is not None else ())
    for name in quantities or []:
        if name not in known:
            raise InputError("command line", "--quantities", f"'{name}' is not a characteristic"
                             f"{did_you_mean(name, known)}")
    grid = _grid(strokes, None, racks)
    if grid.size > 1000:
        raise InputError("command line", "--stroke/--rack", f"{grid.size} states; sensitivities "
                         "are for a few states (at most 1000)")
    with OutputFolder(_folder(out, f"{layout.name}-sensitivity"), "sensitivity", (path,),
                      force) as output:
        result = sensitivity(layout, grid, quantities)
        with output.writing() as tmp:
            write_sensitivity(result, tmp)
    for k, name in enumerate(result.quantities):
        top = ", ".join(f"{p} {v:+.3g}" for p, v in result.ranked(k, 0, 3))
        print(f"  {name:<28s} {top}")
    print(f"wrote {output.given}/ ({result.grid.size} states × {len(result.quantities)} quantities × "
          f"{len(result.parameters)} parameters)")
    return 0


def _compliance_cases(path: Path, layout, cases_path: Path) -> tuple:
    """The load cases of ``cases_path`` for the compliance of ``layout`` (which must have a
    ``compliance:`` block)."""
    from ..analysis.analyze import design_values
    from ..analysis.loads import carriers, member_names
    from ..io.load_cases_file import read_load_cases

    if layout.compliance is None:
        raise InputError(str(path), "corner", "--cases needs the corner's compliance: block "
                         "(bushings, compliant members): the loads alone are dwbopt loads")
    carried = carriers(layout)
    return read_load_cases(cases_path, layout, design_values(layout)["track"],
                           member_names(layout.mechanism, carried)).cases


def run_loads(path: Path, cases_path: Path, strokes: list[float], racks: list[float],
              out: str | None, force: bool = False, plots: bool = True,
              frame: str = "dwbopt", rolls: list[float] | None = None) -> int:
    from ..analysis.analyze import design_values
    from ..analysis.loads import carriers, loads, member_names
    from ..io.layout_file import read_layout
    from ..io.load_cases_file import read_load_cases
    from ..report.loads import write_loads

    layout = read_layout(path)
    try:
        carried = carriers(layout)
    except ValueError as exc:
        raise InputError(str(path), "corner.hardpoints", str(exc)) from None
    load_set = read_load_cases(cases_path, layout, design_values(layout)["track"],
                               member_names(layout.mechanism, carried))
    cases, sections = load_set.cases, dict(load_set.sections)
    grid = _grid(strokes, None, racks)
    if rolls:
        if layout.has("anti_roll_bar") and layout.actuation.bar_rate is None:
            raise InputError(str(path), "corner.anti_roll_bar.rate", "needed for loads in roll "
                             "(--roll): the bar's torsional rate in N·mm/deg, which sets its "
                             "drop link's force")
        from ..problem.grid import Grid

        try:
            grid = Grid(grid.strokes, grid.racks, rolls=rolls)
        except ValueError as exc:
            raise InputError("command line", "--roll", str(exc)) from None
    if grid.size * len(cases) > MAX_STATES:
        raise InputError("command line", "--stroke/--rack", f"{grid.size} states × {len(cases)} "
                         f"cases is more than {MAX_STATES}")
    with OutputFolder(_folder(out, f"{layout.name}-loads"), "loads", (path, cases_path),
                      force) as output:
        result = loads(layout, grid, cases, sections)
        compliant = None
        if layout.compliance is not None:     # the wheel's compliance under the same cases
            from ..analysis.compliance import compliance_over
            from ..problem.grid import Grid

            compliant = compliance_over(layout, Grid(grid.strokes, grid.racks), cases)
        with output.writing() as tmp:
            write_loads(result, tmp, plots, frame, compliant)
    for f in result.analysis.failures:
        print(f"  cannot assemble: {f.describe()}", file=sys.stderr)
    peak = max(((float(abs(result.values[c.name][result.row(m, "axial_force")]).max(initial=0.0)), m)
                for c in result.cases for m in result.members), default=None)
    if peak:
        print(f"  largest member force: {peak[1]} {peak[0]:.0f} N")
    print(f"wrote {output.given}/ ({len(cases)} cases × {result.analysis.q.shape[1]} states × "
          f"{len(result.members)} members)")
    return 1 if result.analysis.failures else 0


def run_serve(target: Path, port: int, open_browser: bool, screenshots: Path | None = None) -> int:
    """``dwbopt serve``: the folder (or a file's folder, opening that file) until Ctrl-C; with
    ``screenshots``, the page's pictures of a problem file's session instead."""
    from ..web.app import serve

    if screenshots is not None:
        return _web_screenshots(target, screenshots)
    if not 0 <= port < 65536:
        raise InputError("command line", "--port", f"a port from 0 to 65535, got {port}")
    if target.is_dir():
        root, opened = target, ""
    elif target.is_file():
        root, opened = target.parent, target.name
    else:
        raise InputError(str(target), None, "is neither a file nor a folder")
    serve(root.resolve(), port, open_browser, opened)
    return 0


def _web_screenshots(problem_path: Path, folder: Path) -> int:
    from ..io.problem_file import read_problem
    from ..io.yamlio import load_yaml
    from ..web.browser import chromium, screenshots

    read_problem(problem_path)        # a bad file is one line, before a browser starts
    start = load_yaml(problem_path).data.get("start")
    if not isinstance(start, str):
        raise InputError(str(problem_path), "start", "--screenshots needs a problem whose start "
                         "is a layout file")
    if chromium() is None:
        raise InputError("command line", "--screenshots", "needs Debian's chromium and the "
                         "playwright package (pip install 'dwbopt[test]')")
    root = problem_path.resolve().parent
    for path in screenshots(root, start, problem_path.name, folder):
        print(f"wrote {path}")
    return 0


def _report_failure(source: object, solution) -> None:
    """One line on stderr: why a solve is not a result, and what binds."""
    named = [f"{b.label} ({b.detail})" for b in solution.binding]
    more = f"; and {len(named) - 5} more (see report.md)" if len(named) > 5 else ""
    why = f"; binding: {'; '.join(named[:5])}{more}" if named else ""
    if solution.recheck_failures:
        why += f"; re-analysis: {solution.recheck_failures[0]}"
    el = solution.elastic
    if el is not None and el.misses:
        worst = max(el.misses, key=lambda m: m.relative)
        why += (f"; the closest layout (closest.yaml) misses {len(el.misses)} limit point(s), "
                f"{worst.label} by {worst.miss:.3g} {worst.unit}".rstrip())
    print(f"dwbopt: error: {source}: {solution.message}{why}", file=sys.stderr)


def _progress(quiet: bool):
    """IPOPT's iterations on stderr, when it is a terminal."""
    if quiet or not sys.stderr.isatty():
        return None

    def show(iteration: int, objective: float, violation: float) -> None:
        print(f"\r  iteration {iteration:4d}: objective {objective:.6g}, constraint violation "
              f"{violation:.2g}   ", end="", file=sys.stderr, flush=True)

    return show


def _compiling(no_compile: bool) -> bool:
    from ..compiled import wanted

    return wanted() and not no_compile


def run_solve(path: Path, out: str | None, force: bool = False, quiet: bool = False,
              no_compile: bool = False, plots: bool = True, construction: str = "structured") -> int:
    from ..io.problem_file import read_problem
    from ..report.solve import write_solution
    from ..studies.outcome import solve_problem

    problem = read_problem(path)
    with OutputFolder(_folder(out, problem.name), "solve", (path,), force) as output:
        folder = output.given
        progress = _progress(quiet)
        outcome = solve_problem(
            problem, _compiling(no_compile), construction,
            started=lambda size: print(f"dwbopt solve {problem.name}: {size}; IPOPT ...", flush=True),
            progress=progress,
            robust_started=lambda: print("  robust design: solving it again without tolerances, "
                                         "and checking both by Monte Carlo ...", flush=True),
            figures=plots)
        if progress:
            print(file=sys.stderr)
        solution, checked = outcome.solution, outcome.robustness
        with output.writing() as tmp:
            write_solution(outcome, tmp, plots)
    print(f"  {solution.message}; {solution.iterations} iterations, {solution.solver_seconds:.3f} s "
          f"solver, objective {solution.objective:.4g}, closure residual "
          f"{solution.closure_residual:.2g} mm, re-check {solution.recheck_difference:.2g}")
    if checked is not None:
        shares = [c.within if c else None for c in (checked.robust_check, checked.nominal_check)]
        print("  within every hard limit (Monte Carlo): " + ", ".join(
            f"{label} {'—' if v is None else f'{100 * v:.2f} %'}"
            for label, v in zip(("robust", "nominal"), shares, strict=True)))
    print(f"wrote {folder}/")
    if not solution.verified:
        _report_failure(path, solution)
        return 1
    return 0


def run_solve_car(path: Path, out: str | None, force: bool = False, quiet: bool = False,
                  no_compile: bool = False, plots: bool = True,
                  construction: str = "structured") -> int:
    """``dwbopt solve`` of a car problem: both axles and the car's rates in one NLP."""
    from ..io.car_file import read_car_problem
    from ..report.car import write_car_solution
    from ..studies.car import solve_car_problem

    problem = read_car_problem(path)
    with OutputFolder(_folder(out, problem.name), "solve", (path,), force) as output:
        folder = output.given
        progress = _progress(quiet)
        outcome = solve_car_problem(
            problem, _compiling(no_compile), construction,
            started=lambda size: print(f"dwbopt solve {problem.name}: {size}; IPOPT ...", flush=True),
            progress=progress, figures=plots)
        if progress:
            print(file=sys.stderr)
        with output.writing() as tmp:
            write_car_solution(outcome, tmp, plots)
    print(f"  {outcome.message}; {outcome.iterations} iterations, {outcome.solver_seconds:.3f} s "
          f"solver, objective {outcome.objective:.4g}, car re-check "
          + (f"{outcome.recheck_difference:.2g}" if not outcome.recheck_failure
             else outcome.recheck_failure))
    print(f"wrote {folder}/")
    if not outcome.verified:
        print(f"dwbopt: error: {path}: {outcome.message}"
              + ("; the solved car does not re-verify (see report.md)" if outcome.success else ""),
              file=sys.stderr)
        return 1
    return 0


def run_explore_car(path: Path, starts: int, seed: int, workers: int | None,
                    scheduler: str | None, out: str | None, force: bool = False,
                    plots: bool = True) -> int:
    """``dwbopt explore`` of a car problem: a multistart over both axles and the car's rates."""
    from ..io.car_file import read_car_problem
    from ..report.car import write_car_exploration
    from ..studies.car import explore_car, free_names

    problem = read_car_problem(path)
    folder = _folder(out, f"{problem.name}-explore")
    with OutputFolder(folder, "explore", (path,), force) as output:
        print(f"dwbopt explore {problem.name}: {starts + 1} starts ({len(free_names(problem))} "
              f"free values) on {scheduler or 'a local Dask cluster'} ...", flush=True)
        result = explore_car(problem, starts, seed, workers, scheduler, figures=plots)
        with output.writing() as tmp:
            write_car_exploration(result, tmp, plots)
    n = len(result.outcomes)
    print(f"  {n} starts in {result.seconds:.2f} s; {len(result.optima)} distinct optim"
          f"{'um' if len(result.optima) == 1 else 'a'}"
          + (f", best objective {result.best.objective:.9g}" if result.best else ""))
    for status, count in result.failures().items():
        print(f"  {count} start{'s' if count > 1 else ''}: {status}")
    print(f"wrote {folder}/")
    if result.best is None:
        print(f"dwbopt: error: {path}: no start reached a verified optimum", file=sys.stderr)
        return 1
    return 0


def run_explore(path: Path, starts: int, seed: int, workers: int | None, scheduler: str | None,
                out: str | None, force: bool = False, plots: bool = True) -> int:
    from ..io.problem_file import read_problem
    from ..report.explore import write_exploration
    from ..studies.explore import explore

    problem = read_problem(path)
    folder = _folder(out, f"{problem.name}-explore")
    with OutputFolder(folder, "explore", (path,), force) as output:
        print(f"dwbopt explore {problem.name}: {starts + 1} starts ({len(problem.free)} free "
              f"coordinates) on {scheduler or 'a local Dask cluster'} ...", flush=True)
        result = explore(problem, starts, seed, workers, scheduler)
        with output.writing() as tmp:
            write_exploration(result, tmp, plots)
    n = len(result.outcomes)
    print(f"  {n} starts in {result.seconds:.2f} s ({n / result.seconds:.1f} solves/s, after "
          f"{result.startup_seconds:.1f} s to start the cluster); "
          f"{len(result.optima)} distinct optim{'um' if len(result.optima) == 1 else 'a'}"
          + (f", best objective {result.best.objective:.9g} from {len(result.best.members)} starts"
             if result.best else ""))
    for status, count in result.failures().items():
        print(f"  {count} start{'s' if count > 1 else ''}: {status}")
    print(f"wrote {folder}/")
    if result.best is None:
        print(f"dwbopt: error: {path}: no start reached a verified optimum", file=sys.stderr)
        return 1
    return 0


def run_pareto_car(path: Path, points: int | None, out: str | None, force: bool = False,
                   plots: bool = True) -> int:
    """``dwbopt pareto`` of a car problem (one process: a car's point is a tenth of a second)."""
    from ..io.car_file import read_car_problem
    from ..report.car import write_car_front
    from ..studies.car import trace_car

    problem = read_car_problem(path)
    if problem.pareto is None:
        raise InputError(str(path), "pareto", "the car problem has no 'pareto:' block with the "
                         "two target groups")
    folder = _folder(out, f"{problem.name}-pareto")
    with OutputFolder(folder, "pareto", (path,), force) as output:
        a, b = problem.pareto.between
        print(f"dwbopt pareto {problem.name}: {points or problem.pareto.points} points between "
              f"{a} and {b} ...", flush=True)
        front = trace_car(problem, points)
        with output.writing() as tmp:
            write_car_front(front, tmp, plots)
    kept = front.kept
    print(f"  {len(kept)} of {len(front.points)} points kept in {front.seconds:.2f} s")
    print(f"wrote {folder}/")
    if len(kept) < len(front.points):
        failed = [p for p in front.points if not p.verified]
        if failed:
            print(f"dwbopt: error: {path}: {len(failed)} points did not verify "
                  f"(first: {failed[0].message})", file=sys.stderr)
            return 1
    return 0


def run_pareto(path: Path, points: int | None, workers: int | None, scheduler: str | None,
               out: str | None, force: bool = False, plots: bool = True) -> int:
    from ..io.problem_file import read_problem
    from ..report.pareto import write_front
    from ..studies.pareto import trace

    problem = read_problem(path)
    if problem.pareto is None:
        raise InputError(str(path), "pareto", "the problem has no 'pareto:' block (between: [A, B])")
    with OutputFolder(_folder(out, problem.name), "pareto", (path,), force) as output:
        folder = output.given
        n = points or problem.pareto.points
        a, b = problem.pareto.between
        print(f"dwbopt pareto {problem.name}: {n} points between {a} and {b} on "
              f"{scheduler or 'a local Dask cluster'} ...", flush=True)
        front = trace(problem, points, workers, scheduler)
        with output.writing() as tmp:
            write_front(front, tmp, plots)
    kept = front.kept
    print(f"  {len(kept)} of {len(front.points)} points on the front ({front.seconds:.1f} s); "
          f"{a} {min(p.goal_a for p in kept) if kept else float('nan'):.4g} … "
          f"{max(p.goal_a for p in kept) if kept else float('nan'):.4g}")
    for m in front.marks:
        where = (f"dominated by point {m.dominated_by + 1}" if m.dominated_by is not None
                 else m.note or "not dominated")
        print(f"  {m.label}: {a} {m.goal_a:.4g}, {b} {m.goal_b:.4g}: {where}")
    print(f"wrote {folder}/")
    if len(kept) < 2:
        print(f"dwbopt: error: {path}: fewer than two points on the front", file=sys.stderr)
        return 1
    return 0


def run_tolerance(path: Path, tolerances: Path, strokes: list[float], racks: list[float],
                  quantities: list[str] | None, samples: int, seed: int, workers: int | None,
                  scheduler: str | None, out: str | None, force: bool = False,
                  plots: bool = True) -> int:
    import numpy as np

    from ..characteristics.catalogue import COMPLIANCE_NAMES, QUANTITY_NAMES
    from ..errors import did_you_mean
    from ..io.layout_file import read_layout
    from ..io.tolerance_file import read_tolerances
    from ..report.tolerance import write_tolerance
    from ..studies.engine import available_mb
    from ..studies.tolerance import DEFAULT_QUANTITIES, monte_carlo_bytes, tolerance_study

    layout = read_layout(path)
    known = QUANTITY_NAMES + (COMPLIANCE_NAMES if layout.compliance is not None else ())
    for name in quantities or []:
        if name not in known:
            raise InputError("command line", "--quantities", f"'{name}' is not a characteristic"
                             f"{did_you_mean(name, known)}")
    tol = read_tolerances(tolerances, tuple(layout.hardpoints),
                          {n: layout.coordinate(n) for n in layout.bushing_rates})
    grid = _grid(strokes, None, racks)
    if grid.size * samples > 50_000_000:
        raise InputError("command line", "--samples", f"{grid.size * samples:,} sample-states; at "
                         "most 50,000,000")
    chosen = tuple(quantities or (q for q in DEFAULT_QUANTITIES if q in QUANTITY_NAMES))
    need = monte_carlo_bytes(samples, grid.size, len(tol.indices), len(chosen)) / 2**20
    available = available_mb()
    if available is not None and need > available / 2:
        states = f"{grid.size} state{'s' if grid.size != 1 else ''}"
        raise InputError("command line", "--samples", f"{samples:,} samples × {states} need about "
                         f"{need:,.0f} MB and the system has {available:,.0f} MB available; use "
                         "fewer samples or states")
    with OutputFolder(_folder(out, f"{layout.name}-tolerance"), "tolerance", (path, tolerances),
                      force) as output:
        folder = output.given
        study = tolerance_study(layout, grid, tol, samples, seed, chosen, workers=workers,
                                scheduler=scheduler)
        with output.writing() as tmp:
            write_tolerance(study, tmp, plots)
    i = int(np.argmax(np.abs(grid.point_strokes))) if grid.size > 1 else 0
    print(f"{layout.name}: {samples:,} samples × {grid.size} states in {study.seconds:.2f} s "
          f"({samples * grid.size / study.seconds:,.0f} sample-states/s); at {grid.label(i)}:")
    for k, name in enumerate(study.quantities):
        print(f"  {name:<20s} RSS σ {study.rss[k, i]:.4g}, Monte Carlo σ {study.std[k, i]:.4g}, "
              f"linear worst ±{study.worst[k, i]:.4g}")
    print(f"wrote {folder}/")
    if np.any(study.failed > 0):
        print(f"dwbopt: error: {path}: up to {100 * study.failed.max():.2f} % of the samples cannot "
              "assemble (see report.md)", file=sys.stderr)
        return 1
    return 0


def _file_out(path: Path, force: bool, source: Path | None = None) -> Path:
    """The file ``--to`` writes (a link's target: the link stays), checked before any work:
    not a folder, not the input itself, in a folder that exists, a name the system takes."""
    shown = shorten(str(path))
    try:
        if path.is_dir():
            raise InputError("command line", "--to", f"'{shown}' is a folder; name the file to "
                             f"write in it (e.g. {shorten(str(path / 'corner.csv'))})")
        target = path.resolve() if path.is_symlink() else path
        if source is not None and target.exists() and os.path.samefile(target, source):
            raise InputError("command line", "--to", f"'{shown}' is the input file itself; "
                             "name another file")
        if target.exists() and not force:
            raise InputError("command line", "--to", f"'{shown}' exists; give --force to replace it")
        if not target.parent.is_dir():
            raise InputError("command line", "--to", f"the folder '{shorten(str(target.parent))}' "
                             "does not exist")
    except OSError as exc:        # a name too long, a folder that cannot be searched
        raise InputError("command line", "--to", f"'{shown}' cannot be written "
                         f"({exc.strerror})") from None
    if len(target.name.encode()) > 240:   # the temporary name beside it must fit too
        raise InputError("command line", "--to", f"'{shown}': the file name is "
                         f"{len(target.name.encode())} bytes; at most 240")
    if not os.access(target.parent, os.W_OK | os.X_OK):
        raise InputError("command line", "--to", f"cannot write in "
                         f"'{shorten(str(target.parent))}' (permission denied)")
    return target


def _write_whole(path: Path, write) -> None:
    """``write(tmp)`` into a file beside ``path``, then one rename: all of it or nothing."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def run_export(path: Path, to: Path, frame: str, origin: tuple[float, float, float],
               decimals: int, force: bool = False) -> int:
    from ..io.hardpoint_table import write_table
    from ..io.layout_file import read_layout

    target = _file_out(to, force, path)
    if to.suffix.lower() not in (".csv", ".xlsx", ".yaml", ".yml"):
        raise InputError("command line", "--to", f"'{to.suffix}' is not a table format "
                         "(.csv, .xlsx, .yaml)")
    layout = read_layout(path)
    _write_whole(target, lambda tmp: write_table(layout, tmp, frame, origin, decimals))
    boxed = f"; {len(layout.packaging)} free coordinates rounded into their packaging box" \
        if layout.packaging else ""
    print(f"wrote {to} ({len(layout.hardpoints) + 1} points, {frame} frame, {decimals} decimals{boxed})")
    return 0


def run_import(path: Path, to: Path, frame: str | None, origin: tuple[float, float, float] | None,
               force: bool = False) -> int:
    from ..io.hardpoint_table import read_table
    from ..io.layout_file import layout_yaml

    if not path.is_file():
        raise InputError(str(path), None, "no such file")
    target = _file_out(to, force, path)
    layout = read_table(path, frame, origin)
    _write_whole(target, lambda tmp: tmp.write_text(
        f"# Imported by dwbopt from {path.name}\n" + layout_yaml(layout), encoding="utf-8"))
    print(f"wrote {to} ({layout.side} corner, {len(layout.hardpoints)} points)")
    return 0


def run_view(path: Path, stroke: float, rack: float, animate: bool, out: str | None,
             force: bool = False, travel: list[float] | None = None) -> int:
    import numpy as np

    from ..analysis.analyze import steering_travel
    from ..io.layout_file import read_layout
    from ..report.views import animation, pose, view_figures

    layout = read_layout(path)
    with OutputFolder(_folder(out, f"{layout.name}-view"), "view", (path,), force) as output:
        folder = output.given
        state = pose(layout, stroke, rack)
        frames = 0
        with output.writing() as tmp:
            names = view_figures([state], tmp)
            if animate:
                car = layout.vehicle.rack_travel
                lo, hi = (-car, car) if car else tuple(0.8 * v for v in steering_travel(layout))
                strokes = np.arange(-60.0, 60.5, 10.0) if travel is None else np.asarray(travel)
                frames = animation(layout, strokes, np.linspace(lo, hi, 13), tmp / "animation.gif")
    print(f"wrote {folder}/ ({', '.join(names)}"
          + (f", animation.gif with {frames} frames" if animate else "") + ")")
    return 0


def run_compare(paths: list[Path], out: str | None, force: bool = False, plots: bool = True,
                strokes: list[float] | None = None, racks: list[float] | None = None) -> int:
    from ..analysis.compare import COMPARISON_GRID, compare
    from ..io.layout_file import read_layout
    from ..report.compare import write_comparison
    from ..report.document import render_markdown

    layouts = [read_layout(p) for p in paths]
    labels = [layout.name for layout in layouts]
    # Two files with one name still get told apart.
    labels = [f"{label} ({Path(p).stem})" if labels.count(label) > 1 else label
              for label, p in zip(labels, paths, strict=True)]
    grid = COMPARISON_GRID
    if strokes is not None or racks is not None:
        grid = _grid(strokes if strokes is not None else COMPARISON_GRID.strokes.tolist(), None,
                     racks if racks is not None else COMPARISON_GRID.racks.tolist())
    folder = _folder(out, "comparison")
    with OutputFolder(folder, "compare", tuple(paths), force) as output:
        comparison = compare(layouts, labels, grid)
        with output.writing() as tmp:
            doc = write_comparison(comparison, tmp, plots=plots)
    print(render_markdown(doc))
    print(f"wrote {folder}/")
    return 0


def run_study(path: Path, out: str | None, force: bool = False, no_compile: bool = False,
              plots: bool = True) -> int:
    from ..io.study_file import read_study
    from ..report.study import write_study
    from ..studies.study import evaluate, solve_entries

    def told(label, problem, solution) -> None:
        if solution is None:
            print(f"dwbopt study {study.name}: solving {label} ({problem.name}, "
                  f"{len(problem.free)} free coordinates, {problem.n_points} grid points) ...",
                  flush=True)
        else:
            print(f"  {solution.message}; {solution.iterations} iterations, "
                  f"{solution.solver_seconds:.3f} s solver")

    study = read_study(path)
    folder = _folder(out, study.name)
    with OutputFolder(folder, "study", (path,), force) as output:
        result = evaluate(study, solve_entries(study, _compiling(no_compile), told))
        with output.writing() as tmp:
            write_study(result, tmp, plots)
    for f in study.figures:
        print(f"  {f.title}: " + ", ".join(f"{label} {value:.4g}"
                                          for label, value in result.figures[f.key].items()))
    print(f"wrote {folder}/")
    for failure in result.failures:
        print(f"dwbopt: error: {path}: {failure}", file=sys.stderr)
    return 1 if result.failures else 0


def run_bench(quick: bool, out: str | None, states: int | None, budget: float | None,
              sizes: list[int] | None, force: bool = False) -> int:
    import math

    if states is not None and not 1 <= states <= 10_000_000:
        raise InputError("command line", "--states", f"must be a whole number from 1 to 10,000,000, "
                         f"got {states}")
    if budget is not None and not (math.isfinite(budget) and 0 < budget <= 3600):
        raise InputError("command line", "--budget", f"must be seconds above 0 and at most 3600, "
                         f"got {budget:g}")
    if sizes is not None and (not sizes or any(not float(n).is_integer() or not 2 <= n <= 5000
                                               for n in sizes)):
        raise InputError("command line", "--sizes", "must be whole numbers of wheel strokes from 2 "
                         "to 5000")
    from ..bench.runner import run_bench as bench

    with OutputFolder(_folder(out, "bench"), "bench", (), force) as output:
        return bench(output, quick, states, budget, sizes and [int(n) for n in sizes])
