"""Helpers shared by the tests of several layers."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np

from dwbopt.analysis.analyze import Analysis, analyze_points
from dwbopt.cli import main


def write_file(folder: Path, text: str, name: str = "f.yaml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def run_cli(args: list[str]) -> tuple[int, str, str]:
    """``dwbopt ARGS`` in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(args)
    return code, out.getvalue(), err.getvalue()


def assembled(layout, strokes, racks) -> Analysis:
    """The analysis at (stroke, rack) pairs, which must all assemble."""
    a = analyze_points(layout, np.asarray(racks, float), strokes=np.asarray(strokes, float))
    assert not a.failures, [f.describe() for f in a.failures]
    return a


def state_point(a: Analysis, name: str, i: int = 0) -> np.ndarray:
    """A moving point of state ``i`` of an analysis."""
    return np.array([a[f"{name}_{x}"][i] for x in "xyz"])
