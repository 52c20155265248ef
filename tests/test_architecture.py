"""The package's layers import only downwards, with no cycles, and the model knows no files."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

import dwbopt

PACKAGE = Path(dwbopt.__file__).resolve().parent

#: Bottom to top; a module may import its own layer and those before it.
LAYERS = (("errors", "interrupts", "compiled"), ("model",), ("characteristics",), ("problem",), ("analysis",),
          ("nlp",), ("studies",), ("io",), ("report",), ("web",), ("bench",), ("cli",))
#: What the symbolic model must not touch: YAML, files, the file layer.
FILE_MODULES = ("yaml", "pathlib", "os", "io", "csv", "json", "shutil", "tempfile", "dwbopt.io")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path) -> set[str]:
    """Every module ``path`` imports, anywhere in the file, as absolute names (``from P import
    x`` counts as importing P and P.x; graph() keeps those that are modules)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            found.add(target)
            # "from . import x" may import a submodule x.
            found.update(f"{target}.{alias.name}" for alias in node.names)
    return found


def graph() -> dict[str, set[str]]:
    """Module → the package's modules it imports.  A package that a module lies in is left
    out: Python runs it before the module anyway, so it is no edge of a cycle."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    out = {}
    for name, path in modules.items():
        parents = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
        out[name] = {m for m in imports(path) if m in modules and m != name and m not in parents}
    return out


def layer(module: str) -> int | None:
    parts = module.split(".")
    for rank, names in enumerate(LAYERS):
        if len(parts) > 1 and parts[1] in names:
            return rank
    return None


def test_no_import_cycles():
    g = graph()
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(g[node]):
            if state.get(nxt) == 1:
                raise AssertionError("import cycle: " + " → ".join(trail + [node, nxt]))
            if nxt not in state:
                visit(nxt, trail + [node])
        state[node] = 2

    for node in sorted(g):
        if node not in state:
            visit(node, [])


def test_layers_import_only_downwards():
    wrong = []
    for module, targets in graph().items():
        here = layer(module)
        if here is None:
            continue
        for target in targets:
            there = layer(target)
            if there is not None and there > here:
                wrong.append(f"{module} imports {target}")
    assert not wrong, wrong


def test_the_model_layer_imports_no_yaml_or_file_code():
    for path in (PACKAGE / "model").rglob("*.py"):
        bad = {m for m in imports(path) if any(m == f or m.startswith(f + ".") for f in FILE_MODULES)}
        assert not bad, f"{path.name} imports {bad}"
        assert "open(" not in path.read_text(encoding="utf-8"), path.name


def test_the_checker_sees_a_cycle_and_an_upward_import(tmp_path, monkeypatch):
    # The walk itself must be able to fail: a cycle and an upward import in a fake package.
    fake = tmp_path / "dwbopt"
    (fake / "model").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "model" / "__init__.py").write_text("")
    (fake / "model" / "a.py").write_text("from . import b\nfrom ..cli import main\n")
    (fake / "model" / "b.py").write_text("from .a import x\n")
    (fake / "cli.py").write_text("")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    g = graph()
    assert "dwbopt.model.b" in g["dwbopt.model.a"] and "dwbopt.model.a" in g["dwbopt.model.b"]
    assert "dwbopt.cli" in g["dwbopt.model.a"]
    with pytest.raises(AssertionError, match="import cycle"):
        test_no_import_cycles()
    with pytest.raises(AssertionError, match="dwbopt.model.a imports dwbopt.cli"):
        test_layers_import_only_downwards()


#: What a mechanism's results are called where they are used: their rows and columns are the
#: mechanism's own business (closures and reaches by name, states by name or the driving index).
STATE_ARRAYS = ("q", "q0", "qs", "nominal_q", "q_mirror", "q4")
ROW_ARRAYS = ("reach", "reach_design", "closures", "out", "outputs", "mirrored", "state", "off",
              "closed")
#: The names of positional knowledge that the mechanism interface replaced.
RETIRED = ("ROW", "ROD_ROW", "LOOPS", "loop_rows", "ROCKER_STATES", "ARM_STATES")


def _constant_index(index: ast.expr) -> bool:
    """Whether a subscript's first index is a fixed position: an integer, or a slice with
    integer bounds."""
    first = index.elts[0] if isinstance(index, ast.Tuple) and index.elts else index
    if isinstance(first, ast.Constant) and isinstance(first.value, int):
        return True
    if isinstance(first, ast.UnaryOp) and isinstance(first.operand, ast.Constant):
        return True
    if isinstance(first, ast.Slice):
        return any(isinstance(b, ast.Constant) and isinstance(b.value, int)
                   for b in (first.lower, first.upper))
    return False


def positional_uses(source: str) -> list[str]:
    """Every place ``source`` reads a mechanism's state, closure or reach by position, or names
    a retired positional constant."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Subscript) and _constant_index(node.slice):
            target = node.value
            name = (target.id if isinstance(target, ast.Name)
                    else target.attr if isinstance(target, ast.Attribute) else None)
            if name in STATE_ARRAYS + ROW_ARRAYS:
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, (ast.Name, ast.alias)):
            name = node.id if isinstance(node, ast.Name) else node.name
            if name in RETIRED:
                found.append(f"line {node.lineno}: {name}")
    return sorted(found, key=lambda use: int(use.split(":")[0][5:]))


def test_no_module_outside_the_mechanisms_reads_a_closure_or_a_state_by_position():
    wrong = []
    for path in PACKAGE.rglob("*.py"):
        if (PACKAGE / "model") in path.parents:
            continue      # the model: the mechanisms and the wheel geometry they share
        wrong += [f"{path.relative_to(PACKAGE)} {use}"
                  for use in positional_uses(path.read_text(encoding="utf-8"))]
    assert not wrong, wrong


def test_the_positional_check_sees_what_the_interface_replaced():
    # The check itself must be able to fail, on the very uses the interface removed.
    uses = positional_uses("if abs(reach[0]) > 1: pass\nrows = [0, 1] + [ROD_ROW]\n"
                           "x = out[1, j]\nt = nominal_q[0]\nq3 = q[3]\nc = closures[:2]\n"
                           "fine = q[:, i] + q[mech.driving_index] + out[row['toe'], j]\n")
    assert [u.split(":")[0] for u in uses] == ["line 1", "line 2", "line 3", "line 4", "line 5",
                                               "line 6"]


def test_every_subpackage_is_installed():
    """A normal install carries every package of the source tree (pyproject lists them)."""
    tomllib = pytest.importorskip("tomllib")
    listed = set(tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    found = {module_name(p) for p in PACKAGE.rglob("__init__.py")}
    assert found <= listed, f"not in pyproject.toml's packages: {sorted(found - listed)}"
