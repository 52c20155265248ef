"""YAML's traps are refused or read as meant, with the file, field and line named."""

from __future__ import annotations

import pytest

from dwbopt.errors import InputError
from dwbopt.io.examples import example
from dwbopt.io.layout_file import read_layout
from dwbopt.io.yamlio import load_yaml

from ..helpers import write_file as write


def test_sexagesimal_looking_ranges_stay_text(tmp_path):
    doc = load_yaml(write(tmp_path, "a: -20:20:5\nb: 20:40:5\nc: 1.5\nd: -3\ne: 1e-8\n"))
    assert doc.data == {"a": "-20:20:5", "b": "20:40:5", "c": 1.5, "d": -3, "e": 1e-8}


def test_yes_no_are_not_booleans(tmp_path):
    doc = load_yaml(write(tmp_path, "a: no\nb: true\n"))
    assert doc.data == {"a": "no", "b": True}


def test_duplicate_keys_are_refused_with_their_line(tmp_path):
    with pytest.raises(InputError) as err:
        load_yaml(write(tmp_path, "a: 1\nb: 2\na: 3\n"))
    assert "f.yaml:3: a: duplicate key" in str(err.value)


@pytest.mark.parametrize("text, message", [
    ("", "is empty"),
    ("[1, 2]", "expected a YAML mapping"),
    ("a: [1, 2\n", "is not valid YAML"),
])
def test_empty_and_broken_files(tmp_path, text, message):
    with pytest.raises(InputError) as err:
        load_yaml(write(tmp_path, text))
    assert message in str(err.value)


def test_layout_field_errors_name_the_line(tmp_path):
    text = example("mori2014_offset.yaml").read_text().replace("[685, 100, -25]", "[685, 100]")
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "[685, 100]" in t)
    with pytest.raises(InputError) as err:
        read_layout(write(tmp_path, text))
    assert f"f.yaml:{line}: corner.hardpoints.tie_rod_outer: expected a point [x, y, z]" in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError) as err:
        read_layout(tmp_path / "nope.yaml")
    assert "file not found" in str(err.value)
