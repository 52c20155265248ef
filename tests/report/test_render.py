"""Figures written on two cores: every file there, byte for byte as written in order, and a
nested block's files there when it ends; with a renderer forked at launch too, one that dies
leaving its jobs to the command, and a command stopped by a signal leaving no renderer."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from matplotlib.figure import Figure

from dwbopt.io.examples import example
from dwbopt.report import render


def _figure(k: int) -> Figure:
    fig = Figure(figsize=(3, 2), dpi=50)
    fig.add_subplot(1, 1, 1).plot([0, 1, 2], [k, k * k, 1])
    return fig


def test_parallel_saves_write_what_serial_saves_write(tmp_path):
    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    serial.mkdir()
    parallel.mkdir()
    for k in range(7):
        render.save(_figure(k), serial / f"{k}.png")
    with render.in_parallel():
        for k in range(7):
            render.save(_figure(k), parallel / f"{k}.png")
            assert not (parallel / f"{k}.png").exists()     # held until the block ends
        with render.in_parallel():
            render.save(_figure(9), parallel / "inner.png")
        assert (parallel / "inner.png").is_file()           # a nested block writes at its end
    for k in range(7):
        assert (parallel / f"{k}.png").read_bytes() == (serial / f"{k}.png").read_bytes()


def test_a_failing_child_leaves_its_share_to_the_parent(tmp_path, monkeypatch):
    calls = []
    real = render._run_all

    def flaky(items):
        import os
        if os.getpid() != parent:
            raise OSError("disk full in the child")
        calls.append(len(items))
        real(items)

    import os
    parent = os.getpid()
    monkeypatch.setattr(render, "_run_all", flaky)
    with render.in_parallel():
        for k in range(5):
            render.save(_figure(k), tmp_path / f"{k}.png")
    assert all((tmp_path / f"{k}.png").is_file() for k in range(5))
    assert calls == [3, 2]      # its own three, then the child's two


def draw(k: int, path: Path) -> None:
    """A job: figure k into ``path``."""
    render.save(_figure(k), path)


def _jobs_against_serial(tmp_path: Path) -> None:
    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    serial.mkdir()
    parallel.mkdir()
    for k in range(6):
        draw(k, serial / f"{k}.png")
    with render.in_parallel():
        for k in range(5):
            render.job(draw, k, parallel / f"{k}.png")
        render.save(_figure(5), parallel / "5.png")      # held here, drawn here
    for k in range(6):
        assert (parallel / f"{k}.png").read_bytes() == (serial / f"{k}.png").read_bytes()


@pytest.mark.skipif(not hasattr(os, "fork") or (os.cpu_count() or 1) < 2, reason="no renderer here")
@pytest.mark.parametrize("dies", [False, True])
def test_a_renderer_draws_its_jobs_or_dying_leaves_them_to_the_command(tmp_path, monkeypatch, dies):
    monkeypatch.delenv("DWBOPT_NO_RENDERER", raising=False)
    render.start()
    renderer = render._renderer
    try:
        if dies:
            os.killpg(renderer.pid, signal.SIGKILL)
        _jobs_against_serial(tmp_path)        # every file there, byte for byte, either way
        assert (renderer.status != 0) if dies else (renderer.sent == 5 and renderer.status == 0)
    finally:
        render.stop()


ENV = {**os.environ, "MPLBACKEND": "Agg", "DWBOPT_NO_COMPILE": "1"}


@pytest.mark.slow
def test_the_console_command_draws_the_same_files_with_and_without_its_renderer(tmp_path):
    layout = example("mori2014_offset.yaml")
    outs = {}
    for name, extra in (("renderer", {}), ("none", {"DWBOPT_NO_RENDERER": "1"})):
        outs[name] = tmp_path / name
        subprocess.run([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--stroke", "-30:30:10",
                        "--out", str(outs[name])], check=True, capture_output=True,
                       env={**ENV, **extra})
    pngs = sorted(p.name for p in outs["renderer"].glob("*.png"))
    assert len(pngs) >= 8 and pngs == sorted(p.name for p in outs["none"].glob("*.png"))
    for name in pngs:
        assert (outs["renderer"] / name).read_bytes() == (outs["none"] / name).read_bytes(), name


def _processes_naming(text: str) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if text in (entry / "cmdline").read_bytes().decode(errors="replace"):
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/cmdline").exists(), reason="needs /proc")
def test_a_command_stopped_by_a_signal_leaves_no_renderer(tmp_path):
    flagship = example("mori2014_offset_redesign.yaml")
    for source in flagship.parent.glob("mori2014_*.yaml"):      # its layouts beside it
        (tmp_path / source.name).write_text(source.read_text())
    problem = tmp_path / flagship.name   # a large grid: the command is still building at 1.5 s
    problem.write_text(flagship.read_text().replace("wheel_stroke: -60:60:10", "wheel_stroke: -60:60:0.25"))
    out = tmp_path / "stopped-run"
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "solve", str(problem), "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    time.sleep(1.5)
    assert len(_processes_naming(str(out))) >= 2    # the command, its renderer (and its helper)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=30)
    assert proc.returncode == 130
    deadline = time.monotonic() + 2
    while _processes_naming(str(out)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _processes_naming(str(out)) == []


def test_the_console_starts_a_renderer_for_exactly_the_commands_that_plot():
    from dwbopt.cli import PLOTTING
    from dwbopt.cli.main import build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    with_flag = {name for name, sub in commands.items()
                 if any("--no-plots" in a.option_strings for a in sub._actions)}
    assert with_flag == set(PLOTTING)
