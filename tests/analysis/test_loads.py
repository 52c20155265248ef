"""Member loads against computations that share nothing with dwbopt's statics: virtual work
on the kinematics' own motion (finite differences of the analysis), the whole corner's
equilibrium, and a statics solve written here in numpy from the analysed points."""

from __future__ import annotations

import numpy as np
import pytest

from dwbopt.analysis.analyze import analyze_points
from dwbopt.analysis.loads import carriers, load_function, loads
from dwbopt.io.layout_file import read_layout
from dwbopt.model.actuation import Actuation
from dwbopt.problem.grid import Grid
from dwbopt.problem.load_cases import CarLoads, LoadCase

PAPER = "problems/mori2014_offset.yaml"
PUSHROD = "problems/fs_pushrod_corner.yaml"
STRUT = "problems/macpherson_front.yaml"


def five_link_with_damper():
    """The shipped five-link rear with a damper from the lower rear link's outer end region of
    the upright to the body."""
    lay = read_layout("problems/five_link_rear.yaml")
    points = dict(lay.hardpoints) | {"damper_arm": np.array([640.0, 40.0, -60.0]),
                                     "damper_body": np.array([560.0, 80.0, 420.0])}
    return lay.replace(hardpoints=points, actuation=Actuation(damper_on="upright"))


def perturbed(path: str, seed: int, mm: float = 8.0):
    """A layout with every hardpoint moved at random by up to ``mm``."""
    lay = read_layout(path)
    rng = np.random.default_rng(seed)
    points = {n: np.asarray(v) + rng.uniform(-mm, mm, 3) for n, v in lay.hardpoints.items()}
    return lay.replace(hardpoints=points)


LAYOUTS = {
    "paper": lambda: read_layout(PAPER),
    "paper-random-1": lambda: perturbed(PAPER, 1),
    "paper-random-2": lambda: perturbed(PAPER, 2),
    "pushrod": lambda: read_layout(PUSHROD),
    "pushrod-random": lambda: perturbed(PUSHROD, 3, 4.0),
    "macpherson": lambda: read_layout(STRUT),
    "five-link": five_link_with_damper,
}


def one_state(layout, stroke: float, rack: float, case: LoadCase) -> dict:
    """(member, quantity) → value at one state."""
    r = loads(layout, Grid(np.array([stroke]), np.array([rack])), (case,))
    assert r.analysis.q.shape[1] == 1
    return {(m, q): float(v) for (m, q, _), v in zip(r.names, r.values[case.name][:, 0],
                                                      strict=True)}


def rate(f, x: float, h: float = 0.05) -> float:
    """df/dx by Richardson-extrapolated central differences (error of order h⁴)."""
    d1 = (f(x + h) - f(x - h)) / (2 * h)
    d2 = (f(x + h / 2) - f(x - h / 2)) / h
    return (4 * d2 - d1) / 3


def column(layout, name: str, stroke: float, rack: float = 0.0) -> float:
    a = analyze_points(layout, np.array([rack]), strokes=np.array([stroke]))
    assert not a.failures
    return float(a[name][0])


@pytest.mark.parametrize("which", LAYOUTS)
def test_spring_force_by_virtual_work(which):
    """Under F_z at the contact patch, T·dL/ds = F_z·dZ_R/ds (the rigid members do no work)."""
    layout = LAYOUTS[which]()
    for stroke in (-15.0, 0.0, 20.0):
        t = one_state(layout, stroke, 0.0, LoadCase("bump", force=(0, 0, 3000.0)))[
            ("spring", "axial_force")]
        d_length = rate(lambda s: column(layout, "spring_length", s), stroke)
        d_contact = rate(lambda s: column(layout, "contact_point_z", s), stroke)
        assert t == pytest.approx(3000.0 * d_contact / d_length, rel=1e-8)
        assert t < 0   # the spring is compressed


def upright_turn(layout, arm_deg: float, rack: float) -> np.ndarray:
    """The upright's rotation vector per mm of rack with the lower arm held (and so the
    paper's damper, which rides on it): from three upright points' velocities."""
    names = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer")

    def points(x: float) -> np.ndarray:
        a = analyze_points(layout, np.array([x]), arm_angles_deg=np.array([arm_deg]))
        return np.array([[a[f"{n}_{c}"][0] for c in "xyz"] for n in names])

    velocity = np.array([[rate(lambda x, i=i, c=c: points(x)[i, c], rack) for c in range(3)]
                         for i in range(3)])
    p = points(rack)
    # v_i = v_0 + ω × (p_i − p_0): six equations in ω from the two other points.
    rows, rhs = [], []
    for i in (1, 2):
        r = p[i] - p[0]
        rows.append(np.array([[0, r[2], -r[1]], [-r[2], 0, r[0]], [r[1], -r[0], 0]]))
        rhs.append(velocity[i] - velocity[0])
    return np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]


