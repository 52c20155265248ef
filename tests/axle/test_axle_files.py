"""Axle files: two explicit corners, the vehicle block, conventions, and the analyze outputs."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from dwbopt.analysis.axle import roll_axle, steer_axle
from dwbopt.io.examples import example
from dwbopt.io.layout_file import layout_dict, layout_yaml, read_layout
from dwbopt.io.tables import read_csv
from dwbopt.model.axle import axle_of
from tests.helpers import run_cli, write_file


def _corners(layout) -> dict:
    data = layout_dict(layout)
    left = data.pop("corner")
    right = yaml.safe_load(yaml.safe_dump(left))
    for point in right["hardpoints"].values():
        point[0] = -point[0]
    if "wheel_centre" in right:
        right["wheel_centre"][0] = -right["wheel_centre"][0]
    data["corners"] = {"left": left, "right": right}
    return data


def test_two_explicit_mirror_corners_are_the_default_axle(tmp_path):
    fs = read_layout(example("fs_front_axle.yaml"))
    explicit = read_layout(write_file(tmp_path, yaml.safe_dump(_corners(fs))))
    assert explicit.other is not None and explicit.other.side == "right"
    assert explicit.vehicle == fs.vehicle and axle_of(explicit).symmetric
    racks = np.array([-25.0, -5.0, 10.0, 30.0])
    a, b = steer_axle(axle_of(fs), racks), steer_axle(axle_of(explicit), racks)
    for name in a.values:
        np.testing.assert_allclose(b.values[name], a.values[name], atol=1e-9, err_msg=name)
    again = read_layout(write_file(tmp_path, layout_yaml(explicit), "again.yaml"))
    assert again.other is not None
    np.testing.assert_allclose(again.other.params(), explicit.other.params(), atol=1e-8)


def test_an_asymmetric_axle_steers_each_corner_as_given(tmp_path):
    fs = read_layout(example("fs_front_axle.yaml"))
    data = _corners(fs)
    data["corners"]["right"]["hardpoints"]["tie_rod_outer"][1] += 8      # a longer right arm
    axle = axle_of(read_layout(write_file(tmp_path, yaml.safe_dump(data))))
    assert not axle.symmetric
    steer = steer_axle(axle, np.array([-20.0, 20.0])).values
    # No longer the mirror image: the two turns differ.
    assert abs(steer["steer_angle_left"][0] + steer["steer_angle_right"][1]) > 0.05
    data["corners"]["right"]["wheel_centre"][2] += 5                     # a higher right wheel
    uneven = axle_of(read_layout(write_file(tmp_path, yaml.safe_dump(data), "uneven.yaml")))
    assert "different heights" in roll_axle(uneven, np.array([1.0])).failures[0]


@pytest.mark.parametrize("change, fragment", [
    ({"vehicle": {"wheelbase": -1}}, "vehicle.wheelbase"),
    ({"vehicle": {"front_brake_fraction": 1.2}}, "within [0, 1]"),
    ({"vehicle": {"brakes": "drum"}}, "outboard, inboard"),
    ({"vehicle": {"wheel_base": 1500}}, "did you mean 'wheelbase'"),
    ({"conventions": {"camber": "lotus"}}, "wheel_plane, front_view"),
])
def test_bad_vehicle_and_convention_keys_exit_2_naming_the_key(tmp_path, change, fragment):
    data = yaml.safe_load(example("fs_front_axle.yaml").read_text())
    for key, block in change.items():
        data.setdefault(key, {}).update(block)
    path = write_file(tmp_path, yaml.safe_dump(data))
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err


def test_analyze_writes_the_axle_and_the_roll(tmp_path):
    out = tmp_path / "o"
    code, _, err = run_cli(["analyze", str(example("fs_front_axle.yaml")), "--stroke", "-20:20:10",
                            "--roll=-2:2:1", "--no-plots", "--out", str(out)])
    assert code == 0, err
    axle = read_csv(out / "axle.csv")
    straight = axle["rack_stroke_mm"] == 0
    assert np.isnan(axle["ackermann_pct"][straight]).all()          # undefined: empty cells
    assert np.isfinite(axle["ackermann_pct"][np.abs(axle["rack_stroke_mm"]) > 10]).all()
    roll = read_csv(out / "roll.csv")
    np.testing.assert_array_equal(roll["roll_deg"], [-2, -1, 0, 1, 2])
    np.testing.assert_allclose(roll["stroke_left_mm"], roll["stroke_right_mm"][::-1], atol=1e-8)
    summary = (out / "summary.md").read_text()
    assert "The axle in steering" in summary and "The axle in body roll" in summary
    # Without a vehicle block no axle table; a roll too far is a failure, exit 1.
    code, _, err = run_cli(["analyze", str(example("mori2014_offset.yaml")), "--roll=25",
                            "--no-plots", "--out", str(tmp_path / "p")])
    assert not (tmp_path / "p" / "axle.csv").exists()
    assert code == 1 and "roll 25 deg" in err
