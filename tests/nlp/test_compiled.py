"""The compile cache: compiled once per structure, loaded warm without compiling or any
symbolic work, and the same optimum as the virtual machine's."""

from __future__ import annotations

import time

import pytest

from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp import compiled, structured
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe

pytestmark = pytest.mark.skipif(compiled.compiler() is None, reason="no C compiler installed")


@pytest.mark.slow
def test_compiled_once_then_loaded_with_the_same_optimum(tmp_path, monkeypatch):
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    text = (example("upper_arm_trail_rc.yaml").read_text()
            .replace("start: mori2014_offset.yaml", f"start: {example('mori2014_offset.yaml')}")
            .replace("mori2014_offset.yaml}", f"{example('mori2014_offset.yaml')}}}"))
    path = tmp_path / "p.yaml"
    path.write_text(text)
    problem = read_problem(path).regrid(strokes=[-60, -30, 0, 30, 60])
    plain = solve_transcription(transcribe(problem))
    cold = solve_transcription(transcribe(problem, compile=True))
    libraries = sorted((tmp_path / "cache").glob("dwbopt_*.so"))
    assert libraries  # one per group of grid points
    stamps = [lib.stat().st_mtime_ns for lib in libraries]

    def no_symbolic_work(*args):
        raise AssertionError("a warm cache built the point functions")

    monkeypatch.setattr(structured, "_point_functions", no_symbolic_work)
    t0 = time.perf_counter()
    warm = solve_transcription(transcribe(problem.regrid(strokes=[-60, -20, 0, 20, 60]), compile=True))
    assert time.perf_counter() - t0 < 5  # loaded, not compiled: another grid, the same structure
    assert [lib.stat().st_mtime_ns for lib in libraries] == stamps
    assert sorted((tmp_path / "cache").glob("dwbopt_*.so")) == libraries
    assert cold.objective == pytest.approx(plain.objective, rel=1e-10)
    assert cold.iterations == plain.iterations and cold.verified and warm.verified


def test_a_failing_compiler_falls_back_to_the_virtual_machine(tmp_path, monkeypatch):
    import casadi as ca

    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(compiled, "compiler", lambda: "false")  # a "compiler" that always fails
    x = ca.SX.sym("x")
    f = ca.Function("twice", [x], [2 * x])
    assert compiled.compiled(lambda: [f], ["twice"], "key") == [f]
    assert not list((tmp_path / "cache").glob("*.so"))
