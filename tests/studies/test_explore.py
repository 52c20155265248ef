"""``dwbopt explore``: many starts on Dask, the distinct optima, the same answer whatever runs
them (one worker, two, or a real scheduler and worker on 127.0.0.1)."""

from __future__ import annotations

import csv
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.studies.explore import explore, sobol_starts
from tests.helpers import run_cli, write_file

TWO_WAYS = example("fs_fvsa_two_ways.yaml")


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_two_mirror_image_optima_are_both_found_and_the_better_named(tmp_path):
    problem = read_problem(TWO_WAYS)
    e = explore(problem, n_starts=12, seed=1, workers=2, progress=False)
    assert len(e.optima) == 2 and all(o.verified for o in e.optima)
    inboard, outboard = e.optima
    assert inboard.objective < outboard.objective
    # The instant centre inboard at the better optimum, outboard at the other; both meet the
    # swing-arm length of 1500 mm closely, as two ways of one target.
    from dwbopt.analysis.analyze import analyze
    from dwbopt.problem.grid import Grid
    for opt, sign in ((inboard, -1), (outboard, 1)):
        a = analyze(e.layout(opt, "x"), Grid([0.0], [0.0]))
        assert np.sign(a["front_view_ic_x"][0] - a["contact_point_x"][0]) == sign
        assert abs(a["front_view_swing_arm_length"][0] - 1500) < 100
    assert sum(len(o.members) for o in e.optima) == 13 - sum(e.failures().values())
    assert e.best_solution is not None and e.best_solution.verified


def test_starts_are_reproducible_from_the_seed_and_inside_the_box():
    problem = read_problem(example("mori2014_offset_redesign.yaml"))
    a, b = sobol_starts(problem, 20, 7), sobol_starts(problem, 20, 7)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, sobol_starts(problem, 20, 8))
    np.testing.assert_array_equal(a[0], problem.start_values())
    lo = np.array([f.lower for f in problem.free])
    hi = np.array([f.upper for f in problem.free])
    assert np.all(a >= lo) and np.all(a <= hi)


def test_a_start_that_cannot_assemble_is_reported_not_fatal(tmp_path):
    # A lower ball joint moved inboard: its arm too short for the 60 mm stroke.
    path = write_file(tmp_path, f"""name: short-arm
start: {example("mori2014_offset.yaml")}
design:
  lower_ball_joint.x: [330, 710]
grid: {{wheel_stroke: [-60, 0, 60], rack_stroke: [0]}}
targets:
  - {{quantity: toe_change, target: 0, normalise: mean}}
""")
    e = explore(read_problem(path), n_starts=8, seed=0, workers=1, progress=False)
    failed = [o for o in e.outcomes if o.status == "Cannot_Assemble"]
    assert failed and "cannot" in failed[0].reason
    assert e.best is not None


def test_the_same_optima_on_one_worker_two_workers_and_a_real_scheduler(tmp_path):
    args = ["explore", str(TWO_WAYS), "--starts", "8", "--seed", "3", "--no-plots"]
    for name, extra in (("one", ["--workers", "1"]), ("two", ["--workers", "2"])):
        code, out, err = run_cli(args + extra + ["--out", str(tmp_path / name)])
        assert code == 0, err
    one, two = (tmp_path / "one" / "optima.csv").read_text(), (tmp_path / "two" / "optima.csv").read_text()
    assert one == two and len(_rows(tmp_path / "one" / "optima.csv")) == 2
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    dask = str(Path(sys.executable).parent / "dask")
    env = {**os.environ, "DASK_DISTRIBUTED__LOGGING__DISTRIBUTED": "error"}
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL, env=env)
    worker = None
    try:
        address = f"tcp://127.0.0.1:{port}"
        worker = subprocess.Popen([dask, "worker", address, "--nworkers", "1", "--nthreads", "1",
                                   "--no-dashboard"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=env)
        deadline = time.time() + 60
        code, err = None, ""
        while time.time() < deadline:
            code, out, err = run_cli(args + ["--scheduler", address, "--out", str(tmp_path / "remote")])
            if code == 0:
                break
            time.sleep(1)
        assert code == 0, err
        assert (tmp_path / "remote" / "optima.csv").read_text() == one
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=30)


@pytest.mark.slow
def test_ctrl_c_cancels_everything_and_writes_nothing(tmp_path):
    out = tmp_path / "res"
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "explore",
                             str(example("mori2014_offset_redesign.yaml")), "--starts", "4000",
                             "--workers", "2", "--no-plots", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert "starts" in proc.stdout.readline()
    time.sleep(4)            # the cluster up, the starts running
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert not out.exists() or not any(out.iterdir())


def _outcome(index: int, objective: float, solution: list[float], active: set[str]):
    from dwbopt.studies.explore import Outcome

    return Outcome(index, np.zeros(len(solution)), "Solve_Succeeded", True, 10, objective,
                   np.array(solution), active=frozenset(active))


def test_optima_are_told_apart_by_active_set_and_objective_not_by_where_ipopt_stopped():
    from dwbopt.studies.explore import cluster

    at_box = {"upper_rear_pivot.z max"}
    # The user's case: one basin, objectives 0.24 % apart, coordinates 0.024 mm apart inside
    # an active bound: one optimum.
    one = [_outcome(0, 1.0e-3, [10.0, 5.0], at_box), _outcome(1, 1.0024e-3, [10.024, 5.0], at_box),
           _outcome(2, 1.0e-3 + 1e-7, [12.0, 3.0], at_box)]   # a flat valley: same objective
    optima, which = cluster(one)
    assert len(optima) == 1 and optima[0].members == [0, 1, 2]
    # Another active set is another optimum, even at the same objective and nearly the same place.
    two = one + [_outcome(3, 1.0e-3, [10.001, 5.0], set())]
    optima, which = cluster(two)
    assert len(optima) == 2 and which[3] != which[0]
    # The same active set, objectives apart beyond the solver's reach and layouts apart: two.
    three = one + [_outcome(4, 2.0e-3, [20.0, 5.0], at_box)]
    assert len(cluster(three)[0]) == 2


@pytest.mark.slow
def test_a_one_basin_problem_reports_one_optimum():
    problem = read_problem(example("mori2014_offset_redesign.yaml"))
    e = explore(problem, n_starts=6, seed=2, workers=1, progress=False)
    assert len(e.optima) == 1 and e.best is not None
    assert len(e.optima[0].members) == 7 - sum(e.failures().values())
