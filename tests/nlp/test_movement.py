"""``minimise_movement``: among equally good layouts the one nearest the start, exact in both
constructions; and every solve report's "what else changed" table against an independent
comparison of the two layouts' analyses."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze
from dwbopt.analysis.sensitivity import sensitivity
from dwbopt.characteristics.catalogue import BY_NAME
from dwbopt.model.parameters import CORNER
from dwbopt.nlp.expanded import transcribe_expanded
from dwbopt.nlp.solution import solve
from dwbopt.nlp.structured import transcribe
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import FreeCoordinate, Problem, Selection, Target
from dwbopt.report.document import render_markdown
from dwbopt.report.solve import solve_document
from dwbopt.studies.explore import solve_start

from .test_structured import assert_derivatives_match


def two_targets(layout, movement: float = 0.0) -> Problem:
    """Every one of the corner's 33 coordinates free within ±5 mm, two targets at the design
    position: 31 directions in which the targets do not care."""
    coordinates = [c for c in CORNER.coordinates() if c.split(".")[0] in layout.hardpoints]
    free = [FreeCoordinate(c, layout.coordinate(c) - 5, layout.coordinate(c) + 5)
            for c in coordinates]
    rch = float(analyze(layout, Grid([0], [0]))["roll_centre_height"][0])
    return Problem("all33-two-targets", layout, free, Grid([0], [0]),
                   targets=(Target("caster_trail", 11.0, Selection(0, 0), 1),
                            Target("roll_centre_height", rch + 4, Selection(0, 0), 0.1)),
                   solver={"tol": 1e-10}, minimise_movement=movement)


def _solve_from(problem: Problem, values: np.ndarray):
    """The problem solved with IPOPT started elsewhere in the box (its reference start kept)."""
    solution, why = solve_start(problem, values)
    assert solution is not None and solution.verified, why
    return solution


@pytest.fixture(scope="module")
def pair(offset):
    still = solve(two_targets(offset, 1e-4))
    assert still.verified
    return solve(two_targets(offset)), still


def test_it_moves_only_what_the_targets_need(pair, offset):
    free, still = pair
    problem = still.problem
    assert len(problem.free) == 33
    # The targets are met either way.
    for solution in pair:
        for t in problem.targets:
            got = solution.values[t.quantity][t.selection.indices(problem.grid)]
            assert np.max(np.abs(got - t.target)) < 0.01 * BY_NAME[t.quantity].typical
    # Independently: the least movement (in box widths) that meets both targets, to first
    # order, from the exact sensitivities of the start: Δ = W²Jᵀ(JW²Jᵀ)⁻¹r.
    sens = sensitivity(offset, Grid([0], [0]), ["caster_trail", "roll_centre_height"])
    cols = [sens.parameters.index(f.name) for f in problem.free]
    jac = sens.d[:, 0, cols]
    w2 = np.diag([(f.upper - f.lower) ** 2 for f in problem.free])
    residual = np.array([t.target for t in problem.targets]) - sens.values[:, 0]
    least = w2 @ jac.T @ np.linalg.solve(jac @ w2 @ jac.T, residual)
    moved = still.x[:33] - problem.start_values()
    assert np.linalg.norm(moved - least) < 0.1 * np.linalg.norm(least)
    # Without the term another IPOPT start finds another layout as good; with it, the same one.
    other = problem.start_values() + 0.6 * np.array([f.upper - f.lower for f in problem.free]) * (
        np.random.default_rng(1).uniform(-0.5, 0.5, 33))
    wander = _solve_from(free.problem, other)
    assert np.max(np.abs(wander.x[:33] - free.x[:33])) > 1.0
    same = _solve_from(problem, other)
    assert np.max(np.abs(same.x[:33] - still.x[:33])) < 0.01


def test_the_term_has_exact_derivatives_in_both_constructions(offset):
    problem = two_targets(offset, 1e-2)
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert_derivatives_match(structured, plain, seed=5, points=2)
    # Its value: the start's objective × weight × mean squared move in box widths.
    x = structured.x0.copy()
    x[:33] = [f.upper for f in problem.free]   # every coordinate 5 mm, half its box, away
    without = dataclasses.replace(problem, minimise_movement=0.0)
    f0 = transcribe(without).objective(structured.x0)
    term = structured.objective(x) - transcribe(without).objective(x)
    assert term == pytest.approx(1e-2 * f0 * np.mean((5 / 10) ** 2), rel=1e-9)


def test_what_else_changed_lists_every_quantity_that_moved(pair):
    _, still = pair
    problem = still.problem
    start = analyze(problem.start, problem.grid).values
    again = analyze(still.layout, problem.grid).values
    expected = set()
    for name, q in BY_NAME.items():
        if name in start and name in again:
            a, b = np.asarray(start[name], float), np.asarray(again[name], float)
            ok = np.isfinite(a) & np.isfinite(b)
            if ok.any() and np.max(np.abs(a[ok] - b[ok])) > q.typical:
                expected.add(name)
    text = render_markdown(solve_document(still, start, None))
    section = text.split("## What else changed\n", 1)[1].split("\n## ", 1)[0]
    listed = {line.split("|")[1].strip() for line in section.splitlines()
              if line.startswith("| ") and not line.startswith("| quantity")}
    assert "caster_trail" in expected and listed == expected
