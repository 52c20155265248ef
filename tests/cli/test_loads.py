"""``dwbopt loads`` end to end: the long table, the report's peaks, the view, and the load-case
file's errors (one line naming the file and the field, exit code 2)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from dwbopt.analysis.loads import loads
from dwbopt.io.layout_file import read_layout
from dwbopt.io.load_cases_file import read_load_cases
from dwbopt.problem.grid import Grid
from tests.helpers import run_cli, write_file

PUSHROD = "problems/fs_pushrod_corner.yaml"
CASES = "problems/fs_load_cases.yaml"


def test_loads_writes_the_long_table_the_peaks_and_the_view(tmp_path):
    out = tmp_path / "loads"
    code, printed, err = run_cli(["loads", PUSHROD, "--cases", CASES, "--stroke=-20:20:10",
                                  "--rack", "0,10", "--out", str(out)])
    assert code == 0, err
    with open(out / "loads.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["case", "wheel_stroke_mm", "rack_stroke_mm", "member", "quantity",
                             "value", "unit"]
    cases = {r["case"] for r in rows}
    assert cases == {"bump_3g", "braking_1g6", "cornering_1g8", "brake_and_turn", "acceleration",
                     "kerb_strike"}
    spring = [float(r["value"]) for r in rows if (r["member"], r["quantity"]) == ("spring", "axial_force")]
    assert len(spring) == 6 * 5 * 2 and max(spring) < 0      # always compressed
    # The report's peak compression of the pushrod is the table's smallest pushrod value.
    pushrod = [(float(r["value"]), r) for r in rows
               if (r["member"], r["quantity"]) == ("pushrod", "axial_force")]
    low, where = min(pushrod, key=lambda t: t[0])
    report = (out / "report.md").read_text()
    line = next(ln for ln in report.splitlines() if ln.startswith("| pushrod |"))
    assert f"{low:.1f}" in line and where["case"] in line
    assert "equal shares" in report     # the lower arm carries the rod: the convention is said
    assert (out / "loads_view.png").stat().st_size > 10_000
    assert "largest member force" in printed


def test_the_shipped_cases_match_the_hand_conversion():
    """The file's vehicle cases as forces: 290 kg, 47 % front, from the layout's CG height
    (280 mm), wheelbase (1530 mm) and brake split (0.65)."""
    layout = read_layout(PUSHROD)
    cases = {c.name: c for c in read_load_cases(CASES, layout, track=1200.0).cases}
    w = 290 * 9.80665
    assert cases["bump_3g"].force == pytest.approx((0, 0, 3 * w * 0.47 / 2))
    braking = cases["braking_1g6"]
    assert braking.force[2] == pytest.approx((w * 0.47 + w * 1.6 * 280 / 1530) / 2)
    assert braking.force[1] == pytest.approx(w * 1.6 * 0.65 / 2)
    corner = cases["cornering_1g8"]
    fz = w * 0.47 / 2 + 0.52 * w * 1.8 * 280 / 1200
    assert corner.force[2] == pytest.approx(fz)
    assert corner.force[0] == pytest.approx(-w * 1.8 * 0.47 * fz / (w * 0.47)), "inboard, by load"
    assert cases["kerb_strike"].force == (-1500.0, 0.0, 4500.0)


@pytest.mark.parametrize(("text", "field", "words"), [
    ("cases: {a: {at: hub, force: [0, 0, 1]}}", "cases.a.at", "contact_patch or wheel_centre"),
    ("cases: {a: {at: contact_patch, force: [0, 1]}}", "cases.a.force", "3 numbers"),
    ("cases: {a: {at: contact_patch}}", "cases.a", "missing key 'force'"),
    ("cases: {a: {lateral_g: 1.5}}", "cases", "needs a 'vehicle:' block"),
    ("vehicle: {mass: 300}\ncases: {a: {lateral_g: 1.5}}", "vehicle", "front_weight"),
    ("vehicle: {mass: 300, front_weight: 1.4, front_lateral_transfer: 0.5}\n"
     "cases: {a: {lateral_g: 1.5}}", "vehicle.front_weight", "within [0, 1]"),
    ("vehicle: {mass: 300, front_weight: 0.4, front_lateral_transfer: 0.5}\n"
     "cases: {a: {lateral_g: 15}}", "cases.a.lateral_g", "in g"),
    ("cases: {a: {lateral_g: 1, force: [0, 0, 1]}}", "cases.a.force", "unknown key"),
    ("cases: []", "cases", "mapping of named cases"),
])
def test_bad_load_case_files_name_the_field(tmp_path, text, field, words):
    path = write_file(tmp_path, text, "cases.yaml")
    code, _, err = run_cli(["loads", PUSHROD, "--cases", str(path), "--out", str(tmp_path / "o")])
    assert code == 2
    assert err.count("\n") == 1 and str(path) in err and field in err and words in err, err
    assert not (tmp_path / "o").exists()


def test_a_layout_without_a_damper_is_refused(tmp_path):
    path = write_file(tmp_path, "cases: {a: {at: contact_patch, force: [0, 0, 1000]}}", "c.yaml")
    code, _, err = run_cli(["loads", "problems/five_link_rear.yaml", "--cases", str(path),
                            "--out", str(tmp_path / "o")])
    assert code == 2 and "nothing holds the wheel's stroke" in err and err.count("\n") == 1


def test_states_that_do_not_assemble_are_reported_and_exit_1(tmp_path):
    path = write_file(tmp_path, "cases: {a: {at: wheel_centre, force: [0, 0, 1000]}}", "c.yaml")
    code, _, err = run_cli(["loads", PUSHROD, "--cases", str(path), "--stroke", "0,400",
                            "--out", str(tmp_path / "o"), "--no-plots"])
    assert code == 1 and "cannot assemble" in err
    report = (tmp_path / "o" / "report.md").read_text()
    assert "do not assemble" in report


def test_loads_scale_with_the_load():
    """Statics is linear: twice the load, twice every force."""
    from dwbopt.problem.load_cases import LoadCase

    layout = read_layout(PUSHROD)
    one, two = (LoadCase(n, force=(-800.0 * k, 300.0 * k, 2000.0 * k), moment=(0, 0, 5e3 * k))
                for n, k in (("one", 1.0), ("two", 2.0)))
    r = loads(layout, Grid(np.array([-10.0, 15.0]), np.array([0.0])), (one, two))
    keep = [i for i, (_, q, _) in enumerate(r.names) if q not in ("force", "moment")]
    np.testing.assert_allclose(r.values["two"][keep], 2 * r.values["one"][keep], rtol=1e-12,
                               atol=1e-9)


@pytest.mark.parametrize(("members", "field", "words"), [
    ("{nope: {rod_end_rating: 1000}}", "members.nope", "unknown key"),
    ("{pushrod: {outer_diameter: 19, wall: 1}}", "members.pushrod", "needs outer_diameter, wall"),
    ("{pushrod: {rod_end_rating: -5}}", "members.pushrod.rod_end_rating", "greater than zero"),
])
def test_bad_member_sections_name_the_field(tmp_path, members, field, words):
    path = write_file(tmp_path, "cases: {a: {at: contact_patch, force: [0, 0, 1000]}}\n"
                      f"members: {members}\n", "cases.yaml")
    code, _, err = run_cli(["loads", PUSHROD, "--cases", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and field in err and words in err and err.count("\n") == 1, err


def test_default_sections_cover_every_member_but_the_spring():
    layout = read_layout(PUSHROD)
    from dwbopt.analysis.loads import carriers, member_names

    members = member_names(layout.mechanism, carriers(layout))
    sections = dict(read_load_cases(CASES, layout, 1200.0, members).sections)
    assert set(sections) == set(members) - {"spring"}
    assert sections["pushrod"].rod_end_rating == 28000 and sections["upper_front_leg"].wall == 0.889


def test_vectors_in_a_teams_frame(tmp_path):
    """With --frame iso8855 (X forward, Y left, Z up) each vector is turned, and the rest is
    as in dwbopt's frame."""
    cases = write_file(tmp_path, "cases: {a: {at: contact_patch, force: [-1000, 400, 3000], "
                       "moment: [0, 0, 20000]}}", "c.yaml")
    tables = {}
    for frame in ("dwbopt", "iso8855"):
        code, _, err = run_cli(["loads", PUSHROD, "--cases", str(cases), "--stroke", "0,10",
                                "--frame", frame, "--out", str(tmp_path / frame), "--no-plots"])
        assert code == 0, err
        with open(tmp_path / frame / "loads.csv", newline="", encoding="utf-8") as fh:
            tables[frame] = {(r["wheel_stroke_mm"], r["member"], r["quantity"]): float(r["value"])
                             for r in csv.DictReader(fh)}
    ours, iso = tables["dwbopt"], tables["iso8855"]
    for (s, m, q), v in ours.items():
        if q in ("force_x", "moment_x"):
            kind = q[:-2]
            assert iso[(s, m, f"{kind}_x")] == pytest.approx(-ours[(s, m, f"{kind}_y")], abs=1e-6)
            assert iso[(s, m, f"{kind}_y")] == pytest.approx(ours[(s, m, f"{kind}_x")], abs=1e-6)
            assert iso[(s, m, f"{kind}_z")] == pytest.approx(ours[(s, m, f"{kind}_z")], abs=1e-6)
        elif q[-2:] not in ("_y", "_z"):
            assert iso[(s, m, q)] == pytest.approx(v, abs=1e-6)
    assert "iso8855 frame" in (tmp_path / "iso8855" / "report.md").read_text()


