"""The web tests' served folders: copies of shipped files in a folder of their own."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest


def served_copy(folder: Path, *names: str) -> Path:
    """``folder`` made, holding copies of the shipped problems ``names``."""
    folder.mkdir()
    for name in names:
        shutil.copy(f"problems/{name}", folder / name)
    return folder


@pytest.fixture
def folder(tmp_path):
    """A served folder with the pushrod corner, its design problem and the FS axle."""
    return served_copy(tmp_path / "served", "fs_pushrod_corner.yaml", "fs_pushrod_design.yaml",
                       "fs_front_axle.yaml")
