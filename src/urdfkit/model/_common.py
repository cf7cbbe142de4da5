"""Shared pieces of the model classes: vector types, kept attributes, uncompared line fields."""

from __future__ import annotations

from dataclasses import field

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
