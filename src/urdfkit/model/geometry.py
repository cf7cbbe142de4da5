"""The shapes of visuals and collisions: box, cylinder, sphere, capsule and mesh (metres)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Union

from ._common import _LINE, Attrib, Vec3, nan_equal
from .raw import RawElement

__all__ = ["SHAPES", "Box", "Capsule", "Cylinder", "Geometry", "Mesh", "ShapeAttr", "ShapeSpec", "Sphere"]


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Box:
    """A box centred on its origin; ``size`` is the full extent along x, y, z (m)."""

    size: Vec3
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Cylinder:
    """A cylinder along z, centred on its origin (m)."""

    radius: float
    length: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Sphere:
    """A sphere centred on its origin (m)."""

    radius: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Capsule:
    """A capsule along z (URDF 1.1): a cylinder of ``length`` with hemispherical caps (m)."""

    radius: float
    length: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Mesh:
    """A mesh file (``package://``, ``file://``, relative or absolute), scaled per axis.

    ``scale`` is None when the file does not give one (the spec default is 1 1 1).
    """

    filename: str
    scale: Vec3 | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


Geometry = Union[Box, Cylinder, Sphere, Capsule, Mesh]


@dataclass(frozen=True, slots=True)
class ShapeAttr:
    """One numeric attribute of a primitive shape: its name (the model field's too), how
    many numbers it holds (1 or 3), what they are, and how a bad value is described."""

    name: str
    count: int
    what: str
    positive: str


@dataclass(frozen=True, slots=True)
class ShapeSpec:
    """How a primitive shape is written: its tag, its numeric attributes (all required
    and positive, in metres), the model class, what a missing attribute should have
    been, and the URDF minor version that introduced it.

    The parser and the writer read primitive shapes through [`SHAPES`][urdfkit.model.SHAPES]
    alone, so a new shape is a class and an entry here (and a way to draw it in
    `urdfkit.plot`); meshes, which name a file, are read and written on their own.
    """

    tag: str
    cls: type[Any]
    attrs: tuple[ShapeAttr, ...]
    expected: str
    since_minor: int = 0


_RADIUS = ShapeAttr("radius", 1, "radius, metres", "a positive radius")
_LENGTH = ShapeAttr("length", 1, "length, metres", "a positive length")

SHAPES: dict[str, ShapeSpec] = {s.tag: s for s in (
    ShapeSpec("box", Box, (ShapeAttr("size", 3, "3 numbers x y z, metres", "positive lengths"),),
              'size="x y z", metres'),
    ShapeSpec("cylinder", Cylinder, (_RADIUS, _LENGTH), "radius and length, metres"),
    ShapeSpec("sphere", Sphere, (_RADIUS,), "radius, metres"),
    ShapeSpec("capsule", Capsule, (_RADIUS, _LENGTH), "radius and length, metres",
              since_minor=1),
)}
"""The primitive shapes by tag (every geometry but the mesh)."""

#: The tags a ``<geometry>`` may hold: the primitive shapes and ``mesh``.
GEOMETRY_TAGS: tuple[str, ...] = (*SHAPES, "mesh")
