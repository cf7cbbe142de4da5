"""Shared pieces of the model classes: vector types, kept attributes, uncompared line fields."""

from __future__ import annotations

import dataclasses
from dataclasses import field
from enum import Enum
from typing import Any

__all__ = ["Attrib"]


Vec3 = tuple[float, float, float]


Vec4 = tuple[float, float, float, float]


#: Unknown attributes of a typed element, as (qualified name, value) pairs in file order.
Attrib = tuple[tuple[str, str], ...]


_LINE = field(default=None, compare=False, repr=False)


# A container's ``layout``: the order of its children in the file when they include kept
# nodes (one letter per child, ``x`` for the next of ``extras``), so that writing puts
# comments back where they were; None means the usual order.  Not part of equality.
_LAYOUT = field(default=None, compare=False, repr=False)


_MISSING = dataclasses.MISSING


def _value_repr(v: Any) -> str:
    if isinstance(v, Enum):
        return f"{type(v).__name__}.{v.name}"
    if isinstance(v, tuple) and v and not any(isinstance(x, (int, float, str)) for x in v):
        return "(" + ", ".join(_value_repr(x) for x in v) + ("," if len(v) == 1 else "") + ")"
    return repr(v)


def short_repr(self: Any) -> str:
    """``Joint(name='q1', type=JointType.REVOLUTE, parent='a', child='b', ...)`` with only
    the fields that differ from their defaults (required fields always), so a loaded
    model does not print walls of ``extras=(), extra_attrib=()``; the text is valid
    Python for the classes of ``urdfkit.model`` (kept XML prints as ``RawElement``'s own
    repr).  Equality and hashing are untouched: they still compare every field."""
    parts = []
    for f in dataclasses.fields(self):
        if not f.repr:
            continue
        v = getattr(self, f.name)
        if f.default is not _MISSING:
            if v == f.default and type(v) is type(f.default):
                continue
        elif f.default_factory is not _MISSING and v == f.default_factory():
            continue
        parts.append(f"{f.name}={_value_repr(v)}")
    return f"{type(self).__name__}({', '.join(parts)})"
