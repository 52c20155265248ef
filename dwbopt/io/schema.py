"""Small validation helpers shared by the layout and problem schemas.

Every helper raises an InputError that names the file, the dotted field and its line.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import did_you_mean
from .yamlio import Document

__all__ = ["RangeError", "range_values", "did_you_mean", "describe", "check_keys", "number",
           "vector3", "text"]


class RangeError(ValueError):
    """A ``START:STOP:STEP`` whose numbers do not make a range (the message says why)."""


def range_values(text: str, what: str, limit: int) -> np.ndarray:
    """``START:STOP:STEP`` with STOP included when on the step.

    Raises RangeError for a zero, wrong-signed or non-finite step or more than ``limit``
    values, and plain ValueError when ``text`` is not three numbers.
    """
    start, stop, step = (float(v) for v in text.split(":"))
    if step == 0 or (stop - start) * step < 0 or not np.isfinite([start, stop, step]).all():
        raise RangeError(f"'{text}': the step must be non-zero and lead from START to STOP")
    with np.errstate(over="ignore"):
        span = np.float64(stop) - np.float64(start)
        count = np.floor(span / step + 1e-9) + 1          # inf for a tiny step
    if not np.isfinite(span):
        raise RangeError(f"'{text}': START to STOP spans more than a number can hold")
    if not count <= limit:
        shown = f"{count:.3g}" if np.isfinite(count) else "too many"
        raise RangeError(f"'{text}' gives {shown} {what}s; at most {limit}")
    n = int(count)
    return start + step * np.arange(n)


def describe(value: Any) -> str:
    """A short description of a value for an error message."""
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if value is None:
        return "nothing (empty value)"
    if isinstance(value, str):
        # Short: an error message must not echo a foreign file's contents.
        return f"text {value[:40]!r}" + ("…" if len(value) > 40 else "")
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, int) and abs(value) > 10**15:
        return "a whole number too large to use"
    return repr(value)[:40]


def check_keys(doc: Document, keypath: tuple, mapping: Any, required: tuple[str, ...],
               optional: tuple[str, ...] = ()) -> dict:
    """``mapping`` must be a dict holding all ``required`` keys and nothing unknown."""
    if not isinstance(mapping, dict):
        raise doc.error(keypath, f"expected a mapping, got {describe(mapping)}")
    allowed = required + optional
    for key in mapping:
        if key not in allowed:
            raise doc.error(keypath + (key,), f"unknown key{did_you_mean(key, allowed, True)}")
    missing = [key for key in required if key not in mapping]
    if missing:   # every one at once: a user fixes a file in one pass, not one per run
        names = ", ".join(f"'{key}'" for key in missing)
        raise doc.error(keypath, f"missing key{'s' if len(missing) > 1 else ''} {names}")
    return mapping


def number(doc: Document, keypath: tuple, value: Any, *, positive: bool = False) -> float:
    """A finite real number (YAML int or float, never a boolean or text)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        hint = ""
        if isinstance(value, str) and value.lower() in ("no", "yes", "on", "off", "y", "n"):
            hint = " (unquoted yes/no/on/off are not numbers)"
        raise doc.error(keypath, f"expected a number, got {describe(value)}{hint}")
    try:
        value = float(value)
    except OverflowError:
        raise doc.error(keypath, "expected a finite number, got a whole number too large to use") from None
    if not math.isfinite(value):
        raise doc.error(keypath, f"expected a finite number, got {value}")
    if positive and value <= 0:
        raise doc.error(keypath, f"must be greater than zero, got {value:g}")
    return value


def vector3(doc: Document, keypath: tuple, value: Any) -> list[float]:
    """A point: a list of three finite numbers [x, y, z] in mm."""
    if not isinstance(value, list) or len(value) != 3:
        raise doc.error(keypath, f"expected a point [x, y, z] of 3 numbers, got {describe(value)}")
    return [number(doc, keypath + (i,), v) for i, v in enumerate(value)]


def text(doc: Document, keypath: tuple, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise doc.error(keypath, f"expected a non-empty text, got {describe(value)}")
    return value


def tidy(value: float) -> float | int:
    """A number as a file writes it: binary noise rounded off (1e-9 kept), whole numbers as
    integers."""
    v = round(float(value), 9)
    return int(v) if v == int(v) and abs(v) < 1e12 else v
