"""``dwbopt pareto``: the ε-constraint front between two target groups."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.studies.pareto import epsilon_values, goal, trace
from tests.helpers import run_cli, write_file


@pytest.fixture(scope="module")
def front():
    # The shipped trade-off on a coarser grid and fewer points, so that it runs quickly.
    problem = read_problem(example("mori2014_pareto.yaml")).regrid(strokes=[-60, -30, 0, 30, 60])
    return trace(problem, points=5, workers=2, progress=False)


def test_every_point_is_verified_non_dominated_and_meets_its_epsilon(front):
    assert len(front.points) == 5 and len(front.kept) == 5
    a, b = [p.goal_a for p in front.kept], [p.goal_b for p in front.kept]
    # Sorted by the camber goal, the bump-steer goal falls: nobody beats anybody.
    assert np.all(np.diff(b) > 0) and np.all(np.diff(a) < 0)
    for p in front.points:
        assert p.verified and p.goal_b <= p.epsilon + 1e-7   # IPOPT's constraint tolerance
    # The ends: the first point is the camber goal's own minimum, the last the bump steer's.
    assert front.points[0].epsilon == pytest.approx(min(b), abs=1e-7)


def test_a_small_front_in_one_process_is_the_clusters_front(front):
    """Without workers asked for, a front of few points runs its chains in this process: the
    same chains, so the same points as on the 2-worker cluster."""
    here = trace(front.problem, points=5, progress=False)
    assert here.workers.startswith("one process")
    for p, q in zip(here.points, front.points, strict=True):
        assert (p.index, p.verified) == (q.index, q.verified)
        np.testing.assert_allclose(p.free, q.free, rtol=0, atol=1e-9)
        assert p.goal_a == pytest.approx(q.goal_a, rel=1e-9)


def test_the_goals_are_the_objective_split_by_group(front):
    problem = front.problem
    from dwbopt.nlp.solution import solve
    plain = problem.replace(pareto=None)
    result = solve(plain)
    tv = result.transcription.target_values
    total = sum(goal(problem, result.values, tv, g) for g in front.between)
    assert total == pytest.approx(result.objective, rel=1e-9)


def test_the_papers_hand_layout_is_on_the_dominated_side(front):
    marks = {m.label: m for m in front.marks}
    paper = marks["paper's hand layout"]
    assert paper.dominated_by is not None
    best = front.points[paper.dominated_by]
    assert best.goal_a < paper.goal_a and best.goal_b < paper.goal_b
    assert "dwbopt flagship" in marks and "start" in marks


def test_epsilon_spacing():
    np.testing.assert_allclose(epsilon_values(1.0, 5.0, 5), [1, 2, 3, 4, 5])
    geo = epsilon_values(1e-4, 1.0, 5)
    np.testing.assert_allclose(geo, [1e-4, 1e-3, 1e-2, 1e-1, 1.0])


@pytest.mark.parametrize("block, fragment", [
    ("{between: [bump_steer, bump_steer]}", "two different target groups"),
    ("{between: [bump_steer, camber_curve]}", "no target is in group 'camber_curve'"),
    ("{between: [bump_steer, camber], points: 1}", "between 2 and 200 points"),
])
def test_a_bad_pareto_block_is_refused_naming_the_field(tmp_path, block, fragment):
    text = example("mori2014_pareto.yaml").read_text()
    head = text[:text.index("pareto:\n")]
    path = write_file(tmp_path, head.replace("start: mori2014_zero_offset.yaml",
                                             f"start: {example('mori2014_zero_offset.yaml')}")
                      .replace("{layout: mori2014_zero_offset.yaml}",
                               f"{{layout: {example('mori2014_zero_offset.yaml')}}}")
                      + f"pareto: {block}\n")
    with pytest.raises(InputError) as err:
        read_problem(path)
    assert fragment in str(err.value) and "pareto" in str(err.value)


@pytest.mark.slow
def test_pareto_command_writes_the_front(tmp_path):
    code, out, err = run_cli(["pareto", str(example("mori2014_pareto.yaml")), "--points", "3",
                              "--workers", "1", "--no-plots", "--out", str(tmp_path / "f")])
    assert code == 0, err
    rows = (tmp_path / "f" / "front.csv").read_text().splitlines()
    assert len(rows) == 4 and rows[0].startswith("point,epsilon,bump_steer,camber")
    assert (tmp_path / "f" / "point-1" / "solution.yaml").exists()
    code, _, err = run_cli(["pareto", str(example("mori2014_offset_redesign.yaml")),
                            "--out", str(tmp_path / "g")])
    assert code == 2 and "no 'pareto:' block" in err


def test_each_goal_is_drawn_as_its_targets_rms_deviation_in_their_unit(front, tmp_path):
    """A single-unit goal as an engineer reads it: the RMS deviation (deg here) of its targets
    over their points, from an analysis of the point's own layout; so the figure's axes."""
    from dwbopt.analysis.analyze import analyze
    from dwbopt.report.plots import front_figure

    problem = front.problem
    point = front.kept[2]
    values = analyze(front.layout(point, "p"), problem.grid).values
    from dwbopt.io.layout_file import read_layout

    zero = analyze(read_layout(example("mori2014_zero_offset.yaml")), problem.grid).values
    at0 = np.isclose(problem.grid.point_racks, 0.0)
    toe = values["toe_change"][at0]
    camber = values["camber"][at0] - zero["camber"][at0]
    assert point.rms_a == pytest.approx(np.sqrt(np.mean(toe**2)), rel=1e-9)
    assert point.rms_b == pytest.approx(np.sqrt(np.mean(camber**2)), rel=1e-9)
    fig = front_figure(front, tmp_path / "front.png")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "camber: RMS deviation from its targets [deg]"
    assert ax.get_ylabel() == "bump_steer: RMS deviation from its targets [deg]"
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_xdata(), [p.rms_b for p in front.kept])
