"""The table through which the later pipeline steps lend `Robot` its convenience methods.

The model is the bottom of the pipeline and imports none of the steps above it.  Each
of them registers, when its module is imported, the function that a `Robot` method
calls (importing any part of urdfkit imports the package, which loads them all), so
``robot.fk(q)`` works without an import going up a layer.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["provide", "service"]

_SERVICES: dict[str, Callable[..., Any]] = {}


def provide(name: str, fn: Callable[..., Any]) -> None:
    """Register ``fn`` as the implementation of the `Robot` method ``name``."""
    _SERVICES[name] = fn


def service(name: str) -> Callable[..., Any]:
    """The function registered for ``name`` (every step registers at import)."""
    return _SERVICES[name]
