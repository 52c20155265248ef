"""Hardpoint tables for CAD: the frames, the other tools' point names, exact round trips and
free coordinates rounded into their packaging box."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from dwbopt.analysis.analyze import analyze
from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.hardpoint_table import read_table, table, write_table
from dwbopt.io.layout_file import inside, layout_yaml, read_layout
from dwbopt.model.parameters import CORNER
from dwbopt.problem.grid import Grid
from tests.helpers import run_cli, write_file

LOTUS = Path(__file__).resolve().parent.parent / "fixtures" / "lotus"
DESIGN = [f.offset + i for f in CORNER.design_fields() for i in range(f.size)] + [
    CORNER.index("side"), *range(CORNER.field("rack_axis").offset, CORNER.field("rack_axis").offset + 3)]


@pytest.mark.parametrize("suffix", [".csv", ".xlsx", ".yaml"])
@pytest.mark.parametrize("frame", ["dwbopt", "iso8855", "sae", "lotus"])
def test_a_round_trip_is_exact(tmp_path, suffix, frame):
    for source in (example("mori2014_offset.yaml"), example("fs_front_axle.yaml")):
        layout = read_layout(source)
        for corner in (layout, layout.mirrored(), layout.replace(rack_axis=(1.0, 0.1, 0.05))):
            path = tmp_path / f"t{suffix}"
            write_table(corner, path, frame, (12.5, -40.0, 7.0), decimals=12)
            back = read_table(path)
            np.testing.assert_allclose(back.params()[DESIGN], corner.params()[DESIGN], atol=1e-9)
            assert back.side == corner.side


def test_the_axis_maps(offset):
    joint = offset.hardpoints["lower_ball_joint"]            # [700, 10, -100]: X left, Y rear
    expect = {"dwbopt": [700, 10, -100], "iso8855": [-10, 700, -100], "sae": [-10, -700, 100],
              "lotus": [10, -700, -100]}
    for frame, xyz in expect.items():
        assert table(offset, frame)["points"]["lower_ball_joint"] == xyz
    moved = table(offset, "iso8855", origin=(100, 0, 0))["points"]["lower_ball_joint"]
    assert moved == [-10, 600, -100] and list(joint) == [700, 10, -100]


def _lotus_points() -> list[tuple[str, str, list[float]]]:
    """(number, name, [x, y, z]) of the Lotus report's point table, parsed from its text."""
    text = (LOTUS / "front_type1_report.txt").read_text(encoding="ascii")
    out = []
    for m in re.finditer(r"^\s*(-?\d+\.\d+)\s+(-?\d+\.\d+)\s+(-?\d+\.\d+)\s+POINT \(\s*(\d+) \) = (.+?)\s*$",
                         text, flags=re.M):
        out.append((m.group(4), m.group(5), [float(m.group(i)) for i in (1, 2, 3)]))
    return out


@pytest.mark.parametrize("by", ["number", "name"])
def test_a_lotus_point_table_imports_as_the_hand_written_fixture(tmp_path, by):
    rows = ["point,x_mm,y_mm,z_mm"] + [f"{num if by == 'number' else name},{x},{y},{z}"
                                        for num, name, (x, y, z) in _lotus_points()]
    rows += ["", "key,value", "frame,lotus", "tire_radius,270"]
    path = write_file(tmp_path, "\n".join(rows) + "\n", "lotus.csv")
    imported = read_table(path)
    fixture = read_layout(LOTUS / "front_type1.yaml")
    assert imported.side == "right" and imported.static_camber == 0 and imported.static_toe == 0
    grid = Grid([-37.5, 0.0, 37.5], [-20.0, 0.0])
    a = analyze(imported.replace(conventions=fixture.conventions, vehicle=fixture.vehicle), grid)
    b = analyze(fixture, grid)
    for name in b.quantities:
        np.testing.assert_allclose(a[name], b[name], atol=1e-9, err_msg=name)


def test_open_kinematics_names_in_the_iso_frame(tmp_path, offset):
    names = {"lower_front_pivot": "LOWER_WISHBONE_INBOARD_FRONT",
             "lower_rear_pivot": "LOWER_WISHBONE_INBOARD_REAR",
             "lower_ball_joint": "LOWER_WISHBONE_OUTBOARD",
             "upper_front_pivot": "UPPER_WISHBONE_INBOARD_FRONT",
             "upper_rear_pivot": "UPPER_WISHBONE_INBOARD_REAR",
             "upper_ball_joint": "UPPER_WISHBONE_OUTBOARD", "tie_rod_outer": "TRACKROD_OUTBOARD",
             "tie_rod_inner": "TRACKROD_INBOARD", "wheel_centre": "WHEEL_CENTER"}
    data = table(offset, "iso8855")
    points = {names.get(k, k): v for k, v in data["points"].items()
              if k not in ("spindle_point", "damper_body", "damper_arm")}
    path = write_file(tmp_path, yaml.safe_dump({"points": points, "meta": {"frame": "iso8855"},
                                                "wheel": data["wheel"]}), "ok.yaml")
    back = read_table(path)
    np.testing.assert_allclose(back.wheel_centre, offset.wheel_centre, atol=1e-9)
    a, b = analyze(back, Grid([-40.0, 40.0], [0.0])), analyze(offset, Grid([-40.0, 40.0], [0.0]))
    np.testing.assert_allclose(a["toe"], b["toe"], atol=1e-9)


