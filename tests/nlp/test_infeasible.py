"""An infeasible problem: every file agrees on each value and status, says it is not solved,
and the elastic mode reports the closest layout and its misses."""

from __future__ import annotations

import os
from unittest import mock

import pytest

from dwbopt.analysis.analyze import analyze_points
from dwbopt.compiled import compiler, wait_for_background
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.io.tables import read_csv
from dwbopt.nlp.structured import transcribe

from ..helpers import run_cli, write_file

PROBLEM = f"""
name: infeasible
start: {example("mori2014_offset.yaml")}
design:
  upper_ball_joint.y: [50, 60]
grid: {{wheel_stroke: [-20, 0, 20], rack_stroke: [0]}}
targets:
  - {{quantity: toe_change, target: 0}}
constraints:
  - {{quantity: caster_trail, stroke: 0, rack: 0, min: 40}}
  - {{quantity: scrub_radius, rack: 0, max: 30}}
"""


def table_rows(report: str, section: str) -> list[list[str]]:
    text = report.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in text.splitlines() if line.startswith("|")][2:]
    return [[c.strip() for c in row.strip("|").split("|")] for row in rows]


@pytest.fixture(scope="module", params=["cold cache", "warm cache"])
def infeasible(request, tmp_path_factory):
    """The user's default path, compiling on: a cold compile cache (solved uncompiled while
    it compiles in the background) and a warm one (the elastic re-solve on compiled point
    functions, which cannot be expanded)."""
    if compiler() is None:
        pytest.skip("no C compiler installed")
    tmp = tmp_path_factory.mktemp("inf")
    out, path = tmp / "out", write_file(tmp, PROBLEM, "p.yaml")
    with mock.patch.dict(os.environ, {"DWBOPT_CACHE": str(tmp / "cache")}):
        os.environ.pop("DWBOPT_NO_COMPILE", None)
        if request.param == "warm cache":
            transcribe(read_problem(path), compile=True, wait=True)
        code, stdout, err = run_cli(["solve", str(path), "--out", str(out)])
        wait_for_background()
    said = {"cold cache": "compiling in the background", "warm cache": "compiled (from the cache)"}
    assert said[request.param] in stdout, stdout
    return code, err, out


def test_every_file_agrees_on_each_value_and_status(infeasible):
    code, err, out = infeasible
    assert code == 1 and len(err.strip().splitlines()) == 1
    report = (out / "report.md").read_text()
    table = read_csv(out / "characteristics.csv")
    rows = table_rows(report, "Hard constraints")
    assert len(rows) == 4 and all(r[-1] == "**violated**" for r in rows)
    binds = report.split("## What binds", 1)[1]
    for quantity, where, _, _, achieved, _, _ in rows:
        s = float(where.split(",")[0].split()[1])
        column = {"caster_trail": "caster_trail_mm", "scrub_radius": "scrub_radius_mm"}[quantity]
        csv_value = float(table[column][list(table["wheel_stroke_mm"].round(6)).index(s)])
        assert float(achieved) == pytest.approx(csv_value, abs=1e-6)
        # The same value, the same verdict in the list of what binds and on stderr.
        assert f"violated: {float(achieved):.6g}" in binds
        assert f"{quantity} at stroke {s:g} mm, rack 0 mm (violated: {float(achieved):.6g}" in err
    assert "and 1 more (see report.md)" in err
    assert "**NOT SOLVED**" in report and "values in this report | from the closed-form" in report
    header = (out / "solution.yaml").read_text().splitlines()[0]
    assert header.startswith("# NOT SOLVED") and "Solved by" not in (out / "solution.yaml").read_text()
    assert read_layout(out / "solution.yaml").description.startswith("not a solution")


def test_the_elastic_mode_reports_the_closest_layout_and_its_misses(infeasible):
    _, err, out = infeasible
    closest = read_layout(out / "closest.yaml")
    assert closest.coordinate("upper_ball_joint.y") == pytest.approx(60.0, abs=1e-6)
    rows = table_rows((out / "report.md").read_text(), "Closest layout (elastic mode)")
    misses = {r[0]: (float(r[2]), float(r[3]), float(r[4])) for r in rows if r[1] in ("min", "max")}
    assert len(misses) == 4
    # Independently: the closest layout analysed again misses each limit by what the report says.
    a = analyze_points(closest, [0.0], strokes=[0.0])
    limit, value, miss = misses["caster_trail at stroke 0 mm, rack 0 mm"]
    assert value == pytest.approx(a["caster_trail"][0], abs=1e-3)
    assert miss == pytest.approx(limit - a["caster_trail"][0], abs=1e-2)
    assert "closest layout (closest.yaml) misses 4 limit point(s)" in err


def test_a_nan_met_on_the_way_is_ipopts_business_not_a_warning_line(capfd):
    """A start where the NLP evaluates to NaN: IPOPT reports it in its status; CasADi's own
    "NaN detected" warning does not reach the terminal."""
    import numpy as np

    from dwbopt.nlp.ipopt import make_solver

    tr = transcribe(read_problem(example("mori2014_offset_redesign.yaml")).regrid(strokes=[-60, 0, 60]))
    solver = make_solver(tr, monitor=False)
    solver(x0=np.full(tr.n_variables, np.nan), lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg,
           **({"p": tr.p0} if tr.p0 is not None else {}))
    err = capfd.readouterr().err
    assert "detected" not in err and "WARNING" not in err, err
