"""``dwbopt bench --quick`` on a tiny size keeps working and reports what it promises.

A benchmark is not a timed test: only agreement, completeness and sanity are asserted."""

from __future__ import annotations

import json

import pytest

from dwbopt.cli import main


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_quick_bench_on_a_tiny_size(tmp_path):
    out = tmp_path / "bench"
    assert main(["bench", "--quick", "--states", "300", "--budget", "0.3", "--sizes", "13,25",
                 "--out", str(out)]) == 0
    data = json.loads((out / "bench.json").read_text())
    f, d, s = data["forward"], data["design"], data["scaling"]
    for key in ("dwbopt_states_per_s", "newton_states_per_s", "rootsolve_states_per_s"):
        assert f[key] > 0
    # All three forward methods find the same points.
    assert f["max_point_difference_newton_mm"] <= 1e-9
    assert f["max_point_difference_rootsolve_mm"] <= 1e-9
    from dwbopt.bench.runner import BLACK_BOXES, DESIGN_PROBLEMS
    assert set(d["problems"]) == {key for key, _ in DESIGN_PROBLEMS}
    for row in d["problems"].values():
        assert row["ipopt_status"] == "Solve_Succeeded"
        for name in BLACK_BOXES:
            b = row[name]
            assert b["evaluations"] > 0
            # A black box never beats the optimum IPOPT certifies (beyond the 1e-4 tolerance).
            assert b["objective"] >= row["ipopt_objective"] * 0.99 or b["violation"] > 0
    assert "IPOPT against black-box searches" in (out / "bench.md").read_text()
    pareto = data["pareto"]
    assert pareto["dwbopt_points"] >= 2 and pareto["dwbopt_hypervolume"] > 0
    assert pareto["nsga2_evaluations"] > 0 and 0 <= pareto["hypervolume_share"] <= 1.5
    assert s["points"] == [13, 25] and len(s["seconds"]) == 2 and s["exponent"] == s["exponent"]
    # The structured construction and the expanded baseline find the same optimum.
    for got, want in zip(s["objective"], s["expanded_objective"], strict=True):
        assert got == pytest.approx(want, rel=1e-9)
    ms = data["multistart"]
    assert ms["solves_per_s"] > 0 and ms["converged"] >= 1
    for key in ("cpu", "cores", "python", "casadi"):
        assert data["machine"][key]
    assert "Forward analysis" in (out / "bench.md").read_text()
    # The first solve of a new problem is timed beside the same solve uncompiled.
    from dwbopt.bench.runner import FIRST_SOLVE
    assert FIRST_SOLVE in data["process"] and "structured, --no-compile" in data["process"]
    # Both optima of the two-optimum problem, and the GA's record of them; member loads.
    two = data["two_optima"]
    assert len(two["optima"]) == 2 and two["explore_s"] > 0 and two["ga_evaluations"] > 0
    assert all(f is None or 0 <= f <= two["ga_budget_s"] + 5 for f in two["ga_found_s"])
    assert "two-optimum problem" in (out / "bench.md").read_text()
    for row in data["loads"].values():
        assert row["vm_states_per_s"] > 0 and row.get("max_difference_N", 0.0) <= 1e-6
