"""Every error class of the README's troubleshooting table: one line naming the file, the
field and the fault, the documented exit code, and previous results untouched."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dwbopt.io.examples import example, examples_folder

from ..helpers import run_cli

OFFSET = example("mori2014_offset.yaml").read_text()
PROBLEM = textwrap.dedent("""\
    name: p
    start: layout.yaml
    design:
      lower_rear_pivot.z:  [-110, -60]
      tie_rod_inner.z:     [-50, 0]
    grid: {wheel_stroke: -40:40:40, rack_stroke: [0, 30]}
    targets:
      - {quantity: toe_change, target: 0}
    constraints:
      - {quantity: caster_trail, stroke: 0, rack: 0, min: 5}
    """)


def run(args: list[str]) -> tuple[int, str]:
    code, _, err = run_cli(args)
    return code, err


def setup(tmp: Path, layout: str = OFFSET, problem: str = PROBLEM) -> tuple[Path, Path]:
    (tmp / "layout.yaml").write_text(layout)
    (tmp / "p.yaml").write_text(problem)
    return tmp / "layout.yaml", tmp / "p.yaml"


def sub(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


# (row of the README table, command, layout text, problem text, exit code, message fragment)
CASES = [
    ("file not found", "analyze", None, None, 2, "nope.yaml: file not found"),
    ("empty file", "analyze", "", PROBLEM, 2, "layout.yaml: is empty"),
    ("not YAML", "analyze", "corner: [1, 2\n", PROBLEM, 2, "is not valid YAML"),
    ("not a mapping", "analyze", "- 1\n- 2\n", PROBLEM, 2, "expected a YAML mapping"),
    ("duplicate key", "analyze", OFFSET + "name: again\n", PROBLEM, 2, "name: duplicate key"),
    ("unknown key", "analyze", sub(OFFSET, "tire_radius:", "tyre_radius:"), PROBLEM, 2,
     "corner.tyre_radius: unknown key; did you mean 'tire_radius'?"),
    ("missing key", "analyze", sub(OFFSET, "  spindle_length: 100    # SW\n", ""), PROBLEM, 2,
     "corner: missing key 'spindle_length'"),
    ("wrong type", "analyze", sub(OFFSET, "spindle_length: 100", "spindle_length: long"), PROBLEM, 2,
     "corner.spindle_length: expected a number, got text 'long'"),
    ("yes/no trap", "analyze", sub(OFFSET, "static_toe: 0", "static_toe: no"), PROBLEM, 2,
     "unquoted yes/no/on/off are not numbers"),
    ("vector length", "analyze", sub(OFFSET, "[685, 100, -25]", "[685, 100]"), PROBLEM, 2,
     "corner.hardpoints.tie_rod_outer: expected a point [x, y, z] of 3 numbers, got a list of 2"),
    ("non-finite", "analyze", sub(OFFSET, "[685, 100, -25]", "[685, .nan, -25]"), PROBLEM, 2,
     "corner.hardpoints.tie_rod_outer.1: expected a finite number"),
    ("zero length", "analyze", sub(OFFSET, "tire_radius: 285", "tire_radius: 0"), PROBLEM, 2,
     "corner.tire_radius: must be greater than zero"),
    ("min > max", "solve", OFFSET, sub(PROBLEM, "[-50, 0]", "[0, -50]"), 2,
     "design.tie_rod_inner.z: min 0 is greater than max -50"),
    ("start outside bounds", "solve", OFFSET, sub(PROBLEM, "[-110, -60]", "[-80, -60]"), 2,
     "design.lower_rear_pivot.z: the start value -85 mm lies outside the bounds [-80, -60]"),
    ("bad grid step", "solve", OFFSET, sub(PROBLEM, "-40:40:40", "-40:40:-10"), 2,
     "grid.wheel_stroke: '-40:40:-10': the step must be non-zero"),
    ("missing reference", "solve", OFFSET, sub(PROBLEM, "start: layout.yaml", "start: lay.yaml"), 2,
     "start: file 'lay.yaml' not found"),
    ("not a layout", "solve", "name: x\nfoo: 1\n", PROBLEM, 2,
     "layout.yaml:1: is not a layout file: it has no 'corner:' block"),
    ("point not on grid", "solve", OFFSET, sub(PROBLEM, "stroke: 0, rack: 0", "stroke: 5, rack: 0"), 2,
     "constraints.0.stroke: 5 mm is not on the grid's stroke values (-40, 0, 40)"),
    ("unknown quantity", "solve", OFFSET, sub(PROBLEM, "quantity: toe_change", "quantity: toe_chnage"), 2,
     "targets.0.quantity: 'toe_chnage' is not a characteristic; did you mean 'toe_change'?"),
    ("coincident pivots", "analyze", sub(OFFSET, "[325, -210, -105]", "[325, 190, -85]"), PROBLEM, 2,
     "lower_rear_pivot: the lower arm pivots coincide"),
    ("ball joint on its axis", "analyze", sub(OFFSET, "[700, 10, -100]", "[325, 0, -95]"), PROBLEM, 2,
     "lower_ball_joint: the ball joint lies on the lower arm's pivot axis"),
    ("cannot assemble", "analyze-rack", OFFSET, PROBLEM, 1,
     "cannot assemble at wheel stroke 0 mm, rack 400 mm: the tie rod cannot reach the rack end"),
    ("stroke beyond travel", "solve", OFFSET, sub(PROBLEM, "-40:40:40", "[-40, 0, 900]"), 1,
     "cannot assemble at wheel stroke 900 mm, rack 0 mm: the wheel cannot reach this stroke"),
    ("infeasible", "solve", OFFSET, sub(PROBLEM, "min: 5}", "min: 80}"), 1,
     "p.yaml: infeasible: no layout inside the packaging box"),
    ("output folder not dwbopt's", "analyze-foreign", OFFSET, PROBLEM, 2,
     "exists and is not a dwbopt result folder"),
    ("bad command-line range", "analyze-range", OFFSET, PROBLEM, 2,
     "command line: --stroke: '-60:60' is neither START:STOP:STEP nor a comma-separated list"),
]


@pytest.mark.parametrize("row, command, layout, problem, code, fragment", CASES,
                         ids=[c[0] for c in CASES])
def test_error_class(tmp_path, row, command, layout, problem, code, fragment):
    out = tmp_path / "out"
    if layout is None:
        args = ["analyze", str(tmp_path / "nope.yaml")]
    else:
        layout_path, problem_path = setup(tmp_path, layout, problem)
        args = {"analyze": ["analyze", str(layout_path)],
                "analyze-rack": ["analyze", str(layout_path), "--stroke", "0", "--rack", "0,400"],
                "analyze-range": ["analyze", str(layout_path), "--stroke", "-60:60"],
                "analyze-foreign": ["analyze", str(layout_path)],
                "solve": ["solve", str(problem_path)]}[command]
    if command == "analyze-foreign":
        out.mkdir()
        (out / "thesis.docx").write_text("a user's work")
    got, err = run(args + ["--out", str(out)])
    assert got == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 if code == 2 else len(lines) >= 1, err
    assert fragment in err, err
    assert "Traceback" not in err
    if code == 2 and command != "analyze-foreign":
        assert not out.exists()
    if command == "analyze-foreign":
        assert (out / "thesis.docx").read_text() == "a user's work"


@pytest.mark.slow
def test_sigterm_leaves_previous_results_untouched(tmp_path):
    layout, _ = setup(tmp_path)
    out = tmp_path / "out"
    assert run(["analyze", str(layout), "--stroke", "0", "--out", str(out)])[0] == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    # A long sweep, terminated while it runs.
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--stroke",
                             "-60:60:0.002", "--rack", "0,10,20,30,40", "--max-states", "400000",
                             "--out", str(out)],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            env={**os.environ, "MPLBACKEND": "Agg"})
    import time

    time.sleep(2.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted; previous results were left untouched" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith((".tmp", ".old"))]
    assert "Traceback" not in err


def test_an_interrupted_write_leaves_the_previous_folder(tmp_path):
    from dwbopt.interrupts import Interrupted
    from dwbopt.io.result_folder import result_folder

    target = tmp_path / "res"
    with result_folder(target) as tmp:
        (tmp / "a.csv").write_text("old")
    with pytest.raises(Interrupted), result_folder(target) as tmp:
        (tmp / "a.csv").write_text("new, half written")
        raise Interrupted()
    assert (target / "a.csv").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["res"]


# --- property-based: mutated valid files never crash, never damage the output ------------

LEAF_JUNK = st.sampled_from(["abc", "no", "yes", None, True, [], {}, [1, 2], ".nan", float("inf"),
                             -1e9, "20:40:5"])


def _paths(data, prefix=()):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _paths(v, prefix + (i,))
    else:
        yield prefix


def _get_parent(data, path):
    for k in path[:-1]:
        data = data[k]
    return data


def mutate(data: dict, choice: int, target: int, junk) -> dict | str:
    """A guaranteed-invalid variant of a valid layout: wrong leaf, lost key, stray key, or text
    that is not YAML."""
    import copy

    data = copy.deepcopy(data)
    leaves = list(_paths(data))
    path = leaves[target % len(leaves)]
    kind = choice % 5
    if kind == 0:  # a leaf of the wrong type or value
        if path[-1] == "name":
            junk = [1, 2]
        _get_parent(data, path)[path[-1]] = junk if not isinstance(junk, (int, float)) or \
            isinstance(junk, bool) or junk != junk or abs(junk) == float("inf") else "x"
        return data
    if kind == 1:  # a required key lost
        keys = [("corner", "hardpoints", "lower_ball_joint"), ("corner", "spindle_length"),
                ("corner", "tire_radius"), ("corner",)]
        k = keys[target % len(keys)]
        del _get_parent(data, k)[k[-1]]
        return data
    if kind == 2:  # a misspelt key
        corner = data["corner"]
        corner["tyre_radius"] = corner.pop("tire_radius")
        return data
    if kind == 3:  # a point of the wrong length
        hp = data["corner"]["hardpoints"]
        name = sorted(hp)[target % len(hp)]
        hp[name] = hp[name][:2]
        return data
    text = yaml.safe_dump(data)
    return text[: max(1, (target * 7) % max(2, len(text) // 3))] + "\n  - : [\n"


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(choice=st.integers(0, 1000), target=st.integers(0, 1000), junk=LEAF_JUNK)
def test_mutated_files_fail_cleanly(tmp_path_factory, choice, target, junk):
    tmp = tmp_path_factory.mktemp("mut")
    base = yaml.safe_load(OFFSET)
    mutated = mutate(base, choice, target, junk)
    text = mutated if isinstance(mutated, str) else yaml.safe_dump(mutated, sort_keys=False)
    (tmp / "m.yaml").write_text(text)
    out = tmp / "out"
    shutil.copytree(examples_folder(), out)  # stands for earlier results; must survive unchanged
    (out / ".dwbopt-result").write_text("x")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    code, err = run(["analyze", str(tmp / "m.yaml"), "--stroke", "0", "--out", str(out)])
    assert code in (1, 2), text
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert "m.yaml" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
