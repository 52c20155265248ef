"""Writing a report's figures on both cores.

Drawing and encoding a PNG is most of a report's time, and each figure is independent of the
others.  Inside :func:`in_parallel` every :func:`save` is held back; when the block ends (before
anything that reads the files, such as the HTML page that embeds them), a
forked child draws every other figure while this process draws the rest (a fork shares the
figures already built, so nothing is sent).  Where there is no ``fork``, one core, or few
figures, they are drawn here in order.  A child that fails leaves its share to this process;
an interrupt stops both.
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

#: Fewer figures than this are not worth a fork.
MIN_TO_SPLIT = 4

_held: list[tuple[object, Path, dict]] | None = None


def save(fig, path: Path, **kwargs: object) -> None:
    """``fig.savefig(path, **kwargs)``, now or when the enclosing :func:`in_parallel` ends."""
    if _held is not None:
        _held.append((fig, path, kwargs))
    else:
        fig.savefig(path, **kwargs)


@contextmanager
def in_parallel() -> Iterator[None]:
    """Hold every :func:`save` of the block and write them on two cores at its end (a nested
    block writes its own at its own end: what follows it may read them)."""
    global _held
    outer, _held = _held, []
    try:
        yield
        items, _held = _held, outer
        _write(items)
    finally:
        _held = outer


def _save_all(items: list) -> None:
    for fig, path, kwargs in items:
        fig.savefig(path, **kwargs)


def _write(items: list) -> None:
    if len(items) < MIN_TO_SPLIT or not hasattr(os, "fork") or (os.cpu_count() or 1) < 2:
        _save_all(items)
        return
    mine, theirs = items[0::2], items[1::2]
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:                      # the child: its share, then out without cleanup
        code = 0
        try:
            _save_all(theirs)
        except BaseException:         # an interrupt or a failure: the parent will know
            code = 1
        os._exit(code)
    try:
        _save_all(mine)
    except BaseException:
        os.kill(pid, signal.SIGTERM)
        os.waitpid(pid, 0)
        raise
    _, status = os.waitpid(pid, 0)
    if status != 0:
        _save_all(theirs)
