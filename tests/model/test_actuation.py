"""Springs as cars have them: the direct damper as before, pushrods to rockers and anti-roll
bars, against a second formulation (numpy rotations and a numeric root solve of each lever's
loop), finite differences along the stroke, open-kinematics' geometry and the NLP's AD."""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from dwbopt.analysis.analyze import analyze, analyze_points
from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.layout_file import layout_yaml, read_layout
from dwbopt.model.actuation import Actuation
from dwbopt.model.axle import axle_of
from dwbopt.model.geometry_numeric import rotated
from dwbopt.problem.grid import Grid

from ..helpers import assembled, run_cli, state_point

FIXTURE = Path(__file__).resolve().parent.parent / "fixtures" / "open_kinematics" / "corner_strut_rocker.yaml"
H = 1e-3   # mm, for central differences along the stroke


@pytest.fixture(scope="module")
def pushrod():
    return read_layout(example("fs_pushrod_corner.yaml"))


def kabsch(design: np.ndarray, now: np.ndarray):
    """The rigid motion (R, t) taking the rows of ``design`` onto those of ``now``."""
    c0, c1 = design.mean(0), now.mean(0)
    u, _, vt = np.linalg.svd((design - c0).T @ (now - c1))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rot = vt.T @ np.diag([1, 1, d]) @ u.T
    return rot, c1 - rot @ c0


def member_point(layout, a, i: int, name: str, member: str) -> np.ndarray:
    """Where a point on ``member`` is at state i, found without the model's own expressions:
    turned about its arm's axis by the state's angle, or carried by the upright's rigid motion
    fitted to its three joints."""
    hp = layout.hardpoints
    if member == "lower_arm":
        return rotated(hp[name], hp["lower_front_pivot"], hp["lower_rear_pivot"], layout.sign * a.q[0, i])
    if member == "upper_arm":
        return rotated(hp[name], hp["upper_front_pivot"], hp["upper_rear_pivot"], a.q[1, i])
    joints = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer")
    rot, t = kabsch(np.array([hp[j] for j in joints]), np.array([state_point(a, j, i) for j in joints]))
    return rot @ hp[name] + t


def lever_root(point: np.ndarray, axis_a: np.ndarray, axis_b: np.ndarray, end: np.ndarray,
               length: float) -> float:
    """The lever angle nearest zero at which ``point`` turned about a → b is ``length`` from
    ``end``: a sign change on a fine scan, then Brent's method."""
    f = lambda phi: np.linalg.norm(rotated(point, axis_a, axis_b, phi) - end) - length  # noqa: E731
    grid = np.radians(np.arange(-80.0, 80.5, 0.5))
    values = np.array([f(g) for g in grid])
    roots = [brentq(f, grid[k], grid[k + 1], xtol=1e-14)
             for k in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))]
    return min(roots, key=abs)


def random_variants(layout, seed: int):
    """The pushrod corner with every point moved by up to ±4 mm, and the rod, the damper and
    the drop link on other members."""
    rng = np.random.default_rng(seed)
    hp = {k: v + rng.uniform(-4, 4, 3) for k, v in layout.hardpoints.items()}
    rod_on = ("lower_arm", "upper_arm", "upright")[seed % 3]
    droplink_on = ("rocker", "lower_arm", "upright", "upper_arm")[seed % 4]
    if rod_on != "lower_arm":   # the rod's outboard end near that member's ball joint
        joint = "upper_ball_joint" if rod_on == "upper_arm" else "lower_ball_joint"
        hp["rod_outboard"] = layout.hardpoints[joint] + np.array([-35.0, 10.0, 15.0])
    if droplink_on != "rocker":
        joint = "upper_ball_joint" if droplink_on == "upper_arm" else "lower_ball_joint"
        hp["droplink_end"] = layout.hardpoints[joint] + np.array([-60.0, 20.0, 40.0])
        hp["arb_lever"] = hp["droplink_end"] + np.array([-40.0, 5.0, -90.0])
        hp["arb_axis_a"] = hp["arb_lever"] + np.array([-300.0, -70.0, 0.0])
        hp["arb_axis_b"] = hp["arb_lever"] + np.array([300.0, -70.0, 0.0])
    return dataclasses.replace(layout, name=f"variant-{seed}", hardpoints=hp,
                               actuation=Actuation("pushrod", rod_on=rod_on, droplink_on=droplink_on,
                                                   spring_rate=30.0))


