"""The ``dwbopt`` command line.

Run as the ``dwbopt`` console command (or ``python -m dwbopt``), the stop signals are handled
from the moment this package is imported, before the heavier imports: a signal then ends the
process with one line and exit code 130 (:mod:`dwbopt.interrupts`).
"""

import os
import sys
from pathlib import Path

from .. import interrupts

if sys.argv and Path(sys.argv[0]).name == "dwbopt":
    interrupts.install()


def main(argv: list[str] | None = None, renderer: bool = False) -> int:
    """Run one ``dwbopt`` command; returns its exit code.  ``renderer``: a plotting command
    starts its figures' renderer at once (:func:`dwbopt.report.render.start`)."""
    from .main import main as run

    return run(argv, renderer)


def console() -> None:
    """The ``dwbopt`` console command: run, flush, and leave without the interpreter's
    shutdown, during which a signal would kill the process instead of stopping it cleanly."""
    code = main(renderer=True)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


__all__ = ["console", "main"]
