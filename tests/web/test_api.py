"""The web app's API through Starlette's test client: the token, the folder, the body size and
the rate are enforced; what it computes is what the command line computes."""

from __future__ import annotations

import csv
import shutil

import numpy as np
import pytest
from starlette.testclient import TestClient

from dwbopt.web.app import MAX_BODY, RATE, create_app
from tests.helpers import run_cli

from .conftest import served_copy

TOKEN = "test-token"


@pytest.fixture
def client(folder):
    with TestClient(create_app(folder, TOKEN, plots=False)) as c:
        c.headers["X-Token"] = TOKEN
        yield c


def test_requests_without_the_token_are_refused(folder):
    with TestClient(create_app(folder, TOKEN)) as c:
        assert c.get("/api/files").status_code == 403
        assert c.get("/api/files", headers={"X-Token": "wrong"}).status_code == 403
        assert c.post("/api/layout", json={"path": "fs_front_axle.yaml"}).status_code == 403
        ok = c.get(f"/api/files?token={TOKEN}")
        assert ok.status_code == 200
        assert ok.json() == {"layouts": ["fs_front_axle.yaml", "fs_pushrod_corner.yaml"],
                             "problems": ["fs_pushrod_design.yaml"]}
        assert c.get("/").status_code == 200     # the page itself holds no data


def test_paths_outside_the_folder_are_refused(client, folder, tmp_path):
    outside = tmp_path / "secret.yaml"
    shutil.copy("problems/fs_front_axle.yaml", outside)
    for path in ("../secret.yaml", str(outside), "/etc/passwd"):
        r = client.post("/api/layout", json={"path": path})
        assert r.status_code == 400 and "outside the folder" in r.json()["error"], path
    (folder / "link.yaml").symlink_to(outside)      # a link inside that leads out
    r = client.post("/api/layout", json={"path": "link.yaml"})
    assert r.status_code == 400 and "outside the folder" in r.json()["error"]
    # A problem whose start lies outside: its text is checked, the file is not read.
    text = (folder / "fs_pushrod_design.yaml").read_text().replace(
        "start: fs_pushrod_corner.yaml", f"start: {outside}")
    r = client.post("/api/problem", json={"path": "fs_pushrod_design.yaml", "text": text})
    assert r.status_code == 400 and "outside the folder" in r.json()["error"]
    r = client.post("/api/save", json={"path": "../escape.yaml", "text": "name: x"})
    assert r.status_code == 400 and not (tmp_path / "escape.yaml").exists()


def test_oversized_bodies_and_floods_are_refused(client):
    r = client.post("/api/layout", content=b"x" * (MAX_BODY + 1),
                    headers={"content-type": "application/json"})
    assert r.status_code == 413
    codes = [client.get("/api/jobs/none").status_code for _ in range(RATE + 5)]
    assert codes.count(404) <= RATE and 429 in codes


def test_bad_input_is_one_line_naming_the_field(client):
    r = client.post("/api/curves", json={"path": "fs_front_axle.yaml",
                                         "hardpoints": {"lower_ball_joint": [1, 2]}})
    assert r.status_code == 400 and "hardpoints.lower_ball_joint" in r.json()["error"]
    r = client.post("/api/curves", json={"path": "fs_front_axle.yaml", "quantities": ["toes"]})
    assert r.status_code == 400 and "not a characteristic" in r.json()["error"]
    r = client.post("/api/layout", json={"path": "fs_front_axle.yaml", "text": "corner: [1"})
    assert r.status_code == 400 and "not valid YAML" in r.json()["error"]
    assert "\n" not in r.json()["error"]


