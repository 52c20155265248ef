"""A design problem of each corner type without a closed form: it solves, its NLP closes and
the Newton re-analysis of the solved layout agrees; its structured derivatives are CasADi's AD
of the expanded NLP."""

from __future__ import annotations

import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe

from ..nlp.test_structured import assert_derivatives_match

DESIGNS = [("five_link_rear_design.yaml", "five_link", 6, "upper_front_link"),
           ("macpherson_front_design.yaml", "macpherson", 4, "strut_line_u")]


@pytest.mark.parametrize("file, kind, n_states, closure", DESIGNS)
def test_design_solves_and_is_reverified(file, kind, n_states, closure):
    problem = read_problem(example(file)).regrid(strokes=[-60, -30, 0, 30, 60])
    tr = transcribe(problem)
    assert tr.mechanism.type == kind and tr.mechanism.n_states == n_states
    assert closure in tr.mechanism.closure_names
    solution = solve_transcription(tr)
    assert solution.success
    assert solution.closure_residual < 1e-8 and solution.recheck_difference < 1e-8
    assert solution.reanalysis_kind == "Newton re-analysis"


def test_a_macpherson_on_two_lower_links_is_designed_too():
    """On links that meet at the A-arm's ball joint, the six-state NLP (its steering axis the
    zero-pitch screw) finds the A-arm's optimum."""
    from .test_macpherson import on_two_links

    problem = read_problem(example("macpherson_front_design.yaml")).regrid(strokes=[-60, 0, 60])
    arm = solve_transcription(transcribe(problem))
    problem = problem.replace(start=on_two_links(problem.start))
    tr = transcribe(problem)
    assert tr.mechanism.n_states == 6 and "lower_front_link" in tr.mechanism.closure_names
    solution = solve_transcription(tr)
    assert arm.success and solution.success and solution.recheck_difference < 1e-8
    assert solution.objective == pytest.approx(arm.objective, rel=1e-7)
    structured, plain = transcribe(problem.regrid(strokes=[-40, 0, 40])), transcribe_expanded(
        problem.regrid(strokes=[-40, 0, 40]))
    assert_derivatives_match(structured, plain, seed=7, points=1)


@pytest.mark.parametrize("file, kind, n_states, closure", DESIGNS)
def test_structured_derivatives_equal_ad_of_the_expanded_nlp(file, kind, n_states, closure):
    problem = read_problem(example(file)).regrid(strokes=[-40, 0, 40])
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=5, points=2)
