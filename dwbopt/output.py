"""Result folders written completely or not at all.

Everything goes into a temporary folder beside the target; only when every file is written
is the previous result moved aside and the new one renamed into place.  An interrupted or
failed run leaves the previous result untouched.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
from collections.abc import Iterator
from pathlib import Path


class Interrupted(Exception):
    """Raised by SIGTERM so that the temporary folder is cleaned up like on Ctrl-C."""


def _raise_interrupted(signum, frame):  # noqa: ARG001 - signal handler signature
    raise Interrupted()


@contextlib.contextmanager
def result_folder(target: str | Path) -> Iterator[Path]:
    """Yield a temporary folder; on success it replaces ``target`` atomically."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{target.name}-", dir=target.parent))
    previous = signal.getsignal(signal.SIGTERM)
    with contextlib.suppress(ValueError):  # not in the main thread: keep the default
        signal.signal(signal.SIGTERM, _raise_interrupted)
    try:
        yield tmp
        old = None
        if target.exists():
            old = target.parent / f".old-{target.name}-{os.getpid()}"
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        with contextlib.suppress(ValueError):
            signal.signal(signal.SIGTERM, previous)
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
