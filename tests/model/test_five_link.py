"""The five-link corner: the double wishbone when its link pairs meet, an independent 6-DOF pose
solve otherwise, its virtual kingpin against finite differences of independent poses, and a
design problem that solves and is re-verified."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from dwbopt.analysis.analyze import analyze_points
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.model.actuation import Actuation
from dwbopt.model.points import FIVE_LINK_LINKS

STROKES = np.array([-60.0, -25.0, 0.0, 30.0, 60.0] * 3)
RACKS = np.repeat([0.0, 20.0, -15.0], 5)


def coincident(layout):
    """The five-link whose link pairs meet at the double wishbone's ball joints."""
    hp = {k: v for k, v in layout.hardpoints.items() if not k.endswith("ball_joint")}
    for _, outer in FIVE_LINK_LINKS:
        hp[outer] = layout.hardpoints[f"{outer.split('_')[0]}_ball_joint"]
    return layout.replace(hardpoints=hp, corner_type="five_link")


def assert_same_values(a, b, skip=("dstroke_dtheta",)):
    common = [k for k in a.values if k in b.values and k not in skip]
    assert len(common) > 60
    for k in common:
        x, y = a.values[k], b.values[k]
        scale = np.maximum(1.0, np.abs(x))
        assert np.allclose(x, y, rtol=0, atol=1e-9 * scale.max(), equal_nan=True), k


@pytest.fixture(scope="module")
def paper():
    # The damper on the upright: a five-link has no lower arm to carry it.
    return read_layout(example("mori2014_offset.yaml")).replace(actuation=Actuation(damper_on="upright"))


def test_coincident_five_link_is_the_double_wishbone_on_the_papers_corner(paper):
    dw, fl = analyze_points(paper, RACKS, STROKES), analyze_points(coincident(paper), RACKS, STROKES)
    assert not dw.failures and not fl.failures
    assert_same_values(dw, fl)
    # Its closures are its own, named, and closed.
    for name in ("upper_front_link", "lower_rear_link"):
        assert np.abs(fl[f"{name}_closure"]).max() < 1e-9


def test_coincident_five_link_is_the_double_wishbone_on_random_layouts(paper):
    rng = np.random.default_rng(7)
    for _ in range(3):
        moved = {n: v + rng.uniform(-15, 15, 3) for n, v in paper.hardpoints.items()}
        layout = paper.replace(hardpoints=moved)
        dw = analyze_points(layout, RACKS, STROKES)
        fl = analyze_points(coincident(layout), RACKS, STROKES)
        assert np.array_equal(dw.assembled, fl.assembled)
        assert_same_values(dw, fl)


@pytest.fixture(scope="module")
def rear():
    return read_layout(example("five_link_rear.yaml"))


