"""Lint and type checks run as part of the suite, so CI fails on either."""

from __future__ import annotations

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
