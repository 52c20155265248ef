"""The MacPherson strut corner: open-kinematics' geometry and the invariants its tests assert,
an independent pose solve, and a design problem that solves and is re-verified."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from dwbopt.analysis.analyze import analyze_points
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout

FIXTURE = Path(__file__).parents[1] / "fixtures" / "open_kinematics" / "macpherson.yaml"


@pytest.fixture(scope="module")
def ok_strut():
    return read_layout(FIXTURE)


def point(a, name, i):
    return np.array([a[f"{name}_{c}"][i] for c in "xyz"])


def test_open_kinematics_sweep_keeps_its_invariants(ok_strut):
    """Their sweep: 41 steps, rack −40 → +40 mm and wheel centre −40 → +120 mm together."""
    racks, strokes = np.linspace(-40, 40, 41), np.linspace(-40, 120, 41)
    a = analyze_points(ok_strut, racks, strokes)
    design = analyze_points(ok_strut, np.zeros(1), np.zeros(1))
    assert not a.failures
    for closure in ("strut_line_u", "strut_line_v", "tie_rod"):
        assert np.abs(a[f"{closure}_closure"]).max() < 1e-9
    hp = ok_strut.hardpoints
    pairs = [("lower_front_pivot", "lower_ball_joint"), ("lower_rear_pivot", "lower_ball_joint"),
             ("tie_rod_inner", "tie_rod_outer"), ("lower_ball_joint", "wheel_centre"),
             ("strut_lower", "lower_ball_joint"), ("strut_lower", "wheel_centre"),
             ("tie_rod_outer", "strut_lower")]
    for i in range(41):
        moved = {n: point(a, n, i) for n in ("lower_ball_joint", "tie_rod_outer", "tie_rod_inner",
                                             "strut_lower", "wheel_centre")}
        for m, n in pairs:
            here = [moved.get(k, hp.get(k)) for k in (m, n)]
            there = [point(design, k, 0) if k in moved else hp[k] for k in (m, n)]
            assert np.linalg.norm(here[0] - here[1]) == pytest.approx(
                np.linalg.norm(there[0] - there[1]), abs=1e-9)
        # The top mount stays on the moving strut's axis.
        axis = moved["strut_lower"] - moved["lower_ball_joint"]
        off = hp["strut_top"] - moved["strut_lower"]
        # (their clamp is on the ball joint's line: the axis through B_L and S passes T)
        assert np.linalg.norm(np.cross(axis / np.linalg.norm(axis), off)) < 1e-6
    length0 = design["damper_length"][0]
    assert a["damper_length"][-1] < length0 - 50 and a["damper_length"][0] > length0 + 10
    assert abs(a["camber"][-1] - a["camber"][0]) > 0.5
    assert a["damper_length"][0] == pytest.approx(
        np.linalg.norm(hp["strut_top"] - point(a, "strut_lower", 0)), abs=1e-9)


def independent_pose(layout, stroke: float, rack: float):
    """B_L and the upright's rotation vector by a root solve of our own: the arm's two links,
    the strut's axis through the top mount where it crosses the mount's height, the tie rod
    and the wheel centre's height, in 10 mm steps from the design position."""
    hp = layout.hardpoints
    b0, w0, top = hp["lower_ball_joint"], layout.wheel_centre, hp["strut_top"]
    s0, axis0 = hp["strut_lower"], hp["strut_top"] - hp["strut_lower"]
    arms = [np.linalg.norm(b0 - hp[n]) for n in ("lower_front_pivot", "lower_rear_pivot")]
    tie = np.linalg.norm(hp["tie_rod_outer"] - hp["tie_rod_inner"])

    def carry(x, p):
        return x[:3] + Rotation.from_rotvec(x[3:]).as_matrix() @ (p - b0)

    def equations(x, stroke, rack):
        rot = Rotation.from_rotvec(x[3:]).as_matrix()
        s, d = carry(x, s0), rot @ axis0
        at_top = s + d * (top[2] - s[2]) / d[2]
        inner = hp["tie_rod_inner"] + rack * np.asarray(layout.rack_axis)
        return [np.linalg.norm(x[:3] - hp["lower_front_pivot"]) - arms[0],
                np.linalg.norm(x[:3] - hp["lower_rear_pivot"]) - arms[1],
                at_top[0] - top[0], at_top[1] - top[1],
                np.linalg.norm(carry(x, hp["tie_rod_outer"]) - inner) - tie,
                carry(x, w0)[2] - w0[2] - stroke]

    x = np.concatenate([b0, np.zeros(3)])
    for t in np.linspace(0, 1, int(max(abs(stroke), abs(rack)) // 10) + 2)[1:]:
        x = fsolve(equations, x, args=(t * stroke, t * rack), xtol=1e-13)
    assert np.abs(equations(x, stroke, rack)).max() < 1e-9
    return x, Rotation.from_rotvec(x[3:]).as_matrix(), carry


@pytest.mark.filterwarnings("ignore:The iteration is not making good progress")
def test_macpherson_matches_an_independent_pose_solve(ok_strut):
    strokes = np.array([-40.0, 0.0, 50.0, 100.0, -20.0, 60.0])
    racks = np.array([0.0, 25.0, 0.0, -30.0, 15.0, 30.0])
    a = analyze_points(ok_strut, racks, strokes)
    assert not a.failures
    hp = ok_strut.hardpoints
    s0 = (ok_strut.wheel_centre - hp["spindle_point"]) / ok_strut.spindle_length
    for i, (stroke, rack) in enumerate(zip(strokes, racks, strict=True)):
        x, rot, carry = independent_pose(ok_strut, stroke, rack)
        spindle = rot @ s0
        assert a["toe"][i] == pytest.approx(math.degrees(math.atan2(-spindle[1], spindle[0])), abs=1e-8)
        assert a["camber"][i] == pytest.approx(
            math.degrees(math.atan2(-spindle[2], math.hypot(spindle[0], spindle[1]))), abs=1e-8)
        kingpin = hp["strut_top"] - x[:3]
        assert a["kpi"][i] == pytest.approx(math.degrees(math.atan(-kingpin[0] / kingpin[2])), abs=1e-8)
        assert a["caster"][i] == pytest.approx(math.degrees(math.atan(kingpin[1] / kingpin[2])), abs=1e-8)
        strut = np.linalg.norm(hp["strut_top"] - carry(x, hp["strut_lower"]))
        assert a["damper_length"][i] == pytest.approx(strut, abs=1e-8)


def test_a_point_of_another_corner_type_is_named_as_such(tmp_path):
    from tests.helpers import run_cli

    text = example("mori2014_offset_redesign.yaml").read_text(encoding="utf-8")
    text = text.replace("tie_rod_inner.z:     [-50, 0]", "strut_top.z: [800, 900]")
    zero = example("mori2014_zero_offset.yaml")
    text = text.replace("start: mori2014_zero_offset.yaml", f"start: {zero}")
    text = text.replace("{layout: mori2014_zero_offset.yaml}", f"{{layout: {zero}}}")
    problem = tmp_path / "p.yaml"
    problem.write_text(text, encoding="utf-8")
    code, _, err = run_cli(["solve", str(problem), "--out", str(tmp_path / "out")])
    assert code == 2 and "a double-wishbone corner has no such point" in err, err


def on_two_links(layout, front_offset=(0.0, 0.0, 0.0), rear_offset=(0.0, 0.0, 0.0)):
    """The MacPherson on two lower links whose outer joints are at (or off) its ball joint."""
    hp = {k: v for k, v in layout.hardpoints.items() if k != "lower_ball_joint"}
    joint = layout.hardpoints["lower_ball_joint"]
    hp["lower_front_outer"] = joint + np.asarray(front_offset)
    hp["lower_rear_outer"] = joint + np.asarray(rear_offset)
    return layout.replace(hardpoints=hp)


@pytest.mark.parametrize("name", ["macpherson_front.yaml", "open_kinematics"])
def test_two_lower_links_meeting_at_the_ball_joint_are_the_a_arm(name, ok_strut):
    """Every characteristic, the steering axis (a zero-pitch screw on links) included, to 1e-9."""
    arm = ok_strut if name == "open_kinematics" else read_layout(example(name))
    strokes = np.array([-60.0, -20.0, 0.0, 30.0, 70.0] * 2)
    racks = np.repeat([0.0, 20.0], 5)
    a, b = analyze_points(arm, racks, strokes), analyze_points(on_two_links(arm), racks, strokes)
    assert not a.failures and not b.failures
    common = [k for k in a.values if k in b.values and k not in ("dstroke_dtheta",)]
    assert len(common) > 60
    for k in common:
        scale = max(1.0, float(np.nanmax(np.abs(a.values[k]))))
        assert np.allclose(a.values[k], b.values[k], rtol=0, atol=1e-9 * scale, equal_nan=True), k


def independent_link_pose(layout, stroke: float, rack: float):
    """The two-link MacPherson's upright by a root solve of our own: a rotation vector about the
    wheel centre and its displacement, from the two links' lengths, the strut's axis through the
    top mount, the tie rod and the wheel centre's height, in 10 mm steps."""
    hp, w0 = layout.hardpoints, layout.wheel_centre
    top, s0, axis0 = hp["strut_top"], hp["strut_lower"], hp["strut_top"] - hp["strut_lower"]
    links = [("lower_front_pivot", "lower_front_outer"), ("lower_rear_pivot", "lower_rear_outer"),
             ("tie_rod_inner", "tie_rod_outer")]
    lengths = [np.linalg.norm(hp[o] - hp[i]) for i, o in links]

    def carry(x, p):
        return w0 + x[3:] + Rotation.from_rotvec(x[:3]).as_matrix() @ (p - w0)

    def equations(x, stroke, rack):
        rot = Rotation.from_rotvec(x[:3]).as_matrix()
        s, d = carry(x, s0), rot @ axis0
        at_top = s + d * (top[2] - s[2]) / d[2]
        out = []
        for (inner, outer), length in zip(links, lengths, strict=True):
            fixed = hp[inner] + (rack * np.asarray(layout.rack_axis) if inner == "tie_rod_inner" else 0)
            out.append(np.linalg.norm(carry(x, hp[outer]) - fixed) - length)
        return out + [at_top[0] - top[0], at_top[1] - top[1], x[5] - stroke]

    x = np.zeros(6)
    for t in np.linspace(0, 1, int(max(abs(stroke), abs(rack)) // 10) + 2)[1:]:
        x = fsolve(equations, x, args=(t * stroke, t * rack), xtol=1e-13)
    assert np.abs(equations(x, stroke, rack)).max() < 1e-9
    return x, Rotation.from_rotvec(x[:3]).as_matrix(), carry


@pytest.mark.filterwarnings("ignore:The iteration is not making good progress")
def test_two_lower_links_match_an_independent_pose_solve_and_screw():
    layout = on_two_links(read_layout(example("macpherson_front.yaml")), (5, -25, -2), (-20, 30, 5))
    strokes, racks = np.array([-50.0, 0.0, 40.0, 80.0, 20.0]), np.array([0.0, 20.0, 0.0, -25.0, 15.0])
    a = analyze_points(layout, racks, strokes)
    assert not a.failures
    hp = layout.hardpoints
    s0 = (layout.wheel_centre - hp["spindle_point"]) / layout.spindle_length
    for i, (stroke, rack) in enumerate(zip(strokes, racks, strict=True)):
        x, rot, carry = independent_link_pose(layout, stroke, rack)
        spindle = rot @ s0
        assert a["toe"][i] == pytest.approx(math.degrees(math.atan2(-spindle[1], spindle[0])), abs=1e-8)
        assert a["camber"][i] == pytest.approx(
            math.degrees(math.atan2(-spindle[2], math.hypot(spindle[0], spindle[1]))), abs=1e-8)
        strut = np.linalg.norm(hp["strut_top"] - carry(x, hp["strut_lower"]))
        assert a["damper_length"][i] == pytest.approx(strut, abs=1e-8)
    # The virtual kingpin: the zero-pitch screw of finite differences of independent poses.
    h = 1e-3
    poses = {key: independent_link_pose(layout, *key) for key in [(-h, 0), (h, 0), (0, -h), (0, h)]}

    def twist(one, two):
        omega = Rotation.from_matrix(two[1] @ one[1].T).as_rotvec() / (2 * h)
        return omega, (two[0][3:] - one[0][3:]) / (2 * h)

    w_s, v_s = twist(poses[(-h, 0)], poses[(h, 0)])
    w_r, v_r = twist(poses[(0, -h)], poses[(0, h)])
    roots = np.roots([w_s @ v_s, w_s @ v_r + w_r @ v_s, w_r @ v_r])
    alpha = roots[np.argmin(np.abs(roots))].real
    omega = alpha * w_s + w_r
    k = omega * np.sign(omega[2])
    d = analyze_points(layout, np.zeros(1), np.zeros(1))
    assert d["caster"][0] == pytest.approx(math.degrees(math.atan(k[1] / k[2])), abs=1e-5)
    assert d["kpi"][0] == pytest.approx(math.degrees(math.atan(-k[0] / k[2])), abs=1e-5)
