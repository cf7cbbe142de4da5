"""Lint and type checks run as part of the suite, so CI fails on either."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys

from conftest import ROOT


def _run(*cmd: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)


def test_ruff_clean() -> None:
    res = _run(sys.executable, "-m", "ruff", "check", "src", "tests", "examples", "benchmarks")
    assert res.returncode == 0, res.stdout + res.stderr


def test_mypy_strict_clean() -> None:
    res = _run(sys.executable, "-m", "mypy")
    assert res.returncode == 0, res.stdout + res.stderr


def test_tools_available() -> None:
    # The two checks above are only meaningful when the tools are installed (the test extra).
    assert shutil.which("ruff") or _run(sys.executable, "-m", "ruff", "--version").returncode == 0


def test_test_modules_do_not_import_each_other() -> None:
    # Importing a test module runs its module-level setup again under another name and
    # ties the two files together; shared helpers live in tests/_helpers.py.
    tests = ROOT / "tests"
    names = {p.stem for p in tests.glob("test_*.py")}
    bad = []
    for path in sorted(tests.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                mods = [node.module]
            elif isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            else:
                continue
            bad += [f"{path.name}:{node.lineno}: {m}" for m in mods if m.split(".")[0] in names]
    assert names and not bad, "test modules import test modules: " + ", ".join(bad)
