"""Result folders written completely or not at all.

Everything goes into a temporary folder beside the target; only when every file is written
is the previous result moved aside and the new one renamed into place.  An interrupted or
failed run leaves the previous result untouched.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from ..errors import InputError

MARKER = ".dwbopt-result"


def check_target(target: Path) -> None:
    """Refuse to replace anything but an earlier dwbopt result (or an empty folder)."""
    if target.exists() and not target.is_dir():
        raise InputError("command line", "--out", f"'{target}' is a file, not a folder")
    if target.is_dir() and any(target.iterdir()) and not (target / MARKER).is_file():
        raise InputError("command line", "--out", f"'{target}' exists and is not a dwbopt result "
                         "folder; dwbopt replaces its output folder whole, so choose another")


@contextlib.contextmanager
def result_folder(target: str | Path) -> Iterator[Path]:
    """Yield a temporary folder; on success it replaces ``target`` atomically."""
    target = Path(target)
    check_target(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{target.name}-", dir=target.parent))
    try:
        yield tmp
        (tmp / MARKER).write_text("written by dwbopt; the folder is replaced whole on the next run\n",
                                  encoding="utf-8")
        old = None
        if target.exists():
            old = target.parent / f".old-{target.name}-{os.getpid()}"
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
