"""User-facing error types: each renders as one line naming the file, the field and the fault."""

from __future__ import annotations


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
        where = self.path if self.line is None else f"{self.path}:{self.line}"
        if self.field:
            return f"{where}: {self.field}: {self.message}"
        return f"{where}: {self.message}"


class GeometryError(DwboptError):
    """A valid layout that cannot assemble or move through the requested states (exit code 1)."""

    exit_code = 1


class SolverError(DwboptError):
    """IPOPT did not return a usable solution (exit code 1)."""

    exit_code = 1
