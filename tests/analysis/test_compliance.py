"""The wheel's compliance against an equilibrium solve written here: the upright held by its
six two-force members to bushed pickups, its pose and the members' forces found by a root
solve under a small load, finite differences of that pose against the compliance matrix; with
the identities it must meet (rigid: zero; symmetric; every rate × k: every compliance ÷ k)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from dwbopt.analysis.analyze import analyze_points
from dwbopt.analysis.compliance import compliance_function, compliance_over, elastic_function
from dwbopt.analysis.loads import carriers
from dwbopt.io.layout_file import read_layout
from dwbopt.model.actuation import Actuation
from dwbopt.model.bushings import Bushing, Compliance
from dwbopt.problem.grid import Grid
from dwbopt.problem.load_cases import LoadCase
from tests.analysis.test_loads import five_link_with_damper


def paper_corner():
    """The paper's offset corner with its damper on the upright: six two-force members."""
    lay = read_layout("problems/mori2014_offset.yaml")
    return lay.replace(actuation=Actuation(damper_on="upright"))


def bushed(layout, pivots: tuple[str, ...], tie_rod_rate: float = 8000.0):
    rng = np.random.default_rng(3)
    bushings = []
    for k, name in enumerate(pivots):
        # An A-arm's pivots may take its pivot axis; any other bushing needs its own.
        on_arm = layout.corner_type != "five_link" and name.endswith("_pivot")
        axis = None if on_arm and k % 2 == 0 else tuple(rng.normal(size=3))
        bushings.append((name, Bushing(2000.0 + 500 * k, 600.0 + 100 * k, axis)))
    bushings.append(("tie_rod_inner", Bushing(stiffness=((9000.0, 300.0, 0.0), (300.0, 4000.0, 0.0),
                                                         (0.0, 0.0, 6000.0)))))
    return layout.replace(compliance=Compliance(tuple(bushings), (("tie_rod", tie_rod_rate),
                                                                   ("spring", 60.0))))


LAYOUTS = {
    "paper": (paper_corner, ("lower_front_pivot", "lower_rear_pivot", "upper_front_pivot",
                             "upper_rear_pivot", "damper_body")),
    "five-link": (five_link_with_damper, ("lower_front_pivot", "lower_rear_pivot",
                                          "upper_front_pivot", "upper_rear_pivot", "damper_body")),
}


def _links(layout, a):
    """Each two-force member at the analysed state: (upright end, body end, name)."""
    from dwbopt.model.statics import Link
    mech = layout.mechanism
    p, q, rack = mech.symbols()
    st = mech.state(p, q, rack)
    path = [c for c in mech.load_path(st, carriers(layout)) if isinstance(c, Link)]
    ends = ca.Function("ends", [p, q, rack], [ca.horzcat(*[ca.horzcat(c.a, c.b) for c in path])])
    e = np.asarray(ends(layout.params(), a.q[:, 0], a.rack[0]))
    return [(e[:, 2 * i], e[:, 2 * i + 1], c.name, c.pickup) for i, c in enumerate(path)], path


def _bushing_matrix(layout, name):
    from dwbopt.model.compliance import bushing_compliance
    b = dict(layout.compliance.bushings)[name]
    return np.asarray(ca.DM(bushing_compliance(layout.mechanism, ca.DM(layout.params()), name, b)))


def equilibrium_pose(layout, a, load: np.ndarray) -> np.ndarray:
    """The upright's small rotation and its contact-patch point's translation under ``load``
    (F at the contact patch, M): a root solve of the members' lengths and the upright's balance,
    each bushed pickup displaced by its compliance times the member's pull on it, each
    compliant member stretched by its force over its rate."""
    links, _ = _links(layout, a)
    r0 = np.array([a["contact_point_x"][0], a["contact_point_y"][0], a["contact_point_z"][0]])
    rates = dict(layout.compliance.members)
    bushing = {n: _bushing_matrix(layout, n) for n, _ in layout.compliance.bushings}
    lengths = [np.linalg.norm(b - u) for u, b, _, _ in links]

    def residual(x):
        rot = Rotation.from_rotvec(x[:3]).as_matrix()
        move = x[3:6]
        tension = x[6:] * 1e3
        res = []
        total_f, total_m = np.array(load[:3], float), np.array(load[3:], float)
        for (u0, b0, name, pickup), t, ell in zip(links, tension, lengths, strict=True):
            u = r0 + move + rot @ (u0 - r0)
            d = (b0 - u) / np.linalg.norm(b0 - u)
            body_end = b0 + (bushing[pickup] @ (-t * d) if pickup in bushing else 0)
            res.append(np.linalg.norm(body_end - u) - ell * (1 + t / rates[name] / ell
                                                             if name in rates else 1))
            total_f += t * d
            total_m += np.cross(u - (r0 + move), t * d)
        return np.concatenate([res, total_f / 1e3, total_m / 1e5])

    x = fsolve(residual, np.zeros(12), xtol=1e-14)
    assert np.max(np.abs(residual(x))) < 1e-9
    return np.concatenate([x[3:6], x[:3]])


