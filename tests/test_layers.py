"""The package is a pipeline of layers, and a lower layer never imports a higher one.

Every import in src/urdfkit is read from the source (module level and inside functions;
only ``if TYPE_CHECKING:`` blocks are skipped, since they never run), resolved to the
module it names, and checked against the layer table below, which docs/architecture.md
shows as a picture.  A new module must be given a layer here.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "urdfkit"

# Lowest first.  A module may import its own layer and any layer below it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("urdfkit.errors", "urdfkit._so3", "urdfkit._version", "urdfkit._fileio",
     "urdfkit._xmltext", "urdfkit._json"),
    ("urdfkit.model", "urdfkit.edit"),
    ("urdfkit.resolve", "urdfkit.write", "urdfkit._preserve"),
    ("urdfkit.parse",),
    # urdfkit.tree and urdfkit.se3: the 0.1 names of two kinematics modules
    ("urdfkit.kinematics", "urdfkit.tree", "urdfkit.se3"),
    ("urdfkit.dh",),
    ("urdfkit.ik", "urdfkit.dask"),
    ("urdfkit.plot", "urdfkit.view", "urdfkit.testing", "urdfkit.diff", "urdfkit.mjcf"),
    ("urdfkit.cli", "urdfkit.__main__"),
)
# The package itself re-exports the public API from every layer; nothing inside it may
# import the package back (that would be an import from the top).
TOP = "urdfkit"


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _layer(module: str) -> int | None:
    if module == TOP:
        return len(LAYERS)
    for i, prefixes in enumerate(LAYERS):
        for p in prefixes:
            if module == p or module.startswith(p + "."):
                return i
    return None


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST, module: str, is_package: bool) -> list[tuple[int, str]]:
    """(line, imported module) for every runtime import in ``tree``."""
    found: list[tuple[int, str]] = []
    package = module if is_package else module.rpartition(".")[0]

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == TOP or alias.name.startswith(TOP + "."):
                    found.append((node.lineno, alias.name))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target == TOP or target.startswith(TOP + "."):
                if target == TOP or node.module is None:
                    # ``from . import x``: each name is a submodule (or a name of the package)
                    for alias in node.names:
                        sub = f"{target}.{alias.name}"
                        found.append((node.lineno, sub if _layer(sub) is not None else target))
                else:
                    found.append((node.lineno, target))
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return found


def _all_modules() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


def test_every_module_has_a_layer() -> None:
    missing = [m for m in map(_module_name, _all_modules()) if m != TOP and _layer(m) is None]
    assert not missing, f"give these modules a layer in tests/test_layers.py: {missing}"


def test_no_import_goes_up_a_layer() -> None:
    upward: list[str] = []
    for path in _all_modules():
        module = _module_name(path)
        if module == TOP:
            continue
        mine = _layer(module)
        assert mine is not None
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for line, target in _imports(tree, module, path.name == "__init__.py"):
            theirs = _layer(target)
            if theirs is None:
                upward.append(f"{path.relative_to(SRC.parent)}:{line}: {module} imports unknown {target}")
            elif theirs > mine:
                upward.append(f"{path.relative_to(SRC.parent)}:{line}: {module} (layer {mine}) "
                              f"imports {target} (layer {theirs})")
    assert not upward, "upward imports:\n" + "\n".join(upward)


@pytest.mark.parametrize("source, expected", [
    ("from ..kinematics import fk\n", ["urdfkit.kinematics"]),
    ("def f():\n    from urdfkit.dh import x\n", ["urdfkit.dh"]),
    ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..dh import x\n", []),
    ("import urdfkit.cli\n", ["urdfkit.cli"]),
])
def test_the_walker_sees_imports_at_every_level(source: str, expected: list[str]) -> None:
    # The checker itself must not miss the edges it exists to find.
    got = [t for _, t in _imports(ast.parse(source), "urdfkit.model.robot", False)]
    assert got == expected