@pytest.mark.parametrize("which", ["paper", "paper-random-1"])
def test_rack_force_by_virtual_work(which):
    """Under an aligning moment M, the rack force R = M·ω_x (ω_x the upright's turn per mm of
    rack with the spring's length held)."""
    layout = LAYOUTS[which]()
    moment = np.array([0.0, 0.0, 2.0e5])
    for arm_deg, rack in ((0.0, 0.0), (2.0, 15.0)):
        a = analyze_points(layout, np.array([rack]), arm_angles_deg=np.array([arm_deg]))
        value = one_state(layout, float(a["wheel_stroke"][0]), rack,
                          LoadCase("align", moment=tuple(moment)))[("rack", "rack_force")]
        expected = float(moment @ upright_turn(layout, arm_deg, rack))
        assert value == pytest.approx(expected, rel=1e-7)


def pickup_position(layout, name: str, rack: float) -> np.ndarray:
    if name == "rocker_pivot":
        return layout.hardpoints["rocker_axis_a"]
    if name == "tie_rod_inner":
        return layout.hardpoints[name] + rack * np.asarray(layout.rack_axis)
    return layout.hardpoints[name]


@pytest.mark.parametrize("which", LAYOUTS)
def test_global_equilibrium(which):
    """The pickups' forces and moments on the body add up to the load on the wheel."""
    layout = LAYOUTS[which]()
    case = LoadCase("combined", force=(-2500.0, 1800.0, 4000.0), centre_force=(100.0, -600.0, 50.0),
                    moment=(1.0e4, -3.0e4, 6.0e4))
    r = loads(layout, Grid(np.array([-25.0, 0.0, 30.0]), np.array([-10.0, 12.0])), (case,))
    v = r.values[case.name]
    a = analyze_points(layout, r.analysis.rack, strokes=r.analysis.values["wheel_stroke"])
    pickups = {m for m, q, _ in r.names if q == "force_x"
               and (m in layout.hardpoints or m == "rocker_pivot")
               and not m.endswith("ball_joint")}
    for k in range(v.shape[1]):
        rack = r.analysis.rack[k]
        total_f, total_m = np.zeros(3), np.zeros(3)
        for name in pickups:
            f = np.array([v[r.row(name, f"force_{c}"), k] for c in "xyz"])
            total_f += f
            total_m += np.cross(pickup_position(layout, name, rack), f)
            if name == "rocker_pivot":
                total_m += np.array([v[r.row(name, f"moment_{c}"), k] for c in "xyz"])
        contact = np.array([a[f"contact_point_{c}"][k] for c in "xyz"])
        centre = np.array([a[f"wheel_centre_{c}"][k] for c in "xyz"])
        f, fw, m = case.vectors()
        scale = np.linalg.norm(f) + np.linalg.norm(fw)
        np.testing.assert_allclose(total_f, f + fw, atol=1e-9 * scale)
        expected_m = np.cross(contact, f) + np.cross(centre, fw) + m
        np.testing.assert_allclose(total_m, expected_m, atol=1e-9 * scale * 1000)


def _unit(v):
    return v / np.linalg.norm(v)


