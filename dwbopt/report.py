"""The solve report (``report.md``): every target, constraint and free coordinate, requested
versus achieved, with the solver's status and the independent re-check."""

from __future__ import annotations

import numpy as np

from .characteristics import BY_NAME
from .solve import RECHECK_TOL, SolveResult, constraint_state


def _unit(quantity: str) -> str:
    unit = BY_NAME[quantity].unit
    return "" if unit == "-" else unit


def _where(problem, j: int) -> str:
    return f"s={problem.grid_strokes[j]:g}, x_rs={problem.grid_racks[j]:g}"


def solve_report(result: SolveResult, achieved: dict[str, np.ndarray],
                 start_values: dict[str, np.ndarray]) -> str:
    """Markdown report; ``achieved`` are the re-analysed solution's values on the grid."""
    tr = result.transcription
    problem = tr.problem
    lines = [f"# {problem.name}: design solve", ""]
    if problem.description:
        lines += [problem.description.strip(), ""]
    verdict = "SOLVED" if result.exit_code == 0 else "NOT SOLVED"
    lines += [f"**{verdict}** — {result.message} (IPOPT status `{result.status}`).", ""]
    lines += ["| | |", "|---|---|",
              f"| problem file | `{problem.path.name}` |",
              f"| free coordinates | {len(problem.free)} |",
              f"| grid | {len(problem.strokes)} wheel strokes × {len(problem.racks)} rack strokes "
              f"= {problem.n_points} points |",
              f"| NLP size | {len(tr.x0)} variables, {len(tr.lbg)} constraints |",
              f"| iterations | {result.iterations} |",
              f"| solver time | {result.solver_seconds:.3f} s |",
              f"| wall time (with model build) | {result.wall_seconds:.3f} s |",
              f"| objective | {result.objective:.6g} |",
              f"| constraint violation | {result.violation:.3g} |",
              f"| largest loop-closure residual | {result.closure_residual:.3g} mm |",
              f"| NLP vs closed-form re-analysis | {result.recheck_difference:.3g} "
              f"(must be ≤ {RECHECK_TOL:g}) |", ""]
    if result.recheck_failures:
        lines += ["The solved layout does not assemble at every grid point in the closed-form "
                  "re-analysis:", ""] + [f"- {f}" for f in result.recheck_failures] + [""]

    lines += ["## Free coordinates", "", "| coordinate | start [mm] | solution [mm] | change [mm] | "
              "bounds [mm] | |", "|---|---:|---:|---:|---|---|"]
    for j, f in enumerate(problem.free):
        v = result.x[j]
        flag = ""
        if any(b.label == f.name for b in result.binding):
            flag = "**at bound**"
        lines.append(f"| {f.name} | {f.start:.4f} | {v:.4f} | {v - f.start:+.4f} | "
                     f"[{f.lower:g}, {f.upper:g}] | {flag} |")
    if problem.fixed:
        lines += ["", "Set and held: " + ", ".join(f"{k} = {v:g} mm" for k, v in problem.fixed.items())
                  + "."]
    lines.append("")

    if problem.targets:
        lines += ["## Targets (least squares)", "",
                  "Each term is weight × Σ (achieved − target)² over its grid points.", "",
                  "| quantity | points | target | weight | RMS deviation | max deviation | "
                  "start RMS deviation | term |", "|---|---|---|---:|---:|---:|---:|---:|"]
        for t in problem.targets:
            idx = t.selection.indices
            dev = achieved[t.quantity][idx] - t.values
            dev0 = start_values[t.quantity][idx] - t.values
            u = _unit(t.quantity)
            lines.append(f"| {t.quantity} | {t.selection.label} ({len(idx)}) | {t.source} | "
                         f"{t.weight:g} | {np.sqrt(np.mean(dev**2)):.4g} {u} | "
                         f"{np.max(np.abs(dev)):.4g} {u} | {np.sqrt(np.mean(dev0**2)):.4g} {u} | "
                         f"{t.weight * np.sum(dev**2):.4g} |")
        lines.append("")
        lines += ["Requested versus achieved at each point:", "",
                  "| quantity | grid point | requested | achieved | start |", "|---|---|---:|---:|---:|"]
        for t in problem.targets:
            for k, j in enumerate(t.selection.indices):
                lines.append(f"| {t.quantity} | {_where(problem, j)} | {t.values[k]:.4f} | "
                             f"{achieved[t.quantity][j]:.4f} | {start_values[t.quantity][j]:.4f} |")
        lines.append("")

    if problem.constraints:
        lines += ["## Hard constraints", "", "| quantity | grid point | min | max | achieved | start "
                  "| status |", "|---|---|---:|---:|---:|---:|---|"]
        for c in problem.constraints:
            for j in c.selection.indices:
                v = achieved[c.quantity][j]
                state, _ = constraint_state(v, c.lower, c.upper)
                status = "**violated**" if state == "violated" else state
                lo = "" if c.lower is None else f"{c.lower:g}"
                hi = "" if c.upper is None else f"{c.upper:g}"
                lines.append(f"| {c.quantity} | {_where(problem, j)} | {lo} | {hi} | {v:.6f} | "
                             f"{start_values[c.quantity][j]:.4f} | {status} |")
        lines.append("")

    lines += ["## What binds at the last iterate", ""]
    if result.binding:
        lines += [f"- {b.label}: {b.detail}" for b in result.binding]
    else:
        lines.append("Nothing: no free coordinate at a bound, no hard constraint active.")
    lines.append("")
    return "\n".join(lines)
