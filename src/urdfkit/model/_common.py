"""Shared pieces of the model classes: vector types, kept attributes, uncompared line fields,
and the NaN-aware equality of the classes that hold numbers."""

from __future__ import annotations

import dataclasses
from dataclasses import field, fields
from enum import Enum
from typing import Any, TypeVar

__all__ = ["Attrib", "nan_equal"]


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


# -- equality that treats NaN as equal to NaN ------------------------------------------

_T = TypeVar("_T")


class _NaNKey:
    """What a NaN float hashes as, so that objects equal under `nan_equal` hash alike."""

    __slots__ = ()

    def __hash__(self) -> int:
        return 0x7FF8


_NAN_KEY = _NaNKey()


def _canon(v: Any) -> Any:
    if v.__class__ is float:
        return _NAN_KEY if v != v else v
    if v.__class__ is tuple:
        return tuple(_canon(x) for x in v)
    if isinstance(v, float):  # a float subclass, e.g. numpy.float64
        return _NAN_KEY if v != v else v
    return v  # str, None, an enum, or a model object (which hashes itself this way)


def _same(a: Any, b: Any) -> bool:
    if a is b:
        return True
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (a != a and b != b)
    if a.__class__ is tuple and b.__class__ is tuple:
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def nan_equal(cls: type[_T]) -> type[_T]:
    """Make the dataclass ``cls`` compare NaN fields as equal to NaN (and hash them
    alike), so that a robot holding a NaN equals itself after a round trip.

    The generated ``__eq__`` (a C-speed tuple comparison) runs first; only when it says
    False are the compared fields looked at again, one by one, with NaN equal to NaN.
    Model objects nested in fields compare through their own ``__eq__``.
    """
    names = tuple(f.name for f in fields(cls) if f.compare)  # type: ignore[arg-type]
    plain_eq = cls.__eq__

    def eq(self: Any, other: object) -> bool:
        result = plain_eq(self, other)
        if result is False:
            return all(_same(getattr(self, n), getattr(other, n)) for n in names)
        return result

    def hash_(self: Any) -> int:
        return hash(tuple(_canon(getattr(self, n)) for n in names))

    eq.__name__, hash_.__name__ = "__eq__", "__hash__"
    eq.__qualname__ = f"{cls.__qualname__}.__eq__"
    hash_.__qualname__ = f"{cls.__qualname__}.__hash__"
    type.__setattr__(cls, "__eq__", eq)
    type.__setattr__(cls, "__hash__", hash_)
    return cls
