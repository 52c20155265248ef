"""Result folders written completely or not at all, and never over someone else's work.

A command first *reserves* its output folder (:class:`OutputFolder`), before it computes
anything: the location is checked (a folder, writable, not a file), a folder holding another
command's results or results for another input is refused unless ``force``, and a lock file
beside the folder keeps a second run off it.  Anything a killed run left behind is then
cleaned up or completed: temporary folders carry a marker file, so that only dwbopt's own
are ever removed.

The results are written into a temporary folder beside the target.  The commit is one atomic
exchange of the two folders (Linux ``renameat2(RENAME_EXCHANGE)``), so that the target always
holds a complete result, old or new; where the file system cannot exchange, the old folder is
renamed aside first and the next run rolls an interrupted commit back.  The commit runs with
the stop signals deferred.  A symlinked output folder is written through: the link stays.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import fcntl
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from .. import __version__, interrupts
from ..errors import DwboptError, InputError

MARKER = ".dwbopt-result"       # in a result folder: which command wrote it, for what input
PARTIAL = ".dwbopt-partial"     # in a temporary folder: not (yet) a result
TMP_PREFIX = ".dwbopt-tmp-"
OLD_PREFIX = ".dwbopt-old-"
LOCK_PREFIX = ".dwbopt-lock-"
TRASH_PREFIX = ".dwbopt-trash-"  # an old result on its way out: removed whatever it still holds

#: Result folders committed by this process (for the message of an interrupt right after).
COMMITTED: list[Path] = []


class OutputBusy(DwboptError):
    """Another dwbopt run holds the output folder (exit code 1)."""

    exit_code = 1


def folder_name(name: str) -> str:
    """A layout's or problem's name as one safe folder name (no separators, no dot-dot)."""
    safe = re.sub(r"[^A-Za-z0-9._+-]+", "-", name).strip("-.")
    return safe[:100] or "result"


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two folders; False where the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP, errno.EXDEV):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _read_json(path: Path) -> dict | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def describe_owner(marker: dict) -> str:
    names = ", ".join(Path(str(p)).name for p in marker.get("inputs") or []) or "nothing"
    return f"`dwbopt {marker.get('command')}` of {names}"


class OutputFolder:
    """The output folder of one command run: reserved on entering, released on leaving."""

    def __init__(self, target: str | Path, command: str, inputs: tuple[Path, ...] = (),
                 force: bool = False):
        self.given = Path(target)
        self.command = command
        self.inputs = tuple(Path(os.path.abspath(p)) for p in inputs)
        self.force = force
        self.committed = False
        self._lock_fd: int | None = None

    # -- reservation ---------------------------------------------------------------------

    @property
    def target(self) -> Path:
        """The folder written: through a symlink, its target."""
        if self.given.is_symlink():
            return Path(os.path.realpath(self.given))
        return self.given

    def __enter__(self) -> OutputFolder:
        target = self.target
        parent = target.parent
        if parent.exists() and not parent.is_dir():
            raise InputError("command line", "--out", f"'{parent}' is not a folder")
        try:
            parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError("command line", "--out",
                             f"cannot create '{parent}' ({exc.strerror})") from None
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError("command line", "--out", f"cannot write in '{parent}' (permission denied)")
        self._lock()
        try:
            self._recover()
            self._check()
        except BaseException:
            self._unlock()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        self._unlock()

    @property
    def _lock_path(self) -> Path:
        return self.target.parent / f"{LOCK_PREFIX}{self.target.name}"

    def _lock(self) -> None:
        path = self._lock_path
        while True:
            try:
                fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
            except OSError as exc:
                raise InputError("command line", "--out", f"cannot write in '{path.parent}' "
                                 f"({exc.strerror})") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise OutputBusy(f"{self.given}: another dwbopt run is writing this folder now; "
                                 "try again when it has finished") from None
            try:
                same = os.stat(path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:  # not a lock file that its holder removed while we opened it
                self._lock_fd = fd
                return
            os.close(fd)

    def _unlock(self) -> None:
        if self._lock_fd is not None:
            with contextlib.suppress(OSError):
                os.unlink(self._lock_path)  # while still holding it: see _lock
            os.close(self._lock_fd)
            self._lock_fd = None

    def _check(self) -> None:
        target = self.target
        if target.exists() and not target.is_dir():
            raise InputError("command line", "--out", f"'{self.given}' is a file, not a folder")
        if not target.is_dir() or not any(target.iterdir()):
            return
        if not (target / MARKER).is_file():
            raise InputError("command line", "--out", f"'{self.given}' exists and is not a dwbopt "
                             "result folder; dwbopt replaces its output folder whole, so choose another")
        if self.force:
            return
        marker = _read_json(target / MARKER)
        if marker is None:
            raise InputError("command line", "--out", f"'{self.given}' holds results of an earlier "
                             "dwbopt version; give another --out, or --force to replace them")
        if (marker.get("command"), self._recorded_inputs(marker)) != (self.command, self.inputs):
            raise InputError("command line", "--out", f"'{self.given}' holds the results of "
                             f"{describe_owner(marker)}; give another --out, or --force to "
                             f"replace them with those of `dwbopt {self.command}`")

    def _recorded_inputs(self, marker: dict) -> tuple[Path, ...]:
        """The inputs a marker names, relative to the folder (so that a moved or freshly
        cloned tree of results and problems keeps matching)."""
        here = os.path.abspath(self.target)
        return tuple(Path(os.path.normpath(os.path.join(here, str(p))))
                     for p in marker.get("inputs") or [])

    def _recover(self) -> None:
        """Finish or roll back what a killed run left (we hold the lock: no run is writing)."""
        target, parent, name = self.target, self.target.parent, self.target.name
        for entry in parent.glob(f"{OLD_PREFIX}{name}-*"):
            # A commit without exchange stopped between its two renames: roll it back.
            if entry.is_dir() and (entry / MARKER).is_file():
                if not target.exists():
                    os.rename(entry, target)
                else:
                    shutil.rmtree(entry, ignore_errors=True)
        for entry in parent.glob(f"{TRASH_PREFIX}{name}-*"):
            shutil.rmtree(entry, ignore_errors=True)    # an old result half removed
        for entry in parent.glob(f"{TMP_PREFIX}{name}-*"):
            # Unfinished new results (marked partial), or old results exchanged out.
            if entry.is_dir() and ((entry / PARTIAL).is_file() or (entry / MARKER).is_file()
                                   or not any(entry.iterdir())):
                shutil.rmtree(entry, ignore_errors=True)
        if (target / PARTIAL).is_file() and (target / MARKER).is_file():
            (target / PARTIAL).unlink()  # exchanged in, the marker file not yet removed

    # -- writing ---------------------------------------------------------------------------

    @contextlib.contextmanager
    def writing(self) -> Iterator[Path]:
        """Yield a temporary folder; when the block ends normally it becomes the result."""
        if self._lock_fd is None:
            raise RuntimeError("reserve the output folder first (with OutputFolder(...):)")
        target = self.target
        tmp = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{target.name}-", dir=target.parent))
        try:
            os.chmod(tmp, 0o777 & ~_umask())
            (tmp / PARTIAL).write_text(json.dumps({"target": target.name}) + "\n", encoding="utf-8")
            yield tmp
            interrupts.test_hook("written")
            interrupts.check()  # a signal swallowed by a library still stops the commit
            (tmp / MARKER).write_text(json.dumps(
                {"command": self.command, "dwbopt": __version__,
                 "inputs": [os.path.relpath(p, os.path.abspath(target)) for p in self.inputs]}) + "\n",
                encoding="utf-8")
            self._commit(tmp)
        finally:
            if tmp.exists() and (tmp / PARTIAL).is_file():
                shutil.rmtree(tmp, ignore_errors=True)

    def _commit(self, tmp: Path) -> None:
        target = self.target
        old: Path | None = None
        try:
            with interrupts.deferred():
                interrupts.test_hook("commit")
                if not target.exists():
                    os.rename(tmp, target)
                elif _exchange(tmp, target):
                    old = tmp               # the old result, now at the temporary name
                else:
                    old = target.parent / f"{OLD_PREFIX}{target.name}-{tmp.name[-8:]}"
                    os.rename(target, old)
                    interrupts.test_hook("aside")
                    os.rename(tmp, target)
                interrupts.test_hook("exchanged")
                (target / PARTIAL).unlink()
                self.committed = True
                COMMITTED.append(self.given)
                if old is not None:
                    # Renamed before it is removed: a removal cut short (its marker gone
                    # first) still leaves a name that the next run's recovery removes.
                    trash = target.parent / f"{TRASH_PREFIX}{target.name}-{old.name[-8:]}"
                    os.rename(old, trash)
                    old = trash
        finally:  # also when a signal deferred during the commit is raised on leaving it
            if old is not None:
                interrupts.test_hook("removing")
                shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def result_folder(target: str | Path, command: str = "write", inputs: tuple[Path, ...] = (),
                  force: bool = False) -> Iterator[Path]:
    """Reserve ``target`` and write it in one step (for writers that compute nothing first)."""
    with OutputFolder(target, command, inputs, force) as out, out.writing() as tmp:
        yield tmp
