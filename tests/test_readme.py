"""The README's python blocks run as they stand, from the repository root."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BLOCKS = re.findall(r"^```python\n(.*?)^```", (ROOT / "README.md").read_text(encoding="utf-8"),
                    flags=re.S | re.M)


def test_the_readme_has_a_python_api_section():
    assert "## Python API" in (ROOT / "README.md").read_text(encoding="utf-8")
    assert BLOCKS


@pytest.mark.parametrize("block", BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_readme_python_block_runs(block):
    out = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip()


def test_the_weight_table_is_the_catalogue():
    from dwbopt.characteristics.catalogue import QUANTITIES

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    for q in QUANTITIES:
        assert f"| `{q.name}` | {q.unit} | {q.typical:g} | {1 / q.typical**2:g} |" in text, q.name
