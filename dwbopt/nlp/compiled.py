"""A compile cache for the structured NLP's per-point functions.

Each group's point functions are generated as C (CasADi's code generator), compiled once with
the system C compiler into a shared library and kept in the user's cache folder
(``$DWBOPT_CACHE``, else ``$XDG_CACHE_HOME/dwbopt`` or ``~/.cache/dwbopt``) under a key made of
the structure: the free coordinates, the group's rows and targets, a hash of the model's source
and the CasADi version.  A warm cache loads the library and needs no symbolic work, code
generation or compiling at all: the functions are built only for a cold cache.  Without a
compiler the functions stay in CasADi's virtual machine.

Large functions are compiled with ``-O0`` (the roll-centre group's Hessian takes tens of
seconds at ``-O1`` for little gain), the others with ``-O1``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from functools import lru_cache
from pathlib import Path

import casadi as ca

#: Above this many SX instructions in a group's Hessian, compile without optimisation.
OPTIMISE_UP_TO = 30_000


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


@lru_cache(maxsize=1)
def model_hash() -> str:
    """A hash of everything the point functions are made of: the model's and the
    characteristics' source, this construction, and CasADi's version."""
    package = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256(ca.__version__.encode())
    for folder in ("model", "characteristics"):
        for path in sorted((package / folder).glob("*.py")):
            digest.update(path.read_bytes())
    digest.update((package / "nlp" / "structured.py").read_bytes())
    return digest.hexdigest()[:16]


def compiled(build: Callable[[], list[ca.Function]], names: Sequence[str],
             key: str) -> list[ca.Function]:
    """The functions ``names`` from a shared library compiled once for ``key`` (see the
    module's text); ``build()`` makes them, and is called only for a cold cache or where no
    compiler is installed (then its functions are returned as they are)."""
    cc = compiler()
    if cc is None:
        return build()
    digest = hashlib.sha256(f"{model_hash()}|{key}".encode()).hexdigest()[:24]
    library = cache_folder() / f"dwbopt_{digest}.so"
    functions = None
    try:
        if not library.is_file():
            functions = build()
            if [f.name() for f in functions] != list(names):
                raise ValueError(f"compiled: built {[f.name() for f in functions]}, not {names}")
            _build(functions, library, cc)
        return [ca.external(name, str(library)) for name in names]
    except (OSError, RuntimeError, subprocess.CalledProcessError):
        # A compiler that fails, a cache that cannot be written: the same functions, uncompiled.
        return build() if functions is None else functions


def _build(functions: list[ca.Function], library: Path, cc: str) -> None:
    library.parent.mkdir(parents=True, exist_ok=True)
    hessian = max(f.n_instructions() for f in functions)
    level = "-O1" if hessian <= OPTIMISE_UP_TO else "-O0"
    with tempfile.TemporaryDirectory(prefix="dwbopt-cc-") as work:
        source = "dwbopt_points.c"
        generator = ca.CodeGenerator(source)
        for f in functions:
            generator.add(f)
        generator.generate(work + os.sep)
        built = Path(work) / library.name
        subprocess.run([cc, level, "-fPIC", "-shared", str(Path(work) / source), "-o", str(built)],
                       check=True, capture_output=True)
        # Into place in one rename: a half-written library is never loaded.
        staged = library.with_name(f".{library.name}.{os.getpid()}")
        shutil.copyfile(built, staged)
        os.replace(staged, library)
