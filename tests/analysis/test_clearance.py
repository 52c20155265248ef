"""Packaging over the motion: clearances, misalignments and the driveshaft against geometry
computed here from the analysis' own moving points; the NLP's packaging rows against the
expanded construction's derivatives; the dense sweep between grid points; the envelopes'
file form and its errors; and the shipped rim-clearance problem."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.analysis.clearance import dense_check, refined_grid, with_values
from dwbopt.io.layout_file import layout_yaml, read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.model.clearance import packaging
from dwbopt.model.envelopes import Driveshaft, Envelopes, Tube
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import Constraint, FreeCoordinate, Problem, Selection, Target
from tests.helpers import run_cli, state_point, write_file
from tests.nlp.test_structured import assert_derivatives_match

GRID = Grid(np.array([-30.0, 0.0, 25.0]), np.array([-25.0, 0.0, 20.0]))


@pytest.fixture(scope="module")
def rim_corner():
    return read_layout("problems/fs_rim_corner.yaml")


def _points(a, name: str) -> np.ndarray:
    return np.stack([state_point(a, name, i) for i in range(a.n)])


def test_tie_rod_to_rim_against_sampling_of_the_analysed_points(rim_corner):
    """The tie rod's clearance to the rim from sampling the tie rod between the analysis'
    joints and the barrel about the analysis' spindle axis."""
    a = with_values(rim_corner, analyze(rim_corner, GRID), ("clearance.tie_rod.rim",))
    outer, inner = _points(a, "tie_rod_outer"), _points(a, "tie_rod_inner")
    centre, wp = _points(a, "wheel_centre"), _points(a, "spindle_point")
    t = np.linspace(0, 1, 20001)[:, None]
    for i in range(a.n):
        axis = (centre[i] - wp[i]) / np.linalg.norm(centre[i] - wp[i])
        pts = outer[i] + t * (inner[i] - outer[i]) - centre[i]
        h = pts @ axis
        radial = np.linalg.norm(pts - h[:, None] * axis, axis=1)
        inside = np.abs(h) <= 90.0
        sampled = 150.0 - 9.0 - radial[inside].max()
        # Sampling misses the exact crossing of the barrel's plane by under a step (0.02 mm).
        assert a.values["clearance.tie_rod.rim"][i] == pytest.approx(sampled, abs=5e-3)
        assert a.values["clearance.tie_rod.rim"][i] <= sampled + 1e-9


def test_member_pairs_against_sampling(rim_corner):
    """Two members' clearance (their capsules) and a member to a frame tube, by sampling."""
    a = with_values(rim_corner, analyze(rim_corner, GRID),
                    ("clearance.tie_rod.lower_rail", "clearance.lower_front_leg.tie_rod"))
    t = np.linspace(0, 1, 1501)[:, None]
    rail = np.array([215, -400, 90.0]) + t * np.array([0, 800, 0.0])
    for i in range(a.n):
        tie = state_point(a, "tie_rod_outer", i) + t * (state_point(a, "tie_rod_inner", i)
                                                       - state_point(a, "tie_rod_outer", i))
        joint = state_point(a, "lower_ball_joint", i)
        leg = joint + t * (rim_corner.hardpoints["lower_front_pivot"] - joint)
        d_rail = np.min(np.linalg.norm(tie[::3, None] - rail[None, ::3], axis=2))
        d_leg = np.min(np.linalg.norm(tie[::3, None] - leg[None, ::3], axis=2))
        assert a.values["clearance.tie_rod.lower_rail"][i] == pytest.approx(d_rail - 9 - 12.5, abs=0.5)
        assert a.values["clearance.lower_front_leg.tie_rod"][i] == pytest.approx(d_leg - 10 - 9, abs=0.5)
        assert a.values["clearance.tie_rod.lower_rail"][i] <= d_rail - 21.5 + 1e-9


def test_carried_caliper_moves_with_the_upright(rim_corner):
    """An upright-carried envelope given through a point of the upright (the steering arm's
    joint) is at that joint at every state: the carried transform is the upright's own."""
    k = tuple(float(v) for v in rim_corner.hardpoints["tie_rod_outer"])
    env = Envelopes(caliper=Tube("caliper", k, (k[0], k[1] + 50.0, k[2]), 0.0),
                    chassis=(Tube("post", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.0),))
    layout = rim_corner.replace(envelopes=env)
    from dwbopt.analysis.clearance import shapes_function
    a = analyze(layout, GRID)
    names, f = shapes_function(layout.mechanism, packaging(layout))
    c = names.index("caliper")
    for i in range(a.n):
        rows = np.asarray(f(layout.params(), a.q[:, i], a.rack[i])).ravel()
        assert np.allclose(rows[7 * c:7 * c + 3], state_point(a, "tie_rod_outer", i), atol=1e-9)


