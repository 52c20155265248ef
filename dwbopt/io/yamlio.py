"""Safe YAML reading that keeps line numbers and avoids YAML 1.1's traps.

PyYAML's SafeLoader reads an unquoted ``-20:20:5`` as a base-60 integer and ``no`` as
false.  dwbopt's files never need either, so this loader resolves only decimal numbers
and ``true``/``false``; everything else stays a string and the schema names it.
Duplicate keys are refused, since the last one silently winning loses a user's edit.
"""

from __future__ import annotations

import re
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


class _Loader(yaml.SafeLoader):
    """SafeLoader with decimal-only numbers and true/false-only booleans."""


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
    lines.setdefault(keypath, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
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
    if isinstance(node, yaml.SequenceNode):
        return [_convert(v, loader, path, keypath + (i,), lines) for i, v in enumerate(node.value)]
    return loader.construct_object(node, deep=True)


def load_yaml(path: str | Path) -> Document:
    """Read ``path`` into plain Python data with line numbers; every fault is an InputError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(path), None, "file not found") from None
    except IsADirectoryError:
        raise InputError(str(path), None, "is a folder, not a YAML file") from None
    except UnicodeDecodeError:
        raise InputError(str(path), None, "is not a UTF-8 text file") from None
    except OSError as exc:
        raise InputError(str(path), None, f"cannot be read ({exc.strerror})") from None
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise InputError(str(path), None, "is empty; expected a YAML mapping")
        lines: dict[tuple, int] = {}
        data = _convert(node, loader, path, (), lines)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        raise InputError(str(path), None, f"is not valid YAML ({exc.problem})", line) from None
    except yaml.YAMLError as exc:
        raise InputError(str(path), None, f"is not valid YAML ({exc})") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise InputError(str(path), None, "expected a YAML mapping at the top level")
    return Document(path, data, lines)
