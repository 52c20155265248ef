"""``dwbopt study``: the paper's offset-caster study, reproduced and beaten in one command.

A study file names a design problem, the reference layout whose behaviour is to be kept
(the zero-offset layout) and the hand-tuned layout to match or beat (the paper's offset
layout).  The study solves the problem, compares the three layouts in the paper's figures
and states dwbopt's and the paper's figures side by side in ``study.md``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from . import compare, schema
from .layout import read_layout
from .output import result_folder
from .problem import read_problem, resolve
from .solve import solve
from .solve_job import write_solution
from .transcription import transcribe
from .yamlio import load_yaml

#: The figures the paper's offset layout was tuned for (smaller is better), and their labels.
FIGURES = (
    ("max_toe_change", "max |toe change| over ±60 mm at rack 0 [deg]"),
    ("camber_rms_deviation", "RMS deviation of body camber from the zero-offset curve, rack 0 [deg]"),
    ("roll_centre_shift", "static kinematic roll-centre height shift from zero offset [mm]"),
    ("swing_arm_angle_change", "change of the side-view swing-arm angle from zero offset [deg]"),
)


def camber_spread(items: list[compare.Compared]) -> tuple[float, float]:
    """Largest camber difference between layouts at equal steer angle and at equal rack stroke
    (θ_L = 0, over the steer range all layouts reach): the finding of the paper's Fig. 16."""
    lo = max(c.steering["steer_angle"].min() for c in items)
    hi = min(c.steering["steer_angle"].max() for c in items)
    steer = np.linspace(lo, hi, 200)
    by_steer = [np.interp(steer, np.sort(c.steering["steer_angle"]),
                          c.steering["camber"][np.argsort(c.steering["steer_angle"])]) for c in items]
    by_rack = [c.steering["camber"] for c in items]
    return (float(np.max(np.ptp(np.array(by_steer), axis=0))),
            float(np.max(np.ptp(np.array(by_rack), axis=0))))


def study_markdown(name: str, items: list[compare.Compared], figures: list[dict[str, float]], result,
                   verdicts: dict[str, bool], spread: tuple[float, float]) -> str:
    """``figures``: :func:`compare.metrics` of each of ``items`` against the first."""
    zero, paper, ours = items
    mz, mp, mo = figures
    lines = [f"# {name}: the offset-caster study", "",
             f"dwbopt's layout ({ours.label}) against the paper's hand-tuned offset layout "
             f"({paper.label}), both with the kingpin 20 mm behind the wheel centre, and the "
             f"zero-offset layout ({zero.label}) whose behaviour both aim to keep.", "",
             "| figure (smaller is better) | zero offset | paper's offset | dwbopt's offset | "
             "dwbopt at least as good |", "|---|---:|---:|---:|---|"]
    for key, label in FIGURES:
        lines.append(f"| {compare.md(label)} | {mz[key]:.4f} | {mp[key]:.4f} | {mo[key]:.4f} | "
                     f"{'yes' if verdicts[key] else '**no**'} |")
    lines += ["", "| other figures | zero offset | paper's offset | dwbopt's offset |",
              "|---|---:|---:|---:|"]
    for key, label in (("caster_trail", "static caster trail [mm]"), ("caster", "static caster [deg]")):
        lines.append(f"| {label} | {zero.static[key]:.3f} | {paper.static[key]:.3f} | "
                     f"{ours.static[key]:.3f} |")
    for key, label in (("ground_camber_60_rack_50", "ground camber at +60 mm bump, rack 50 mm [deg]"),
                       ("steer_25", "steer angle at rack 25 mm, θ_L = 0 [deg]"),
                       ("steer_50", "steer angle at rack 50 mm, θ_L = 0 [deg]")):
        lines.append(f"| {label} | {mz[key]:.3f} | {mp[key]:.3f} | {mo[key]:.3f} |")
    lines += ["", f"Fig. 16's finding: at equal tyre steer angle the three layouts' body camber "
              f"differs by at most {spread[0]:.2g} deg, at equal rack stroke by up to "
              f"{spread[1]:.3f} deg.", "",
              f"Solve: {result.message}; {result.iterations} IPOPT iterations, objective "
              f"{result.objective:.5g}, largest loop-closure residual {result.closure_residual:.2g} mm, "
              f"NLP versus closed-form re-analysis {result.recheck_difference:.2g}. Details in "
              "`redesign/report.md`; all characteristics in `comparison.md`.", ""]
    return "\n".join(lines)


def run_study(path: Path, out: str | None) -> int:
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, ("name", "problem", "reference", "paper"),
                             ("description",))
    name = schema.text(doc, ("name",), data["name"])
    problem = read_problem(resolve(doc, ("problem",), data["problem"]))
    reference = read_layout(resolve(doc, ("reference",), data["reference"]))
    paper = read_layout(resolve(doc, ("paper",), data["paper"]))
    folder = Path(out) if out else Path("results") / name
    tr = transcribe(problem)
    print(f"dwbopt study {name}: solving {problem.name} ({len(problem.free)} free coordinates, "
          f"{problem.n_points} grid points) ...", flush=True)
    result = solve(tr)
    print(f"  {result.message}; {result.iterations} iterations, {result.solver_seconds:.3f} s solver")
    reference.path = str(data["reference"])
    paper.path = str(data["paper"])
    result.layout.path = "redesign/solution.yaml"
    items = [compare.study_layout(reference, "zero offset"),
             compare.study_layout(paper, "offset (paper)"),
             compare.study_layout(result.layout, "offset (dwbopt)")]
    figures = [compare.metrics(c, items[0]) for c in items]
    m_paper, m_ours = figures[1:]
    verdicts = {key: m_ours[key] <= m_paper[key] for key, _ in FIGURES}
    spread = camber_spread(items)
    with result_folder(folder) as tmp:
        (tmp / "redesign").mkdir()
        write_solution(result, tmp / "redesign")
        compare.write_comparison(items, tmp, f"{name}: zero offset, the paper's offset and dwbopt's")
        (tmp / "study.md").write_text(study_markdown(name, items, figures, result, verdicts, spread),
                                      encoding="utf-8")
        summary = {"solve": {"status": result.status, "iterations": result.iterations,
                             "objective": result.objective,
                             "closure_residual_mm": result.closure_residual,
                             "recheck_difference": result.recheck_difference},
                   "metrics": {c.label: m for c, m in zip(items, figures, strict=True)},
                   "at_least_as_good": verdicts,
                   "camber_spread_deg": {"equal_steer": spread[0], "equal_rack": spread[1]},
                   "solution": {f.name: float(result.x[j]) for j, f in enumerate(problem.free)}}
        (tmp / "study.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    for key, label in FIGURES:
        print(f"  {label}: paper {m_paper[key]:.4f}, dwbopt {m_ours[key]:.4f}")
    print(f"wrote {folder}/")
    worse = [label for key, label in FIGURES if not verdicts[key]]
    if result.exit_code != 0 or worse:
        why = result.message if result.exit_code != 0 else "worse than the paper on " + "; ".join(worse)
        print(f"dwbopt: error: {path}: {why}", file=sys.stderr)
        return 1
    return 0