def test_an_edited_layouts_curves_are_dwbopt_analyze_of_its_file(client, tmp_path):
    """The server's analysis of an edited layout equals ``dwbopt analyze`` of the layout file
    the page downloads for that edit (to 1e-9)."""
    edit = {"tie_rod_inner": [228.0, 71.0, 168.5], "upper_ball_joint": [547.0, 20.0, 388.0]}
    strokes, racks = np.linspace(-30, 30, 61), [0.0, 15.0, 30.0]
    quantities = ["toe_change", "camber", "caster_trail", "roll_centre_height", "ackermann"]
    r = client.post("/api/curves", json={"path": "fs_front_axle.yaml", "hardpoints": edit,
                                         "strokes": strokes.tolist(), "racks": racks,
                                         "quantities": quantities})
    assert r.status_code == 200, r.text
    served = r.json()
    assert served["server_ms"] > 0 and not served["failures"]
    layout_file = tmp_path / "edited.yaml"
    layout_file.write_bytes(client.post("/api/export", json={
        "path": "fs_front_axle.yaml", "hardpoints": edit, "format": "yaml"}).content)
    code, _, err = run_cli(["analyze", str(layout_file), "--stroke=-30:30:1", "--rack", "0,15,30",
                            "--out", str(tmp_path / "a"), "--no-plots"])
    assert code == 0, err
    with open(tmp_path / "a" / "characteristics.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    column = {"toe_change": "toe_change_deg", "camber": "camber_deg",
              "caster_trail": "caster_trail_mm", "roll_centre_height": "roll_centre_height_mm"}
    for name in column:
        for k, rack in enumerate(racks):
            cli = [float(row[column[name]]) if row[column[name]] else np.nan
                   for row in rows if float(row["rack_stroke_mm"]) == rack]
            web = [np.nan if v is None else v for v in served["values"][name][k]]
            np.testing.assert_allclose(web, cli, atol=1e-9, rtol=1e-9, err_msg=f"{name} rack {rack}")
    # Ackermann at stroke 0 against the steering sweep's (axle.csv, over the rack).
    with open(tmp_path / "a" / "axle.csv", newline="") as fh:
        axle = {float(row["rack_stroke_mm"]): row["ackermann_pct"] for row in csv.DictReader(fh)}
    for k, rack in enumerate(racks[1:], start=1):
        # (the CSV prints 10 digits)
        assert served["values"]["ackermann"][k][30] == pytest.approx(float(axle[rack]), rel=1e-9)
    assert served["values"]["ackermann"][0][30] is None          # undefined straight ahead
    # And the edit took: the file's own curve differs.
    plain = client.post("/api/curves", json={"path": "fs_front_axle.yaml", "quantities": ["toe_change"],
                                             "strokes": strokes.tolist(), "racks": racks}).json()
    assert abs(plain["values"]["toe_change"][0][0] - served["values"]["toe_change"][0][0]) > 1e-3


def test_the_scene_is_both_corners_at_the_state(client):
    """The 3-D view's points: the left corner's are the analysis' at the state, the right
    corner's its mirror image (X negated), and in roll the wheels take opposite strokes."""
    from dwbopt.analysis.analyze import analyze_points
    from dwbopt.io.layout_file import read_layout

    s = client.post("/api/scene", json={"path": "fs_front_axle.yaml", "stroke": 12, "rack": 8}).json()
    left, right = s["corners"]
    a = analyze_points(read_layout("problems/fs_front_axle.yaml"), np.array([8.0]),
                       strokes=np.array([12.0]))
    for name in ("lower_ball_joint", "upper_ball_joint", "wheel_centre", "tie_rod_inner"):
        np.testing.assert_allclose(left["points"][name], [a[f"{name}_{c}"][0] for c in "xyz"],
                                   atol=1e-9)
    assert left["side"] == "left" and right["side"] == "right"
    assert right["points"]["lower_front_pivot"][0] == -left["points"]["lower_front_pivot"][0]
    assert {m["part"] for m in left["members"]} >= {"lower arm", "upper arm", "tie rod", "upright"}
    assert len(left["construction"]) == 3 and len(left["wheel"]) == 4 * 73
    # The side view's construction meets at its instant centre, in the contact point's plane.
    side = analyze_points(read_layout("problems/fs_front_axle.yaml"), np.array([8.0]),
                          strokes=np.array([12.0]), quantities=("side_view_ic_y", "side_view_ic_z"))
    assert len(left["side_construction"]) == 3
    for _, ic in left["side_construction"]:
        np.testing.assert_allclose(ic, [left["points"]["contact_point"][0], side["side_view_ic_y"][0],
                                        side["side_view_ic_z"][0]], atol=1e-9)
    rolled = client.post("/api/scene", json={"path": "fs_front_axle.yaml", "roll": 2}).json()
    strokes = [c["stroke"] for c in rolled["corners"]]
    assert strokes[0] < -10 and strokes[1] > 10        # left rises, right compresses