def test_misalignment_and_driveshaft_against_the_analysed_points(rim_corner):
    inner = (150.0, 10.0, 240.0)
    layout = rim_corner.replace(envelopes=Envelopes(driveshaft=Driveshaft(inner)))
    names = ("misalignment.tie_rod.tie_rod_inner", "driveshaft.plunge", "driveshaft.outer_angle")
    a = with_values(layout, analyze(layout, GRID), names)
    d0 = layout.hardpoints["tie_rod_inner"] - layout.hardpoints["tie_rod_outer"]
    length0 = np.linalg.norm(layout.wheel_centre - np.array(inner))
    for i in range(a.n):
        d = state_point(a, "tie_rod_inner", i) - state_point(a, "tie_rod_outer", i)
        cos = d @ d0 / np.linalg.norm(d) / np.linalg.norm(d0)
        assert a.values[names[0]][i] == pytest.approx(np.degrees(np.arccos(min(cos, 1))), abs=1e-6)
        w, wp = state_point(a, "wheel_centre", i), state_point(a, "spindle_point", i)
        shaft = w - np.array(inner)
        assert a.values[names[1]][i] == pytest.approx(np.linalg.norm(shaft) - length0, abs=1e-9)
        s = (w - wp) / np.linalg.norm(w - wp)
        angle = np.degrees(np.arccos(shaft @ s / np.linalg.norm(shaft)))
        assert a.values[names[2]][i] == pytest.approx(angle, abs=1e-6)


def _problem(layout) -> Problem:
    free = ("tie_rod_outer.x", "tie_rod_outer.z", "tie_rod_inner.y")
    return Problem("pack", layout, tuple(FreeCoordinate.around(n, layout.coordinate(n), 5)
                                         for n in free),
                   Grid(np.array([-20.0, 25.0]), np.array([-25.0, 10.0])),
                   targets=(Target("toe_change", 0.0, Selection(rack=10)),
                            Target("clearance.tie_rod.rim", 20.0, Selection(), 0.01)),
                   constraints=(Constraint("clearance.min", Selection(), -50.0),
                                Constraint("misalignment.tie_rod.tie_rod_outer", Selection(),
                                           None, 60.0)))


def test_packaging_rows_have_the_expanded_constructions_derivatives(rim_corner):
    problem = _problem(rim_corner)
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    n_pairs = len([q for q in packaging(rim_corner).quantities
                   if q.startswith("clearance.") and q != "clearance.min"])
    # clearance.min: one row per pair at each point, not their minimum.
    assert sum(r.label.startswith("clearance.") for r in structured.rows) == 4 * n_pairs
    assert_derivatives_match(structured, plain, seed=3, points=2, inside=(0.45, 0.55))


def test_dense_check_finds_a_limit_missed_between_grid_points(rim_corner):
    """A lower limit on a rod end's swing, met at the stroke ends, misses at design between
    them (the swing is zero there); the refined grid adds that state."""
    problem = Problem("between", rim_corner, (FreeCoordinate.around("tie_rod_inner.z", 160.0, 1),),
                      Grid(np.array([-30.0, 30.0]), np.array([0.0])),
                      constraints=(Constraint("misalignment.tie_rod.tie_rod_inner", Selection(),
                                              1.0),))
    name = "misalignment.tie_rod.tie_rod_inner"
    at_grid = with_values(rim_corner, analyze(rim_corner, problem.grid), (name,)).values
    assert np.all(at_grid[name] > 1.0)
    (result,) = dense_check(problem, rim_corner, at_grid)
    assert result.met_at_grid and result.missed_between
    assert result.dense_extreme == pytest.approx(0.0, abs=1e-6)
    assert result.stroke == pytest.approx(0.0, abs=1e-9)
    assert 0.0 in refined_grid(problem, [result]).strokes


def test_envelopes_round_trip_and_errors(tmp_path, rim_corner):
    again = read_layout(write_file(tmp_path, layout_yaml(rim_corner)))
    assert again.envelopes == rim_corner.envelopes
    text = layout_yaml(rim_corner).replace("tie_rod: 18", "tie_rodd: 18")
    code, _, err = run_cli(["analyze", str(write_file(tmp_path, text, "bad.yaml")), "--no-plots"])
    assert code == 2 and "envelopes.members.tie_rodd" in err and "no such member" in err
    problem = (f"name: p\nstart: {tmp_path / 'f.yaml'}\ndesign: {{tie_rod_inner: {{z: {{within: 5}}}}}}\n"
               "grid: {wheel_stroke: [0], rack_stroke: [0]}\n"
               "constraints:\n  - {quantity: clearance.tie_rod.rimm, min: 3}\n")
    code, _, err = run_cli(["solve", str(write_file(tmp_path, problem, "p.yaml")), "--no-plots"])
    assert code == 2 and "constraints.0.quantity" in err and "clearance.tie_rod.rim" in err


