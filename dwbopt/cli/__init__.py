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


#: The commands that draw figures unless given ``--no-plots``.
PLOTTING = ("analyze", "solve", "compare", "study", "explore", "pareto", "tolerance", "loads")


def main(argv: list[str] | None = None) -> int:
    """Run one ``dwbopt`` command; returns its exit code."""
    from .main import main as run

    return run(argv)


def console() -> None:
    """The ``dwbopt`` console command: run, flush, and leave without the interpreter's
    shutdown, during which a signal would kill the process instead of stopping it cleanly.

    A command that will plot forks its figures' renderer first, before any import of the
    command line (:mod:`dwbopt.report.render`): matplotlib is then imported on the other core
    while the command reads, builds and solves."""
    from ..report import render

    args = sys.argv[1:]
    if args and args[0] in PLOTTING and not {"--no-plots", "-h", "--help"} & set(args):
        render.start()
    try:
        code = main()
    finally:   # one still at work belongs to a command that stopped before its figures
        render.stop()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


__all__ = ["console", "main"]
