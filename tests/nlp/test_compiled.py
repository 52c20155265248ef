"""The compile cache: keyed by what it compiles, compiled in the background on a cold cache
(the solve does not wait), loaded warm without deriving anything, and the same optimum as the
virtual machine's."""

from __future__ import annotations

import time

import casadi as ca
import pytest

from dwbopt import compiled
from dwbopt.io.examples import example
from dwbopt.io.problem_file import read_problem
from dwbopt.nlp import formulation, structured
from dwbopt.nlp.solution import solve_transcription
from dwbopt.nlp.structured import transcribe

pytestmark = pytest.mark.skipif(compiled.compiler() is None, reason="no C compiler installed")


def _problem(tmp_path):
    text = (example("upper_arm_trail_rc.yaml").read_text()
            .replace("start: mori2014_offset.yaml", f"start: {example('mori2014_offset.yaml')}")
            .replace("mori2014_offset.yaml}", f"{example('mori2014_offset.yaml')}}}"))
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return read_problem(path).regrid(strokes=[-60, -30, 0, 30, 60])


@pytest.mark.slow
def test_compiled_once_then_loaded_with_the_same_optimum(tmp_path, monkeypatch):
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    problem = _problem(tmp_path)
    plain = solve_transcription(transcribe(problem))
    tr = transcribe(problem, compile=True, wait=True)
    assert tr.compilation == "compiled now"
    cold = solve_transcription(tr)
    libraries = sorted((tmp_path / "cache").glob("dwbopt_*.so"))
    assert libraries  # one per group of grid points
    stamps = [lib.stat().st_mtime_ns for lib in libraries]

    def no_derivatives(*args):
        raise AssertionError("a warm cache derived the point functions")

    # (Not _derived itself: the key holds the source of the module that derives.)
    monkeypatch.setattr(structured.ca, "hessian", no_derivatives)
    t0 = time.perf_counter()
    tr = transcribe(problem.regrid(strokes=[-60, -20, 0, 20, 60]), compile=True)
    warm = solve_transcription(tr)
    assert tr.compilation == "compiled (from the cache)"
    assert time.perf_counter() - t0 < 5  # loaded, not compiled: another grid, the same structure
    assert [lib.stat().st_mtime_ns for lib in libraries] == stamps
    assert sorted((tmp_path / "cache").glob("dwbopt_*.so")) == libraries
    assert cold.objective == pytest.approx(plain.objective, rel=1e-10)
    assert cold.iterations == plain.iterations and cold.verified and warm.verified


@pytest.mark.slow
def test_a_cold_cache_solves_uncompiled_and_compiles_in_the_background(tmp_path, monkeypatch):
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    problem = _problem(tmp_path).regrid(strokes=[-60, 0, 60])
    tr = transcribe(problem, compile=True)
    assert tr.compilation == "uncompiled this time: compiling in the background for the next solve"
    first = solve_transcription(tr)            # the virtual machine's functions, not waited for
    compiled.wait_for_background()
    assert list((tmp_path / "cache").glob("dwbopt_*.so"))
    assert not list((tmp_path / "cache").glob(".*"))   # no lock, no work folder left
    tr = transcribe(problem, compile=True)
    assert tr.compilation == "compiled (from the cache)"
    second = solve_transcription(tr)
    assert first.verified and second.verified
    assert second.objective == pytest.approx(first.objective, rel=1e-10)


def test_the_key_is_what_is_compiled_not_where_its_code_lives(tmp_path, monkeypatch):
    """Any change to the functions is a new library, whichever module it was made in; the
    same functions built again are the same library."""
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    problem = _problem(tmp_path)
    key = (), ("toe_change",), (False,), False, False
    model = formulation.point_model(problem, key)
    again = formulation.point_model(problem, key)
    library = compiled.library_for(model, structured._derived)
    assert compiled.library_for(again, structured._derived) == library
    # An edit of the characteristics (a module the old key's list of sources left out would
    # be served stale): here, toe measured in other units.
    exprs = formulation.characteristic_exprs

    def edited(*args, **kwargs):
        out = exprs(*args, **kwargs)
        return {**out, "toe_change": 2 * out["toe_change"]}

    monkeypatch.setattr(formulation, "characteristic_exprs", edited)
    changed = formulation.point_model(problem, key)
    assert compiled.library_for(changed, structured._derived) != library
    other_targets = formulation.point_model(problem, ((), ("camber",), (False,), False, False))
    assert compiled.library_for(other_targets, structured._derived) != library


