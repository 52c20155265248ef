"""Both sides, the wheel-centre form, the rack axis and optional dampers."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from dwbopt.analysis.analyze import analyze
from dwbopt.io.layout_file import layout_dict, layout_yaml, read_layout
from dwbopt.problem.grid import Grid
from tests.helpers import run_cli, write_file

#: Body-frame X positions: a mirror image negates them.
X_POSITIONS = ("contact_point_x", "front_view_ic_x")
GRID = Grid(np.arange(-60.0, 61.0, 15.0), [-30.0, 0.0, 25.0])


def _right_file(tmp_path, layout) -> str:
    data = layout_dict(layout)
    corner = data["corner"]
    corner["side"] = "right"
    for point in corner["hardpoints"].values():
        point[0] = -point[0]
    return write_file(tmp_path, yaml.safe_dump(data), "right.yaml")


def _compare(left, right, mirrored_rack: bool = True) -> None:
    a = analyze(left, GRID)
    # The rack is one body moving to +X: the right corner at rack −x is the mirror image of the
    # left corner at rack x (for a rack parallel to X).
    b = analyze(right, Grid(GRID.strokes, -GRID.racks if mirrored_rack else GRID.racks))
    assert not a.failures and not b.failures
    assert a.quantities == b.quantities
    for name in a.quantities:
        want = a[name]
        if name in X_POSITIONS:
            want = -want
        if name == "heading_angle":            # a mirror image steers the other way
            want = -want
        # 1e-9 of the column's magnitude: derivative quantities such as the roll centre are
        # small differences of large terms, so rounding alone moves them by a few 1e-9 mm.
        scale = max(1.0, float(np.max(np.abs(want[np.isfinite(want)]), initial=1.0)))
        np.testing.assert_allclose(b[name], want, atol=1e-9 * scale, rtol=1e-9, err_msg=name)


def test_a_right_corner_is_the_mirror_image_of_the_left(tmp_path, offset, random_layouts):
    for layout in [offset, *random_layouts[:2]]:
        right = read_layout(_right_file(tmp_path, layout))
        assert right.side == "right" and right.hardpoints["lower_ball_joint"][0] < 0
        _compare(layout, right)
        _compare(layout, layout.mirrored())


def test_every_sign_convention_holds_on_the_right(tmp_path, offset):
    d = analyze(read_layout(_right_file(tmp_path, offset)), Grid([0.0], [0.0]))
    assert d["track"][0] > 0 and d["kpi"][0] > 0 and d["scrub_radius"][0] > 0
    assert d["camber"][0] == pytest.approx(offset.static_camber)
    assert d["camber_gain"][0] < 0                  # negative camber in bump, as on the left


def test_a_right_corner_without_side_is_refused(tmp_path, offset):
    path = _right_file(tmp_path, offset)
    text = path.read_text().replace("  side: right\n", "")
    path.write_text(text)
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2
    assert "is this a right corner? set side: right" in err and len(err.strip().splitlines()) == 1
    # A left corner declared right: named as well.
    left = write_file(tmp_path, layout_yaml(offset).replace("corner:\n", "corner:\n  side: right\n"))
    code, _, err = run_cli(["analyze", str(left), "--out", str(tmp_path / "o")])
    assert code == 2 and "is this a left corner?" in err


def test_a_wheel_centre_inboard_of_the_ball_joint_is_refused(tmp_path, offset):
    data = layout_dict(offset)
    data["corner"]["spindle_length"] = 1
    data["corner"]["hardpoints"]["spindle_point"][0] = 600      # W at X 601 < B_L 700
    code, _, err = run_cli(["analyze", str(write_file(tmp_path, yaml.safe_dump(data))),
                            "--out", str(tmp_path / "o")])
    assert code == 2 and "inboard of the lower ball joint" in err


def test_the_wheel_centre_form_gives_the_same_table(tmp_path, offset, random_layouts):
    for layout in [offset, *random_layouts[:2]]:
        data = layout_dict(layout)
        corner = data["corner"]
        del corner["hardpoints"]["spindle_point"], corner["spindle_length"]
        corner["wheel_centre"] = [float(v) for v in layout.wheel_centre]
        by_centre = read_layout(write_file(tmp_path, yaml.safe_dump(data)))
        assert by_centre.wheel_centre_given
        np.testing.assert_allclose(by_centre.wheel_centre, layout.wheel_centre, atol=1e-9)
        a, b = analyze(layout, GRID), analyze(by_centre, GRID)
        assert a.quantities == b.quantities
        for name in a.quantities:
            scale = max(1.0, float(np.max(np.abs(a[name][np.isfinite(a[name])]), initial=1.0)))
            np.testing.assert_allclose(b[name], a[name], atol=1e-9 * scale, rtol=1e-9, err_msg=name)
        # Written back in the form it was given, and read back as the same corner.
        again = read_layout(write_file(tmp_path, layout_yaml(by_centre), "again.yaml"))
        assert "wheel_centre" in layout_yaml(by_centre) and again.wheel_centre_given
        np.testing.assert_allclose(again.params(), by_centre.params(), atol=1e-8)


def test_static_camber_turns_the_wheel_about_its_centre_in_the_wheel_centre_form(tmp_path, offset):
    data = layout_dict(offset)
    corner = data["corner"]
    del corner["hardpoints"]["spindle_point"], corner["spindle_length"]
    corner["wheel_centre"] = [float(v) for v in offset.wheel_centre]
    track = {}
    for camber in (-1.0, -3.0):
        corner["static_camber"] = camber
        layout = read_layout(write_file(tmp_path, yaml.safe_dump(data)))
        np.testing.assert_allclose(layout.wheel_centre, offset.wheel_centre, atol=1e-9)
        track[camber] = analyze(layout, Grid([0.0], [0.0]))["track"][0]
    # Only the tyre's lean moves the contact point: R_T·(sin 3° − sin 1°) per side.
    lean = 2 * offset.tire_radius * (np.sin(np.radians(3)) - np.sin(np.radians(1)))
    assert track[-3.0] - track[-1.0] == pytest.approx(lean, rel=1e-3)


def test_a_tilted_rack_moves_the_inner_joint_along_its_axis(tmp_path, offset):
    axis = np.array([1.0, 0.2, -0.1])
    tilted = offset.replace(rack_axis=tuple(axis))
    a = analyze(tilted, Grid([0.0], [10.0]))
    moved = np.array([a[f"tie_rod_inner_{c}"][0] for c in "xyz"])
    np.testing.assert_allclose(moved - offset.hardpoints["tie_rod_inner"],
                               10 * axis / np.linalg.norm(axis), atol=1e-12)
    # The default axis is X: the paper's numbers do not move.
    straight = analyze(offset.replace(rack_axis=(2.0, 0.0, 0.0)), Grid([0.0], [10.0]))
    np.testing.assert_allclose(straight["toe"], analyze(offset, Grid([0.0], [10.0]))["toe"], atol=1e-12)
    data = layout_dict(tilted)
    assert read_layout(write_file(tmp_path, layout_yaml(tilted))).rack_axis == pytest.approx(
        tuple(axis / np.linalg.norm(axis))) and "rack_axis" in data["corner"]


def test_a_corner_without_a_damper_has_no_spring_quantities(tmp_path, offset):
    data = layout_dict(offset)
    del data["corner"]["hardpoints"]["damper_body"], data["corner"]["hardpoints"]["damper_arm"]
    path = write_file(tmp_path, yaml.safe_dump(data))
    layout = read_layout(path)
    assert not layout.has_damper
    a = analyze(layout, Grid([0.0, 10.0], [0.0]))
    assert "lever_ratio" not in a.quantities and "spring_length" not in a.quantities
    np.testing.assert_allclose(a["camber"], analyze(offset, Grid([0.0, 10.0], [0.0]))["camber"])
    code, _, _ = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 0
    header = (tmp_path / "o" / "characteristics.csv").read_text().splitlines()[0]
    assert "lever_ratio" not in header and "camber_deg" in header
    # Only one of the two damper points: named.
    data["corner"]["hardpoints"]["damper_arm"] = [650, -10, -75]
    code, _, err = run_cli(["analyze", str(write_file(tmp_path, yaml.safe_dump(data))),
                            "--out", str(tmp_path / "p")])
    assert code == 2 and "damper_body" in err
