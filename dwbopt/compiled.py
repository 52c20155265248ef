"""A compile cache for CasADi functions: the structured NLP's point functions, the tolerance
Monte Carlo's sample function.

A group of functions is *derived* from one *model* function (a point's rows of g and share of
the objective; its derivatives are the derived functions).  The cache key is made of the
model's own serialisation, the source of the module that derives from it, the C flags and
CasADi's version: any change to what the functions are made of, wherever in the code it was
made, is a new key.  A warm cache loads the shared library and derives nothing; the libraries
are kept in the user's cache folder (``$DWBOPT_CACHE``, else ``$XDG_CACHE_HOME/dwbopt`` or
``~/.cache/dwbopt``).

A cold cache never makes a solve wait for the compiler unless asked to (``wait``): the derived
functions are returned as they are, for CasADi's virtual machine, while a detached,
idle-priority process (this module run as a program) waits for the command to end (at most
:data:`DEFER_SECONDS`), derives them again from the model, writes their C code, compiles it and
puts the library in place in one rename; the next solve of the same structure loads it.  Without
a compiler the functions stay in the virtual machine.

Large functions are compiled with ``-O0`` (the roll-centre group's Hessian takes tens of
seconds at ``-O1`` for little gain), the others with ``-O1``.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import inspect
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import casadi as ca

#: Above this many SX instructions in a group's Hessian, compile without optimisation.
OPTIMISE_UP_TO = 30_000

#: A background compile whose lock is older than this is taken to have died.
STALE_LOCK_SECONDS = 600.0

#: What :func:`compiled` did, as said in a command's progress line.
LOADED, COMPILED, BACKGROUND, UNCOMPILED = ("loaded compiled", "compiled now",
                                            "compiling in the background", "uncompiled")


def cache_folder() -> Path:
    if os.environ.get("DWBOPT_CACHE"):
        return Path(os.environ["DWBOPT_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "dwbopt"


def compiler() -> str | None:
    return shutil.which("gcc") or shutil.which("cc")


def wanted() -> bool:
    """Compile by default where a compiler is installed, unless ``DWBOPT_NO_COMPILE`` is set."""
    return compiler() is not None and not os.environ.get("DWBOPT_NO_COMPILE")


def library_for(model: ca.Function, derive: Callable[[ca.Function], list[ca.Function]]) -> Path:
    """The cache's library for the functions ``derive(model)`` (see the module's text)."""
    digest = hashlib.sha256(ca.__version__.encode())
    digest.update(model.serialize().encode())
    digest.update(Path(inspect.getsourcefile(derive) or "").read_bytes())
    digest.update(f"{OPTIMISE_UP_TO}|-fPIC -shared".encode())
    return cache_folder() / f"dwbopt_{digest.hexdigest()[:24]}.so"


def as_is(fn: ca.Function) -> list[ca.Function]:
    """The ``derive`` of a function compiled as it is (nothing derived from it)."""
    return [fn]


def compiled(model: ca.Function, derive: Callable[[ca.Function], list[ca.Function]],
             names: Sequence[str], wait: bool = False,
             said: Callable[[str], None] | None = None,
             later: Background | None = None) -> list[ca.Function]:
    """The functions ``names`` of ``derive(model)``, from the compile cache (see the module's
    text): loaded from a warm cache; from a cold one compiled now with ``wait``, else returned
    uncompiled while a background process compiles them for the next call (the process of
    ``later``, when given, started by its owner with the other cold libraries).  ``said`` is
    told which of :data:`LOADED`, :data:`COMPILED`, :data:`BACKGROUND`, :data:`UNCOMPILED` it
    did."""
    said = said or (lambda _: None)
    cc = compiler()
    if cc is None:
        said(UNCOMPILED)
        return derive(model)
    library = library_for(model, derive)
    if library.is_file():
        if intact(library):
            try:
                functions = [ca.external(name, str(library)) for name in names]
                said(LOADED)
                return functions
            except RuntimeError:
                pass
        # Truncated, overwritten or unloadable (loading a truncated library can kill the
        # process with SIGBUS), or an older dwbopt's without a check file: removed, and
        # compiled again below like a cold one.
        if _check_file(library).exists():
            print(f"dwbopt: notice: the compile cache's {library.name} was damaged; it is "
                  "compiled again (uncompiled meanwhile)", file=sys.stderr)
        _discard(library)
    functions = derive(model)
    if [f.name() for f in functions] != list(names):
        raise ValueError(f"compiled: derived {[f.name() for f in functions]}, not {list(names)}")
    try:
        if wait:
            _build(functions, library, cc)
            loaded = [ca.external(name, str(library)) for name in names]
            said(COMPILED)
            return loaded
        if later is None:
            later = Background(derive)
            later.add(model, library)
            later.start()
        else:
            later.add(model, library)   # or already under way elsewhere
        said(BACKGROUND)
    except (OSError, RuntimeError, subprocess.CalledProcessError):
        # A compiler that fails, a cache that cannot be written: the same functions, uncompiled.
        said(UNCOMPILED)
    return functions


def _generate(functions: list[ca.Function], work: Path) -> tuple[Path, str]:
    """The functions' C source in ``work``, and the optimisation level to compile it at."""
    hessian = max(f.n_instructions() for f in functions)
    level = "-O1" if hessian <= OPTIMISE_UP_TO else "-O0"
    source = "dwbopt_points.c"
    generator = ca.CodeGenerator(source)
    for f in functions:
        generator.add(f)
    generator.generate(str(work) + os.sep)
    return work / source, level


