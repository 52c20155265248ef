"""Never lose a result, whatever the user or the machine does (issue 16's cases, by number)."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dwbopt.io.examples import example
from dwbopt.io.result_folder import MARKER, PARTIAL, OutputFolder

from ..helpers import run_cli

OFFSET = example("mori2014_offset.yaml")
OFFSET_TEXT = OFFSET.read_text()
PROBLEM = f"""\
name: p
start: {OFFSET}
design:
  tie_rod_inner.z: [-50, 0]
grid: {{wheel_stroke: [-40, 0, 40], rack_stroke: [0]}}
targets:
  - {{quantity: toe_change, target: 0}}
"""
ENV = {**os.environ, "MPLBACKEND": "Agg"}


def dwbopt(*args: str, env: dict | None = None, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "dwbopt", *args], capture_output=True, text=True,
                          env={**ENV, **(env or {})}, timeout=300, **kw)


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file of a result folder but dwbopt's own bookkeeping."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name not in (MARKER, PARTIAL)}


def leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith(".dwbopt-"))


def guarded(proc: subprocess.Popen, timeout: float = 60.0) -> bool:
    """Wait until ``proc`` handles SIGTERM (its caught-signals mask in /proc) or has ended;
    True if it handles it.  What comes before is the unguarded window: the interpreter's
    start-up, which no Python code can shorten."""
    deadline = time.monotonic() + timeout
    while proc.poll() is None and time.monotonic() < deadline:
        try:
            with open(f"/proc/{proc.pid}/status") as status:
                mask = next(int(line.split()[1], 16) for line in status if line.startswith("SigCgt:"))
        except (OSError, StopIteration):
            mask = 0
        if mask & (1 << (signal.SIGTERM - 1)):
            return True
        time.sleep(0.001)
    return False


@pytest.fixture
def files(tmp_path):
    layout = tmp_path / "layout.yaml"
    layout.write_text(OFFSET_TEXT)
    problem = tmp_path / "p.yaml"
    problem.write_text(PROBLEM)
    return layout, problem


# 1. A command never replaces another command's results, nor results for another input ------

def test_analyze_of_a_solution_does_not_replace_the_solve(tmp_path, files):
    _, problem = files
    out = tmp_path / "res"
    assert run_cli(["solve", str(problem), "--out", str(out)])[0] == 0
    before = snapshot(out)
    code, _, err = run_cli(["analyze", str(out / "solution.yaml"), "--out", str(out)])
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "holds the results of `dwbopt solve` of p.yaml" in err and "--force" in err
    assert snapshot(out) == before
    assert run_cli(["analyze", str(out / "solution.yaml"), "--out", str(out), "--force"])[0] == 0
    assert not (out / "report.md").exists() and (out / "summary.md").exists()


def test_relative_paths_match_their_own_results_again(tmp_path, files, monkeypatch):
    # The README's own commands: relative input and output, run twice (and from a fresh
    # clone, whose committed results were written elsewhere).
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert run_cli(["analyze", "layout.yaml", "--stroke", "0", "--out", "results/r"])[0] == 0
    moved = tmp_path / "clone"
    moved.mkdir()
    (tmp_path / "layout.yaml").rename(moved / "layout.yaml")
    (tmp_path / "results").rename(moved / "results")
    monkeypatch.chdir(moved)
    assert run_cli(["analyze", "layout.yaml", "--stroke", "0", "--out", "results/r"])[0] == 0


def test_same_command_same_input_replaces_another_input_does_not(tmp_path, files):
    layout, _ = files
    out = tmp_path / "res"
    assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(out)])[0] == 0
    assert run_cli(["analyze", str(layout), "--stroke", "0,10", "--out", str(out)])[0] == 0
    other = tmp_path / "other.yaml"
    other.write_text(OFFSET_TEXT)
    code, _, err = run_cli(["analyze", str(other), "--out", str(out)])
    assert code == 2 and "holds the results of `dwbopt analyze` of layout.yaml" in err


# 2. SIGTERM or Ctrl-C while IPOPT iterates ---------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("action", ["term", "int"])
def test_a_signal_during_the_iterations_exits_130_and_keeps_the_results(tmp_path, files, action):
    _, problem = files
    out = tmp_path / "res"
    assert run_cli(["solve", str(problem), "--out", str(out)])[0] == 0
    before = snapshot(out)
    r = dwbopt("solve", str(problem), "--out", str(out),
               env={"DWBOPT_TEST_HOOK": f"ipopt-iteration:{action}"})
    assert r.returncode == 130, r.stderr
    assert r.stderr.strip() == "dwbopt: interrupted; previous results were left untouched"
    assert snapshot(out) == before and leftovers(tmp_path) == []


# 3. Signals at other moments, and 4. leftovers of killed runs --------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.0, 0.02, 0.08, 0.2, 0.5])
def test_a_signal_during_start_up_and_imports_is_a_clean_stop(tmp_path, files, delay):
    """From the moment the handler is installed (``delay`` after it, through the imports and
    the model build), whatever the machine's load."""
    layout, _ = files
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--out",
                             str(tmp_path / "res")], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                            text=True, env=ENV)
    assert guarded(proc)
    time.sleep(delay)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    if proc.returncode == 0:  # it finished first: nothing to see
        return
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["dwbopt: interrupted; previous results were left untouched"]
    assert not (tmp_path / "res").exists() and leftovers(tmp_path) == []


