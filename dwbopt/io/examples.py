"""The example problems shipped with dwbopt (the repository's ``problems/`` folder).

An installed dwbopt carries them as package data (``dwbopt/examples/``); a checkout run in
place (an editable install) reads them from ``problems/`` beside the package.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent


def examples_folder() -> Path:
    """The folder holding the shipped example layouts and problems."""
    installed = PACKAGE / "examples"
    if installed.is_dir():
        return installed
    return PACKAGE.parent / "problems"


def example(name: str) -> Path:
    """The path of a shipped example file, e.g. ``example("mori2014_offset.yaml")``."""
    path = examples_folder() / name
    if not path.is_file():
        raise FileNotFoundError(f"no shipped example {name!r} in {examples_folder()}")
    return path
