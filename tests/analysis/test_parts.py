"""A part that cannot assemble (a rocker past dead centre) blanks its own columns only, and a
part near a singular position is a warning at design."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze, design_values, design_warnings
from dwbopt.analysis.functions import part_outputs
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.problem.grid import Grid


@pytest.fixture(scope="module")
def corner():
    return read_layout(example("fs_pushrod_corner.yaml"))


def dead_centre(layout, arm_mm: float):
    """The rod's inboard end ``arm_mm`` from the rocker's axis, in the plane normal to it."""
    hp = dict(layout.hardpoints)
    a, b = hp["rocker_axis_a"], hp["rocker_axis_b"]
    axis = (b - a) / np.linalg.norm(b - a)
    radial = np.cross(axis, [0.0, 0.0, 1.0])
    radial /= np.linalg.norm(radial)
    hp["rod_inboard"] = a + 0.5 * (b - a) + arm_mm * np.cross(radial, axis)
    return layout.replace(hardpoints=hp, name="dead-centre")


def test_a_failing_rocker_blanks_only_its_own_columns(corner):
    broken = dead_centre(corner, 1.1)
    grid = Grid(np.arange(-30.0, 31.0, 10.0), [0.0])
    a, reference = analyze(broken, grid), analyze(corner, grid)
    assert not a.failures and a.n == grid.size            # every state kept
    failed = {f.wheel_stroke for f in a.part_failures}
    assert failed and 0.0 not in failed and all(f.part == "rocker" for f in a.part_failures)
    at = np.isin(a["wheel_stroke"], sorted(failed))
    own = set(part_outputs(corner.mechanism, None, "rocker"))
    assert {"rocker_angle", "motion_ratio", "damper_length"} <= own
    assert not own & {"toe", "camber", "caster_trail", "roll_centre_height"}
    for name in ("toe", "camber", "caster_trail", "roll_centre_height", "track"):
        # The rocker takes no part in the wheel's motion: the intact corner's values, everywhere.
        np.testing.assert_allclose(a[name], reference[name], atol=1e-9, err_msg=name)
    for name in own & set(a.values):
        assert np.all(np.isnan(a[name][at])), name
        assert np.all(np.isfinite(a[name][~at])) or name.endswith("_reach"), name


def test_a_part_near_a_singular_position_is_a_warning_at_design(corner):
    assert design_warnings(corner, design_values(corner)) == []
    near = dead_centre(corner, 1.1)
    warned = design_warnings(near, design_values(near))
    assert any("rod_inboard is 1.1 mm from the axis of the rocker" in w for w in warned), warned
    assert any(w.startswith("motion_ratio is") for w in warned), warned
