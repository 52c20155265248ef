"""A layout's name is text wherever it goes: no HTML in the markdown reports (as the HTML one
escapes it), no mathtext in the figures; and a plotting backend named in the environment is
no business of a command that draws to files."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dwbopt.io.examples import example

from ..helpers import run_cli

NAME = r"$\foo$ <img src=x onerror=alert(1)> & co"


def _layout(tmp_path):
    text = example("mori2014_offset.yaml").read_text(encoding="utf-8")
    quoted = "name: '" + NAME.replace("'", "''") + "'"
    text = re.sub(r"^name: .*$", lambda _: quoted, text, count=1, flags=re.M)
    path = tmp_path / "named.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_name_with_markup_stays_text_in_every_report(tmp_path):
    layout = _layout(tmp_path)
    code, _, err = run_cli(["analyze", str(layout), "--stroke", "-20:20:10", "--out",
                            str(tmp_path / "a")])
    assert code == 0, err
    summary = (tmp_path / "a" / "summary.md").read_text(encoding="utf-8")
    assert "<img" not in summary and "&lt;img src=x onerror=alert(1)> &amp; co" in summary
    assert list((tmp_path / "a").glob("*.png"))      # the figures, with the name in them
    code, _, err = run_cli(["compare", str(layout), str(example("mori2014_zero_offset.yaml")),
                            "--out", str(tmp_path / "c")])
    assert code == 0, err
    comparison = (tmp_path / "c" / "comparison.md").read_text(encoding="utf-8")
    assert "<img" not in comparison
    code, _, err = run_cli(["view", str(layout), "--out", str(tmp_path / "v")])
    assert code == 0, err


def test_a_backend_in_the_environment_that_does_not_exist_changes_nothing(tmp_path):
    env = {**os.environ, "MPLBACKEND": "no-such-backend"}
    run = subprocess.run([sys.executable, "-m", "dwbopt", "analyze",
                          str(example("mori2014_offset.yaml")), "--stroke", "0", "--out",
                          str(tmp_path / "a")], env=env, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "a" / "summary.md").exists()


def test_a_file_name_thousands_of_characters_long_is_one_short_line(tmp_path):
    """Pasted whole into a problem's ``start:`` or onto the command line: exit 2, and the
    message shows the name's start and its length, not the name."""
    long = "a" * 5000 + ".yaml"
    problem = tmp_path / "long.yaml"
    problem.write_text(f"name: x\nstart: {long}\ndesign: {{tie_rod_inner.z: [-50, 0]}}\n"
                       "grid: {wheel_stroke: [0]}\ntargets:\n  - {quantity: toe, target: 0}\n",
                       encoding="utf-8")
    for args in (["solve", str(problem)], ["analyze", str(tmp_path / long)],
                 ["solve", str(tmp_path / long)]):
        code, _, err = run_cli(args)
        assert code == 2
        assert err.count("\n") == 1 and len(err) < 400 and " characters)" in err, err


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(length=st.integers(min_value=100, max_value=6000),
       char=st.sampled_from(["a", "é", "日", " ", "-", "%", "\\\\x"]))
def test_any_long_reference_is_one_bounded_line(tmp_path, length, char):
    """The family: a referenced file's name of any length and alphabet gives exit 2 and one line
    that never grows with the name."""
    name = (char * length)[:length] + ".yaml"
    problem = tmp_path / "long.yaml"
    problem.write_text("name: x\nstart: '" + name.replace("'", "''") + "'\n"
                       "design: {tie_rod_inner.z: [-50, 0]}\ngrid: {wheel_stroke: [0]}\n"
                       "targets:\n  - {quantity: toe, target: 0}\n", encoding="utf-8")
    code, _, err = run_cli(["solve", str(problem)])
    assert code == 2 and err.count("\n") == 1 and len(err) < 600, err