@pytest.mark.parametrize("which", LAYOUTS)
def test_compliance_matrix_is_an_equilibrium_solves_finite_differences(which):
    make, pivots = LAYOUTS[which]
    layout = bushed(make(), pivots)
    a = analyze_points(layout, np.array([5.0]), strokes=np.array([12.0]))
    carried = carriers(layout)
    f = compliance_function(layout.mechanism, carried, layout.compliance)
    c = np.asarray(f(layout.params(), a.q[:, 0], a.rack[0])[1]).reshape(6, 6, order="F")
    # Symmetric (Maxwell-Betti), and the matrix of the equilibrium's response.
    assert np.allclose(c, c.T, rtol=0, atol=1e-9 * np.abs(c).max())
    fd = np.zeros((6, 6))
    for k, h in enumerate([1.0, 1.0, 1.0, 100.0, 100.0, 100.0]):
        load = np.zeros(6)
        load[k] = h
        fd[:, k] = (equilibrium_pose(layout, a, load) - equilibrium_pose(layout, a, -load)) / (2 * h)
    scale = np.abs(c).max(axis=0)
    assert np.allclose(fd, c, rtol=0, atol=1e-5 * scale[None, :].max())


def test_rigid_is_the_kinematics_and_rates_scale_the_compliance():
    layout = bushed(paper_corner(), LAYOUTS["paper"][1])
    grid = Grid([-20.0, 0.0, 30.0], [0.0, 10.0])
    cases = (LoadCase("corner", force=(-3000.0, 200.0, 4000.0), moment=(0, 0, 5e4)),)
    base = compliance_over(layout, grid, cases)
    stiff = compliance_over(layout.replace(compliance=layout.compliance.scaled(4.0)), grid, cases)
    for name, v in base.values.items():
        assert np.allclose(stiff.values[name], v / 4.0, rtol=1e-9, atol=1e-15), name
    rigid = compliance_over(layout.replace(compliance=Compliance()), grid, cases)
    assert all(np.all(v == 0) for v in rigid.values.values())
    kinematic = rigid.analysis.values
    assert np.array_equal(rigid.cases["corner"]["toe"], kinematic["toe"])
    assert np.array_equal(rigid.cases["corner"]["camber"], kinematic["camber"])
    # A loaded wheel turns: the elastic toe under the case is the compliance times its load.
    assert np.max(np.abs(base.cases["corner"]["toe_change"])) > 1e-3


def test_elastic_turn_under_a_case_is_the_compliance_times_its_load():
    """The case's toe change against the compliance quantities' own lateral and braking steer,
    for a case of a lateral and a rearward force at the contact patch."""
    layout = bushed(paper_corner(), LAYOUTS["paper"][1])
    a = analyze_points(layout, np.array([0.0, 10.0]), strokes=np.array([0.0, -15.0]),
                       quantities=("toe", "camber"))
    carried = carriers(layout)
    f = compliance_function(layout.mechanism, carried, layout.compliance)
    g = elastic_function(layout.mechanism, carried, layout.compliance)
    for k in range(2):
        q = f(layout.params(), a.q[:, k], a.rack[k])[0]
        lateral, braking = 1500.0, 800.0     # N: inboard and rearward
        d = g(layout.params(), a.q[:, k], a.rack[k], [-lateral, braking, 0.0], [0, 0, 0], [0, 0, 0])
        names = ("lateral_compliance_steer", "braking_compliance_steer")
        from dwbopt.characteristics.catalogue import COMPLIANCE_NAMES
        expect = (lateral * float(q[COMPLIANCE_NAMES.index(names[0])])
                  + braking * float(q[COMPLIANCE_NAMES.index(names[1])])) / 1000.0
        assert float(d[0]) == pytest.approx(expect, rel=1e-9)