def test_the_unguarded_window_is_the_interpreters_own_start_up():
    """Before its handler a signal kills dwbopt as any program: that window must be no longer
    than a bare interpreter's start-up to its first statement, measured side by side."""
    def window(args: list[str]) -> float:
        t0 = time.perf_counter()
        proc = subprocess.Popen([sys.executable, *args], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, env=ENV)
        try:
            assert guarded(proc)
            return time.perf_counter() - t0
        finally:
            proc.kill()
            proc.wait()

    bare = ["-c", "import signal, time; signal.signal(signal.SIGTERM, print); time.sleep(30)"]
    ours = ["-m", "dwbopt", "analyze", str(OFFSET), "--stroke", "-60:60:1", "--no-plots",
            "--out", os.devnull]
    bare_s, ours_s = [], []
    for _ in range(5):   # interleaved, the medians: the machine's load falls on both
        bare_s.append(window(bare))
        ours_s.append(window(ours))
    assert float(np.median(ours_s)) < 1.25 * float(np.median(bare_s)) + 0.015, (ours_s, bare_s)


def rerun_with_hook(tmp_path: Path, layout: Path, hook: str):
    """An earlier result in ``res``, then a run over it stopped by the test hook ``hook``:
    (the folder, the earlier result's files, the stopped run)."""
    out = tmp_path / "res"
    assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(out)])[0] == 0
    old = snapshot(out)
    r = dwbopt("analyze", str(layout), "--stroke", "0,10", "--out", str(out),
               env={"DWBOPT_TEST_HOOK": hook})
    return out, old, r


@pytest.mark.slow
@pytest.mark.parametrize("phase, complete", [("written", "old"), ("commit", "new"),
                                             ("exchanged", "new")])