def test_downloads_in_a_chosen_frame(client, tmp_path):
    from dwbopt.io.hardpoint_table import read_table

    r = client.post("/api/export", json={"path": "fs_pushrod_corner.yaml", "format": "xlsx",
                                         "frame": "sae", "hardpoints": {"rod_inboard": [270, 15, 432]}})
    assert r.status_code == 200 and "fs-pushrod-corner.xlsx" in r.headers["content-disposition"]
    path = tmp_path / "t.xlsx"
    path.write_bytes(r.content)
    back = read_table(path)
    np.testing.assert_allclose(back.hardpoints["rod_inboard"], [270, 15, 432], atol=1e-9)
    assert back.actuation.bar_rate == 8000
    r = client.post("/api/export", json={"path": "fs_pushrod_corner.yaml", "format": "csv",
                                         "frame": "nope"})
    assert r.status_code == 400 and "frame" in r.json()["error"]


def test_a_saved_file_is_checked_first_and_written_whole(client, folder):
    text = (folder / "fs_front_axle.yaml").read_text()
    copy = text.replace("name: fs-front-axle", "name: copy")
    r = client.post("/api/save", json={"path": "copy.yaml", "text": copy})
    assert r.status_code == 200 and (folder / "copy.yaml").read_text().count("name: copy") == 1
    r = client.post("/api/save", json={"path": "copy.yaml", "text": "name: broken\ncorner: {}"})
    assert r.status_code == 400 and "name: copy" in (folder / "copy.yaml").read_text()
    assert not list(folder.glob("*.tmp"))


@pytest.mark.slow
def test_solves_from_two_tabs_run_apart_and_one_is_cancelled(client, folder):
    """Two solves at once (two tabs): each its own process and folder, both verified, their
    report files served; a third, cancelled, ends as cancelled."""
    import time

    ids = [client.post("/api/run/solve", json={"path": "fs_pushrod_design.yaml"}).json()["job"]
           for _ in range(2)]
    assert len(set(ids)) == 2
    states = {}
    deadline = time.time() + 240
    while time.time() < deadline and len(states) < 2:
        for i in ids:
            j = client.get(f"/api/jobs/{i}").json()
            if j["state"] != "running":
                states[i] = j
        time.sleep(0.5)
    for i, j in states.items():
        assert j["state"] == "done", j["log"]
        assert j["result"]["verified"] and j["result"]["binding"]
        assert any(kind == "progress" for kind, _ in j["log"])
        page = client.get(f"/api/report/{i}/report.html")
        assert page.status_code == 200 and "fs-pushrod-design" in page.text
    assert client.get(f"/api/report/{ids[0]}/../../fs_front_axle.yaml").status_code == 404
    third = client.post("/api/run/solve", json={"path": "fs_pushrod_design.yaml"}).json()["job"]
    assert client.delete(f"/api/jobs/{third}").json()["state"] == "cancelled"


def _finished(client, job: str, seconds: float = 300.0) -> dict:
    import time

    deadline = time.time() + seconds
    while time.time() < deadline:
        j = client.get(f"/api/jobs/{job}").json()
        if j["state"] != "running":
            return j
        time.sleep(0.5)
    raise AssertionError(f"job {job} still running after {seconds} s")