def test_shipped_bushed_corner_reads_round_trips_and_analyses(tmp_path):
    """The shipped five-link with bushings: read, written and read back the same; analysed with
    its cases, the elastic changes measured from its static case (zero there)."""
    from dwbopt.io.layout_file import layout_yaml
    from tests.helpers import run_cli, write_file

    layout = read_layout("problems/five_link_rear_bushed.yaml")
    again = read_layout(write_file(tmp_path, layout_yaml(layout)))
    assert again.compliance == layout.compliance
    code, _, err = run_cli(["analyze", "problems/five_link_rear_bushed.yaml", "--stroke", "-40:40:20",
                            "--cases", "problems/road_rear_load_cases.yaml", "--no-plots",
                            "--out", str(tmp_path / "out")])
    assert code == 0, err
    import csv
    rows = list(csv.DictReader(open(tmp_path / "out" / "compliance.csv")))
    assert len(rows) == 5
    assert all(abs(float(r["toe_change@static_deg"])) < 1e-12 for r in rows)
    assert all(float(r["lateral_compliance_steer_deg_per_kN"]) > 0 for r in rows)


def test_compliance_block_errors_are_one_line(tmp_path):
    from tests.helpers import run_cli, write_file

    text = open("problems/five_link_rear_bushed.yaml").read()
    bad = text.replace("damper_body:       {radial: 800", "damper_bodyy:      {radial: 800")
    code, _, err = run_cli(["analyze", str(write_file(tmp_path, bad)), "--no-plots"])
    assert code == 2 and "compliance.bushings.damper_bodyy" in err and "pickup" in err
    bad = text.replace("lower_front_pivot: {radial: 3500, axial: 700, axis: [0, 1, 0]}",
                       "lower_front_pivot: {radial: 3500, axial: 700}")
    code, _, err = run_cli(["analyze", str(write_file(tmp_path, bad, "g.yaml")), "--no-plots"])
    assert code == 2 and "lower_front_pivot.axis" in err
    code, _, err = run_cli(["analyze", "problems/fs_front_axle.yaml", "--cases",
                            "problems/fs_load_cases.yaml", "--no-plots", "--out",
                            str(tmp_path / "o")])
    assert code == 2 and "compliance" in err


def _design_problem(with_rates: bool):
    from dwbopt.problem.problem import Constraint, FreeCoordinate, Problem, Selection, Target

    layout = read_layout("problems/five_link_rear_bushed.yaml")
    free = [FreeCoordinate.around(n, layout.coordinate(n), 15)
            for n in ("tie_rod_inner.y", "tie_rod_inner.z", "lower_front_pivot.y")]
    if with_rates:
        free += [FreeCoordinate(n, layout.coordinate(n) / 3, 3 * layout.coordinate(n))
                 for n in ("bushings.lower_front_pivot.radial", "bushings.tie_rod_inner.axial")]
    return Problem("c", layout, tuple(free), Grid(np.array([-30.0, 0.0, 30.0]), np.array([0.0])),
                   targets=(Target("toe_change", 0.0, Selection(), 10.0),
                            Target("lateral_compliance_steer", 0.15, Selection(stroke=0), 100.0)),
                   constraints=(Constraint("braking_compliance_steer", Selection(), 0.0),
                                Constraint("wheel_centre_recession", Selection(), None, 5.0)))


@pytest.mark.parametrize("with_rates", [False, True])
def test_compliance_rows_have_the_expanded_constructions_derivatives(with_rates):
    """Compliance targets and limits, with hardpoints and bushing rates free: the structured
    construction's derivatives equal CasADi's AD of the expanded one."""
    from dwbopt.nlp.expanded import transcribe_expanded
    from dwbopt.nlp.structured import transcribe
    from tests.nlp.test_structured import assert_derivatives_match

    problem = _design_problem(with_rates)
    structured, plain = transcribe(problem), transcribe_expanded(problem)
    assert structured.rows == plain.rows
    assert_derivatives_match(structured, plain, seed=4, points=2, inside=(0.45, 0.55))


