"""Where results cannot go: export onto a folder, onto its own input, through a link, under a
name the system refuses; and a disk that stops taking bytes (a file-size limit) in the middle
of an analysis — one line each, the right exit code, nothing of the user's lost or left."""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys

from dwbopt.io.examples import example

from ..helpers import run_cli


def _layout(tmp_path):
    path = tmp_path / "lay.yaml"
    shutil.copy(example("mori2014_offset.yaml"), path)
    return path


def test_export_refuses_a_folder_its_own_input_and_a_name_too_long(tmp_path):
    layout = _layout(tmp_path)
    before = layout.read_bytes()
    (tmp_path / "existing").mkdir()
    cases = [(["--to", str(tmp_path / "existing")], "is a folder"),
             (["--to", str(layout), "--force"], "is the input file itself"),
             (["--to", str(tmp_path / ("n" * 300 + ".csv"))], "cannot be written"),
             (["--to", str(tmp_path / "none" / "x.csv")], "does not exist")]
    for extra, words in cases:
        code, _, err = run_cli(["export", str(layout), *extra])
        assert code == 2 and words in err and err.count("\n") == 1, err
    assert layout.read_bytes() == before


def test_export_through_a_link_writes_its_target_and_keeps_the_link(tmp_path):
    layout = _layout(tmp_path)
    target = tmp_path / "target.csv"
    target.write_text("old\n", encoding="utf-8")
    link = tmp_path / "link.csv"
    link.symlink_to(target.name)
    code, _, err = run_cli(["export", str(layout), "--to", str(link), "--force"])
    assert code == 0, err
    assert link.is_symlink() and target.read_text(encoding="utf-8").startswith("point,")


def test_a_file_size_limit_mid_analysis_is_one_line_and_leaves_nothing(tmp_path):
    layout = _layout(tmp_path)

    def limit():           # 20 KiB: the analysis' CSV and figures do not fit
        resource.setrlimit(resource.RLIMIT_FSIZE, (20 * 1024, 20 * 1024))

    run = subprocess.run([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=300,
                         preexec_fn=limit, env={**os.environ, "DWBOPT_DEBUG": ""})
    assert run.returncode == 1, run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "cannot write" in lines[0] and "File too large" in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lay.yaml"]
