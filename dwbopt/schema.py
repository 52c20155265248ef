"""Small validation helpers shared by the layout and problem schemas.

Every helper raises an InputError that names the file, the dotted field and its line.
"""

from __future__ import annotations

import difflib
import math
from typing import Any

from .yamlio import Document


def describe(value: Any) -> str:
    """A short description of a value for an error message."""
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if value is None:
        return "nothing (empty value)"
    if isinstance(value, str):
        return f"text {value!r}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a mapping"
    return repr(value)


def check_keys(doc: Document, keypath: tuple, mapping: Any, required: tuple[str, ...],
               optional: tuple[str, ...] = ()) -> dict:
    """``mapping`` must be a dict holding all ``required`` keys and nothing unknown."""
    if not isinstance(mapping, dict):
        raise doc.error(keypath, f"expected a mapping, got {describe(mapping)}")
    allowed = required + optional
    for key in mapping:
        if key not in allowed:
            guess = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean '{guess[0]}'?" if guess else f"; allowed: {', '.join(allowed)}"
            raise doc.error(keypath + (key,), f"unknown key{hint}")
    for key in required:
        if key not in mapping:
            raise doc.error(keypath, f"missing key '{key}'")
    return mapping


def number(doc: Document, keypath: tuple, value: Any, *, positive: bool = False) -> float:
    """A finite real number (YAML int or float, never a boolean or text)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        hint = ""
        if isinstance(value, str) and value.lower() in ("no", "yes", "on", "off", "y", "n"):
            hint = " (unquoted yes/no/on/off are not numbers)"
        raise doc.error(keypath, f"expected a number, got {describe(value)}{hint}")
    value = float(value)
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
