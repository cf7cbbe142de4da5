"""The shapes of visuals and collisions: box, cylinder, sphere, capsule and mesh (metres)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

from ._common import _LINE, Attrib, Vec3
from .raw import RawElement

__all__ = ["Box", "Capsule", "Cylinder", "Geometry", "Mesh", "Sphere"]


@dataclass(slots=True, frozen=True, kw_only=True)
class Box:
    """A box centred on its origin; ``size`` is the full extent along x, y, z (m)."""

    size: Vec3
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Cylinder:
    """A cylinder along z, centred on its origin (m)."""

    radius: float
    length: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Sphere:
    """A sphere centred on its origin (m)."""

    radius: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Capsule:
    """A capsule along z (URDF 1.1): a cylinder of ``length`` with hemispherical caps (m)."""

    radius: float
    length: float
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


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