def numpy_statics(layout, stroke: float, rack: float, case: LoadCase) -> dict[str, float]:
    """The paper's corner (damper on the lower arm), the MacPherson (damper the strut) and the
    five-link (damper on the upright) solved here: the upright's and the lower arm's balances,
    moments about the origin, the arm's pivot forces the least-squares (smallest) solution."""
    a = analyze_points(layout, np.array([rack]), strokes=np.array([stroke]))
    pt = {n[:-2]: None for n in a.values if n.endswith("_x")}
    pt = {n: np.array([a[f"{n}_{c}"][0] for c in "xyz"]) for n in pt
          if all(f"{n}_{c}" in a.values for c in "xyz")}
    hp = layout.hardpoints
    f_c, f_w, moment = case.vectors()
    kind = layout.corner_type
    # Unknowns: scalar link tensions, then 3-vectors.
    links: list[tuple[str, np.ndarray, np.ndarray, str]] = []   # name, upright/arm end, body end, body
    vectors: list[tuple[str, np.ndarray, str]] = []             # name, point, body it acts on
    if kind == "double_wishbone":
        for leg in ("front", "rear"):
            links.append((f"upper_{leg}_leg", pt["upper_ball_joint"], hp[f"upper_{leg}_pivot"], "upright"))
        links.append(("spring", pt["damper_arm"], hp["damper_body"], "lower_arm"))
        vectors += [("lower_ball_joint", pt["lower_ball_joint"], "ball"),
                    ("lower_front_pivot", hp["lower_front_pivot"], "lower_arm"),
                    ("lower_rear_pivot", hp["lower_rear_pivot"], "lower_arm")]
    elif kind == "five_link":
        for arm in ("upper", "lower"):
            for leg in ("front", "rear"):
                links.append((f"{arm}_{leg}_link", pt[f"{arm}_{leg}_outer"], hp[f"{arm}_{leg}_pivot"],
                              "upright"))
        links.append(("spring", pt["damper_arm"], hp["damper_body"], "upright"))
    else:
        for leg in ("front", "rear"):
            links.append((f"lower_{leg}_leg", pt["lower_ball_joint"], hp[f"lower_{leg}_pivot"], "upright"))
        links.append(("spring", pt["strut_lower"], hp["strut_top"], "upright"))
        vectors.append(("strut_top", hp["strut_top"], "top"))
    links.append(("tie_rod", pt["tie_rod_outer"], pt["tie_rod_inner"], "upright"))
    bodies = ["upright"] + (["lower_arm"] if kind == "double_wishbone" else [])
    n = len(links) + 3 * len(vectors)
    rows = np.zeros((6 * len(bodies), n))
    rhs = np.zeros(6 * len(bodies))

    def add(body: str, col: slice | int, point: np.ndarray, direction: np.ndarray) -> None:
        """Column(s) ``col`` put ``direction`` (per unit unknown) on ``body`` at ``point``."""
        b = bodies.index(body) * 6
        rows[b:b + 3, col] += direction
        rows[b + 3:b + 6, col] += np.cross(point, direction.T).T

    for j, (_, end, body_end, body) in enumerate(links):
        add(body, j, end, _unit(body_end - end))
    for k, (_, point, role) in enumerate(vectors):
        cols = slice(len(links) + 3 * k, len(links) + 3 * k + 3)
        if role == "ball":      # the upright's force on the arm: +on the arm, −on the upright
            add("lower_arm", cols, point, np.eye(3))
            add("upright", cols, point, -np.eye(3))
        elif role == "top":     # the upright's force on the body at the top mount
            add("upright", cols, point, -np.eye(3))
        else:                   # the arm's force on the body at a pivot
            add(role, cols, point, -np.eye(3))
    contact = np.array([a[f"contact_point_{c}"][0] for c in "xyz"])
    centre = np.array([a[f"wheel_centre_{c}"][0] for c in "xyz"])
    rhs[:3] = -(f_c + f_w)
    rhs[3:6] = -(np.cross(contact, f_c) + np.cross(centre, f_w) + moment)
    if kind == "macpherson":    # the strut slides: its top mount carries nothing along the axis
        axis = _unit(hp["strut_top"] - pt["strut_lower"])
        extra = np.zeros(n)
        extra[len(links):len(links) + 3] = axis
        rows, rhs = np.vstack([rows, extra]), np.append(rhs, 0.0)
    x = np.linalg.lstsq(rows, rhs, rcond=None)[0]
    assert np.allclose(rows @ x, rhs, atol=1e-8 * np.abs(rhs).max())
    out = {name: x[j] for j, (name, *_) in enumerate(links)}
    for k, (name, _, role) in enumerate(vectors):
        vec = x[len(links) + 3 * k:len(links) + 3 * k + 3]
        if role == "top":       # the mount carries the strut's spring too
            spring = next(j for j, link in enumerate(links) if link[0] == "spring")
            vec = vec + x[spring] * _unit(pt["strut_lower"] - hp["strut_top"])
        out |= {f"{name}.{c}": vec[i] for i, c in enumerate("xyz")}
    return out