def test_direct_on_the_lower_arm_gives_the_spring_length_and_lever_ratio_as_before(repo_root):
    """The committed FS axle results were written before actuation existed: the same numbers
    to their print precision, and |E_U − E_L| from a numpy rotation of the damper point."""
    layout = read_layout(example("fs_front_axle.yaml"))
    with open(repo_root / "results" / "fs-front-axle" / "characteristics.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    strokes = np.array([float(r["wheel_stroke_mm"]) for r in rows])
    racks = np.array([float(r["rack_stroke_mm"]) for r in rows])
    a = assembled(layout, strokes, racks)
    np.testing.assert_allclose(a["spring_length"], [float(r["spring_length_mm"]) for r in rows],
                               rtol=1e-9)
    np.testing.assert_allclose(a["lever_ratio"], [float(r["lever_ratio"]) for r in rows], rtol=1e-8)
    hp = layout.hardpoints
    for i in range(0, len(rows), 7):
        e_l = member_point(layout, a, i, "damper_arm", "lower_arm")
        assert a["spring_length"][i] == pytest.approx(np.linalg.norm(hp["damper_body"] - e_l), abs=1e-9)
    # A direct damper is its own spring: the damper's length and motion ratio are the spring's.
    np.testing.assert_array_equal(a["damper_length"], a["spring_length"])
    np.testing.assert_array_equal(a["motion_ratio"], a["spring_motion_ratio"])
    # With the stroke at the wheel centre dZ_W/ds = 1: the lever ratio is −1/motion ratio.
    np.testing.assert_allclose(a["motion_ratio"], -1 / a["lever_ratio"], rtol=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_rocker_and_bar_angles_equal_a_numeric_root_solve_of_their_loops(pushrod, seed):
    layout = pushrod if seed == 0 else random_variants(pushrod, seed)
    act, hp = layout.actuation, layout.hardpoints
    a = assembled(layout, [-25.0, -5.0, 12.0, 28.0], [0.0, 12.0, -10.0, 0.0])
    for i in range(a.n):
        out = member_point(layout, a, i, "rod_outboard", act.rod_on)
        length = np.linalg.norm(hp["rod_outboard"] - hp["rod_inboard"])
        phi = lever_root(hp["rod_inboard"], hp["rocker_axis_a"], hp["rocker_axis_b"], out, length)
        assert a["rocker_angle"][i] == pytest.approx(math.degrees(phi), abs=1e-8)
        arm = rotated(hp["damper_arm"], hp["rocker_axis_a"], hp["rocker_axis_b"], phi)
        assert a["damper_length"][i] == pytest.approx(np.linalg.norm(arm - hp["damper_body"]), abs=1e-8)
        np.testing.assert_allclose(state_point(a, "rod_outboard", i), out, atol=1e-8)
        if act.droplink_on == "rocker":
            drop = rotated(hp["droplink_end"], hp["rocker_axis_a"], hp["rocker_axis_b"], phi)
        else:
            drop = member_point(layout, a, i, "droplink_end", act.droplink_on)
        link = np.linalg.norm(hp["droplink_end"] - hp["arb_lever"])
        psi = lever_root(hp["arb_lever"], hp["arb_axis_a"], hp["arb_axis_b"], drop, link)
        assert a["arb_lever_angle"][i] == pytest.approx(math.degrees(psi), abs=1e-8)
        rod_travel = np.linalg.norm(out - hp["rod_inboard"]) - length
        assert a["pushrod_length_change"][i] == pytest.approx(rod_travel, abs=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ratios_equal_central_differences_along_the_stroke(pushrod, seed):
    layout = pushrod if seed == 0 else random_variants(pushrod, seed)
    for s in (-20.0, 0.0, 17.0):
        a = assembled(layout, [s - H, s, s + H], [5.0] * 3)
        mid = 1

        def d(name, a=a):
            return (a[name][2] - a[name][0]) / (2 * H)
        assert a["motion_ratio"][mid] == pytest.approx(-d("damper_length"), rel=1e-6, abs=1e-8)
        assert a["spring_motion_ratio"][mid] == pytest.approx(-d("spring_length"), rel=1e-6, abs=1e-8)
        assert a["motion_ratio_gradient"][mid] == pytest.approx(d("motion_ratio"), rel=1e-4, abs=1e-8)
        assert a["arb_ratio"][mid] == pytest.approx(d("arb_lever_angle"), rel=1e-6, abs=1e-8)
        assert a["wheel_rate"][mid] == pytest.approx(30.0 * a["spring_motion_ratio"][mid] ** 2
                                                      if seed else 35.0 * a["spring_motion_ratio"][mid] ** 2)
        assert a["lever_ratio"][mid] == pytest.approx(d("wheel_centre_z") / d("damper_length"), rel=1e-6)


def test_open_kinematics_rocker_corner_holds_its_links_over_the_sweep():
    """open-kinematics' pushrod-rocker corner (frame converted; see the fixture's provenance):
    its tests' expected output, the pushrod's design length held to 1e-5 mm over ±50 mm of
    wheel travel, reached exactly; here to 1e-9, with every rocker point keeping its radius
    and the rocker angle equal to the root solve."""
    layout = read_layout(FIXTURE)
    hp = layout.hardpoints
    strokes = np.arange(-50.0, 50.5, 5.0)
    a = assembled(layout, strokes, np.zeros_like(strokes))
    np.testing.assert_allclose(a["wheel_stroke"], strokes, atol=1e-7)
    length = np.linalg.norm(hp["rod_outboard"] - hp["rod_inboard"])
    axis_a, axis_b = hp["rocker_axis_a"], hp["rocker_axis_b"]
    k = (axis_b - axis_a) / np.linalg.norm(axis_b - axis_a)

    def radius(p):
        return np.linalg.norm(np.cross(p - axis_a, k))
    for i in range(a.n):
        inboard = state_point(a, "rod_inboard", i)
        outboard = state_point(a, "rod_outboard", i)
        assert np.linalg.norm(outboard - inboard) == pytest.approx(length, abs=1e-9)
        assert radius(inboard) == pytest.approx(radius(hp["rod_inboard"]), abs=1e-9)
        assert radius(state_point(a, "damper_arm", i)) == pytest.approx(radius(hp["damper_arm"]), abs=1e-9)
        phi = lever_root(hp["rod_inboard"], axis_a, axis_b,
                         member_point(layout, a, i, "rod_outboard", "upright"), length)
        assert a["rocker_angle"][i] == pytest.approx(math.degrees(phi), abs=1e-8)


def test_bar_twist_in_roll_and_none_in_heave(pushrod):
    """A U-bar twists in roll and not in heave (both wheels at one stroke: both levers turn
    alike about the bar's axis), and its rate per degree of roll is the derivative of the
    twist (central differences over the roll)."""
    from dwbopt.analysis.axle import roll_axle

    axle = axle_of(pushrod)
    for s in (-20.0, 15.0):
        left = analyze(axle.left, Grid([s], [0.0]))["arb_lever_angle"][0]
        right = analyze(axle.right, Grid([s], [0.0]))["arb_lever_angle"][0]
        assert left + right == pytest.approx(0.0, abs=1e-9)    # the right corner's axis is reversed
    roll = roll_axle(axle, np.array([-1.0, 1.0 - 1e-3, 1.0, 1.0 + 1e-3]))
    twist = roll.values["arb_twist"]
    assert twist[0] == pytest.approx(-twist[2], abs=1e-9) and twist[2] > 0
    assert roll.values["arb_twist_per_roll"][2] == pytest.approx((twist[3] - twist[1]) / 2e-3, rel=1e-5)


def test_layout_files_round_trip_the_actuation(pushrod, tmp_path):
    path = tmp_path / "again.yaml"
    path.write_text(layout_yaml(pushrod))
    again = read_layout(path)
    assert again == pushrod and again.actuation == pushrod.actuation
    text = path.read_text()
    assert "  actuation:\n    type: pushrod\n    spring_rate: 35\n" in text
    assert "  anti_roll_bar:\n    droplink_on: rocker\n" in text


@pytest.mark.parametrize("change, field, words", [
    ("    rocker_axis_b:     [240, 45, 390]", "rocker_axis_b: [240, -15, 390]", "axis points coincide"),
    ("    rod_inboard:       [275, 15, 430]", "rod_inboard: [520, 15, 145]", "pushrod's ends coincide"),
    ("    rod_inboard:       [275, 15, 430]", "rod_inboard: [240, 0, 390]", "lies on the rocker's axis"),
    ("    droplink_end:      [225, 25, 400]", "droplink_end: [170, 30, 330]", "drop link's ends coincide"),
])
def test_degenerate_rockers_and_links_exit_2_naming_the_point(tmp_path, change, field, words):
    text = example("fs_pushrod_corner.yaml").read_text()
    assert change in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(change, "    " + field))
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and field.split(":")[0] in err and words in err, err


def test_file_errors_name_the_field(tmp_path):
    text = example("fs_pushrod_corner.yaml").read_text()
    block = "{type: pushrod, rod_on: lower_arm, spring_rate: 35}"
    for old, new, words in (
            (block, "{type: springy}", "expected one of"),
            (block, "{spring_rate: 35}", "type: pushrod or pullrod"),
            ("{droplink_on: rocker, rate: 8000}", "{droplink_on: wheel}", "expected one of"),
            ("rate: 8000}", "rate: -5}", "anti_roll_bar.rate"),
            ("    arb_lever:         [170, 30, 330]\n", "", "missing key 'arb_lever'")):
        path = tmp_path / "bad.yaml"
        path.write_text(text.replace(old, new))
        with pytest.raises(InputError) as err:
            read_layout(path)
        assert words in str(err.value), (new, str(err.value))


def test_a_rod_that_cannot_reach_its_rocker_is_named_like_the_other_loops(pushrod):
    hp = dict(pushrod.hardpoints)
    # A short rocker lever: beyond a few mm of bump the rod's circle leaves the rocker's reach.
    hp["rod_inboard"] = hp["rocker_axis_a"] + np.array([8.0, 30.0, 0.0])
    hp["rod_outboard"] = hp["rod_inboard"] + np.array([250.0, 0.0, -280.0])
    short = dataclasses.replace(pushrod, hardpoints=hp)
    a = analyze_points(short, np.zeros(3), strokes=np.array([0.0, 25.0, 30.0]))
    # The rocker alone fails: the state stays, with the rocker's columns blank.
    assert a.assembled.all() and not a.failures
    text = a.part_failures[-1].describe()
    assert text.startswith("wheel stroke 30 mm, rack 0 mm") and "rocker loop" in text
    assert np.isnan(a["motion_ratio"][2]) and np.isfinite(a["camber"][2])


def test_motion_ratio_targets_have_exact_derivatives_in_both_constructions():
    from dwbopt.io.problem_file import read_problem
    from dwbopt.nlp.expanded import transcribe_expanded
    from dwbopt.nlp.structured import transcribe

    from ..nlp.test_structured import assert_derivatives_match

    problem = read_problem(example("fs_pushrod_design.yaml")).regrid(strokes=[-20, 0, 20])
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=2, points=2, inside=(0.45, 0.55))


ROCKER_QUANTITIES = ("rocker_angle", "damper_length", "motion_ratio", "motion_ratio_gradient",
                     "spring_motion_ratio", "wheel_rate", "arb_lever_angle", "arb_ratio",
                     "lever_ratio", "toe_change", "camber_gain")


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_rocker_as_a_state_with_the_rod_closure_gives_the_closed_form_rates(pushrod, seed):
    """The NLP's formulation (φ_R a state, its rate dφ_R/dθ_L by implicit differentiation of
    the rod's closure with the other two) against the analysis' (φ_R in closed form, its rate
    by differentiating the circle-sphere solution): the same quantities, first and second
    stroke derivatives included, on layouts with the rod on each member."""
    from dwbopt.model.mechanisms import mechanism
    from dwbopt.nlp.transcription import PointRows, point_function

    layout = pushrod if seed == 0 else random_variants(pushrod, seed)
    a = assembled(layout, [-25.0, -4.0, 0.0, 18.0], [6.0, -8.0, 0.0, 0.0])
    params = layout.params()
    arm_mech, rocker_mech = mechanism(), mechanism(rocker_state=True)
    arm, rocker = point_function(arm_mech), point_function(rocker_mech)
    row, rod_row = PointRows.of(arm_mech), PointRows.of(rocker_mech)
    for i in range(a.n):
        q4 = np.append(a.q[:, i], math.radians(a["rocker_angle"][i]))
        closed, state = (np.asarray(f(params, q, a.rack[i])).ravel()
                         for f, q in ((arm, a.q[:, i]), (rocker, q4)))
        assert abs(state[rod_row["rod_loop"]]) < 1e-10
        assert max(abs(state[rod_row[n]]) for n in ("kingpin_loop", "tie_rod_loop")) < 1e-10
        for name in ROCKER_QUANTITIES:
            assert state[rod_row[name]] == pytest.approx(closed[row[name]], rel=1e-9, abs=1e-10), name
        # Off the rod's closure the state's φ_R, not the closed form, drives the rocker.
        off = rocker(params, q4 + np.array([0, 0, 0, 0.01]), a.rack[i]).full().ravel()
        assert off[rod_row["rocker_angle"]] == pytest.approx(a["rocker_angle"][i] + math.degrees(0.01))
        assert abs(off[rod_row["rod_loop"]]) > 1e-3


def test_the_rocker_is_one_more_state_of_the_nlp_and_its_rod_one_more_closure():
    from dwbopt.io.problem_file import read_problem
    from dwbopt.nlp.solution import solve
    from dwbopt.nlp.structured import transcribe

    problem = read_problem(example("fs_pushrod_design.yaml")).regrid(strokes=[-20, 0, 20])
    tr = transcribe(problem)
    n = problem.grid.size
    assert tr.n_states == 4 and tr.n_variables == len(problem.free) + 4 * n
    assert list(tr.blocks)[:4] == ["kingpin_loop", "tie_rod_loop", "stroke", "rod_loop"]
    assert all(r.kind == "closure" and r.label.startswith("rod loop") for r in tr.rows[tr.blocks["rod_loop"]])
    solution = solve(problem)
    assert solution.verified
    _, q = tr.split(solution.x)
    # The NLP's rocker angle where its rod closes is the closed form's on the solved layout.
    a = analyze(solution.layout, problem.grid)
    np.testing.assert_allclose(np.degrees(q[3]), a["rocker_angle"], atol=1e-7)
    np.testing.assert_allclose(q[:3], a.q, atol=1e-9)
    assert solution.closure_residual < 1e-8


@pytest.mark.slow
def test_the_shipped_pushrod_design_solves_and_its_motion_ratio_is_rechecked(tmp_path):
    from dwbopt.io.problem_file import read_problem
    from dwbopt.nlp.solution import solve

    problem = read_problem(example("fs_pushrod_design.yaml"))
    solution = solve(problem)
    assert solution.verified and solution.recheck_difference < 1e-8
    a = analyze(solution.layout, problem.grid)
    assert np.max(np.abs(a["motion_ratio"] - 1.0)) < 0.01
    assert a["arb_ratio"][problem.grid.index(3, 0)] == pytest.approx(-0.4, abs=1e-6)
    np.testing.assert_allclose(solution.nlp_values["motion_ratio"], a["motion_ratio"], atol=1e-9)


ROLL_TWIST_PROBLEM = """
name: arb-twist-design
start: {start}
design:
  droplink_end: {{x: {{within: 30}}, z: {{within: 30}}}}
grid:
  wheel_stroke: [-20, 0, 20]
  rack_stroke: 0
  roll: [1, 2]
normalise: mean
targets:
  - {{quantity: arb_twist, roll: [1, 2], target: [-4, -8], weight: 100}}
  - {{quantity: toe_change, target: 0, weight: 1}}
constraints:
  - {{quantity: arb_twist, roll: 2, min: -9}}
"""


@pytest.mark.slow
def test_the_bar_twist_in_roll_is_a_target_with_the_opposite_wheel_at_the_opposite_roll(tmp_path):
    """At a roll point the NLP carries the opposite corner at the opposite roll; the twist it
    reaches is the one the axle's roll analysis (both wheels rolled, its own formula) finds
    for the solved layout, and its derivatives equal AD of the plain construction."""
    from dwbopt.analysis.axle import roll_axle
    from dwbopt.io.problem_file import read_problem
    from dwbopt.nlp.expanded import transcribe_expanded
    from dwbopt.nlp.solution import solve
    from dwbopt.nlp.structured import transcribe

    from ..nlp.test_structured import assert_derivatives_match

    path = tmp_path / "p.yaml"
    path.write_text(ROLL_TWIST_PROBLEM.format(start=example("fs_pushrod_corner.yaml")))
    problem = read_problem(path)
    assert problem.axle_points.tolist() == [3, 4]          # the two roll points
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=4, points=2, inside=(0.45, 0.55))
    solution = solve(problem)
    assert solution.verified
    twist = solution.values["arb_twist"]
    assert np.isnan(twist[:3]).all()                       # not a quantity of heave
    np.testing.assert_allclose(twist[3:], [-4.0, -8.0], atol=1e-6)
    # A left corner rolled towards itself by φ is roll −φ of roll.csv (left side down).
    rolled = roll_axle(axle_of(solution.layout), np.array([-1.0, -2.0]))
    np.testing.assert_allclose(rolled.values["arb_twist"], twist[3:], atol=1e-9)
    # The solve's report plots it over a roll sweep, the opposite wheel rolled too.
    code, _, err = run_cli(["solve", str(path), "--out", str(tmp_path / "out")])
    assert code == 0, err
    assert (tmp_path / "out" / "arb_twist_in_roll.png").stat().st_size > 0


