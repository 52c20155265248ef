"""Exact sensitivities against central finite differences of the closed form, on random
layouts and at states away from the design position."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze_points
from dwbopt.analysis.sensitivity import sensitivity
from dwbopt.model.parameters import CORNER
from dwbopt.problem.grid import Grid

from ..helpers import run_cli

H = 1e-3  # mm (or degrees) for the central differences


def central(layout, j: int, per_degree: bool, stroke: float, rack: float) -> dict[str, float]:
    p0 = layout.params()
    step = H * (math.pi / 180 if per_degree else 1.0)
    plus, minus = p0.copy(), p0.copy()
    plus[j] += step
    minus[j] -= step
    a = analyze_points(layout.with_params(plus), [rack], strokes=[stroke])
    b = analyze_points(layout.with_params(minus), [rack], strokes=[stroke])
    assert not a.failures and not b.failures
    return {q: (a[q][0] - b[q][0]) / (2 * H) for q in a.values}


@pytest.mark.parametrize("stroke, rack", [(0.0, 0.0), (35.0, 20.0), (-45.0, -15.0)])
def test_sensitivities_equal_central_differences(offset, random_layouts, stroke, rack):
    for layout in (offset, random_layouts[1]):
        s = sensitivity(layout, Grid([stroke], [rack]))
        for j, name in enumerate(s.parameters):
            fd = central(layout, CORNER.index(name), s.units[j] == "deg", stroke, rack)
            for k, quantity in enumerate(s.quantities):
                exact = s.d[k, 0, j]
                if not np.isfinite(s.values[k, 0]):
                    continue
                assert exact == pytest.approx(fd[quantity], rel=1e-6, abs=1e-6 * max(1.0, abs(exact))), \
                    (layout.name, name, quantity)


def test_geometric_identities_of_the_sensitivities(offset):
    s = sensitivity(offset)
    k = {q: i for i, q in enumerate(s.quantities)}
    j = {p: i for i, p in enumerate(s.parameters)}
    # Static toe and camber set toe and camber one for one at the design position.
    assert s.d[k["toe"], 0, j["static_toe"]] == pytest.approx(1.0, abs=1e-9)
    assert s.d[k["camber"], 0, j["static_camber"]] == pytest.approx(1.0, abs=1e-9)
    # The whole corner moved 1 mm outboard moves the contact point 1 mm outboard.
    points = [p for p in s.parameters if p.endswith(".x") and not p.startswith("tie_rod_inner")]
    total = sum(s.d[k["contact_point_x"], 0, j[p]] for p in points + ["tie_rod_inner.x"])
    assert total == pytest.approx(1.0, abs=1e-9)


def test_the_command_writes_the_table_report_and_heat_map(tmp_path, offset):
    out = tmp_path / "sens"
    code, stdout, err = run_cli(["sensitivity", offset.source, "--stroke", "0,20", "--rack", "0",
                                 "--quantities", "toe_change,camber", "--out", str(out)])
    assert code == 0, err
    with open(out / "sensitivity.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 2 * 37
    assert {r["unit"] for r in rows if r["parameter"] == "tie_rod_inner.z"} == {"deg/mm"}
    assert {r["unit"] for r in rows if r["parameter"] == "static_toe"} == {"deg/deg"}
    report = (out / "report.md").read_text()
    assert "## At stroke 20 mm, rack 0 mm" in report and "tie_rod_inner.z" in report
    assert (out / "heat_map.png").stat().st_size > 0
    code, _, err = run_cli(["sensitivity", offset.source, "--quantities", "toe_chnage",
                            "--out", str(tmp_path / "x")])
    assert code == 2 and "did you mean 'toe_change'" in err


def test_the_ranking_names_only_real_influences(offset):
    from dwbopt.analysis.sensitivity import sensitivity

    s = sensitivity(offset, quantities=["toe", "camber", "track"])
    for k in range(len(s.quantities)):
        ranked = s.ranked(k, 0, 5)
        assert all(abs(v) > 0 for _, v in ranked)
        row = s.d[k, 0]
        assert len(ranked) == min(5, int(np.sum(np.abs(row) > 1e-12 * max(1.0, np.abs(row).max()))))