def test_rounding_stays_inside_the_packaging_box():
    assert inside(604.996, 525, 605, 2) == 605.0
    assert inside(605.0000004, 525, 605, 2) == 605.0
    assert inside(525.004, 525.005, 605, 2) == 525.01
    assert inside(330.12345678, 300, 400, 3) == 330.123


def test_a_solution_is_written_rounded_into_its_box(tmp_path):
    code, _, err = run_cli(["solve", str(example("fs_fvsa_two_ways.yaml")), "--no-plots", "--quiet",
                            "--out", str(tmp_path / "s")])
    assert code == 0, err
    solved = read_layout(tmp_path / "s" / "solution.yaml")
    lo, hi = solved.packaging["upper_front_pivot.z"]
    z = solved.coordinate("upper_front_pivot.z")
    assert lo <= z <= hi and round(z, 6) == z
    code, out, err = run_cli(["export", str(tmp_path / "s" / "solution.yaml"), "--to",
                              str(tmp_path / "cad.csv"), "--decimals", "1"])
    assert code == 0 and "rounded into their packaging box" in out, err
    text = (tmp_path / "cad.csv").read_text()
    row = next(r for r in text.splitlines() if r.startswith("upper_front_pivot,"))
    assert lo <= float(row.split(",")[3]) <= hi
    # An existing file needs --force; an unknown point is named.
    code, _, err = run_cli(["export", str(tmp_path / "s" / "solution.yaml"), "--to",
                            str(tmp_path / "cad.csv")])
    assert code == 2 and "--force" in err
    bad = write_file(tmp_path, "point,x_mm,y_mm,z_mm\nknuckle_top,1,2,3\n", "bad.csv")
    code, _, err = run_cli(["import", str(bad), "--to", str(tmp_path / "x.yaml")])
    assert code == 2 and "knuckle_top" in err and not (tmp_path / "x.yaml").exists()
    assert "packaging" in layout_yaml(solved)


@pytest.mark.parametrize("suffix", [".csv", ".xlsx", ".yaml"])
def test_the_vehicle_and_conventions_survive_export_and_import(tmp_path, suffix):
    from dwbopt.analysis.axle import analyze_with_axle

    layout = read_layout(example("fs_front_axle.yaml"))
    layout = layout.replace(conventions=dataclasses.replace(layout.conventions, ackermann="mean_steer"))
    assert layout.vehicle.wheelbase is not None and not layout.conventions.is_default
    path = tmp_path / f"t{suffix}"
    write_table(layout, path, "iso8855", decimals=12)
    back = read_table(path)
    assert back.vehicle == layout.vehicle and back.conventions == layout.conventions
    # So the quantities that need the car come back too: Ackermann and anti-dive.
    grid = Grid([0.0], [10.0])
    a, b = analyze_with_axle(layout, grid, True), analyze_with_axle(back, grid, True)
    for name in ("ackermann", "anti_dive", "caster_trail"):
        assert np.isfinite(a[name][0]) and b[name][0] == pytest.approx(a[name][0], abs=1e-9), name


def test_a_rocker_given_as_a_pivot_and_an_axis_direction(tmp_path):
    """As teams give it: one pivot point and the axis direction (in the table's frame)."""
    layout = read_layout(example("fs_pushrod_corner.yaml"))
    path = tmp_path / "t.csv"
    write_table(layout, path, "iso8855", decimals=12)
    hp = layout.hardpoints
    axis = (hp["rocker_axis_b"] - hp["rocker_axis_a"]) * 3.7       # any length, its direction
    iso = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    pivot = hp["rocker_axis_a"] + 0.25 * (hp["rocker_axis_b"] - hp["rocker_axis_a"])  # on the axis
    lines = [line for line in path.read_text().splitlines()
             if not line.startswith(("rocker_axis_a", "rocker_axis_b"))]
    at = lines.index("")
    lines.insert(at, "bellcrank pivot," + ",".join(f"{v:.12f}" for v in iso @ pivot))
    lines.append("rocker_axis," + ",".join(f"{v:.12f}" for v in iso @ axis))
    path.write_text("\n".join(lines) + "\n")
    back = read_table(path)
    # The actuation's settings ride along: the spring's and the bar's rates.
    assert back.actuation == layout.actuation and back.actuation.bar_rate == 8000
    grid = Grid(np.arange(-30.0, 31.0, 10.0), [0.0])
    a, b = analyze(layout, grid), analyze(back, grid)
    for name in ("rocker_angle", "motion_ratio", "damper_length", "camber"):
        np.testing.assert_allclose(b[name], a[name], atol=1e-9, err_msg=name)


def test_every_missing_item_is_named_in_one_message(tmp_path):
    layout = read_layout(example("mori2014_offset.yaml"))
    path = tmp_path / "t.csv"
    write_table(layout, path)
    text = "\n".join(line for line in path.read_text().splitlines()
                     if not line.startswith(("wheel_centre", "spindle_point", "tire_radius",
                                             "upper_ball_joint", "tie_rod_inner")))
    path.write_text(text + "\n")
    with pytest.raises(InputError) as err:
        read_table(path)
    message = str(err.value)
    for item in ("the wheel centre", "upper_ball_joint", "tie_rod_inner", "tire_radius"):
        assert item in message, message
    assert len(message.splitlines()) == 1


def test_an_unknown_name_gets_its_line_and_a_guess(tmp_path):
    layout = read_layout(example("mori2014_offset.yaml"))
    path = tmp_path / "t.csv"
    write_table(layout, path)
    lines = path.read_text().splitlines()
    row = next(i for i, line in enumerate(lines) if line.startswith("upper_ball_joint,"))
    lines[row] = lines[row].replace("upper_ball_joint", "uper_ball_joint")
    key = next(i for i, line in enumerate(lines) if line.startswith("tire_radius,"))
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=rf":{row + 1}: uper_ball_joint: .*did you mean 'upper_ball_joint'"):
        read_table(path)
    lines[row] = lines[row].replace("uper_ball_joint", "upper_ball_joint")
    lines[key] = lines[key].replace("tire_radius", "tyre_radius")
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=rf":{key + 1}: tyre_radius: unknown key; did you mean 'tire_"):
        read_table(path)


def _exported(tmp_path, suffix: str = ".csv") -> Path:
    path = tmp_path / f"table{suffix}"
    write_table(read_layout(example("mori2014_offset.yaml")), path)
    return path


@pytest.mark.parametrize("key", ["static_toe", "static_camber", "tire_radius", "tire_diameter"])
@pytest.mark.parametrize("value", ["abc", "nan", "inf", "1,2"])
def test_a_wheel_value_that_is_not_a_number_is_named_with_its_line(tmp_path, key, value):
    path = _exported(tmp_path)
    text = re.sub(rf"^{key},[^\n]*$", f'{key},"{value}"', path.read_text(encoding="utf-8"),
                  count=1, flags=re.M)
    path.write_text(text, encoding="utf-8")
    line = next(i for i, row in enumerate(text.splitlines(), 1) if row.startswith(f"{key},"))
    with pytest.raises(InputError, match=rf"table.csv:{line}: {key}: expected a (finite )?number"):
        read_table(path)


def test_a_side_that_is_neither_is_named(tmp_path):
    path = _exported(tmp_path)
    path.write_text(path.read_text(encoding="utf-8").replace("side,left", "side,up"),
                    encoding="utf-8")
    with pytest.raises(InputError, match="side: 'up' is not left or right"):
        read_table(path)


def test_a_workbook_that_is_not_one_is_one_line(tmp_path):
    import zipfile

    not_zip = tmp_path / "a.xlsx"
    not_zip.write_text("just text", encoding="utf-8")
    with pytest.raises(InputError, match="is not an Excel workbook"):
        read_table(not_zip)
    no_book = tmp_path / "b.xlsx"
    with zipfile.ZipFile(no_book, "w") as z:
        z.writestr("hello.txt", "x")
    with pytest.raises(InputError, match="is not an Excel workbook openpyxl can read"):
        read_table(no_book)
    # A small file that unpacks to far more than a table: refused before it is inflated.
    bomb = tmp_path / "c.xlsx"
    with zipfile.ZipFile(bomb, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("xl/worksheets/sheet1.xml", b"\0" * (60 * 2**20))
    assert bomb.stat().st_size < 2**20
    with pytest.raises(InputError, match="unpacks to"):
        read_table(bomb)
    code, _, err = run_cli(["import", str(bomb), "--to", str(tmp_path / "x.yaml")])
    assert code == 2 and len(err.strip().splitlines()) == 1