@pytest.mark.parametrize("which", ["paper", "paper-random-2", "macpherson", "five-link"])
def test_against_a_separate_statics_solve(which):
    layout = LAYOUTS[which]()
    case = LoadCase("combined", force=(-2500.0, 1800.0, 4000.0), moment=(0.0, 1.0e4, 3.0e4))
    for stroke, rack in ((0.0, 0.0), (25.0, -15.0)):
        ours = one_state(layout, stroke, rack, case)
        theirs = numpy_statics(layout, stroke, rack, case)
        for key, value in theirs.items():
            name, _, axis = key.partition(".")
            mine = ours[(name, f"force_{axis}")] if axis else ours[(name, "axial_force")]
            assert mine == pytest.approx(value, abs=1e-7 * 5000), key


def test_legs_meet_in_the_ball_joint_force():
    """Where an arm is two two-force legs, its ball joint's force is the legs' sum, and the legs
    pull the pivots along themselves."""
    layout = read_layout(PAPER)
    v = one_state(layout, 10.0, 5.0, LoadCase("c", force=(-1500.0, 800.0, 3000.0)))
    a = analyze_points(layout, np.array([5.0]), strokes=np.array([10.0]))
    joint = np.array([a[f"upper_ball_joint_{c}"][0] for c in "xyz"])
    total = np.zeros(3)
    for leg in ("front", "rear"):
        pivot = layout.hardpoints[f"upper_{leg}_pivot"]
        t = v[(f"upper_{leg}_leg", "axial_force")]
        f = np.array([v[(f"upper_{leg}_pivot", f"force_{c}")] for c in "xyz"])
        np.testing.assert_allclose(f, t * _unit(joint - pivot), atol=1e-9)
        total += f
    np.testing.assert_allclose([v[("upper_ball_joint", f"force_{c}")] for c in "xyz"], total,
                               atol=1e-9)