def test_a_signal_in_the_commit_window_completes_or_leaves_the_commit(tmp_path, files, phase, complete):
    out, old, r = rerun_with_hook(tmp_path, files[0], f"{phase}:term")
    assert r.returncode == 130, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    if complete == "old":
        assert snapshot(out) == old and "left untouched" in r.stderr
    else:
        assert "characteristics.csv" in snapshot(out) and snapshot(out) != old
        assert "interrupted after writing" in r.stderr
    assert leftovers(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("phase", ["written", "commit", "exchanged"])
def test_a_killed_commit_leaves_old_or_new_and_the_next_run_cleans_up(tmp_path, files, phase):
    layout = files[0]
    out, old, r = rerun_with_hook(tmp_path, layout, f"{phase}:kill")
    assert r.returncode == -signal.SIGKILL
    now = snapshot(out)
    assert now == old or ("characteristics.csv" in now and len(now) == len(old))
    assert run_cli(["analyze", str(layout), "--stroke", "0,20", "--out", str(out)])[0] == 0
    assert leftovers(tmp_path) == [] and not (out / PARTIAL).exists()


def test_an_old_result_half_removed_is_removed_by_the_next_run(tmp_path, files):
    """Killed while the replaced result is being removed (its marker perhaps gone already):
    the new result stands, and the next run removes what is left of the old one."""
    layout = files[0]
    out, _, r = rerun_with_hook(tmp_path, layout, "removing:kill")
    assert r.returncode == -signal.SIGKILL and "characteristics.csv" in snapshot(out)
    left = [p for p in tmp_path.iterdir() if p.name.startswith(".dwbopt-trash-")]
    assert len(left) == 1
    (left[0] / MARKER).unlink(missing_ok=True)         # as a removal cut short would leave it
    assert run_cli(["analyze", str(layout), "--stroke", "0,20", "--out", str(out)])[0] == 0
    assert leftovers(tmp_path) == []


def test_a_symlinked_out_is_written_through(tmp_path, files):
    layout, _ = files
    real = tmp_path / "real"
    link = tmp_path / "link"
    link.symlink_to(real)
    for _ in range(2):
        assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(link)])[0] == 0
    assert link.is_symlink() and (real / "summary.md").is_file()
    assert leftovers(tmp_path) == []


def test_a_second_writer_is_told_and_the_first_keeps_its_folder(tmp_path, files):
    layout, _ = files
    out = tmp_path / "res"
    with OutputFolder(out, "analyze", (layout,)):
        code, _, err = run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(out)])
    assert code == 1 and err.strip() == (f"dwbopt: error: {out}: another dwbopt run is writing "
                                         "this folder now; try again when it has finished")
    assert not out.exists()


def test_result_folders_get_the_umask_mode(tmp_path, files):
    layout, _ = files
    old = os.umask(0o022)
    try:
        assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(tmp_path / "res")])[0] == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "res").stat().st_mode) == 0o755


# 5. Unbounded input ----------------------------------------------------------------------

BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 10)}]\n" for i in range(8))


