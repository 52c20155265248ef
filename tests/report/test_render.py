"""Figures written on two cores: every file there, byte for byte as written in order, and a
nested block's files there when it ends."""

from __future__ import annotations

from matplotlib.figure import Figure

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
    real = render._save_all

    def flaky(items):
        import os
        if os.getpid() != parent:
            raise OSError("disk full in the child")
        calls.append(len(items))
        real(items)

    import os
    parent = os.getpid()
    monkeypatch.setattr(render, "_save_all", flaky)
    with render.in_parallel():
        for k in range(5):
            render.save(_figure(k), tmp_path / f"{k}.png")
    assert all((tmp_path / f"{k}.png").is_file() for k in range(5))
    assert calls == [3, 2]      # its own three, then the child's two
