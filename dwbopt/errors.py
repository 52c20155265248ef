"""User-facing error types: each renders as one line naming the file, the field and the fault.

This module sits below every layer: the model raises :class:`LinkageError` and the problem
layer :class:`ProblemError` without knowing about files; the file readers turn both into an
:class:`InputError` that carries the file and the line.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable

_UNPRINTABLE = re.compile(r"[\x00-\x1f\x7f\ud800-\udfff]")


def printable(text: str) -> str:
    """``text`` on one line, with control characters (and undecodable bytes) escaped."""
    return _UNPRINTABLE.sub(lambda m: m.group().encode("unicode_escape", "backslashreplace")
                            .decode("ascii") if not 0xD800 <= ord(m.group()) <= 0xDFFF
                            else f"\\x{ord(m.group()) - 0xDC00:02x}", text)


#: A file name longer than this is shown by its start and its length.
SHOWN_NAME = 120


def shorten(text: str, limit: int = SHOWN_NAME) -> str:
    """``text``, or its start and its length when it is longer than ``limit`` (a file name
    pasted whole, thousands of characters, is no message)."""
    return text if len(text) <= limit else f"{text[:limit - 20]}… ({len(text):,} characters)"


class DwboptError(Exception):
    """Base class; ``exit_code`` is what the command line returns for it."""

    exit_code = 1


class InputError(DwboptError):
    """A problem or layout file that is not valid input (exit code 2)."""

    exit_code = 2

    def __init__(self, path: str, field: str | None, message: str, line: int | None = None):
        self.path = str(path)
        self.field = field
        self.line = line
        self.message = message
        super().__init__(str(self))

    def __str__(self) -> str:
        path = shorten(self.path)
        where = path if self.line is None else f"{path}:{self.line}"
        if self.field:
            return printable(f"{where}: {self.field}: {self.message}")
        return printable(f"{where}: {self.message}")


class LinkageError(DwboptError):
    """A layout that describes no linkage (coincident pivots, a ball joint on its axis, ...).

    ``point`` names the hardpoint at fault; the file readers add the file and its line.
    """

    exit_code = 2

    def __init__(self, point: str, reason: str):
        self.point = point
        self.reason = reason
        super().__init__(f"{point}: {reason}")


class ProblemError(DwboptError):
    """A design problem that is inconsistent (bounds, selections, targets, ...).

    ``keypath`` is the field in the problem's file structure (``("design", "tie_rod_inner.z")``,
    ``("targets", 0, "stroke")``), so that a file reader can name the line.
    """

    exit_code = 2

    def __init__(self, keypath: tuple, message: str):
        self.keypath = tuple(keypath)
        self.message = message
        field = ".".join(str(k) for k in self.keypath)
        super().__init__(f"{field}: {message}" if field else message)


class GeometryError(DwboptError):
    """A valid layout that cannot assemble or move through the requested states (exit code 1)."""

    exit_code = 1


class ClusterError(DwboptError):
    """The Dask cluster a study was told to use cannot be reached (exit code 1)."""

    exit_code = 1


class SolverError(DwboptError):
    """IPOPT did not return a usable solution (exit code 1)."""

    exit_code = 1


def did_you_mean(name: object, choices: Iterable[str], list_all: bool = False) -> str:
    """"; did you mean 'x'?" for the closest choice; else the allowed list or nothing."""
    choices = list(choices)
    guess = difflib.get_close_matches(str(name), choices, n=1)
    if guess:
        return f"; did you mean '{guess[0]}'?"
    return f"; allowed: {', '.join(choices)}" if list_all else ""