def test_loads_in_roll(tmp_path):
    """``--roll``: the roll points after the stroke × rack states, a ``roll_deg`` column, the
    drop link's force from the bar's twist (zero at zero roll and at the stroke states), the
    figure of the forces over roll; a bar without a rate is refused, naming the field."""
    out = tmp_path / "roll"
    code, _, err = run_cli(["loads", PUSHROD, "--cases", CASES, "--stroke=-10:10:10",
                            "--roll=-2:2:2", "--out", str(out)])
    assert code == 0, err
    with open(out / "loads.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[:4] == ["case", "wheel_stroke_mm", "rack_stroke_mm", "roll_deg"]
    drop = [r for r in rows if (r["case"], r["member"], r["quantity"])
            == ("bump_3g", "drop_link", "axial_force")]
    assert [r["roll_deg"] for r in drop] == ["", "", "", "-2", "0", "2"]
    values = [float(r["value"]) for r in drop]
    assert values[:3] == [0.0, 0.0, 0.0] and abs(values[4]) < 1e-6
    assert values[3] > 500 and values[5] < -500    # odd in roll: the bar resists both ways
    assert float(next(r for r in drop if r["roll_deg"] == "2")["wheel_stroke_mm"]) > 15
    assert (out / "loads_roll.png").stat().st_size > 0
    assert "body roll -2 to 2°" in (out / "report.md").read_text()
    no_rate = write_file(tmp_path, open(PUSHROD).read().replace(", rate: 8000", ""))
    code, _, err = run_cli(["loads", str(no_rate), "--cases", CASES, "--roll=1",
                            "--out", str(tmp_path / "x")])
    assert code == 2 and "corner.anti_roll_bar.rate" in err and len(err.strip().splitlines()) == 1, err