@pytest.mark.parametrize("name, text, fragment", [
    ("alias bomb", BOMB, "an alias bomb?"),
    ("recursive alias", "a: &a [1, *a]\n", "a recursive alias"),
    ("deep nesting", "a: " + "[" * 10000 + "]" * 10000 + "\n", "nests"),
    ("huge file", "a: 1\n" + "#" * (2 << 20) + "\n", "a dwbopt file is at most"),
])
def test_hostile_files_are_refused_quickly_and_small(tmp_path, name, text, fragment):
    path = tmp_path / "f.yaml"
    path.write_text(text)
    t0 = time.perf_counter()
    # The child reports its own peak memory (RUSAGE_CHILDREN would be the largest of every
    # child this test process has run).
    run = ("import resource, sys\nfrom dwbopt.cli import main\ntry:\n    code = main(sys.argv[1:])\n"
           "finally:\n    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\nsys.exit(code)")
    r = subprocess.run([sys.executable, "-c", run, "analyze", str(path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, env=ENV, timeout=300)
    assert time.perf_counter() - t0 < 10
    assert r.returncode == 2 and fragment in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert int(r.stdout.split()[-1]) < 1 << 20  # KiB: under 1 GB


def test_the_alias_bomb_is_refused_as_fast_as_a_typo(tmp_path):
    """Refused as it is composed, before anything is expanded: milliseconds, like any error."""
    from dwbopt.errors import InputError
    from dwbopt.io.yamlio import load_yaml

    def refusal_seconds(text: str, fragment: str) -> float:
        path = tmp_path / "f.yaml"
        path.write_text(text)
        t0 = time.perf_counter()
        with pytest.raises(InputError, match=fragment):
            load_yaml(path)
        return time.perf_counter() - t0

    typo = min(refusal_seconds(BOMB.replace("]\nc:", "\nc:"), "not valid YAML") for _ in range(3))
    bomb = min(refusal_seconds(BOMB, "alias bomb") for _ in range(3))
    assert bomb < typo + 0.02, (bomb, typo)


def test_devices_and_pipes_are_not_read(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    for path in ("/dev/zero", "/dev/urandom", str(fifo)):
        code, _, err = run_cli(["analyze", path, "--out", str(tmp_path / "o")])
        assert code == 2 and "is not a regular file" in err, err


@pytest.mark.parametrize("args, fragment", [
    (["--stroke", "-60:60:0.0001"], "raise it with --max-states"),
    (["--rack", "0,1e6"], "raise it with --max-states"),
    (["--stroke", ","], "a grid needs at least one stroke"),
    (["--stroke", "nan"], "must be finite"),
    (["--rack", "inf"], "must be finite"),
    (["--rack", "0,0"], "lists a rack stroke twice"),
    (["--max-states", "0"], "--max-states: must be at least 1"),
])
def test_grids_are_limited_and_checked(tmp_path, files, args, fragment):
    layout, _ = files
    code, _, err = run_cli(["analyze", str(layout), *args, "--out", str(tmp_path / "o")])
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args, fragment", [
    (["--budget", "nan"], "--budget: must be seconds"),
    (["--budget", "-1"], "--budget: must be seconds"),
    (["--states", "-5"], "--states: must be a whole number"),
    (["--sizes", "1.5,3"], "--sizes: must be whole numbers"),
])
def test_bench_arguments_are_finite(tmp_path, args, fragment):
    code, _, err = run_cli(["bench", "--quick", *args, "--out", str(tmp_path / "b")])
    assert code == 2 and fragment in err, err


# 6. Bad input is exit 2 with one line --------------------------------------------------------

@pytest.mark.parametrize("old, new, fragment", [
    ("spindle_length: 100", "spindle_length: 1" + "0" * 400, "too large"),
    ("spindle_length: 100", "spindle_length: !!float abc", "not valid YAML"),
    ("spindle_length: 100", "spindle_length: 100\x00", "not valid YAML"),
    ("spindle_length: 100", "spindle_length: 1\x07", "not valid YAML"),
])
def test_bad_values_are_input_errors(tmp_path, old, new, fragment):
    path = tmp_path / "l.yaml"
    path.write_text(OFFSET_TEXT.replace(old, new))
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err
    assert "internal error" not in err


def test_odd_file_names_are_input_errors(tmp_path):
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    undecodable = os.fsdecode(str(tmp_path).encode() + b"/\xff\xfe.yaml")
    for name in ("a\0b.yaml", "x" * 300 + ".yaml", str(loop), undecodable):
        code, _, err = run_cli(["analyze", name, "--out", str(tmp_path / "o")])
        assert code == 2 and len(err.strip().splitlines()) == 1 and "internal error" not in err, err


@pytest.mark.parametrize("option, fragment", [
    ("hessian_approximation: sometimes", "'sometimes' is not one of exact, limited-memory"),
    ("print_level: 13", "13 is outside IPOPT's range [0, 12]"),
    ("mu_strategy: yolo", "'yolo' is not one of adaptive, monotone"),
    ("linear_solver: ma57", "the HSL solvers are not installed"),
    ("max_iter: 100000000000000000000", "outside IPOPT's range"),
    ("bound_frac: 0.9", "outside IPOPT's range (0, 0.5]"),
])
def test_ipopt_options_are_checked_before_the_build(tmp_path, files, option, fragment):
    _, problem = files
    problem.write_text(PROBLEM + f"solver: {{{option}}}\n")
    out = tmp_path / "o"
    code, stdout, err = run_cli(["solve", str(problem), "--out", str(out)])
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err
    assert "IPOPT ..." not in stdout and not out.exists()


def test_unwritable_outputs_are_refused_before_computing(tmp_path, files):
    _, problem = files
    (tmp_path / "afile").write_text("x")
    readonly = tmp_path / "ro"
    readonly.mkdir()
    readonly.chmod(0o500)
    try:
        for out, fragment in ((tmp_path / "afile" / "res", "is not a folder"),
                              (readonly / "res", "cannot write in")):
            code, stdout, err = run_cli(["solve", str(problem), "--out", str(out)])
            if os.geteuid() == 0 and fragment == "cannot write in":
                continue  # root writes anywhere
            assert code == 2 and fragment in err and stdout == "", err
    finally:
        readonly.chmod(0o700)


@pytest.mark.slow
def test_a_closed_or_full_stdout_is_still_success(tmp_path, files):
    layout, _ = files
    out = tmp_path / "res"
    # `dwbopt analyze ... | head -1`
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0 and err == ""
    assert (out / "summary.md").is_file()
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--out", str(out)],
                           stdout=full, stderr=subprocess.PIPE, text=True, env=ENV, timeout=120)
    assert r.returncode == 0 and r.stderr == ""
    r = dwbopt("analyze", str(layout), "--out", str(out), env={"PYTHONIOENCODING": "ascii"})
    assert r.returncode == 0 and r.stderr == "" and "\\u03b8" in r.stdout


