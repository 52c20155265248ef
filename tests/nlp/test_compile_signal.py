"""A stop while the C compiler runs in the foreground (the tolerance Monte Carlo waits for its
library): the command exits as interrupted, gcc's passes (cc1, as) end with it, and none of
their temporary files stay behind."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dwbopt import interrupts
from dwbopt.compiled import compiler
from dwbopt.io.examples import example

pytestmark = [pytest.mark.skipif(compiler() is None, reason="no C compiler installed"),
              pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc")]


def _compiling(marker: str) -> list[int]:
    """The processes whose command line names ``marker`` (our temporary folder)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            except OSError:
                continue
            if marker in cmd and "cc1" in cmd:
                found.append(int(entry.name))
    return found


def test_sigterm_during_a_foreground_compile_ends_the_compiler_and_leaves_no_files(tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {**os.environ, "DWBOPT_CACHE": str(tmp_path / "cache"), "TMPDIR": str(tmp)}
    layout = tmp_path / "lay.yaml"
    shutil.copy(example("mori2014_offset.yaml"), layout)
    tolerances = tmp_path / "tol.yaml"
    shutil.copy(example("mori2014_tolerances.yaml"), tolerances)
    process = subprocess.Popen([sys.executable, "-m", "dwbopt", "tolerance", str(layout),
                                "--tolerances", str(tolerances), "--samples", "1000", "--out",
                                str(tmp_path / "out")], env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not _compiling(str(tmp)) and process.poll() is None:
        time.sleep(0.05)
    if process.poll() is not None:
        pytest.skip("the compile ended before it could be stopped")
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == interrupts.EXIT_CODE, err
    time.sleep(0.5)
    assert _compiling(str(tmp)) == []
    assert list(tmp.iterdir()) == [], list(tmp.iterdir())
    assert not (tmp_path / "out").exists()
