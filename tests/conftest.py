"""Shared fixtures: the real-robot corpora and quiet loading."""

from __future__ import annotations

import importlib.metadata
import warnings
from pathlib import Path
from typing import Any

import pytest

import urdfkit

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
DATA = Path(__file__).resolve().parent / "data"


def distribution_files(dist: str, suffix: str) -> list[Path]:
    """Files of an installed distribution whose names end with ``suffix``, sorted."""
    files = importlib.metadata.distribution(dist).files or []
    return sorted(Path(str(f.locate())) for f in files if str(f).endswith(suffix))


def erd_urdfs() -> list[Path]:
    """Every URDF that example-robot-data ships."""
    return distribution_files("example-robot-data", ".urdf")


def erd_file(name: str) -> Path:
    """One example-robot-data URDF by file name, e.g. ``panda.urdf``."""
    for p in erd_urdfs():
        if p.name == name:
            return p
    raise FileNotFoundError(name)


def load_quiet(source: Any, **kwargs: Any) -> urdfkit.Robot:
    """Load without emitting URDFWarning (the diagnostics stay on the robot)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        return urdfkit.load(source, **kwargs)


def loads_quiet(text: str | bytes, **kwargs: Any) -> urdfkit.Robot:
    """Parse text without emitting URDFWarning."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        return urdfkit.loads(text, **kwargs)


@pytest.fixture(autouse=True)
def _close_figures() -> Any:
    """Close the matplotlib figures a test leaves open (a plot test returns its figure
    for the test to look at), so that later tests do not meet pyplot's 20-figure warning."""
    yield
    import sys

    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")


@pytest.fixture(scope="session")
def corpus() -> list[Path]:
    """The example-robot-data URDF files (about 70)."""
    files = erd_urdfs()
    assert len(files) >= 60, "example-robot-data should ship about 70 URDFs"
    return files