#: How much of each end of a library its check covers (bytes): with its size, enough to see a
#: truncated or overwritten file without reading a 10 MB library on every solve.
CHECKED_BYTES = 1 << 16


def _fingerprint(path: Path) -> str:
    """The size of ``path`` and a hash of its first and last :data:`CHECKED_BYTES`."""
    size = path.stat().st_size
    digest = hashlib.sha256(str(size).encode())
    with open(path, "rb") as fh:
        digest.update(fh.read(CHECKED_BYTES))
        fh.seek(max(0, size - CHECKED_BYTES))
        digest.update(fh.read(CHECKED_BYTES))
    return f"{size} {digest.hexdigest()}"


def _check_file(library: Path) -> Path:
    return library.with_name(f"{library.name}.check")


def intact(library: Path) -> bool:
    """Whether ``library`` is the file its build left (its check file says so)."""
    try:
        return _check_file(library).read_text(encoding="ascii") == _fingerprint(library)
    except (OSError, UnicodeDecodeError):
        return False


def _discard(library: Path) -> None:
    for path in (library, _check_file(library)):
        with contextlib.suppress(OSError):
            path.unlink(missing_ok=True)


def _compile(command: list[str], work: Path) -> None:
    """Run the compiler in a process group of its own, its temporary files (the ``cc*.s`` of
    its passes) in ``work``: a stop (Ctrl-C, SIGTERM) while it runs ends the whole group —
    gcc's ``cc1`` and ``as`` too — and leaves no file behind."""
    env = {**os.environ, "TMPDIR": str(work)}
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                               start_new_session=True)
    try:
        _, err = process.communicate()
    except BaseException:
        with contextlib.suppress(OSError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()
        raise
    if process.returncode != 0:
        raise subprocess.CalledProcessError(process.returncode, command, stderr=err)


def _build(functions: list[ca.Function], library: Path, cc: str) -> None:
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="dwbopt-cc-") as work:
        source, level = _generate(functions, Path(work))
        built = Path(work) / library.name
        _compile([cc, level, "-fPIC", "-shared", str(source), "-o", str(built)], Path(work))
        # Into place in one rename, its check file first: a half-written library is never
        # loaded, and one damaged later is seen before it is.
        staged = library.with_name(f".{library.name}.{os.getpid()}")
        check = _check_file(library)
        staged_check = check.with_name(f".{check.name}.{os.getpid()}")
        try:
            shutil.copyfile(built, staged)
            staged_check.write_text(_fingerprint(staged), encoding="ascii")
            os.replace(staged_check, check)
            os.replace(staged, library)
        finally:      # a full or read-only cache leaves nothing behind
            for path in (staged, staged_check):
                with contextlib.suppress(OSError):
                    path.unlink(missing_ok=True)


