"""Problem and layout files: read without numerics, written back exactly, faults with lines."""

from __future__ import annotations

import subprocess
import sys

import pytest

from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.layout_file import layout_yaml, read_layout
from dwbopt.io.problem_file import read_problem
from dwbopt.problem.grid import Grid
from dwbopt.problem.problem import (
    Constraint,
    FreeCoordinate,
    LayoutReference,
    Problem,
    Selection,
    Target,
)

from ..helpers import write_file


def test_reading_a_problem_file_does_no_numerics():
    # Not even CasADi is imported: the {layout: FILE} targets stay declarative.
    code = ("import sys; from dwbopt.io.problem_file import read_problem; "
            f"p = read_problem({str(example('mori2014_offset_redesign.yaml'))!r}); "
            "assert 'casadi' not in sys.modules, 'casadi imported'; "
            "print(type(p.targets[1].target).__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "LayoutReference"


def test_a_problem_file_reads_as_the_problem_built_in_python(offset, zero_offset):
    problem = read_problem(example("upper_arm_trail_rc.yaml"))
    built = Problem(
        "upper-arm-trail-rc", offset.replace(name="upper-arm-trail-rc"),
        (FreeCoordinate("upper_front_pivot.z", 260, 350), FreeCoordinate("upper_rear_pivot.z", 240, 330),
         FreeCoordinate("upper_ball_joint.y", 30, 80), FreeCoordinate("tie_rod_inner.z", -60, 0)),
        Grid(range(-60, 61, 10), [0, 25, 50]),
        (Target("roll_centre_height", 90, Selection(0, 0), 0.01),
         Target("toe_change", 0, Selection(rack=0), 10),
         Target("camber", LayoutReference(offset, "mori2014_offset.yaml"), Selection(rack=0), 0.1)),
        (Constraint("caster_trail", Selection(0, 0), 15, 15),
         Constraint("ground_camber", Selection(60, 50), None, 0)),
        {"tol": 1e-8, "max_iter": 500})
    assert problem.free == built.free and problem.grid == built.grid
    assert problem.constraints == built.constraints and dict(problem.solver) == dict(built.solver)
    assert problem.start == built.start
    for got, want in zip(problem.targets, built.targets, strict=True):
        assert (got.quantity, got.selection, got.weight, got.source) == \
            (want.quantity, want.selection, want.weight, want.source)
    assert problem.targets[2].target.layout == offset


def test_a_layout_written_reads_back_as_the_same_layout(tmp_path, random_layouts):
    for layout in random_layouts:
        rounded = read_layout(write_file(tmp_path, layout_yaml(layout)))
        assert rounded.params() == pytest.approx(layout.params(), abs=1e-9)
        again = read_layout(write_file(tmp_path, layout_yaml(rounded), "g.yaml"))
        assert again == rounded


def test_a_whole_point_freed_is_named_on_its_own_line(tmp_path):
    text = (f"name: p\nstart: {example('mori2014_offset.yaml')}\ndesign:\n"
            "  upper_front_pivot:\n    x: [400, 420]\n    z: [320, 310]\n"
            "grid: {wheel_stroke: [0], rack_stroke: [0]}\n"
            "targets:\n  - {quantity: toe, target: 0}\n")
    with pytest.raises(InputError) as err:
        read_problem(write_file(tmp_path, text))
    assert str(err.value).endswith("f.yaml:6: design.upper_front_pivot.z: min 320 is greater than max 310")
