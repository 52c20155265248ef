"""Safe YAML reading that keeps line numbers and avoids YAML 1.1's traps.

PyYAML's SafeLoader reads an unquoted ``-20:20:5`` as a base-60 integer and ``no`` as
false.  dwbopt's files never need either, so this loader resolves only decimal numbers
and ``true``/``false``; everything else stays a string and the schema names it.
Duplicate keys are refused, since the last one silently winning loses a user's edit.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import re
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml

from ..errors import InputError

_INT = re.compile(r"^[-+]?(0|[1-9][0-9_]*)$")
_FLOAT = re.compile(
    r"^[-+]?(\.[0-9]+|[0-9][0-9_]*(\.[0-9_]*)?)([eE][-+]?[0-9]+)?$"
    r"|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$"
)
_BOOL = re.compile(r"^(true|True|TRUE|false|False|FALSE)$")
_DROPPED = ("int", "float", "bool")


#: Limits that keep a hostile or broken file from taking the machine: its size, how many
#: values it may expand to (aliases count each time they are used) and how deep it may nest.
MAX_FILE_BYTES = 1 << 20
MAX_NODES = 200_000
MAX_DEPTH = 64


class _Loader(yaml.SafeLoader):
    """SafeLoader with decimal-only numbers and true/false-only booleans, which measures
    every collection as it is composed: how many values it expands to (an alias counts its
    target's values each time it is used) and how deep it nests.  An alias bomb is refused
    when its first oversized level is composed, in milliseconds, before anything is
    expanded; an alias inside the collection it names (a recursive alias) likewise."""

    def compose_document(self) -> yaml.Node:
        self.measured: dict[int, tuple[int, int]] = {}   # id(node) → (values, depth)
        return super().compose_document()

    def compose_scalar_node(self, anchor: str | None) -> yaml.Node:
        node = super().compose_scalar_node(anchor)
        self.measured[id(node)] = (1, 0)
        return node

    def compose_sequence_node(self, anchor: str | None) -> yaml.Node:
        return self._measure(super().compose_sequence_node(anchor), False)

    def compose_mapping_node(self, anchor: str | None) -> yaml.Node:
        return self._measure(super().compose_mapping_node(anchor), True)

    def _measure(self, node: yaml.CollectionNode, mapping: bool) -> yaml.Node:
        children = [n for pair in node.value for n in pair] if mapping else node.value
        values, depth = 1, 0
        for child in children:
            if id(child) not in self.measured:   # still being composed: an ancestor
                raise _Refused("an alias refers to the collection that contains it (a recursive "
                               "alias)", child.start_mark.line + 1)
            v, d = self.measured[id(child)]
            values, depth = values + v, max(depth, d + 1)
        if values > MAX_NODES:
            raise _Refused(f"expands to more than {MAX_NODES:,} values (an alias bomb?); a "
                           "dwbopt file is far smaller", node.start_mark.line + 1)
        if depth > MAX_DEPTH:
            raise _Refused(f"nests deeper than {MAX_DEPTH} levels", node.start_mark.line + 1)
        self.measured[id(node)] = (values, depth)
        return node


class _Refused(Exception):
    """A file over the limits, found while it is composed (see :class:`_Loader`)."""

    def __init__(self, message: str, line: int):
        super().__init__(message)
        self.message, self.line = message, line


_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag.split(":")[-1] not in _DROPPED]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver("tag:yaml.org,2002:bool", _BOOL, list("tTfF"))
_Loader.add_implicit_resolver("tag:yaml.org,2002:int", _INT, list("-+0123456789"))
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+.0123456789"))


class Document:
    """A loaded YAML file: its data, and the line of every key path (1-based)."""

    def __init__(self, path: Path, data: Any, lines: dict[tuple, int]):
        self.path = path
        self.data = data
        self.lines = lines

    def line(self, keypath: tuple) -> int | None:
        """The line of ``keypath`` or of its nearest ancestor that has one."""
        for n in range(len(keypath), -1, -1):
            if keypath[:n] in self.lines:
                return self.lines[keypath[:n]]
        return None

    def error(self, keypath: tuple, message: str) -> InputError:
        field = ".".join(str(k) for k in keypath) if keypath else None
        return InputError(str(self.path), field, message, self.line(keypath))


def _convert(node: yaml.Node, loader: _Loader, path: Path, keypath: tuple, lines: dict) -> Any:
    """Plain data of a node the loader measured (so within the limits and not recursive)."""
    if isinstance(node, yaml.CollectionNode):
        return _convert_collection(node, loader, path, keypath, lines)
    lines.setdefault(keypath, node.start_mark.line + 1)
    return _scalar(node, loader, path, keypath)


def _scalar(node: yaml.Node, loader: _Loader, path: Path, keypath: tuple) -> Any:
    """A scalar's value; one that its tag cannot make (``!!bool maybe``, ``!!timestamp x``,
    ``!!float abc``) is an InputError at its line, naming the tag."""
    try:
        return loader.construct_object(node, deep=True)
    except (ValueError, TypeError, OverflowError, KeyError, AttributeError, IndexError,
            yaml.YAMLError):
        tag = node.tag.rsplit(":", 1)[-1]
        text = str(node.value)
        shown = text[:40] + ("…" if len(text) > 40 else "")
        raise InputError(str(path), ".".join(map(str, keypath)) or None,
                         f"not valid YAML ({shown!r} cannot be read as a YAML {tag})",
                         node.start_mark.line + 1) from None


def _convert_collection(node: yaml.CollectionNode, loader: _Loader, path: Path,
                        keypath: tuple, lines: dict) -> Any:
    lines.setdefault(keypath, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise InputError(str(path), ".".join(map(str, keypath)) or None,
                                 "mapping keys must be plain names", key_node.start_mark.line + 1)
            key = _scalar(key_node, loader, path, keypath)
            if not isinstance(key, (str, int, float)):
                raise InputError(str(path), ".".join(map(str, keypath)) or None,
                                 "mapping keys must be plain names", key_node.start_mark.line + 1)
            if key in out:
                field = ".".join(str(k) for k in keypath + (key,))
                raise InputError(str(path), field, "duplicate key (appears twice in this mapping)",
                                 key_node.start_mark.line + 1)
            lines[keypath + (key,)] = key_node.start_mark.line + 1
            out[key] = _convert(value_node, loader, path, keypath + (key,), lines)
        return out
    return [_convert(v, loader, path, keypath + (i,), lines) for i, v in enumerate(node.value)]


#: The folder every file read must lie in (the web app's), None: anywhere.
_ROOT: contextvars.ContextVar[Path | None] = contextvars.ContextVar("dwbopt_read_root", default=None)


@contextlib.contextmanager
def confined_to(root: Path) -> Iterator[None]:
    """Within the block, :func:`read_text_file` (every YAML file a layout, problem or load-case
    file refers to) refuses a file outside ``root``, symbolic links resolved."""
    token = _ROOT.set(Path(root).resolve())
    try:
        yield
    finally:
        _ROOT.reset(token)


def outside_root(path: Path) -> bool:
    """Whether ``path`` lies outside the folder of :func:`confined_to` (False outside one)."""
    root = _ROOT.get()
    return root is not None and not Path(path).resolve().is_relative_to(root)


def read_text_file(path: Path, limit: int = MAX_FILE_BYTES) -> str:
    """The text of a regular UTF-8 file of at most ``limit`` bytes; every fault an InputError."""
    where = str(path)
    if outside_root(path):
        raise InputError(where, None, "lies outside the folder dwbopt serves; only files under "
                         "it are read")
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise InputError(where, None, "file not found") from None
    except ValueError:  # an embedded NUL
        raise InputError(where, None, "is not a usable file name") from None
    except OSError as exc:
        raise InputError(where, None, f"cannot be read ({exc.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(where, None, "is a folder, not a YAML file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(where, None, "is not a regular file (a device, pipe or socket)")
    if info.st_size > limit:
        raise InputError(where, None, f"is {info.st_size:,} bytes; a dwbopt file is at most "
                         f"{limit:,} bytes")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as exc:
        raise InputError(where, None, f"cannot be read ({exc.strerror})") from None
    if len(raw) > limit:
        raise InputError(where, None, f"is more than {limit:,} bytes; a dwbopt file is at most "
                         f"{limit:,} bytes")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(where, None, "is not a UTF-8 text file") from None


def load_yaml(path: str | Path, text: str | None = None) -> Document:
    """Read ``path`` into plain Python data with line numbers; every fault is an InputError.
    With ``text``, that is the file's text (an edit not saved yet; ``path`` names it and places
    the files it refers to)."""
    path = Path(path)
    if text is None:
        text = read_text_file(path)
    elif len(text.encode("utf-8")) > MAX_FILE_BYTES:
        raise InputError(str(path), None, f"is more than {MAX_FILE_BYTES:,} bytes; a dwbopt "
                         f"file is at most {MAX_FILE_BYTES:,} bytes")
    loader = None
    try:
        loader = _Loader(text)  # its reader refuses control characters at once
        node = loader.get_single_node()
        if node is None:
            raise InputError(str(path), None, "is empty; expected a YAML mapping")
        lines: dict[tuple, int] = {}
        data = _convert(node, loader, path, (), lines)
    except _Refused as exc:
        raise InputError(str(path), None, exc.message, exc.line) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        raise InputError(str(path), None, f"is not valid YAML ({exc.problem})", line) from None
    except yaml.YAMLError as exc:
        raise InputError(str(path), None, f"is not valid YAML ({exc})") from None
    except RecursionError:
        raise InputError(str(path), None, "nests too deeply to be a dwbopt file") from None
    except (ValueError, TypeError, OverflowError) as exc:  # e.g. !!float abc
        raise InputError(str(path), None, f"is not valid YAML (a value cannot be read: {exc})") from None
    finally:
        if loader is not None:
            loader.dispose()
    if not isinstance(data, dict):
        raise InputError(str(path), None, "expected a YAML mapping at the top level")
    return Document(path, data, lines)