def test_a_rate_is_a_design_variable_and_its_derivative_is_the_analysis():
    """A bushing's rate in the parameter vector moves the compliance as the analysis of the
    layout with that rate says (a central difference of two analyses against the NLP's
    exact derivative)."""
    from dwbopt.model.parameters import CORNER

    layout = read_layout("problems/five_link_rear_bushed.yaml")
    a = analyze_points(layout, np.array([0.0]), strokes=np.array([10.0]))
    carried = carriers(layout)
    f = compliance_function(layout.mechanism, carried, layout.compliance)
    p, q, rack = layout.mechanism.symbols()
    name = "bushings.tie_rod_inner.radial"
    k = CORNER.index(name)
    grad = ca.Function("g", [p], [ca.jacobian(f(p, a.q[:, 0], 0.0)[0], p)[:, k]])
    exact = np.asarray(grad(layout.params())).ravel()
    h = 1.0
    up = compliance_over(layout.with_rates({name: 5000.0 + h}), Grid([10.0], [0.0])).values
    down = compliance_over(layout.with_rates({name: 5000.0 - h}), Grid([10.0], [0.0])).values
    from dwbopt.characteristics.catalogue import COMPLIANCE_NAMES
    fd = np.array([(up[n][0] - down[n][0]) / (2 * h) for n in COMPLIANCE_NAMES])
    assert np.allclose(exact, fd, rtol=1e-5, atol=1e-12)
    assert np.abs(exact).max() > 0


def test_rate_names_in_a_problem_file(tmp_path):
    from tests.helpers import run_cli, write_file

    write_file(tmp_path, open("problems/five_link_rear_bushed.yaml").read(),
               "five_link_rear_bushed.yaml")
    text = open("problems/five_link_rear_compliance_design.yaml").read()
    bad = text.replace("bushings.tie_rod_inner.radial:     [1700, 15000]",
                       "bushings.upper_rear_pivott.radial: [1700, 15000]")
    code, _, err = run_cli(["solve", str(write_file(tmp_path, bad)), "--no-plots"])
    assert code == 2 and "bushings.upper_rear_pivott.radial" in err
    bad = text.replace("[1700, 15000]", "[0, 15000]")
    code, _, err = run_cli(["solve", str(write_file(tmp_path, bad, "g.yaml")), "--no-plots"])
    assert code == 2 and "positive" in err


@pytest.mark.slow
def test_shipped_compliance_design_solves_and_is_reverified(tmp_path):
    from tests.helpers import run_cli

    code, _, err = run_cli(["solve", "problems/five_link_rear_compliance_design.yaml", "--out",
                            str(tmp_path / "out")])
    assert code == 0, err
    solution = read_layout(tmp_path / "out" / "solution.yaml")
    assert solution.compliance != read_layout("problems/five_link_rear_bushed.yaml").compliance
    c = compliance_over(solution, Grid([-20.0, 0.0, 20.0], [0.0]))
    assert c.values["lateral_compliance_steer"][1] == pytest.approx(0.12, abs=1e-4)
    assert np.all(c.values["braking_compliance_steer"] >= -1e-6)
    assert np.all(c.values["lateral_compliance"] <= 1.2 + 1e-6)


def _fd_compliance(layout, stroke: float, rack: float) -> np.ndarray:
    """The compliance matrix from central differences of :func:`equilibrium_pose`."""
    a = analyze_points(layout, np.array([rack]), strokes=np.array([stroke]))
    fd = np.zeros((6, 6))
    for k, h in enumerate([1.0, 1.0, 1.0, 100.0, 100.0, 100.0]):
        load = np.zeros(6)
        load[k] = h
        fd[:, k] = (equilibrium_pose(layout, a, load) - equilibrium_pose(layout, a, -load)) / (2 * h)
    return fd


@pytest.mark.parametrize("which, coordinate", [("paper", "tie_rod_inner.z"),
                                                ("five-link", "lower_front_pivot.y")])