# 7. Paths --------------------------------------------------------------------------------

@pytest.mark.parametrize("name, folder", [("../../escaped", "escaped"),
                                          ("IRG front / v2", "IRG-front-v2"),
                                          ("'line\\nbreak'", "line-nbreak")])
def test_names_become_safe_folder_names(tmp_path, name, folder):
    work = tmp_path / "work"
    work.mkdir()
    layout = work / "l.yaml"
    layout.write_text(OFFSET_TEXT.replace("name: mori2014-offset", f"name: {name}"))
    r = dwbopt("analyze", "l.yaml", "--stroke", "0", cwd=work)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (work / "results").iterdir()) == [folder]
    assert not (tmp_path / "escaped").exists()


def test_references_stay_in_the_problem_folder_and_foreign_text_is_not_echoed(tmp_path, files):
    _, problem = files
    secret = tmp_path / "secret.txt"
    secret.write_text("SECRET-FIRST-LINE: root:x:0:0\n")
    sub = tmp_path / "sub"
    sub.mkdir()
    rel = sub / "p.yaml"
    rel.write_text(PROBLEM.replace(f"start: {OFFSET}", "start: ../secret.txt"))
    code, _, err = run_cli(["solve", str(rel), "--out", str(tmp_path / "o")])
    assert code == 2 and "leaves the folder of p.yaml" in err and "SECRET" not in err
    absolute = sub / "q.yaml"
    absolute.write_text(PROBLEM.replace(f"start: {OFFSET}", f"start: {secret}"))
    code, _, err = run_cli(["solve", str(absolute), "--out", str(tmp_path / "o")])
    assert code == 2 and "is not a valid layout file" in err and "SECRET" not in err, err


# 8. Selections ---------------------------------------------------------------------------

@pytest.mark.parametrize("selection, fragment", [
    ("stroke: 40.00005", "40.00005 mm is not on the grid's stroke values"),
    ("stroke: []", "an empty list selects no grid point"),
])
def test_selections_must_hit_the_grid(tmp_path, files, selection, fragment):
    _, problem = files
    problem.write_text(PROBLEM.replace("{quantity: toe_change, target: 0}",
                                       f"{{quantity: toe_change, {selection}, target: 0}}"))
    code, _, err = run_cli(["solve", str(problem), "--out", str(tmp_path / "o")])
    assert code == 2 and fragment in err, err