def independent_pose(layout, stroke: float, rack: float):
    """The upright's pose by a root solve of our own: a rotation vector and the spindle point's
    displacement, from the five link lengths and the wheel centre's height, in 10 mm steps
    from the design position."""
    hp = layout.hardpoints
    wp0, w0 = hp["spindle_point"], layout.wheel_centre
    links = list(FIVE_LINK_LINKS) + [("tie_rod_inner", "tie_rod_outer")]
    lengths = [np.linalg.norm(hp[o] - hp[i]) for i, o in links]
    rack_axis = np.asarray(layout.rack_axis)

    def place(x, name_or_point):
        rot = Rotation.from_rotvec(x[:3]).as_matrix()
        point = hp[name_or_point] if isinstance(name_or_point, str) else name_or_point
        return wp0 + x[3:] + rot @ (point - wp0)

    def equations(x, stroke=stroke, rack=rack):
        out = []
        for (inner, outer), length in zip(links, lengths, strict=True):
            fixed = hp[inner] + (rack * rack_axis if inner == "tie_rod_inner" else 0)
            out.append(np.linalg.norm(place(x, outer) - fixed) - length)
        out.append(place(x, w0)[2] - w0[2] - stroke)
        return out

    x = np.zeros(6)
    for t in np.linspace(0, 1, int(max(abs(stroke), abs(rack)) // 10) + 2)[1:]:
        x = fsolve(equations, x, args=(t * stroke, t * rack), xtol=1e-13)
    assert np.abs(equations(x)).max() < 1e-9
    rot = Rotation.from_rotvec(x[:3]).as_matrix()
    return x, rot, place(x, w0)


def test_five_link_matches_an_independent_pose_solve(rear):
    a = analyze_points(rear, RACKS, STROKES)
    assert not a.failures
    s0 = (rear.wheel_centre - rear.hardpoints["spindle_point"]) / rear.spindle_length
    for i, (stroke, rack) in enumerate(zip(STROKES, RACKS, strict=True)):
        x, rot, centre = independent_pose(rear, stroke, rack)
        spindle = rot @ s0
        toe = math.degrees(math.atan2(-spindle[1], spindle[0]))
        camber = math.degrees(math.atan2(-spindle[2], math.hypot(spindle[0], spindle[1])))
        assert a["toe"][i] == pytest.approx(toe, abs=1e-8)
        assert a["camber"][i] == pytest.approx(camber, abs=1e-8)
        for k, axis in enumerate("xyz"):
            assert a[f"wheel_centre_{axis}"][i] == pytest.approx(centre[k], abs=1e-8)
        outer = rot @ (rear.hardpoints["upper_rear_outer"] - rear.hardpoints["spindle_point"])
        outer += rear.hardpoints["spindle_point"] + x[3:]
        assert a["upper_rear_outer_x"][i] == pytest.approx(outer[0], abs=1e-8)


# fsolve says it cannot improve a 1e-3 mm step's root, already closed to 1e-9 (asserted).
@pytest.mark.filterwarnings("ignore:The iteration is not making good progress")
def test_virtual_kingpin_is_the_zero_pitch_screw_of_independent_poses(rear):
    """Caster, KPI, trail and scrub from the screw of finite differences of independently
    solved poses: the twists of unit stroke and unit rack, and their zero-pitch combination."""
    h = 1e-3

    def twist(pair):
        (x1, r1, c1), (x2, r2, c2) = pair
        omega = Rotation.from_matrix(r2 @ r1.T).as_rotvec() / (2 * h)
        return omega, (c2 - c1) / (2 * h)

    poses = {key: independent_pose(rear, *key) for key in [(-h, 0), (h, 0), (0, -h), (0, h)]}
    w_s, v_s = twist((poses[(-h, 0)], poses[(h, 0)]))
    w_r, v_r = twist((poses[(0, -h)], poses[(0, h)]))
    a2, a1, a0 = w_s @ v_s, w_s @ v_r + w_r @ v_s, w_r @ v_r
    roots = np.roots([a2, a1, a0])
    alpha = roots[np.argmin(np.abs(roots))].real
    omega, v = alpha * w_s + w_r, alpha * v_s + v_r
    centre = rear.wheel_centre
    point = centre + np.cross(omega, v) / (omega @ omega)
    k = omega * np.sign(omega[2])
    a = analyze_points(rear, np.zeros(1), np.zeros(1))
    contact = np.array([a[f"contact_point_{c}"][0] for c in "xyz"])
    ground = point + k * (contact[2] - point[2]) / k[2]
    assert a["caster"][0] == pytest.approx(math.degrees(math.atan(k[1] / k[2])), abs=1e-5)
    assert a["kpi"][0] == pytest.approx(math.degrees(math.atan(-k[0] / k[2])), abs=1e-5)
    assert a["caster_trail"][0] == pytest.approx(contact[1] - ground[1], abs=1e-4)
    assert a["scrub_radius"][0] == pytest.approx(contact[0] - ground[0], abs=1e-4)


def test_five_link_monte_carlo_spread_is_the_linear_stack(rear):
    """The sampled five-links (Newton from the nominal states, per sample) spread as the exact
    sensitivities (implicit differentiation of the closures) say, at small tolerances."""
    from dwbopt.io.tolerance_file import read_tolerances
    from dwbopt.problem.grid import Grid
    from dwbopt.studies.tolerance import tolerance_study

    tol = read_tolerances(example("mori2014_tolerances.yaml"),
                          points=tuple(rear.hardpoints)).scaled(0.1)
    study = tolerance_study(rear, Grid([-40.0, 30.0], [0.0, 10.0]), tol, samples=3000,
                            compile=False, linearity=())
    assert not study.failed.any()
    assert np.allclose(study.std, study.rss, rtol=0.08)
    assert np.all(np.abs(study.mean - study.nominal) <= 0.1 * study.rss + 1e-12)


def test_coincident_five_link_with_parts_is_the_double_wishbone():
    """A pushrod on the upright with its rocker, the damper and the bar's drop link on the
    rocker: the parts ride on the five-link's upright as on the double wishbone's."""
    from dataclasses import replace

    dw = read_layout(example("fs_pushrod_corner.yaml"))
    dw = dw.replace(actuation=replace(dw.actuation, rod_on="upright"))
    strokes, racks = np.array([-25.0, 0.0, 25.0] * 2), np.repeat([0.0, 10.0], 3)
    a, b = analyze_points(dw, racks, strokes), analyze_points(coincident(dw), racks, strokes)
    assert not a.failures and not b.failures
    assert_same_values(a, b)
    assert {"motion_ratio", "arb_ratio", "rocker_angle", "wheel_rate"} <= set(b.values)


def test_what_a_five_link_has_not_is_refused_in_one_line(tmp_path):
    from tests.helpers import run_cli

    code, _, err = run_cli(["analyze", str(example("five_link_rear.yaml")), "--arm-angle", "0,5"])
    assert code == 2 and "has no lower-arm angle" in err and err.count("\n") == 1
    study = tmp_path / "s.yaml"
    study.write_text(f"name: s\nlayouts: {{rear: {example('five_link_rear.yaml')}}}\n"
                     "figures:\n  toe: {quantity: toe, lower_arm_angle: 0, rack: -10:10:5}\n",
                     encoding="utf-8")
    code, _, err = run_cli(["study", str(study), "--out", str(tmp_path / "out")])
    assert code == 2 and "'rear' is a five-link corner" in err, err
