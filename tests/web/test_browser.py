"""The page end to end in a real headless Chromium (Debian's, driven by Playwright): open a
shipped layout, edit a hardpoint, see the curve change, solve a problem, see what binds,
download the hardpoint table."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.io.hardpoint_table import read_table
from dwbopt.web.browser import Session, chromium, served

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(chromium() is None, reason="no chromium and playwright")]


def test_edit_see_the_curve_move_solve_and_download(folder, tmp_path):
    with served(folder) as url, Session(url) as s:
        s.open("fs_pushrod_corner.yaml")
        assert s.page.locator("#view canvas").count() == 1
        before = s.curve("toe_change")
        assert len(before) == 61 and all(v is not None for v in before)
        z = float(s.js("window.dwbopt.state.file.hardpoints['tie_rod_inner'][2]"))
        s.edit("tie_rod_inner", "z", z + 8.0)
        after = s.curve("toe_change")
        # Raising the inner tie-rod joint changes the bump steer: the curve tilts.
        assert abs((after[-1] - after[0]) - (before[-1] - before[0])) > 0.05
        assert "moved" in s.page.locator('#points tr[data-point="tie_rod_inner"]').get_attribute("class")
        s.click_and_wait("#undo")
        np.testing.assert_allclose(s.curve("toe_change"), before, atol=1e-9)
        s.click_and_wait("#redo")
        table = read_table(s.download("csv", tmp_path))
        assert table.hardpoints["tie_rod_inner"][2] == pytest.approx(z + 8.0, abs=1e-9)
        # Another layout compared: its curves join each chart (3 racks: 1 + 3 × 3 series).
        assert s.js("window.dwbopt.charts.camber.series.length") == 7
        before = s.updates()
        s.page.select_option("#compare", "fs_front_axle.yaml")
        s.page.wait_for_function(f"window.dwbopt.updates > {before} && !window.dwbopt.busy")
        assert s.js("window.dwbopt.charts.camber.series.length") == 10
        # … and its linkage, faint, in the 3-D view at the same state.
        assert s.js("window.dwbopt.state.compareScene.corners.length") == 2
        s.page.check("#side-ic")

        s.open("fs_pushrod_design.yaml")
        assert "fs-pushrod-design" in s.page.input_value("#problem-text")
        # The form: a box narrowed, applied to the YAML the solve then reads.
        s.page.click("#form-box summary")
        s.page.locator('#form-design tr[data-name="rod_inboard.x"] input').nth(1).fill("300")
        s.page.click("#apply-form")
        s.page.wait_for_function(
            "document.getElementById('problem-text').value.includes('rod_inboard.x: [245, 300]')")
        headline = s.solve()
        assert headline.startswith("solved and verified"), headline
        binding = s.binding()
        assert binding and any("price" in b for b in binding), binding
        assert "iteration" in s.page.inner_text("#progress")
        assert s.page.locator("#result-charts > div").count() >= 3
        assert not s.errors, s.errors
