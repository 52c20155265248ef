"""Loads as the design NLP's quantities: exact derivatives in both constructions for every
mechanism, the NLP's values equal to the analysis', a solve whose limit holds when the solved
layout's loads are computed afresh, and the problem file's errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dwbopt.analysis.loads import loads
from dwbopt.errors import ProblemError
from dwbopt.io.layout_file import read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.loads import load_values, nlp_torques
from dwbopt.nlp.solution import solve
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from dwbopt.problem.load_cases import LoadCase, LoadSet, Section
from dwbopt.problem.problem import Constraint, FreeCoordinate, Problem, Selection, Target
from tests.analysis.test_loads import five_link_with_damper
from tests.helpers import run_cli, write_file
from tests.nlp.test_structured import assert_derivatives_match

CASES = (LoadCase("kerb", force=(-1500.0, 300.0, 4500.0), moment=(0.0, 0.0, 2.0e4)),
         LoadCase("brake", force=(0.0, 1500.0, 1200.0), centre_force=(0.0, -200.0, 0.0)))
TUBE = Section(19.05, 1.245, 205000.0, 460.0, 28000.0)


def problem_of(layout, free: list[str], member: str, pickup: str) -> Problem:
    """A small problem on ``layout`` with a load target and load limits."""
    grid = Grid(np.array([-15.0, 20.0]), np.array([0.0, 10.0]))
    return Problem(
        "loads", layout,
        tuple(FreeCoordinate(n, layout.coordinate(n) - 5, layout.coordinate(n) + 5) for n in free),
        grid,
        targets=(Target("toe_change", 0.0, Selection()),
                 Target(f"{member}.axial_force@kerb", 0.0, Selection(), 1e-6)),
        constraints=(Constraint(f"{pickup}.force_z@brake", Selection(rack=0), -1e5, 1e5),
                     Constraint(f"{member}.buckling_utilisation@kerb", Selection(stroke=20),
                                None, 10.0),
                     Constraint("rack.rack_force@kerb", Selection(), -1e5, 1e5),
                     Constraint("body.jacking_force@brake", Selection(), -1e5, 1e5)),
        loads=LoadSet(CASES, ((member, TUBE),)))


LAYOUTS = {
    "pushrod": (lambda: read_layout("problems/fs_pushrod_corner.yaml"),
                ["rod_inboard.x", "rod_outboard.z", "tie_rod_inner.z"], "pushrod",
                "lower_front_pivot"),
    "macpherson": (lambda: read_layout("problems/macpherson_front.yaml"),
                   ["strut_top.x", "lower_ball_joint.z", "tie_rod_inner.z"], "tie_rod",
                   "strut_top"),
    "five-link": (five_link_with_damper, ["upper_front_outer.z", "damper_arm.x", "tie_rod_inner.z"],
                  "lower_rear_link", "lower_rear_pivot"),
}


@pytest.mark.parametrize("which", LAYOUTS)
def test_load_rows_have_the_expanded_constructions_derivatives(which):
    make, free, member, pickup = LAYOUTS[which]
    problem = problem_of(make(), free, member, pickup)
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert any("@kerb" in r.label for r in structured.rows)
    assert_derivatives_match(structured, plain, seed=5, points=2, inside=(0.45, 0.55))


def test_the_nlps_loads_are_the_analysis_loads():
    """At the start's own states, the NLP's load quantities equal ``dwbopt loads``' numbers."""
    make, free, member, pickup = LAYOUTS["pushrod"]
    layout = make()
    problem = problem_of(layout, free, member, pickup)
    tr = transcribe(problem)
    _, q = tr.split(tr.x0)
    mine = load_values(problem, tr.mechanism, layout.params(), q, problem.grid.point_racks)
    r = loads(layout, problem.grid, CASES, {member: TUBE})
    for name, values in mine.items():
        head, case = name.split("@")
        m, kind = head.rsplit(".", 1)
        np.testing.assert_allclose(values, r.values[case][r.row(m, kind)], rtol=1e-9, atol=1e-7)


def roll_problem(bar_rate: float | None = 8000.0) -> Problem:
    """The pushrod corner with loads asked at roll points: there the NLP carries the opposite
    corner and twists the bar between them."""
    layout = read_layout("problems/fs_pushrod_corner.yaml")
    layout = layout.replace(actuation=replace(layout.actuation, bar_rate=bar_rate))
    grid = Grid(np.array([-15.0, 20.0]), np.array([0.0]), rolls=np.array([-2.0, 1.5]))
    free = ["rod_inboard.x", "droplink_end.z", "arb_lever.y", "tie_rod_inner.z"]
    return Problem(
        "roll-loads", layout,
        tuple(FreeCoordinate(n, layout.coordinate(n) - 5, layout.coordinate(n) + 5) for n in free),
        grid,
        targets=(Target("toe_change", 0.0, Selection()),
                 Target("pushrod.axial_force@kerb", 0.0, Selection(roll=1.5), 1e-6)),
        constraints=(Constraint("drop_link.axial_force@brake", Selection(roll=(-2.0, 1.5)),
                                -1e5, 1e5),
                     Constraint("body.jacking_force@kerb", Selection(roll=-2.0), -1e5, 1e5),
                     Constraint("pushrod.axial_force@kerb", Selection(), -1e5, None)),
        loads=LoadSet(CASES, ()))


def test_roll_point_loads_have_the_expanded_constructions_derivatives():
    """The bar's torque at roll points is a function of both corners' states and the
    hardpoints; both constructions differentiate it alike."""
    problem = roll_problem()
    np.testing.assert_array_equal(problem.axle_points, [2, 3])     # the two roll points
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=7, points=2, inside=(0.45, 0.55))