def test_a_study_figure_of_the_bar_twist_is_taken_in_roll(tmp_path):
    """A study's arb_twist figure at roll states, against the axle's roll analysis; at stroke
    states it is refused, naming the field."""
    from dwbopt.analysis.axle import roll_axle
    from dwbopt.io.study_file import read_study
    from dwbopt.studies.study import Entry, evaluate

    car = example("fs_pushrod_corner.yaml")
    path = tmp_path / "study.yaml"
    path.write_text(f"name: bar\nlayouts: {{car: {car}}}\nfigures:\n"
                    "  twist: {quantity: arb_twist, roll: [1, 2], measure: max_abs}\n")
    layout = read_layout(car)
    result = evaluate(read_study(path), [Entry("car", layout)])
    twist = roll_axle(axle_of(layout), np.array([-1.0, -2.0])).values["arb_twist"]
    assert result.figures["twist"]["car"] == pytest.approx(np.max(np.abs(twist)), abs=1e-9)
    path.write_text(path.read_text().replace("roll: [1, 2]", "stroke: 0"))
    with pytest.raises(InputError) as err:
        read_study(path)
    assert err.value.field == "figures.twist.quantity" and "select roll points" in str(err.value)


def test_the_bar_twist_is_refused_at_stroke_points(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(ROLL_TWIST_PROBLEM.format(start=example("fs_pushrod_corner.yaml")).replace(
        "{quantity: arb_twist, roll: 2, min: -9}", "{quantity: arb_twist, stroke: 0, min: -9}"))
    from dwbopt.io.problem_file import read_problem

    with pytest.raises(InputError) as err:
        read_problem(path)
    assert err.value.field == "constraints.0.quantity" and "select roll points" in str(err.value)


def test_a_drop_link_on_a_rocker_needs_a_rocker():
    """The layout's own rule, for scripts and files alike (a file names the bar block's key)."""
    layout = read_layout(example("fs_front_axle.yaml"))
    with pytest.raises(ValueError, match="anti_roll_bar.droplink_on: a direct-acting damper has no rocker"):
        dataclasses.replace(layout, actuation=Actuation(droplink_on="rocker"))