class Background:
    """Cold libraries to compile in one detached, idle-priority process (:meth:`start`) that
    derives the functions from each model, generates their C code and compiles it (this module
    run as a program: the command's own process does none of that work)."""

    def __init__(self, derive: Callable[[ca.Function], list[ca.Function]]):
        self.where = f"{derive.__module__}:{derive.__qualname__}"
        self.jobs: list[tuple[Path, Path]] = []     # (lock, library)

    def add(self, model: ca.Function, library: Path) -> None:
        """Take ``library`` on, unless another process is compiling it already (its lock is
        fresh); the lock holds the model."""
        library.parent.mkdir(parents=True, exist_ok=True)
        lock = library.with_name(f".{library.name}.lock")
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            if time.time() - lock.stat().st_mtime < STALE_LOCK_SECONDS:
                return
            lock.unlink(missing_ok=True)    # a compile that died: this one takes over
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        try:
            os.write(fd, model.serialize().encode())
        finally:
            os.close(fd)
        self.jobs.append((lock, library))

    def start(self) -> None:
        """One process for every library taken on (none when there is none)."""
        if not self.jobs:
            return
        args = [str(path) for job in self.jobs for path in job]
        try:
            subprocess.Popen([sys.executable, "-c", _LAUNCH, self.where, *args],
                             stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, close_fds=True, **_OWN_GROUP)
        except OSError:
            for lock, _ in self.jobs:     # nothing will compile them: free them for another
                lock.unlink(missing_ok=True)
            raise
        self.jobs = []


#: The background job waits this long for the command that started it to end (a command-line
#: solve usually does), so that it never shares the machine with it; a longer-lived process (a
#: script, a study's worker) gets its libraries this much later.
DEFER_SECONDS = 3.0

#: The background job's start: the idle scheduling class (gcc inherits it) before anything is
#: imported, a wait for its parent (:data:`DEFER_SECONDS`), then this module as a program.  It
#: stays in the command's session, where Linux weighs priorities against the command's own (a
#: session of its own would be scheduled as a group beside the command's, with an equal share
#: whatever its priority).
_LAUNCH = f"""
import contextlib, os, runpy, time
with contextlib.suppress(OSError, AttributeError):
    os.nice(19)
    os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
parent, deadline = os.getppid(), time.monotonic() + {DEFER_SECONDS!r}
while os.getppid() == parent and time.monotonic() < deadline:
    time.sleep(0.05)
runpy.run_module({__name__!r}, run_name="__main__")
"""

#: A process group of its own: a Ctrl-C at the terminal stops the command, not the compile.
_OWN_GROUP = ({"process_group": 0} if sys.version_info >= (3, 11)
              else {"preexec_fn": os.setpgrp})


def _compile_jobs(where: str, jobs: list[tuple[Path, Path]]) -> None:
    """The background process: for each (lock, library), the model from its lock file, the
    functions derived by the function named ``module:name``, compiled into place; each lock
    goes whatever happens to its library."""
    module, name = where.split(":")
    derive = getattr(importlib.import_module(module), name)
    for lock, library in jobs:
        try:
            _build(derive(ca.Function.deserialize(lock.read_text())), library, compiler() or "cc")
        except (OSError, RuntimeError, subprocess.CalledProcessError):
            pass              # that library stays cold: the next solve runs uncompiled again
        finally:
            lock.unlink(missing_ok=True)


def _compiling() -> bool:
    """Whether a background compile of this cache folder is running: a fresh lock (a stale
    one is a compile that died, :data:`STALE_LOCK_SECONDS`, and the next cold solve takes it
    over)."""
    now = time.time()
    for lock in cache_folder().glob(".dwbopt_*.so.lock"):
        try:
            if now - lock.stat().st_mtime < STALE_LOCK_SECONDS:
                return True
        except FileNotFoundError:
            continue          # finished meanwhile
    return False


def wait_for_background(seconds: float = 300.0) -> None:
    """Wait until no background compile of this cache folder is running (for tests and the
    bench, which measure the compiled path)."""
    deadline = time.monotonic() + seconds
    while _compiling() and time.monotonic() < deadline:
        time.sleep(0.05)


if __name__ == "__main__":   # the background compile (see Background)
    _paths = [Path(a) for a in sys.argv[2:]]
    _compile_jobs(sys.argv[1], list(zip(_paths[::2], _paths[1::2], strict=True)))