@pytest.fixture
def studies(tmp_path):
    root = served_copy(tmp_path / "studies", "mori2014_zero_offset.yaml", "mori2014_offset.yaml",
                       "mori2014_pareto.yaml", "mori2014_offset_redesign.yaml",
                       "fs_front_axle.yaml", "fs_fvsa_two_ways.yaml")
    with TestClient(create_app(root, TOKEN, plots=False)) as c:
        c.headers["X-Token"] = TOKEN
        yield c, root


@pytest.mark.slow
def test_explore_and_pareto_from_the_page(studies):
    """An explore run (its starts on a local Dask cluster, in the job's process) finds the
    two-optimum problem's optima; a Pareto run traces the paper's front; both write their
    command's folder under the served folder's results/."""
    client, root = studies
    job = client.post("/api/run/explore", json={"path": "fs_fvsa_two_ways.yaml", "starts": 7}).json()["job"]
    j = _finished(client, job)
    assert j["state"] == "done", j["log"]
    r = j["result"]
    assert r["kind"] == "explore" and len(r["optima"]) >= 2 and r["verified"], r["optima"]
    assert sum(o["starts"] for o in r["optima"]) == 8
    folder = next((root / "results").glob("web-fs_fvsa_two_ways-explore-*"))
    assert (folder / "optima.csv").is_file() and (folder / "best" / "solution.yaml").is_file()
    job = client.post("/api/run/pareto", json={"path": "mori2014_pareto.yaml", "points": 4}).json()["job"]
    j = _finished(client, job)
    assert j["state"] == "done", j["log"]
    r = j["result"]
    kept = sorted((p for p in r["points"] if p["kept"]), key=lambda p: p["goal_b"])
    assert len(kept) >= 2 and r["between"] == ["bump_steer", "camber"]
    # A front: as goal B is allowed more, goal A gets no worse.
    assert all(a["goal_a"] >= b["goal_a"] - 1e-9 for a, b in zip(kept, kept[1:], strict=False))
    assert client.get(f"/api/report/{job}/report.html").status_code == 200
    bad = client.post("/api/run/pareto", json={"path": "fs_fvsa_two_ways.yaml"}).json()["job"]
    j = _finished(client, bad)
    assert j["state"] == "failed" and "pareto" in j["log"][-1][1]
    assert client.post("/api/run/explore", json={"path": "fs_fvsa_two_ways.yaml",
                                                 "starts": 10**6}).status_code == 400


def test_the_problem_form_writes_the_yaml_the_command_line_reads(client, folder):
    """The form's boxes, targets and constraints applied to the problem's YAML: the new text
    is a problem file the reader takes, with the edits and every other block as it was."""
    from dwbopt.io.problem_file import read_problem

    r = client.post("/api/problem", json={"path": "fs_pushrod_design.yaml"}).json()
    form = r["form"]
    assert form["design"][0] == {"name": "rod_inboard.x", "lower": 245.0, "upper": 305.0}
    assert form["targets"][1] == {"quantity": "arb_ratio", "target": -0.4, "stroke": 0, "weight": 10000}
    form["design"][0]["upper"] = 300.0
    form["design"].pop()                                   # tie_rod_inner.z fixed again
    form["targets"][0]["weight"] = "5000"
    form["constraints"].append({"quantity": "caster_trail", "stroke": "[0, 10]", "min": "1", "max": ""})
    r = client.post("/api/problem/form", json={"path": "fs_pushrod_design.yaml", **form})
    assert r.status_code == 200, r.text
    text = r.json()["text"]
    assert "- {quantity: caster_trail, stroke: [0, 10], min: 1}" in text
    new = read_problem(folder / "fs_pushrod_design.yaml", text)
    old = read_problem(folder / "fs_pushrod_design.yaml")
    assert [f.name for f in new.free] == [f.name for f in old.free][:-1]
    assert new.free[0].upper == 300.0 and new.targets[0].weight == 5000.0
    assert new.constraints[-1].lower == 1.0 and new.constraints[-1].selection.stroke == (0.0, 10.0)
    assert new.grid == old.grid and dict(new.solver) == dict(old.solver)
    bad = dict(form, constraints=[{"quantity": "caster_trial", "min": "1"}])
    r = client.post("/api/problem/form", json={"path": "fs_pushrod_design.yaml", **bad})
    error = r.json()["error"]
    assert r.status_code == 400 and "constraints.0" in error and "caster_trail" in error


