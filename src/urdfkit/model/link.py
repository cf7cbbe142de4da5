"""A link and its parts: materials, inertials, visuals and collisions."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ._common import _LAYOUT, _LINE, Attrib, Vec4, nan_equal
from .geometry import Geometry
from .origin import Origin
from .raw import RawElement

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

__all__ = ["Collision", "Inertia", "Inertial", "Link", "Material", "Visual"]


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Material:
    """A material: a top-level definition, or a visual's reference/inline definition.

    ``rgba`` components are in [0, 1]; ``texture`` is a filename.  Either may be None.
    ``color_*`` and ``texture_*`` keep what ``<color>`` and ``<texture>`` hold besides
    the rgba or filename (vendor attributes, comments, vendor tags).
    """

    name: str | None = None
    rgba: Vec4 | None = None
    texture: str | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    color_extras: tuple[RawElement, ...] = ()
    color_extra_attrib: Attrib = ()
    texture_extras: tuple[RawElement, ...] = ()
    texture_extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Inertia:
    """The six terms of the symmetric rotational inertia (kg·m²), about the inertial origin."""

    ixx: float = 0.0
    ixy: float = 0.0
    ixz: float = 0.0
    iyy: float = 0.0
    iyz: float = 0.0
    izz: float = 0.0
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE

    def matrix(self) -> NDArray[np.float64]:
        """The 3x3 inertia matrix."""
        import numpy as np

        return np.array([[self.ixx, self.ixy, self.ixz],
                         [self.ixy, self.iyy, self.iyz],
                         [self.ixz, self.iyz, self.izz]])


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Inertial:
    """Mass properties of a link: centre-of-mass frame ``origin``, ``mass`` (kg), ``inertia``.

    ``mass_extras`` and ``mass_extra_attrib`` keep what ``<mass>`` holds besides its value.
    """

    origin: Origin = field(default_factory=Origin)
    mass: float = 0.0
    inertia: Inertia = field(default_factory=Inertia)
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    mass_extras: tuple[RawElement, ...] = ()
    mass_extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT


@dataclass(slots=True, frozen=True, kw_only=True)
class Visual:
    """Visual geometry of a link, placed by ``origin`` in the link frame.

    ``geometry_extras`` and ``geometry_attrib`` keep what the ``<geometry>`` element
    holds besides its shape (comments, vendor tags, attributes), ``geometry_layout``
    the order of its children (as ``layout`` does for the visual's).
    """

    name: str | None = None
    origin: Origin = field(default_factory=Origin)
    geometry: Geometry | None = None
    material: Material | None = None
    geometry_extras: tuple[RawElement, ...] = ()
    geometry_attrib: Attrib = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT
    geometry_layout: str | None = field(default=None, compare=False, repr=False)  # its children


@dataclass(slots=True, frozen=True, kw_only=True)
class Collision:
    """Collision geometry of a link, placed by ``origin`` in the link frame (``geometry_*``
    as for [`Visual`][urdfkit.model.Visual])."""

    name: str | None = None
    origin: Origin = field(default_factory=Origin)
    geometry: Geometry | None = None
    geometry_extras: tuple[RawElement, ...] = ()
    geometry_attrib: Attrib = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT
    geometry_layout: str | None = field(default=None, compare=False, repr=False)  # its children


@dataclass(slots=True, frozen=True, kw_only=True)
class Link:
    """A rigid body with optional mass properties and any number of visuals and collisions."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Visual, ...] = ()
    collisions: tuple[Collision, ...] = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT
