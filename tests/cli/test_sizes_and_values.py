"""Bad values and sizes a careless user gives on the command line or in YAML: each one line,
exit 2, in well under a second, and nothing written; sizes checked against what they cost
before the work starts."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dwbopt.analysis.analyze import steering_count, steering_racks
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.studies import engine

from ..helpers import run_cli

OFFSET = str(example("mori2014_offset.yaml"))


def _refused(args: list[str], tmp_path, expect: str) -> None:
    t0 = time.perf_counter()
    code, _, err = run_cli([*args, "--out", str(tmp_path / "o")])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and expect in lines[0], err
    assert time.perf_counter() - t0 < 5.0 and not (tmp_path / "o").exists()


@pytest.mark.parametrize("text", ["0:1:1e-320", "-1e308:1e308:1e308", "0:1e300:1e-300",
                                  "0:5:inf", "nan:1:1"])
def test_a_range_that_cannot_be_made_is_bad_input(tmp_path, text):
    _refused(["analyze", OFFSET, f"--stroke={text}"], tmp_path, "--stroke")


@settings(max_examples=25, deadline=None)
@given(st.lists(st.sampled_from(["nan", "inf", "-inf", "1e999", "NaN"]), min_size=1, max_size=3),
       st.sampled_from(["--stroke", "--rack", "--roll"]))
def test_a_value_that_is_not_a_finite_number_is_bad_input(tmp_path_factory, values, option):
    tmp = tmp_path_factory.mktemp("v")
    _refused(["analyze", OFFSET, f"{option}=0,{','.join(values)}"], tmp, option)


def test_a_rack_whose_steering_sweep_would_fill_the_memory_is_refused_before_it_is_made(tmp_path):
    _refused(["analyze", OFFSET, "--rack", "0,1e9"], tmp_path, "states to compute")


@pytest.mark.parametrize("racks", [[0.0, 10.0, 20.0], [0.0, 30.5], [0.2], [-45.7, 3.0]])
def test_the_steering_sweep_is_counted_as_it_is_made(racks):
    layout = read_layout(example("mori2014_offset.yaml"))
    assert steering_count(racks, layout) == len(steering_racks(racks, layout))


@pytest.mark.parametrize("command", [["explore", str(example("fs_fvsa_two_ways.yaml"))],
                                     ["tolerance", OFFSET, "--tolerances",
                                      str(example("mori2014_tolerances.yaml"))]])
@pytest.mark.parametrize("seed", ["-1", str(2**32)])
def test_a_seed_out_of_range_is_bad_input(tmp_path, command, seed):
    _refused([*command, "--seed", seed], tmp_path, "--seed: a whole number")


def test_a_monte_carlo_bigger_than_the_memory_is_refused_before_it_starts(tmp_path, monkeypatch):
    _refused(["tolerance", OFFSET, "--tolerances", str(example("mori2014_tolerances.yaml")),
              "--stroke", "0", "--samples", "20000000"], tmp_path, "need about")
    # The estimate scales with the machine: a small one refuses what a large one runs.
    monkeypatch.setattr(engine, "available_mb", lambda: 100.0)
    _refused(["tolerance", OFFSET, "--tolerances", str(example("mori2014_tolerances.yaml")),
              "--stroke", "0", "--samples", "200000"], tmp_path, "system has 100 MB available")


@pytest.mark.parametrize("value, tag", [("!!bool maybe", "bool"), ("!!timestamp x", "timestamp"),
                                        ("!!float abc", "float"), ("!!int 1.5.2", "int"),
                                        ("!!omap x", "omap")])
def test_a_yaml_value_its_tag_cannot_make_is_one_line_at_its_line(tmp_path, value, tag):
    path = tmp_path / "bad.yaml"
    path.write_text(f"name: x\n\ndescription: {value}\n", encoding="utf-8")
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert f"{path}:3: description:" in lines[0] and f"YAML {tag}" in lines[0]
