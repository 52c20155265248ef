"""The ``dwbopt`` command line.

Run as the ``dwbopt`` console command (or ``python -m dwbopt``), the stop signals are handled
from the moment this package is imported, before the heavier imports: a signal then ends the
process with one line and exit code 130 (:mod:`dwbopt.interrupts`).
"""

import sys
from pathlib import Path

from .. import interrupts

if sys.argv and Path(sys.argv[0]).name == "dwbopt":
    interrupts.install()


def main(argv: list[str] | None = None) -> int:
    """Run one ``dwbopt`` command; returns its exit code."""
    from .main import main as run

    return run(argv)


__all__ = ["main"]