def test_the_nlps_roll_loads_are_the_analysis_loads():
    """At the start's own states the NLP's loads at the roll points, the bar twisted by the
    two corners' NLP states, equal ``dwbopt loads --roll``'s numbers (the bar's twist from the
    closed form of both corners)."""
    problem = roll_problem()
    tr = transcribe(problem)
    _, q = tr.split(tr.x0)
    params = problem.start.params()
    torques = nlp_torques(problem, tr.mechanism, params, q, tr.mirror_states(tr.x0))
    assert torques[:2].tolist() == [0.0, 0.0] and np.all(np.abs(torques[2:]) > 1e4)
    mine = load_values(problem, tr.mechanism, params, q, problem.grid.point_racks, torques)
    r = loads(problem.start, problem.grid, CASES)
    for name in ("drop_link.axial_force@brake", "pushrod.axial_force@kerb",
                 "body.jacking_force@kerb"):
        head, case = name.split("@")
        m, kind = head.rsplit(".", 1)
        np.testing.assert_allclose(mine[name], r.values[case][r.row(m, kind)], rtol=1e-8,
                                   atol=1e-6)
    assert abs(mine["drop_link.axial_force@brake"][2]) > 100


@pytest.mark.slow
def test_a_drop_link_limit_in_roll_holds_when_the_loads_are_computed_afresh():
    """The start's drop link pulls with 1.6 kN at 2° of roll away in the braking case; held to
    ±1.15 kN at both roll points, the solved layout's bar twisted by the analysis' closed form
    gives no more."""
    problem = roll_problem()
    problem = problem.replace(constraints=(
        Constraint("drop_link.axial_force@brake", Selection(roll=(-2.0, 1.5)), -1150.0, 1150.0),))
    start = loads(problem.start, problem.grid, CASES)
    row = start.row("drop_link", "axial_force")
    assert np.abs(start.values["brake"][row]).max() > 1500
    solution = solve(problem)
    assert solution.verified, solution.message
    again = loads(solution.layout, problem.grid, CASES)
    assert np.abs(again.values["brake"][row]).max() <= 1150.0 * (1 + 1e-7)


def test_roll_point_loads_need_the_bar_rate():
    with pytest.raises(ProblemError, match="anti_roll_bar.rate"):
        roll_problem(None)


@pytest.mark.slow
def test_a_load_limited_design_holds_its_limit_when_its_loads_are_computed_afresh():
    problem = read_problem("problems/fs_pushrod_loads_design.yaml").regrid(strokes=[-30, 0, 30])
    solution = solve(problem)
    assert solution.verified, solution.message
    limit = next(c for c in problem.constraints if c.quantity.startswith("pushrod.axial_force"))
    r = loads(solution.layout, problem.grid, problem.loads.cases, dict(problem.loads.sections))
    row = r.row("pushrod", "axial_force")
    worst = min(float(v[row].min()) for v in r.values.values())
    assert worst >= limit.lower - 1e-7 * abs(limit.lower)   # IPOPT's feasibility tolerance
    assert any(b.label.startswith("pushrod.axial_force") for b in solution.binding)
    start = loads(problem.start, problem.grid, problem.loads.cases)
    assert min(float(v[start.row("pushrod", "axial_force")].min())
               for v in start.values.values()) < limit.lower   # the start breaks it


BASE = """name: p
start: {start}
loads: {loads}
design: {{rod_inboard: {{x: {{within: 5}}}}}}
grid: {{wheel_stroke: [-10, 10], rack_stroke: 0}}
targets: [{{quantity: toe_change, target: 0}}]
constraints: [{constraint}]
"""
INLINE = "{cases: {kerb: {at: contact_patch, force: [0, 0, 4000]}}}"


@pytest.mark.parametrize(("constraint", "loads_block", "field", "words"), [
    ("{load: axial_force, member: pushrod, case: nope, min: -1}", INLINE, "constraints.0.case",
     "not a load case"),
    ("{load: axial_force, member: upper_arm, case: all, min: -1}", INLINE, "constraints.0.member",
     "not a member with a axial_force"),
    ("{load: torque, member: pushrod, case: all, min: -1}", INLINE, "constraints.0.load",
     "not a load"),
    ("{load: axial_force, member: pushrod, case: all, quantity: toe, min: -1}", INLINE,
     "constraints.0", "not both"),
    ("{quantity: pushrod.axial_force@kerb, min: -1}", None, "constraints.0.quantity",
     "needs a 'loads:' block"),
    ("{quantity: pushrod.yield_utilisation@kerb, max: 1}", INLINE, "constraints.0.quantity",
     "needs a section"),
    ("{quantity: lower_arm.axial_force@kerb, max: 1}", INLINE, "constraints.0.quantity",
     "has no axial_force of 'lower_arm'"),
])
def test_bad_load_limits_name_the_field(tmp_path, constraint, loads_block, field, words):
    text = BASE.format(start=Path("problems/fs_pushrod_corner.yaml").resolve(),
                       loads=loads_block, constraint=constraint)
    if loads_block is None:
        text = text.replace("loads: None\n", "")
    path = write_file(tmp_path, text, "p.yaml")
    code, _, err = run_cli(["solve", str(path), "--out", str(tmp_path / "o"), "--no-compile"])
    assert code == 2, err
    assert field in err and words in err and err.count("\n") == 1, err