def test_compliance_derivative_against_the_equilibrium_solve(which, coordinate):
    """d C_L / d (a hardpoint coordinate), exact through the closures, against central
    differences of the separately written equilibrium solve's compliance."""
    from dwbopt.model.parameters import CORNER

    make, pivots = LAYOUTS[which]
    layout = bushed(make(), pivots)
    mech = layout.mechanism
    carried = carriers(layout)
    f = compliance_function(mech, carried, layout.compliance)
    h = 0.5
    x0 = layout.coordinate(coordinate)
    fd_c = [(_fd_compliance(layout.with_coordinates({coordinate: x0 + s * h}), 12.0, 5.0))
            for s in (1, -1)]
    fd = (fd_c[0] - fd_c[1]) / (2 * h)
    p, q, rack = mech.symbols()
    k = CORNER.index(coordinate)
    dc_dp = ca.Function("d", [p, q, rack], [ca.jacobian(f(p, q, rack)[1], p)[:, k],
                                             ca.jacobian(f(p, q, rack)[1], q)])
    a = analyze_points(layout, np.array([5.0]), strokes=np.array([12.0]))
    # The state's own change with the coordinate, at the held stroke and rack.
    shifted = [analyze_points(layout.with_coordinates({coordinate: x0 + s * h}), np.array([5.0]),
                              strokes=np.array([12.0])).q[:, 0] for s in (1, -1)]
    dq = (shifted[0] - shifted[1]) / (2 * h)
    direct, by_q = (np.asarray(v) for v in dc_dp(layout.params(), a.q[:, 0], 5.0))
    exact = (direct.ravel() + by_q @ dq).reshape(6, 6, order="F")
    scale = np.abs(exact).max()
    assert scale > 0
    assert np.allclose(fd, exact, rtol=0, atol=1e-4 * scale)


def test_sensitivity_covers_the_compliance_and_the_rates():
    """dwbopt sensitivity of a bushed corner: each compliance's derivative per 1 % of a rate
    against central differences of two analyses; the kinematic characteristics do not move
    with a rate."""
    from dwbopt.analysis.sensitivity import sensitivity

    layout = read_layout("problems/five_link_rear_bushed.yaml")
    s = sensitivity(layout, Grid([15.0], [0.0]))
    rate = "bushings.tie_rod_inner.axial"
    j = s.parameters.index(rate)
    assert s.units[j] == "%"
    value = layout.coordinate(rate)
    h = 0.001 * value          # a tenth of a per cent
    up = compliance_over(layout.with_rates({rate: value + h}), Grid([15.0], [0.0])).values
    down = compliance_over(layout.with_rates({rate: value - h}), Grid([15.0], [0.0])).values
    for name in ("lateral_compliance_steer", "wheel_centre_recession"):
        k = s.quantities.index(name)
        assert s.d[k, 0, j] == pytest.approx((up[name][0] - down[name][0]) / 0.2, rel=1e-5)
        from dwbopt.characteristics.catalogue import quantity_info
        assert s.unit(k, j) == f"{quantity_info(name).unit}/%"
    assert s.d[s.quantities.index("camber"), 0, j] == 0.0


def test_tolerance_monte_carlo_of_rates_agrees_with_the_linear_stack(tmp_path):
    """Bushing rates ± a few per cent (a tolerance file's N%): the Monte Carlo's spread of a
    compliance equals the linear stack's (small tolerances), and the kinematics do not spread."""
    from dwbopt.io.tolerance_file import read_tolerances
    from dwbopt.studies.tolerance import tolerance_study
    from tests.helpers import write_file

    layout = read_layout("problems/five_link_rear_bushed.yaml")
    path = write_file(tmp_path, "distribution: normal\ntolerances:\n"
                      "  bushings.lower_front_pivot.radial: 3%\n"
                      "  bushings.tie_rod_inner.axial: 3%\n")
    tol = read_tolerances(path, tuple(layout.hardpoints),
                          {n: layout.coordinate(n) for n in layout.bushing_rates})
    assert tol.values["bushings.tie_rod_inner.axial"] == pytest.approx(0.03 * 1500.0)
    study = tolerance_study(layout, Grid([0.0, 30.0], [0.0]), tol, samples=20000, seed=3,
                            quantities=("lateral_compliance_steer", "wheel_centre_recession",
                                        "toe"), compile=False, linearity=())
    for k in range(2):
        assert np.allclose(study.std[k], study.rss[k], rtol=0.03)
    assert np.all(study.std[2] < 1e-12)
