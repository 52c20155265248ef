"""The black boxes of the bench race IPOPT fairly: each minimises the same model, targets and
limits as IPOPT's NLP (its objective at IPOPT's optimum is IPOPT's, its limits met there), and
each of CMA-ES, the genetic algorithm, differential evolution and Nelder–Mead runs on it and
improves on the start.  Not timed."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.bench.blackbox import BlackBoxObjective
from dwbopt.bench.runner import BLACK_BOXES, DESIGN_PROBLEMS, run_black_box
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe


@pytest.mark.parametrize("key, file", DESIGN_PROBLEMS)
def test_the_black_box_objective_at_ipopts_optimum_is_ipopts(key, file):
    problem = read_problem(example(file))
    result = solve_transcription(transcribe(problem))
    assert result.success
    box = BlackBoxObjective(problem)
    objective, violation = box.evaluate(result.x[:len(problem.free)])
    assert objective == pytest.approx(result.objective, rel=1e-7)
    assert violation <= 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", BLACK_BOXES)
def test_every_black_box_runs_on_the_same_objective_and_improves(name):
    problem = read_problem(example(DESIGN_PROBLEMS[0][1])).regrid(strokes=[-60, 0, 60])
    box = BlackBoxObjective(problem)
    start = box(problem.start_values())
    bounds = [(f.lower, f.upper) for f in problem.free]
    run_black_box(name, box, bounds, problem.start_values(), budget_s=3.0)
    assert len(box.log) > 20
    values = [o + box.penalty * v**2 for _, o, v in box.log]
    assert np.isfinite(min(values)) and min(values) < start


def test_the_hypervolume_of_two_goals():
    from dwbopt.bench.runner import hypervolume

    ref = np.array([1.0, 1.0])
    assert hypervolume(np.array([[0.0, 0.5], [0.5, 0.0]]), ref) == pytest.approx(0.75)
    # A dominated point and one beyond the reference add nothing.
    assert hypervolume(np.array([[0.0, 0.5], [0.5, 0.0], [0.6, 0.6], [2.0, 0.0]]), ref) == \
        pytest.approx(0.75)
    assert hypervolume(np.zeros((0, 2)), ref) == 0.0