def test_a_failing_compiler_falls_back_to_the_virtual_machine(tmp_path, monkeypatch):
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(compiled, "compiler", lambda: "false")  # a "compiler" that always fails
    x = ca.SX.sym("x")
    f = ca.Function("twice", [x], [2 * x])
    said = []
    assert compiled.compiled(f, lambda m: [m], ["twice"], wait=True, said=said.append) == [f]
    assert said == [compiled.UNCOMPILED]
    assert not list((tmp_path / "cache").glob("*.so"))


def test_a_compile_that_died_does_not_hold_up_a_wait(tmp_path, monkeypatch):
    """A lock left by a background compile that was killed (older than STALE_LOCK_SECONDS) is
    not a compile running: waiting for the background returns at once; a fresh one is waited
    for."""
    import os

    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path))
    lock = tmp_path / ".dwbopt_0123456789abcdef01234567.so.lock"
    lock.write_text("model")
    old = time.time() - compiled.STALE_LOCK_SECONDS - 60
    os.utime(lock, (old, old))
    t0 = time.perf_counter()
    compiled.wait_for_background(seconds=5.0)
    assert time.perf_counter() - t0 < 1.0
    lock.touch()
    t0 = time.perf_counter()
    compiled.wait_for_background(seconds=0.5)
    assert time.perf_counter() - t0 >= 0.5


def _square(k: float = 0.0) -> ca.Function:
    x = ca.SX.sym("x", 3)
    return ca.Function("square", [x], [ca.sumsqr(x) + ca.sin(x[0]) * x[1] + k])


@pytest.mark.skipif(compiled.compiler() is None, reason="needs a C compiler")
@pytest.mark.parametrize("damage", ["truncate", "overwrite"])
def test_a_damaged_library_is_never_loaded_and_is_compiled_again(tmp_path, monkeypatch, capsys,
                                                                 damage):
    """A library truncated after its build (its ELF header kept: loading it would kill the
    process with SIGBUS) or overwritten in place is seen by its check file, removed, and
    compiled again; the functions stay right.  (Built without loading it here: a library this
    process has mapped must not be damaged under it.)"""
    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path))
    fn = _square(1.0 if damage == "truncate" else 2.0)
    want = float(fn([1.0, 2.0, 3.0]))
    library = compiled.library_for(fn, lambda m: [m])
    compiled._build([fn], library, compiled.compiler())
    assert compiled.intact(library)
    data = library.read_bytes()
    if damage == "truncate":
        library.write_bytes(data[: len(data) // 2])
    else:
        library.write_bytes(data[:-100] + b"\x00" * 100)
    assert not compiled.intact(library)
    said = []
    again = compiled.compiled(fn, lambda m: [m], ["square"], wait=True, said=said.append)
    assert said == [compiled.COMPILED] and compiled.intact(library)
    assert float(again[0]([1.0, 2.0, 3.0])) == pytest.approx(want)
    assert "was damaged" in capsys.readouterr().err
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]   # nothing staged left


@pytest.mark.skipif(compiled.compiler() is None, reason="needs a C compiler")
def test_a_cache_that_cannot_be_written_leaves_nothing_and_stays_uncompiled(tmp_path, monkeypatch):
    import os

    monkeypatch.setenv("DWBOPT_CACHE", str(tmp_path))
    monkeypatch.setattr(os, "replace", lambda *a: (_ for _ in ()).throw(OSError(28, "No space")))
    said = []
    out = compiled.compiled(_square(), lambda m: [m], ["square"], wait=True, said=said.append)
    assert said == [compiled.UNCOMPILED] and float(out[0]([1.0, 0.0, 0.0])) == pytest.approx(
        1.0 + 0.0)
    assert list(tmp_path.iterdir()) == []
