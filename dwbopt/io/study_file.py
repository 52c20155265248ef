"""Study files: a design problem, the reference layout and the paper's layout."""

from __future__ import annotations

from pathlib import Path

from ..studies.offset_caster import Study
from . import schema
from .problem_file import read_layout_reference, read_problem, resolve
from .yamlio import load_yaml


def read_study(path: str | Path) -> Study:
    """Read a study file; the layouts keep the names the file gives them, for the report."""
    doc = load_yaml(path)
    data = schema.check_keys(doc, (), doc.data, ("name", "problem", "reference", "paper"),
                             ("description",))
    name = schema.text(doc, ("name",), data["name"])
    problem = read_problem(resolve(doc, ("problem",), data["problem"]))
    reference = read_layout_reference(doc, ("reference",), data["reference"])
    paper = read_layout_reference(doc, ("paper",), data["paper"])
    return Study(name, problem, reference.replace(source=str(data["reference"])),
                 paper.replace(source=str(data["paper"])), str(data.get("description", "")),
                 str(path))