def test_a_nan_characteristic_never_leaves_with_exit_0(tmp_path, files, monkeypatch):
    import dwbopt.analysis.analyze as an

    real = an.evaluate

    def with_a_nan(mechanism, params, q, rack, *which):
        values = real(mechanism, params, q, rack, *which)
        if "roll_centre_height" in values:
            values["roll_centre_height"] = np.where(np.arange(len(rack)) == 0, np.nan,
                                                    values["roll_centre_height"])
        return values

    monkeypatch.setattr(an, "evaluate", with_a_nan)
    layout, _ = files
    code, _, err = run_cli(["analyze", str(layout), "--stroke", "0,10", "--out", str(tmp_path / "o")])
    assert code == 1 and "roll_centre_height at wheel stroke 0 mm, rack 0 mm is not a number" in err


# 9. Noise --------------------------------------------------------------------------------

@pytest.mark.slow
def test_clean_runs_print_nothing_on_stderr(tmp_path):
    layout = tmp_path / "l.yaml"
    layout.write_text(OFFSET_TEXT.replace("name: mori2014-offset", "name: 前輪サスペンション"))
    locked = tmp_path / "mpl"
    locked.mkdir()
    locked.chmod(0o500)
    r = dwbopt("analyze", str(layout), "--stroke", "0", "--out", str(tmp_path / "o"),
               env={"MPLCONFIGDIR": str(locked)})
    locked.chmod(0o700)
    assert r.returncode == 0 and r.stderr == ""


def test_a_key_with_a_newline_gives_a_one_line_error(tmp_path):
    path = tmp_path / "l.yaml"
    path.write_text(OFFSET_TEXT + '"bad\\nkey": 1\n')
    code, _, err = run_cli(["analyze", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and len(err.strip().splitlines()) == 1 and "bad\\nkey" in err, err


# Property: an interrupted run leaves the old or the new result, and no temporary folder
# survives the next run.

@pytest.mark.slow
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(delay=st.floats(0.0, 2.5), how=st.sampled_from([signal.SIGTERM, signal.SIGINT, signal.SIGKILL]))
def test_interrupted_at_random_the_folder_is_old_or_new(tmp_path_factory, delay, how):
    tmp = tmp_path_factory.mktemp("prop")
    layout = tmp / "layout.yaml"
    layout.write_text(OFFSET_TEXT)
    out, reference = tmp / "res", tmp / "ref"
    assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(out)])[0] == 0
    assert run_cli(["analyze", str(layout), "--stroke", "-30:30:10", "--out", str(reference)])[0] == 0
    old, new = snapshot(out), snapshot(reference)
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "analyze", str(layout), "--stroke",
                             "-30:30:10", "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, env=ENV)
    assert guarded(proc) or how == signal.SIGKILL   # a kill needs no handler
    time.sleep(delay)
    proc.send_signal(how)
    proc.wait(timeout=120)
    assert proc.returncode in (0, 130, -signal.SIGKILL), proc.stderr.read()
    assert snapshot(out) in (old, new)
    assert run_cli(["analyze", str(layout), "--stroke", "0", "--out", str(out)])[0] == 0
    assert snapshot(out) == old and leftovers(tmp) == []


@pytest.mark.slow
def test_sigint_during_the_build_of_a_large_grid_stops_within_two_seconds(tmp_path):
    # 481 strokes × 3 racks = 1443 grid points: the expanded construction took minutes to
    # build, and ignored Ctrl-C meanwhile.
    problem = tmp_path / "big.yaml"
    problem.write_text(PROBLEM.replace("grid: {wheel_stroke: [-40, 0, 40], rack_stroke: [0]}",
                                       "grid: {wheel_stroke: -60:60:0.25, rack_stroke: [0, 20, 40]}"))
    proc = subprocess.Popen([sys.executable, "-m", "dwbopt", "solve", str(problem), "--no-compile",
                             "--out", str(tmp_path / "res")], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=ENV)
    time.sleep(1.0)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert time.perf_counter() - sent < 2.0
    assert proc.returncode == 130 and "interrupted" in err
    assert not (tmp_path / "res").exists()
