"""Active limits from IPOPT's own information: a coordinate that a wider box would move is
reported active, the same optimum reached from two starts reports the same active set, and a
limit's price is the objective's change per unit of relaxation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dwbopt.model.parameters import CORNER
from dwbopt.nlp.limits import classify, objective_scale
from dwbopt.nlp.solution import solve
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import Constraint, FreeCoordinate, LayoutReference, Problem, Selection, Target

S = Selection


def all_free(layout, zero_offset, shift: float = 0.0) -> Problem:
    coordinates = [c for c in CORNER.coordinates() if c.split(".")[0] in layout.hardpoints]
    start = layout.with_coordinates({c: layout.coordinate(c) + shift for c in coordinates})
    free = [FreeCoordinate(c, layout.coordinate(c) - 5, layout.coordinate(c) + 5)
            for c in coordinates]
    return Problem("all33", start, free, Grid(range(-60, 61, 20), [0, 25]),
                   targets=(Target("toe_change", 0.0, S(rack=0), 10),
                            Target("camber", LayoutReference(zero_offset)),
                            Target("roll_centre_height", 90.0, S(0, 0), 0.01),
                            Target("caster_trail", 20.0, S(0, 0), 0.1),
                            Target("lever_ratio", -1.0, S(0, 0), 10)),
                   constraints=(Constraint("ground_camber", S(60, 25), upper=-0.8),),
                   solver={"tol": 1e-8})


def active(solution) -> set[str]:
    return {lim.label for lim in solution.limits if lim.state == "active"}


@pytest.fixture(scope="module")
def solved(offset, zero_offset):
    solution = solve(all_free(offset, zero_offset))
    assert solution.verified
    return solution


@pytest.mark.slow
def test_every_coordinate_a_wider_box_would_move_is_active(solved):
    problem = solved.problem
    inactive = [j for j, lim in enumerate(solved.bound_limits()) if lim.state != "active"]
    assert len(active(solved)) > 20 and inactive  # most coordinates sit at their box edge
    for j in inactive:
        f = problem.free[j]
        wider = list(problem.free)
        wider[j] = dataclasses.replace(f, lower=f.lower - 5, upper=f.upper + 5)
        again = solve(dataclasses.replace(problem, free=tuple(wider)))
        assert again.x[j] == pytest.approx(solved.x[j], abs=1e-3), f.name
        assert again.objective == pytest.approx(solved.objective, rel=1e-7), f.name


@pytest.mark.slow
def test_two_starts_reaching_one_optimum_report_one_active_set(solved, offset, zero_offset):
    other = solve(all_free(offset, zero_offset, shift=0.5))
    assert other.objective == pytest.approx(solved.objective, rel=1e-8)
    np.testing.assert_allclose(other.x, solved.x, atol=1e-3)
    assert active(other) == active(solved)


@pytest.mark.slow
def test_the_price_of_a_limit_is_the_objective_change_when_it_is_relaxed(solved):
    problem = solved.problem
    ranked = sorted((lim for lim in solved.bound_limits() if lim.state == "active"),
                    key=lambda lim: -lim.price)
    step = 1e-3
    for lim in ranked[:3]:
        j = next(i for i, f in enumerate(problem.free) if f.name == lim.label)
        f = problem.free[j]
        relaxed = list(problem.free)
        relaxed[j] = (dataclasses.replace(f, lower=f.lower - step) if lim.side == "min"
                      else dataclasses.replace(f, upper=f.upper + step))
        again = solve(dataclasses.replace(problem, free=tuple(relaxed)))
        change = (solved.objective - again.objective) / step
        assert change == pytest.approx(lim.price, rel=0.05), lim.label


def test_the_classification_rule():
    # On the limit: active whatever the price; beyond it: violated; far: met whatever the price.
    assert classify(1e-6, 0.0, 10.0, 0.0, 3.0, 10.0) == ("active", "min")
    assert classify(-1e-3, 0.0, 10.0, 0.0, 3.0, 10.0) == ("violated", "min")
    assert classify(0.5, 0.0, 10.0, 1e3, 3.0, 10.0) == ("met", "")
    # Near it, the price against the distance decides, at any scale of the objective.
    for f in (1e-9, 1e-3, 1.0, 1e6):
        assert classify(0.01, 0.0, 10.0, 1e-2 * f, f, 10.0) == ("active", "min")    # b 0.1, d 1e-3
        assert classify(0.01, 0.0, 10.0, 1e-6 * f, f, 10.0) == ("met", "")          # b 1e-5
        assert classify(9.99, None, 10.0, 1e-2 * f, f, 10.0) == ("active", "max")


def test_a_small_objective_does_not_make_a_distant_limit_active():
    """The user's case: a toe limit 0.048 deg inside its bound, multiplier 1e-5 against an
    objective of 1e-3, was called active by an absolute multiplier test."""
    assert classify(0.302, -0.35, 0.35, 1e-5, 1e-3, 1.0) == ("met", "")
    assert objective_scale(0.0, 0.5) == pytest.approx(5e-7)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["mori2014_offset_redesign.yaml", "upper_arm_trail_rc.yaml",
                                  "mori2014_robust.yaml", "fs_front_axle_design.yaml",
                                  "fs_pushrod_design.yaml"])
def test_what_binds_agrees_with_a_re_solve_at_every_limit(name):
    """Every limit of a shipped problem relaxed in turn (by another amount than the product's
    own check): the objective falls, by about its price, for each one listed as active, and
    stays for every other."""
    from dwbopt.io.examples import example
    from dwbopt.io.problem_file import read_problem
    from dwbopt.nlp.ipopt import make_solver
    from dwbopt.nlp.limits import limit_size
    from dwbopt.nlp.solution import confirm_noise, solve_transcription
    from dwbopt.nlp.structured import transcribe

    problem = read_problem(example(name))
    tr = transcribe(problem)
    solver = make_solver(tr, monitor=False)
    solved = solve_transcription(tr, solver, elastic=False)
    assert solved.verified
    nf, first = len(problem.free), tr.blocks["constraints.0"].start if problem.constraints else 0
    noise = confirm_noise(solved)
    listed = 0
    bounds = {"lbx": tr.lbx, "ubx": tr.ubx, "lbg": tr.lbg, "ubg": tr.ubg}
    unrelaxed = float(solver(x0=solved.x, p=tr.p0, **bounds)["f"])   # the same path, nothing relaxed
    for k, lim in enumerate(solved.limits):
        lo, hi = ((problem.free[k].lower, problem.free[k].upper) if k < nf
                  else (tr.lbg[first + k - nf], tr.ubg[first + k - nf]))
        delta = 2e-3 * limit_size(lim.kind, lo, hi)
        relaxed = {k: v.copy() for k, v in bounds.items()}
        key, i = ("x", k) if k < nf else ("g", first + k - nf)
        relaxed[f"lb{key}"][i] -= delta     # both sides: whichever is near
        relaxed[f"ub{key}"][i] += delta
        again = solver(x0=solved.x, p=tr.p0, **relaxed)
        assert solver.stats()["return_status"] == "Solve_Succeeded", lim.label
        fall = unrelaxed - float(again["f"])
        if lim.state == "active":
            listed += 1
            assert fall > noise and 0.25 * lim.price * delta < fall < 1.5 * lim.price * delta, lim
        else:
            assert abs(fall) <= noise, (lim, fall)
    assert listed >= 1
