"""JSON text that is JSON: NaN and infinities become ``null``.

Python's `json.dumps` writes bare ``NaN``, ``Infinity`` and ``-Infinity`` by default,
which no JSON parser but Python's reads (RFC 8259 has no such numbers).  Every JSON
urdfkit prints goes through [`finite_json`][urdfkit._json.finite_json].
"""

from __future__ import annotations

import json
import math
from typing import Any

__all__ = ["finite_json", "nulled"]


def nulled(obj: Any) -> tuple[Any, int]:
    """``obj`` (dicts, lists, tuples, numbers, strings) with every non-finite float
    replaced by None, and how many were replaced."""
    count = 0

    def walk(x: Any) -> Any:
        nonlocal count
        if isinstance(x, float):
            if math.isfinite(x):
                return x
            count += 1
            return None
        if isinstance(x, dict):
            return {k: walk(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [walk(v) for v in x]
        return x

    return walk(obj), count


def finite_json(obj: Any, **kwargs: Any) -> tuple[str, int]:
    """``json.dumps(obj, **kwargs)`` with NaN and infinities written as ``null``
    (``allow_nan=False`` holds it to that); returns the text and how many were nulled."""
    clean, count = nulled(obj)
    return json.dumps(clean, allow_nan=False, **kwargs), count
