"""``dwbopt view``: the linkage's pictures at a state, and the animation."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.report.views import ISO, RIM, TYRE_WIDTH, pose
from tests.helpers import run_cli


def test_a_pose_is_the_analysis_state(offset):
    p = pose(offset, stroke=30.0, rack=10.0)
    # The wheel: two sidewalls, circles of the tyre radius about the spindle axis half the
    # section width either side of the wheel centre, and the rim's two flanges; the kingpin
    # line reaches the ground under the contact point.
    spindle = p.points["wheel_centre"] - p.points["spindle_point"]
    spindle /= np.linalg.norm(spindle)
    offset_from_centre = p.wheel - p.points["wheel_centre"][:, None]
    axial = spindle @ offset_from_centre
    radial = np.linalg.norm(offset_from_centre - np.outer(spindle, axial), axis=0)
    diameter = offset.tire_diameter or 2 * offset.tire_radius
    half = 0.5 * TYRE_WIDTH * diameter
    for k, (radius, along) in enumerate([(offset.tire_radius, half), (offset.tire_radius, -half),
                                         (0.5 * RIM * diameter, 0.8 * half),
                                         (0.5 * RIM * diameter, -0.8 * half)]):
        ring = slice(73 * k, 73 * (k + 1))
        np.testing.assert_allclose(radial[ring], radius, rtol=1e-12)
        np.testing.assert_allclose(axial[ring], along, atol=1e-9)
    assert p.kingpin[2, 1] == p.ground_z == p.points["contact_point"][2]
    assert abs(p.points["wheel_centre"][2] - offset.wheel_centre[2] - 30.0) < 1e-8
    np.testing.assert_allclose(ISO @ ISO.T, [[1, 0], [0, 1]], atol=1e-12)   # a true projection


@pytest.mark.slow
def test_view_writes_four_pictures_and_an_animation(tmp_path):
    code, out, err = run_cli(["view", str(example("fs_front_axle.yaml")), "--stroke", "20",
                              "--animate", "--out", str(tmp_path / "v")])
    assert code == 0, err
    for view in ("front", "side", "top", "iso"):
        with Image.open(tmp_path / "v" / f"view_{view}.png") as im:
            assert im.size[0] > 300
    with Image.open(tmp_path / "v" / "animation.gif") as gif:
        assert gif.n_frames == 26
    code, _, err = run_cli(["view", str(example("fs_front_axle.yaml")), "--stroke", "0,20",
                            "--out", str(tmp_path / "w")])
    assert code == 2 and "one state" in err


def test_a_right_corner_is_drawn_at_its_own_side(tmp_path):
    layout = read_layout(example("mori2014_offset.yaml")).mirrored()
    p = pose(layout)
    assert p.points["wheel_centre"][0] < 0 and np.all(p.wheel[0] < 0)