def test_a_target_on_the_least_clearance_is_refused(rim_corner):
    from dwbopt.errors import ProblemError
    with pytest.raises(ProblemError, match="no smooth"):
        Problem("t", rim_corner, (FreeCoordinate.around("tie_rod_inner.z", 160.0, 1),),
                GRID, targets=(Target("clearance.min", 5.0),))


@pytest.mark.slow
def test_shipped_rim_problem_solves_clear_of_the_rim_and_dense_sweep_agrees(tmp_path):
    code, out, err = run_cli(["solve", "problems/fs_rim_clearance.yaml", "--out",
                              str(tmp_path / "out"), "--force"])
    assert code == 0, err
    solution = read_layout(tmp_path / "out" / "solution.yaml")
    problem = read_problem("problems/fs_rim_clearance.yaml")
    start = with_values(problem.start, analyze(problem.start, problem.grid),
                        ("clearance.tie_rod.rim",)).values["clearance.tie_rod.rim"]
    assert start.min() < -5          # the start's tie rod fouls the rim at lock
    fine = Grid(np.linspace(-30, 30, 25), np.linspace(-30, 30, 25))
    after = with_values(solution, analyze(solution, fine), ("clearance.tie_rod.rim",))
    assert after.values["clearance.tie_rod.rim"].min() >= 3 - 1e-4
    report = (tmp_path / "out" / "report.md").read_text()
    assert "Packaging between grid points" in report and "clearance_view.png" in report


def _kabsch(design: np.ndarray, now: np.ndarray) -> np.ndarray:
    """The rotation taking the rows of ``design`` onto those of ``now`` (both centred)."""
    a, b = design - design.mean(axis=0), now - now.mean(axis=0)
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1, 1, d]) @ vt


def test_ball_joint_and_arm_rod_end_misalignment_from_the_moving_points():
    """A ball joint's swing from the upright's rotation (fitted to its moving points) and the
    arm's (its turn about the pivot axis, from the ball joint's position), and a pushrod's
    rod end on the lower arm, each computed here."""
    layout = read_layout("problems/fs_pushrod_corner.yaml").replace(envelopes=Envelopes())
    names = ("misalignment.lower_arm.lower_ball_joint", "misalignment.upper_arm.upper_ball_joint",
             "misalignment.pushrod.rod_outboard")
    a = with_values(layout, analyze(layout, GRID), names)
    hp = layout.hardpoints
    upright = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_centre",
               "spindle_point")
    design = np.stack([layout.point(n) if n != "wheel_centre" else layout.wheel_centre
                       for n in upright])
    stud = hp["upper_ball_joint"] - hp["lower_ball_joint"]
    stud /= np.linalg.norm(stud)

    def arm_rotation(arm: str, i: int) -> np.ndarray:
        front, rear = hp[f"{arm}_front_pivot"], hp[f"{arm}_rear_pivot"]
        axis = (rear - front) / np.linalg.norm(rear - front)
        b0, b = hp[f"{arm}_ball_joint"], state_point(a, f"{arm}_ball_joint", i)
        u0 = b0 - front - ((b0 - front) @ axis) * axis
        u = b - front - ((b - front) @ axis) * axis
        angle = np.arctan2(np.cross(u0, u) @ axis, u0 @ u)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k

    def angle(u: np.ndarray, v: np.ndarray) -> float:
        return float(np.degrees(np.arccos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v),
                                                  -1, 1))))

    for i in range(a.n):
        rot = _kabsch(design, np.stack([state_point(a, n, i) for n in upright]))
        for arm, name in (("lower", names[0]), ("upper", names[1])):
            seen = arm_rotation(arm, i).T @ rot @ stud
            assert a.values[name][i] == pytest.approx(angle(seen, stud), abs=1e-5)
        rod = state_point(a, "rod_inboard", i) - state_point(a, "rod_outboard", i)
        rod0 = hp["rod_inboard"] - hp["rod_outboard"]
        assert a.values[names[2]][i] == pytest.approx(angle(arm_rotation("lower", i).T @ rod, rod0),
                                                      abs=1e-5)
    assert a.values[names[0]].max() > 1.0


def test_dense_check_takes_each_bound_of_a_two_sided_limit(rim_corner):
    """A limit with a min and a max is checked against both: the least value for the min,
    the largest for the max, each with where it lies."""
    name = "misalignment.tie_rod.tie_rod_inner"
    problem = Problem("both", rim_corner, (FreeCoordinate.around("tie_rod_inner.z", 160.0, 1),),
                      Grid(np.array([-30.0, 30.0]), np.array([0.0])),
                      constraints=(Constraint(name, Selection(), 1.0, 100.0),))
    at_grid = with_values(rim_corner, analyze(rim_corner, problem.grid), (name,)).values
    low, high = dense_check(problem, rim_corner, at_grid)
    assert low.missed_between and low.dense_extreme == pytest.approx(0.0, abs=1e-6)
    assert not high.missed_between and high.met_dense
    assert high.dense_extreme >= high.grid_extreme == pytest.approx(np.max(at_grid[name]))