def test_serve_refuses_bad_input_in_one_line(tmp_path):
    code, _, err = run_cli(["serve", str(tmp_path / "nowhere"), "--no-browser"])
    assert code == 2 and "neither a file nor a folder" in err and len(err.strip().splitlines()) == 1
    code, _, err = run_cli(["serve", str(tmp_path), "--port", "70000", "--no-browser"])
    assert code == 2 and "--port" in err
    code, _, err = run_cli(["serve", "problems/fs_load_cases.yaml", "--screenshots", str(tmp_path)])
    assert code == 2 and "fs_load_cases.yaml" in err


def test_an_axle_curve_where_a_state_does_not_assemble_is_null_not_an_error(client):
    """Beyond the arm's travel a state does not assemble: the corner's curves are null there,
    an axle quantity (both wheels needed at every state) null throughout, the failure named."""
    r = client.post("/api/curves", json={"path": "fs_front_axle.yaml", "racks": [0, 30],
                                         "strokes": [-300, 0, 300],
                                         "quantities": ["ackermann", "toe_change"]})
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["values"]["toe_change"][0][1] == 0.0 and out["values"]["toe_change"][0][2] is None
    assert out["values"]["ackermann"] == [[None] * 3, [None] * 3]
    assert "beyond the lower arm's travel" in out["failures"][0]


def test_packaging_in_the_curves_and_the_scene(tmp_path):
    """With envelopes the page may plot a clearance (the analysis' own values) and its 3-D view
    draws the envelopes and the least clearance's pair, the same as ``dwbopt analyze``'s."""
    from dwbopt.analysis.analyze import analyze
    from dwbopt.analysis.clearance import pair_minima, with_values
    from dwbopt.io.layout_file import read_layout
    from dwbopt.problem.grid import Grid

    folder = served_copy(tmp_path / "served", "fs_rim_corner.yaml")
    with TestClient(create_app(folder, TOKEN, plots=False)) as c:
        c.headers["X-Token"] = TOKEN
        listed = c.post("/api/layout", json={"path": "fs_rim_corner.yaml"}).json()
        assert "clearance.tie_rod.rim" in [q["name"] for q in listed["quantities"]]
        r = c.post("/api/curves", json={"path": "fs_rim_corner.yaml", "strokes": [-20, 0, 30],
                                        "racks": [-30, 0], "quantities": ["clearance.tie_rod.rim"]})
        assert r.status_code == 200, r.text
        got = np.array(r.json()["values"]["clearance.tie_rod.rim"])
        s = c.post("/api/scene", json={"path": "fs_rim_corner.yaml", "stroke": 30, "rack": -30}).json()
    layout = read_layout("problems/fs_rim_corner.yaml")
    grid = Grid([-20.0, 0.0, 30.0], [-30.0, 0.0])
    want = with_values(layout, analyze(layout, grid), ("clearance.tie_rod.rim",))
    np.testing.assert_allclose(got.ravel(), want.values["clearance.tie_rod.rim"], atol=1e-8)
    left = s["corners"][0]
    assert len(left["envelopes"]) >= 2                 # the rim's two edges at least
    at = analyze(layout, Grid([30.0], [-30.0]))
    least = min(pair_minima(layout, at), key=lambda m: m.clearance)
    assert left["nearest"]["label"].startswith(f"{least.pair[0]} – {least.pair[1]}")
    np.testing.assert_allclose(left["nearest"]["points"][0], least.on_first, atol=1e-9)
