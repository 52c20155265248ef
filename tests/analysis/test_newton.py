"""Analysis without a closed form: Newton on the named closures, along the stroke, against the
double wishbone's closed form (a separate solution of the same loops) on the paper's corner
and a pushrod corner whose rocker angle is a state closed by the rod's loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze_points
from dwbopt.analysis.newton import solve_states
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.model.layout import Layout
from dwbopt.model.mechanisms.double_wishbone import DoubleWishbone


@dataclass(frozen=True)
class WithoutClosedForm(DoubleWishbone):
    """The double wishbone as a mechanism with no closed form: analysed by Newton alone."""

    @property
    def has_closed_form(self) -> bool:
        return False


STROKES = np.array([-40.0, -10.0, 0.0, 15.0, 35.0, 0.0, 20.0])
RACKS = np.array([0.0, 12.0, -20.0, 5.0, 0.0, 30.0, -25.0])


@pytest.mark.parametrize("name, rocker", [("mori2014_offset.yaml", False),
                                          ("fs_pushrod_corner.yaml", True)])
def test_newton_on_the_named_closures_gives_the_closed_form_analysis(name, rocker, monkeypatch):
    layout = read_layout(example(name))
    closed = analyze_points(layout, RACKS, strokes=STROKES)
    assert not closed.failures
    monkeypatch.setattr(Layout, "mechanism", property(lambda self: WithoutClosedForm(rocker)))
    newton = analyze_points(layout, RACKS, strokes=STROKES)
    assert not newton.failures and newton.q.shape[0] == (4 if rocker else 3)
    np.testing.assert_allclose(newton.q[:3], closed.q, atol=1e-10)
    for quantity in closed.quantities:
        np.testing.assert_allclose(newton[quantity], closed[quantity], rtol=1e-8, atol=1e-8,
                                   err_msg=quantity)


def test_newton_by_the_driving_coordinate_and_its_failures(monkeypatch):
    layout = read_layout(example("mori2014_offset.yaml"))
    angles = np.array([-8.0, 0.0, 6.0])
    closed = analyze_points(layout, np.zeros(3), arm_angles_deg=angles)
    monkeypatch.setattr(Layout, "mechanism", property(lambda self: WithoutClosedForm()))
    newton = analyze_points(layout, np.zeros(3), arm_angles_deg=angles)
    np.testing.assert_allclose(newton.q, closed.q, atol=1e-10)
    np.testing.assert_allclose(newton["toe"], closed["toe"], atol=1e-9)
    # Beyond the travel, or a rack the tie rod cannot follow: named like the closed form's.
    far = analyze_points(layout, np.array([0.0, 0.0, 400.0]), strokes=np.array([0.0, 500.0, 0.0]))
    assert far.assembled.tolist() == [True, False, False]
    reasons = [f.reason for f in far.failures]
    assert "cannot reach this stroke" in reasons[0]
    assert "tie rod cannot reach the rack end" in reasons[1]


def test_the_continuation_stays_on_the_design_branch():
    """From the design position every state is the closed form's branch, even where a cold
    Newton from q = 0 would jump: a large steer at full bump."""
    layout = read_layout(example("mori2014_offset.yaml"))
    strokes, racks = np.array([60.0, -60.0]), np.array([45.0, -45.0])
    closed = analyze_points(layout, racks, strokes=strokes)
    roots = solve_states(WithoutClosedForm(), layout.params(), strokes, racks)
    assert roots.converged.all()
    np.testing.assert_allclose(roots.q, closed.q, atol=1e-10)


@pytest.mark.parametrize("name", ["five_link_rear.yaml", "macpherson_front.yaml",
                                  "mori2014_offset.yaml"])
def test_a_sweep_from_neighbour_to_neighbour_finds_the_continuations_roots(name):
    """The compiled sweep (predictor and two Newton steps per state) against the continuation
    from the design position at every state, on the stroke's and the rack's grid; the
    double wishbone as a mechanism without its closed form."""
    from dwbopt.analysis.newton import sweep_states

    layout = read_layout(example(name))
    mech = layout.mechanism if name != "mori2014_offset.yaml" else WithoutClosedForm(False)
    strokes = np.tile(np.arange(-70.0, 71.0, 7.0), 3)
    racks = np.repeat([-15.0, 0.0, 25.0], len(strokes) // 3)
    a = solve_states(mech, layout.params(), strokes, racks)
    b = sweep_states(mech, layout.params(), strokes, racks, compile=False)
    assert a.converged.all() and b.converged.all()
    assert np.abs(a.q - b.q).max() < 1e-10


def test_a_sweep_past_the_linkages_travel_fails_as_the_continuation_does():
    from dwbopt.analysis.newton import failure, sweep_states

    layout = read_layout(example("macpherson_front.yaml"))
    mech = layout.mechanism
    strokes, racks = np.array([0.0, 40.0, 2000.0]), np.zeros(3)
    b = sweep_states(mech, layout.params(), strokes, racks, compile=False)
    assert b.converged.tolist() == [True, True, False]
    a = solve_states(mech, layout.params(), strokes[2:], racks[2:])
    assert failure(mech, b.worst[2]) == failure(mech, a.worst[0])