def wheel_rates(layout, stroke: float, rack: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(the velocity of the wheel's point at the contact patch, the wheel centre's) per mm of
    stroke, rack held: dW/ds + ω_s × (R − W), ω_s from three upright points' velocities.  (The
    geometric contact point slides round the tyre as the wheel cambers: its rate differs in X
    and Y, not in Z.)"""
    names = ("wheel_centre", "spindle_point", "tie_rod_outer")

    def points(s: float) -> np.ndarray:
        a = analyze_points(layout, np.array([rack]), strokes=np.array([s]))
        return np.array([[a[f"{n}_{c}"][0] for c in "xyz"] for n in names + ("contact_point",)])

    p = points(stroke)
    v = np.array([[rate(lambda s, i=i, c=c: points(s)[i, c], stroke) for c in range(3)]
                  for i in range(3)])
    rows, rhs = [], []
    for i in (1, 2):
        r = p[i] - p[0]
        rows.append(np.array([[0, r[2], -r[1]], [-r[2], 0, r[0]], [r[1], -r[0], 0]]))
        rhs.append(v[i] - v[0])
    omega = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]
    return v[0] + np.cross(omega, p[3] - p[0]), v[0]


@pytest.mark.parametrize("which", LAYOUTS)
def test_spring_force_by_virtual_work_under_any_force(which):
    """Under any force on the wheel, T·dL/ds = F·v_R + F_W·v_W (v_R the velocity of the wheel's
    point at the contact patch)."""
    layout = LAYOUTS[which]()
    force, centre = np.array([-3000.0, 500.0, 2000.0]), np.array([0.0, -400.0, 0.0])
    for stroke in (-30.0, 20.0):
        t = one_state(layout, stroke, 0.0, LoadCase("any", force=tuple(force),
                                                    centre_force=tuple(centre)))[("spring", "axial_force")]
        v_r, v_w = wheel_rates(layout, stroke)
        d_length = rate(lambda s: column(layout, "spring_length", s), stroke)
        assert t == pytest.approx((force @ v_r + centre @ v_w) / d_length, rel=1e-7)


@pytest.mark.parametrize("which", ["paper", "pushrod", "macpherson"])
def test_jacking_force_is_lateral_force_times_the_contact_patch_slope(which):
    """Under a lateral force alone, the jacking force is −F_x·v_Rx/v_Rz (the slope of the
    wheel's motion at the contact patch: the line to the front-view instant centre)."""
    layout = LAYOUTS[which]()
    for stroke in (-25.0, 0.0):
        v = one_state(layout, stroke, 0.0, LoadCase("lat", force=(-3000.0, 0.0, 0.0)))
        v_r, _ = wheel_rates(layout, stroke)
        assert v[("body", "jacking_force")] == pytest.approx(3000.0 * v_r[0] / v_r[2], rel=1e-7)
    bump = one_state(layout, 0.0, 0.0, LoadCase("bump", force=(0.0, 0.0, 3000.0)))
    assert abs(bump[("body", "jacking_force")]) < 1e-9 * 3000


def test_derivatives_against_finite_differences():
    """d(every load)/d(hardpoints) by CasADi's AD equals central differences of the loads."""
    import casadi as ca

    layout = read_layout(PUSHROD)
    names, _, f = load_function(layout.mechanism, carriers(layout))
    a = analyze_points(layout, np.array([0.0]), strokes=np.array([10.0]))
    q, rack, p = a.q[:, 0], 0.0, layout.params()
    # With the bar twisted (the drop link's given force depends on the hardpoints too).
    args = (np.array([-2000.0, 500.0, 3500.0]), np.zeros(3), np.array([0.0, 0.0, 2.0e4]), 3.0e4)
    p_sym = ca.SX.sym("p", p.size)
    jac = ca.Function("j", [p_sym], [ca.jacobian(f(p_sym, q, rack, *args), p_sym)])
    exact = np.asarray(jac(p))
    h = 1e-4
    for col in np.flatnonzero(np.abs(exact).sum(axis=0) > 0)[:40:3]:
        dp = np.zeros(p.size)
        dp[col] = h
        fd = (np.asarray(f(p + dp, q, rack, *args)) - np.asarray(f(p - dp, q, rack, *args)))[:, 0] / (2 * h)
        np.testing.assert_allclose(exact[:, col], fd, rtol=1e-5, atol=1e-5)


def test_vehicle_cases_balance_the_car():
    """The four corners' forces from one set of accelerations add up to the car's: weight and
    inertia forces, the pitch and roll moments of load transfer."""
    car = dict(mass=300.0, front_weight=0.47, cg_height=300.0, wheelbase=1550.0, track=1200.0,
               front_lateral_transfer=0.55, front_brake=0.65, front_drive=0.0)
    ax, ay, nz = 1.2, 1.4, 1.1
    weight = 300.0 * 9.80665
    corners = {}
    for axle in ("front", "rear"):
        loads_ = CarLoads(**car, axle=axle)
        # a_y > 0: the modelled (left) corner is the outer wheel; the right is the inner one.
        corners[(axle, "outer")] = loads_.case("c", ax, ay, nz, side=1.0)
        corners[(axle, "inner")] = loads_.case("c", ax, -ay, nz, side=1.0)
    fz = {k: c.force[2] + c.centre_force[2] for k, c in corners.items()}
    assert sum(fz.values()) == pytest.approx(nz * weight)
    front = fz[("front", "outer")] + fz[("front", "inner")]
    assert (front - nz * weight * 0.47) * 1550.0 == pytest.approx(weight * ax * 300.0)
    roll = sum((fz[(a, "outer")] - fz[(a, "inner")]) * 1200.0 / 2 for a in ("front", "rear"))
    assert roll == pytest.approx(weight * ay * 300.0)
    # Lateral: the car's W·a_y, towards the turn's centre (the inner side is the outer wheel's
    # inboard, −X for a left outer wheel; the inner wheel as a right corner would point +X too:
    # built here as a left corner with a_y < 0, its X is outboard, i.e. towards the centre).
    lateral = sum(abs(c.force[0]) for c in corners.values())
    assert lateral == pytest.approx(weight * ay)
    brake = sum(c.force[1] for c in corners.values())
    assert brake == pytest.approx(weight * ax)


def test_inboard_brakes_and_drive_act_at_the_wheel_centre():
    car = dict(mass=1500.0, front_weight=0.6, cg_height=500.0, wheelbase=2700.0, track=1550.0,
               front_lateral_transfer=0.6, front_brake=0.7, front_drive=1.0)
    outboard = CarLoads(**car).case("b", 0.9)
    inboard = CarLoads(**car, brakes="inboard").case("b", 0.9)
    assert outboard.force[1] == pytest.approx(inboard.centre_force[1]) and inboard.force[1] == 0
    drive = CarLoads(**car).case("d", -0.4)
    assert drive.force[1] == 0 and drive.centre_force[1] == pytest.approx(-1500 * 9.80665 * 0.4 / 2)


def test_margins_are_the_textbook_formulas():
    """Euler buckling of a pinned tube, yield and the rod ends, from the member's force and its
    length between the analysed points."""
    from dwbopt.problem.load_cases import Section

    layout = read_layout(PUSHROD)
    tube = Section(19.05, 1.245, 205000.0, 460.0, 28000.0)
    r = loads(layout, Grid(np.array([-20.0, 25.0]), np.array([0.0])),
              (LoadCase("kerb", force=(-1500.0, 0.0, 4500.0)),), {"pushrod": tube})
    a = analyze_points(layout, r.analysis.rack, strokes=r.analysis.values["wheel_stroke"])
    d_in = 19.05 - 2 * 1.245
    area = np.pi / 4 * (19.05 ** 2 - d_in ** 2)
    inertia = np.pi / 64 * (19.05 ** 4 - d_in ** 4)
    v = r.values["kerb"]
    for k in range(2):
        ends = [np.array([a[f"{n}_{c}"][k] for c in "xyz"]) for n in ("rod_outboard", "rod_inboard")]
        length = np.linalg.norm(ends[1] - ends[0])
        t = v[r.row("pushrod", "axial_force"), k]
        assert t < 0
        euler = np.pi ** 2 * 205000.0 * inertia / length ** 2
        assert v[r.row("pushrod", "buckling_utilisation"), k] == pytest.approx(-t / euler, rel=1e-12)
        assert v[r.row("pushrod", "yield_utilisation"), k] == pytest.approx(-t / (460.0 * area),
                                                                           rel=1e-12)
        assert v[r.row("pushrod", "rod_end_utilisation"), k] == pytest.approx(-t / 28000.0, rel=1e-12)


def test_a_section_needs_a_whole_tube_or_a_rating():
    from dwbopt.problem.load_cases import Section

    with pytest.raises(ValueError, match="outer_diameter, wall"):
        Section(19.05, 1.2)
    with pytest.raises(ValueError, match="more than the tube's radius"):
        Section(10.0, 6.0, 2e5, 400.0)
    with pytest.raises(ValueError, match="tube .* or a rod_end_rating"):
        Section()
    with pytest.raises(ValueError, match="not a two-force member"):
        loads(read_layout(PUSHROD), Grid(np.array([0.0]), np.array([0.0])),
              (LoadCase("a", force=(0, 0, 1000.0)),), {"lower_arm": Section(rod_end_rating=1e4)})


@pytest.mark.parametrize("which", ["paper", "pushrod", "macpherson"])
def test_condensed_bodies_give_the_full_systems_forces(which):
    """The arm on its two pivots and the rocker condensed to one row each (the default) give
    every force of the whole system, each body's six rows with its pivots' unknowns."""
    import casadi as ca

    from dwbopt.model.statics import solve

    layout = LAYOUTS[which]()
    mech = layout.mechanism
    a = analyze_points(layout, np.array([10.0]), strokes=np.array([15.0]))
    p, q, rack = mech.symbols()
    st = mech.state(p, q, rack)
    path = mech.load_path(st, carriers(layout))
    load = (ca.DM([-1800.0, 700.0, 3500.0]), ca.DM([0.0, -250.0, 0.0]), ca.DM([0.0, 0.0, 3.0e4]))
    # A drop link (the pushrod corner's, on its rocker) pulling with a given 900 N.
    given = {"drop_link": ca.SX(900.0)} if layout.has("anti_roll_bar") else {}
    values = []
    for condense in (True, False):
        s = solve(path, st.contact_point, st.wheel_centre, *load, condense=condense, given=given)
        exprs = ([s.axial[k] for k in sorted(s.axial)] + [s.joints[k] for k in sorted(s.joints)]
                 + [s.pickups[k] for k in sorted(s.pickups)]
                 + [s.pickup_moments[k] for k in sorted(s.pickup_moments)]
                 + [s.spring_per_vertical_load] + list(s.spring_per_given.values()))
        f = ca.Function("f", [p, q, rack], [ca.vertcat(*exprs)])
        values.append(np.asarray(f(layout.params(), a.q[:, 0], 10.0)).ravel())
    np.testing.assert_allclose(values[0], values[1], rtol=1e-10, atol=1e-7)
