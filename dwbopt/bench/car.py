"""The bench's car row: ``dwbopt solve`` of the shipped car problem (both axles and the car's
rates in one NLP) as whole processes, the structured construction compiled from a warm cache
(with and without the reports' figures) against the expanded one in CasADi's VM, and the IPOPT
time of each in one process."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from ..compiled import wait_for_background
from ..io.car_file import read_car_problem
from ..io.examples import example
from ..studies.car import solve_car_problem

#: The car problem the bench solves.
CAR_PROBLEM = "fs_car_design.yaml"
#: The issue's goal for the whole process with a warm compile cache (s).
CAR_GOAL_S = 2.0


def bench_car(repeats: int = 3) -> dict:
    """Median seconds of ``repeats`` whole ``dwbopt solve`` processes per construction, each
    after a run that warms the compile cache; and the solver's seconds and iterations of each
    construction in this process."""
    path = str(example(CAR_PROBLEM))
    runs = {"expanded construction, --no-compile": ["--construction", "expanded", "--no-compile"],
            "structured, compiled, warm cache": [],
            "structured, compiled, warm cache, --no-plots": ["--no-plots"]}
    env = {**os.environ, "MPLBACKEND": "Agg"}
    out: dict = {"problem": CAR_PROBLEM, "process": {}}
    with tempfile.TemporaryDirectory(prefix="dwbopt-bench-car-") as work:
        for label, extra in runs.items():
            times = []
            for k in range(repeats + 1):
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "dwbopt", "solve", path, "--quiet", *extra,
                                "--out", os.path.join(work, "out"), "--force"],
                               check=True, capture_output=True, env=env)
                if k:
                    times.append(time.perf_counter() - t0)
                wait_for_background()
            out["process"][label] = float(np.median(times))
    problem = read_car_problem(path)
    for construction in ("structured", "expanded"):
        o = solve_car_problem(problem, compile=construction == "structured",
                              construction=construction, figures=False)
        out[construction] = {"solver_s": o.solver_seconds, "iterations": o.iterations,
                             "objective": o.objective, "verified": o.verified}
    return out


def car_markdown(c: dict) -> list[str]:
    """The car row's section of bench.md."""
    pr = c["process"]
    base = pr["expanded construction, --no-compile"]
    lines = [f"## The whole car: `dwbopt solve` of problems/{c['problem']}, whole processes", "",
             "| run | seconds | ratio to the expanded construction |", "|---|---:|---:|"]
    lines += [f"| {label} | {sec:.2f} | {sec / base:.2f} |" for label, sec in pr.items()]
    fast = pr["structured, compiled, warm cache, --no-plots"]
    lines += ["", "| construction | IPOPT [s] | iterations | objective | verified |",
              "|---|---:|---:|---:|---|"]
    lines += [f"| {k} | {c[k]['solver_s']:.3f} | {c[k]['iterations']} | {c[k]['objective']:.9g} | "
              f"{'yes' if c[k]['verified'] else 'no'} |" for k in ("structured", "expanded")]
    lines += ["", f"The goal, the whole process within {CAR_GOAL_S:g} s with a warm compile cache: "
              f"{fast:.2f} s without the figures ({'met' if fast <= CAR_GOAL_S else 'not met'}), "
              f"{pr['structured, compiled, warm cache']:.2f} s with both axles' report figures.", ""]
    return lines
