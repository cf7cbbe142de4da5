"""The URDF document model: typed, slotted dataclasses for every element of the spec.

The model stores what the file says, not what a consumer derives from it: an origin
keeps its ``xyz`` and ``rpy`` (or ``quat_xyzw``) as written, optional attributes are
``None`` when absent (spec defaults are applied by the kinematic tree), and anything
urdfkit does not type (``<gazebo>``, vendor tags, comments) is kept as
[`RawElement`][urdfkit.model.RawElement] in the ``extras`` of the element that holds it, so writing a
loaded robot loses nothing.

Units are SI throughout: metres, radians, kilograms, kg·m².  The model is immutable:
every class is a frozen dataclass and collections are tuples, so a model is cheap to
compare and safe to share, and what a robot derives from it (name tables, the
compiled kinematic tree) can be kept with it and never goes stale.  Edit with
`dataclasses.replace`, which returns new objects.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import FrozenInstanceError, dataclass, field, fields
from enum import Enum
from typing import TYPE_CHECKING, Any, Union

from ..errors import BAD_ARGUMENT_TYPE, BadArgumentTypeError, Diagnostic, UnknownNameError

if TYPE_CHECKING:
    import numpy as np
    from lxml import etree
    from numpy.typing import NDArray

__all__ = [
    "Actuator",
    "Attrib",
    "Box",
    "Calibration",
    "Capsule",
    "Collision",
    "Cylinder",
    "Dynamics",
    "Geometry",
    "Inertia",
    "Inertial",
    "Joint",
    "JointType",
    "Limit",
    "Link",
    "Material",
    "Mesh",
    "Mimic",
    "Origin",
    "RawElement",
    "Robot",
    "SafetyController",
    "Sphere",
    "Transmission",
    "TransmissionJoint",
    "Visual",
]

Vec3 = tuple[float, float, float]
Vec4 = tuple[float, float, float, float]
#: Unknown attributes of a typed element, as (qualified name, value) pairs in file order.
Attrib = tuple[tuple[str, str], ...]


class RawElement:
    """An XML node urdfkit does not type, kept verbatim: an element, comment or PI.

    ``xml`` is its serialization (without tail text); two raw elements are equal when
    their serializations are.  The lxml element is built on demand by
    [`element`][urdfkit.model.RawElement.element], so keeping unknown content costs almost nothing at
    load time. Like the rest of the model it is immutable, and it pickles as its XML text (the
    source line is not kept).
    """

    __slots__ = ("_el", "_xml")
    _el: etree._Element | None
    _xml: str | None

    def __init__(self, xml: str | None = None, *, element: etree._Element | None = None) -> None:
        if xml is None and element is None:
            raise BadArgumentTypeError("RawElement needs xml text or an lxml element",
                                       code=BAD_ARGUMENT_TYPE)
        _set_xml(self, xml)  # the slots' own setters: object.__setattr__ costs twice as much
        _set_el(self, element)

    def __setattr__(self, name: str, value: object) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")

    def __reduce__(self) -> tuple[type[RawElement], tuple[str]]:
        return (RawElement, (self.xml,))

    def __copy__(self) -> RawElement:
        return self  # immutable

    def __deepcopy__(self, memo: dict[int, object]) -> RawElement:
        return self

    @property
    def xml(self) -> str:
        """The node's XML text."""
        text = self._xml
        if text is None:
            from lxml import etree

            assert self._el is not None
            text = etree.tostring(self._el, encoding="unicode", with_tail=False)
            _set_xml(self, text)  # a cache of what _el already says
        return text

    def element(self) -> etree._Element:
        """A fresh lxml copy of the node (changing it does not change the model)."""
        from copy import deepcopy

        from lxml import etree

        if self._el is not None:
            return deepcopy(self._el)
        text = self.xml
        if text.startswith(("<!--", "<?")):  # a comment or PI is no document on its own
            return etree.fromstring(f"<_>{text}</_>")[0]
        return etree.fromstring(text)

    @property
    def tag(self) -> str:
        """The element's qualified tag (``{ns}local``), or ``"!comment"``/``"!pi"``
        (``"!text"`` for text kept where the file had it)."""
        if self._el is None and not self.xml.lstrip().startswith("<"):
            return "!text"
        el = self._el if self._el is not None else self.element()
        tag = el.tag
        if isinstance(tag, str):
            return tag
        from lxml import etree

        return "!comment" if isinstance(el, etree._Comment) else "!pi"

    @property
    def attrib(self) -> dict[str, str]:
        """The element's attributes (a copy)."""
        if self._el is None and not self.xml.lstrip().startswith("<"):
            return {}  # text
        el = self._el if self._el is not None else self.element()
        if not isinstance(el.tag, str):
            return {}
        return {str(k): str(v) for k, v in el.attrib.items()}

    @property
    def line(self) -> int | None:
        """The node's line in the file it was read from (None when built in code)."""
        line = self._el.sourceline if self._el is not None else None
        return line if isinstance(line, int) else None

    def get(self, key: str, default: str | None = None) -> str | None:
        """One attribute of the element, like ``lxml``'s ``get``."""
        el = self._el
        if el is not None and isinstance(el.tag, str):
            value: str | None = el.get(key, default)
            return value
        return self.attrib.get(key, default)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RawElement):
            return NotImplemented
        return self.xml == other.xml

    def __hash__(self) -> int:
        return hash(self.xml)

    def __repr__(self) -> str:
        text = self.xml
        return f"RawElement({text[:60] + '...' if len(text) > 60 else text!r})"


_set_xml: Any = RawElement.__dict__["_xml"].__set__
_set_el: Any = RawElement.__dict__["_el"].__set__

_LINE = field(default=None, compare=False, repr=False)
# A container's ``layout``: the order of its children in the file when they include kept
# nodes (one letter per child, ``x`` for the next of ``extras``), so that writing puts
# comments back where they were; None means the usual order.  Not part of equality.
_LAYOUT = field(default=None, compare=False, repr=False)


@dataclass(slots=True, frozen=True, kw_only=True)
class Origin:
    """A pose: translation ``xyz`` (m) then fixed-axis rotation.

    The rotation is ``rpy`` (rad), R = Rz(yaw)·Ry(pitch)·Rx(roll), unless
    ``quat_xyzw`` (URDF 1.1) is given, which then takes precedence.
    """

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    quat_xyzw: Vec4 | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE

    def matrix(self) -> NDArray[np.float64]:
        """The 4x4 homogeneous transform of this origin."""
        from .._so3 import origin_matrix

        return origin_matrix(self.xyz, self.rpy, self.quat_xyzw)

    @property
    def is_identity(self) -> bool:
        """True when the origin is exactly the identity pose."""
        if self.quat_xyzw is not None:
            q = self.quat_xyzw
            return self.xyz == (0.0, 0.0, 0.0) and q[0] == q[1] == q[2] == 0.0 and q[3] > 0
        return self.xyz == (0.0, 0.0, 0.0) and self.rpy == (0.0, 0.0, 0.0)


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


class JointType(str, Enum):
    """The six URDF joint types."""

    REVOLUTE = "revolute"
    CONTINUOUS = "continuous"
    PRISMATIC = "prismatic"
    FIXED = "fixed"
    FLOATING = "floating"
    PLANAR = "planar"

    @property
    def nq(self) -> int:
        """Number of configuration values: 1, 0, 3 (planar x, y, angle) or 7 (floating)."""
        return _NQ[self]

    @property
    def nv(self) -> int:
        """Number of velocity values (degrees of freedom): 1, 0, 3 or 6."""
        return _NV[self]

    def __str__(self) -> str:
        return self.value


_NQ = {JointType.REVOLUTE: 1, JointType.CONTINUOUS: 1, JointType.PRISMATIC: 1,
       JointType.FIXED: 0, JointType.FLOATING: 7, JointType.PLANAR: 3}
_NV = {**_NQ, JointType.FLOATING: 6}


@dataclass(slots=True, frozen=True, kw_only=True)
class Limit:
    """Joint limits: position (rad or m), effort (N·m or N), velocity, and URDF 1.2's
    acceleration, deceleration and jerk.  None means the file does not say."""

    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None
    acceleration: float | None = None
    deceleration: float | None = None
    jerk: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Dynamics:
    """Joint damping (N·s/m or N·m·s/rad) and static friction (N or N·m)."""

    damping: float | None = None
    friction: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Calibration:
    """Joint positions of the calibration edges (rad or m)."""

    rising: float | None = None
    falling: float | None = None
    reference_position: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Mimic:
    """This joint's value is ``multiplier * value(joint) + offset``.

    ``multiplier`` and ``offset`` are None when absent (defaults 1 and 0); use
    [`factor`][urdfkit.model.Mimic.factor] and [`shift`][urdfkit.model.Mimic.shift] for the effective values.
    """

    joint: str
    multiplier: float | None = None
    offset: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE

    @property
    def factor(self) -> float:
        """The effective multiplier (1 when absent)."""
        return 1.0 if self.multiplier is None else self.multiplier

    @property
    def shift(self) -> float:
        """The effective offset (0 when absent), in rad or m."""
        return 0.0 if self.offset is None else self.offset


@dataclass(slots=True, frozen=True, kw_only=True)
class SafetyController:
    """Soft limits (rad or m) and the gains of the PR2-style safety controller."""

    soft_lower_limit: float | None = None
    soft_upper_limit: float | None = None
    k_position: float | None = None
    k_velocity: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Joint:
    """A joint from ``parent`` to ``child``; its frame is ``origin`` in the parent frame.

    ``axis`` is None when the file has no ``<axis>`` (the spec default is (1, 0, 0));
    it is expressed in the joint frame and, for planar joints, is the plane normal.
    ``axis_*``, ``parent_*`` and ``child_*`` keep what ``<axis>``, ``<parent>`` and
    ``<child>`` hold besides the xyz or link name (vendor attributes, comments, tags).
    """

    name: str
    type: JointType
    parent: str = ""
    child: str = ""
    origin: Origin = field(default_factory=Origin)
    axis: Vec3 | None = None
    limit: Limit | None = None
    dynamics: Dynamics | None = None
    calibration: Calibration | None = None
    mimic: Mimic | None = None
    safety_controller: SafetyController | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    axis_extras: tuple[RawElement, ...] = ()
    axis_extra_attrib: Attrib = ()
    parent_extras: tuple[RawElement, ...] = ()
    parent_extra_attrib: Attrib = ()
    child_extras: tuple[RawElement, ...] = ()
    child_extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT

    @property
    def axis_or_default(self) -> Vec3:
        """The axis as written, or the spec default (1, 0, 0) when absent."""
        return (1.0, 0.0, 0.0) if self.axis is None else self.axis

    @property
    def is_actuated(self) -> bool:
        """True when the joint moves and does not mimic another joint."""
        return self.type is not JointType.FIXED and self.mimic is None


@dataclass(slots=True, frozen=True, kw_only=True)
class TransmissionJoint:
    """A joint a transmission drives, with its hardware interfaces."""

    name: str
    hardware_interfaces: tuple[str, ...] = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Actuator:
    """An actuator of a transmission.

    ``tag`` is ``actuator`` in the ROS format; the PR2 format also has
    ``leftActuator``/``rightActuator``.
    """

    name: str
    mechanical_reduction: float | None = None
    hardware_interfaces: tuple[str, ...] = ()
    tag: str = "actuator"
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@dataclass(slots=True, frozen=True, kw_only=True)
class Transmission:
    """A transmission, in the ROS format (``<type>`` child) or the older PR2 format
    (``type=`` attribute, ``legacy=True``)."""

    name: str
    type: str | None = None
    legacy: bool = False
    joints: tuple[TransmissionJoint, ...] = ()
    actuators: tuple[Actuator, ...] = ()
    mechanical_reduction: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT


TopLevel = Union[Material, Link, Joint, Transmission, RawElement]


class _Derived:
    """The slot a [`Robot`][urdfkit.model.Robot] keeps derived data in (name tables, independent joints,
    compiled trees): not a dataclass field, so it is never compared, copied by
    `dataclasses.replace` or pickled, and never stale, since the robot is frozen."""

    __slots__ = ("_cache",)
    _cache: dict[Any, Any]


@dataclass(slots=True, frozen=True, kw_only=True, repr=False)
class Robot(_Derived):
    """A URDF robot: the document model, immutable (edit with `dataclasses.replace`).

    ``materials``, ``links``, ``joints`` and ``transmissions`` keep document order;
    ``extras`` holds every other top-level node (``<gazebo>``, ``ros2_control``,
    comments).  ``layout`` records how these kinds interleave in the file so writing
    reproduces it; it is optional and ignored in comparisons.  ``name`` is None when
    the ``<robot>`` has none.

    Look elements up by name with [`link`][urdfkit.model.Robot.link],
    [`joint`][urdfkit.model.Robot.joint] and [`material`][urdfkit.model.Robot.material]
    (O(1)).  Where the robot came from is kept, not compared, and carried over by
    `dataclasses.replace`: ``diagnostics`` (what the parser found), ``source``
    (the file), ``packages`` (the ``{package: directory}`` map it was loaded with, as
    pairs; see [`package_map`][urdfkit.model.Robot.package_map]) and ``display_source`` (the name
    diagnostics give for xacro-expanded text, whose lines are not the file's).
    """

    name: str | None
    version: str | None = None
    materials: tuple[Material, ...] = ()
    links: tuple[Link, ...] = ()
    joints: tuple[Joint, ...] = ()
    transmissions: tuple[Transmission, ...] = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    namespaces: tuple[tuple[str | None, str], ...] = ()
    layout: str | None = field(default=None, compare=False, repr=False)
    diagnostics: tuple[Diagnostic, ...] = field(default=(), compare=False, repr=False)
    source: str | None = field(default=None, compare=False, repr=False)
    packages: tuple[tuple[str, str], ...] = field(default=(), compare=False, repr=False)
    display_source: str | None = field(default=None, compare=False, repr=False)
    line: int | None = _LINE

    def __post_init__(self) -> None:
        _set = object.__setattr__
        for attr in ("materials", "links", "joints", "transmissions", "extras", "diagnostics"):
            value = getattr(self, attr)
            if not isinstance(value, tuple):
                _set(self, attr, tuple(value))
        packages: Any = self.packages
        if not isinstance(packages, tuple):  # a {package: directory} mapping
            items = packages.items() if hasattr(packages, "items") else packages
            _set(self, "packages", tuple((str(k), os.fspath(v)) for k, v in items))
        _set(self, "_cache", {})

    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]:
        # The fields only: derived data is rebuilt on demand, so a pickle stays small.
        # (A __reduce__ rather than __getstate__, which dataclasses replaces on 3.10.)
        return (_unpickle_robot, ({f.name: getattr(self, f.name) for f in fields(self)},))

    def __repr__(self) -> str:
        # A summary: the full dataclass repr of a real robot runs to hundreds of kilobytes.
        version = f", version={self.version!r}" if self.version is not None else ""
        src = f", source={self.source!r}" if self.source else ""
        return (f"Robot(name={self.name!r}{version}, links={len(self.links)}, "
                f"joints={len(self.joints)}, dof={self.dof}, materials={len(self.materials)}, "
                f"transmissions={len(self.transmissions)}, extras={len(self.extras)}{src})")

    @property
    def package_map(self) -> dict[str, str]:
        """The package map it was loaded with, ``{package: directory}`` (a copy)."""
        return dict(self.packages)

    # -- lookups -------------------------------------------------------------
    def _lookup(self, kind: str, items: tuple[Any, ...]) -> dict[str, Any]:
        table: dict[str, Any] | None = self._cache.get(kind)
        if table is None:
            table = {}
            for item in items:
                if item.name is not None:
                    table.setdefault(item.name, item)
            self._cache[kind] = table
        return table

    def link(self, name: str) -> Link:
        """The link called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] (a KeyError) if there is none.
        """
        try:
            found: Link = self._lookup("link", self.links)[name]
        except KeyError:
            raise UnknownNameError("link", name, [x.name for x in self.links]) from None
        return found

    def joint(self, name: str) -> Joint:
        """The joint called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] (a KeyError) if there is none.
        """
        try:
            found: Joint = self._lookup("joint", self.joints)[name]
        except KeyError:
            raise UnknownNameError("joint", name, [x.name for x in self.joints]) from None
        return found

    def material(self, name: str) -> Material:
        """The top-level material called ``name``.

        Raises [`UnknownNameError`][urdfkit.errors.UnknownNameError] if there is none.
        """
        try:
            found: Material = self._lookup("material", self.materials)[name]
        except KeyError:
            names = [m.name for m in self.materials if m.name is not None]
            raise UnknownNameError("material", name, names) from None
        return found

    def has_link(self, name: str) -> bool:
        """Whether a link called ``name`` exists."""
        return name in self._lookup("link", self.links)

    def has_joint(self, name: str) -> bool:
        """Whether a joint called ``name`` exists."""
        return name in self._lookup("joint", self.joints)

    @property
    def link_names(self) -> tuple[str, ...]:
        """Link names in document order."""
        return tuple(x.name for x in self.links)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in document order."""
        return tuple(x.name for x in self.joints)

    # -- structure -------------------------------------------------------------
    @property
    def roots(self) -> tuple[str, ...]:
        """Links that are no joint's child, in document order (a valid robot has one)."""
        children = {j.child for j in self.joints}
        return tuple(x.name for x in self.links if x.name not in children)

    @property
    def root(self) -> str | None:
        """The root link: the first link that is no joint's child (None if there is none)."""
        roots = self.roots
        return roots[0] if roots else None

    @property
    def leaves(self) -> tuple[str, ...]:
        """Links that are no joint's parent, in document order."""
        parents = {j.parent for j in self.joints}
        return tuple(x.name for x in self.links if x.name not in parents)

    @property
    def actuated_joints(self) -> tuple[Joint, ...]:
        """The joints that take configuration values, in [`joint_order`][urdfkit.model.Robot.joint_order]."""
        own = self._independent()
        return tuple(j for j in self.joints if j.name in own)

    @property
    def joint_order(self) -> tuple[str, ...]:
        """Names of the actuated joints, in document order: the order of ``q``.

        A joint is actuated when it is not fixed and does not mimic another joint
        of this robot (a mimic of a missing joint, or of itself, moves on its own).
        """
        return tuple(j.name for j in self.actuated_joints)

    @property
    def dof(self) -> int:
        """Length of a configuration vector: 1 per revolute, continuous or prismatic
        joint, 3 per planar and 7 per floating joint (xyz + quaternion)."""
        return sum(j.type.nq for j in self.actuated_joints)

    def _independent(self) -> frozenset[str]:
        names: frozenset[str] | None = self._cache.get("independent")
        if names is None:
            names = self._cache["independent"] = independent_joints(self.joints)
        return names

    # -- iteration helpers ------------------------------------------------------
    def iter_geometry(self) -> Iterator[tuple[Link, Visual | Collision]]:
        """Every visual and collision with its link, in document order."""
        for lk in self.links:
            for v in lk.visuals:
                yield lk, v
            for c in lk.collisions:
                yield lk, c

    # -- writing, paths, kinematics (thin wrappers over later pipeline steps) ------
    def to_xml(self) -> str:
        """The robot as URDF text (see [`urdfkit.dumps`][urdfkit.write.dumps])."""
        from ..write import dumps

        return dumps(self)

    def resolve(self, filename: str, **kwargs: Any) -> Any:
        """Resolve a mesh or texture filename to a path (see [`urdfkit.resolve`][urdfkit.resolve])."""
        from ..resolve import resolve_for_robot

        return resolve_for_robot(self, filename, **kwargs)

    def tree(self, *, strict: bool = False) -> Any:
        """The compiled kinematic tree, built once per robot (the robot is immutable)."""
        key = ("tree", strict)
        tree = self._cache.get(key)
        if tree is None:
            from ..kinematics.tree import KinematicTree

            tree = self._cache[key] = KinematicTree.from_robot(self, strict=strict)
        return tree

    def fk(self, q: Any = None, link: str | None = None, **kwargs: Any) -> Any:
        """Forward kinematics; see [`urdfkit.kinematics.fk`][urdfkit.kinematics.forward.fk]."""
        from ..kinematics.forward import fk

        return fk(self.tree(), q, link=link, **kwargs)

    def dh(self, base: str | None = None, tip: str | None = None, **kwargs: Any) -> Any:
        """Denavit-Hartenberg table of the chain from ``base`` to ``tip``; see [`urdfkit.dh`][urdfkit.dh]."""
        from ..dh import extract_dh

        return extract_dh(self, base=base, tip=tip, **kwargs)


def _unpickle_robot(values: dict[str, Any]) -> Robot:
    """A pickled [`Robot`][urdfkit.model.Robot] from its fields (see ``Robot.__reduce__``)."""
    return Robot(**values)


def independent_joints(joints: tuple[Joint, ...]) -> frozenset[str]:
    """Names of the joints that move on their own (the actuated joints).

    A joint is dependent when it is fixed, or mimics a joint that exists and is not
    itself.  Mimic cycles are broken at the first joint of the cycle in document
    order, which then moves on its own.
    """
    by_name: dict[str, Joint] = {}
    for j in joints:
        by_name.setdefault(j.name, j)
    own: set[str] = set()
    for j in joints:
        if j.type is JointType.FIXED:
            continue
        m = j.mimic
        if m is None or m.joint not in by_name or m.joint == j.name:
            own.add(j.name)
    # Mimic cycles: follow each chain; a chain that comes back breaks at its first
    # member in document order.
    order = {j.name: i for i, j in reversed(list(enumerate(joints)))}
    for j in joints:
        if j.name in own or j.type is JointType.FIXED:
            continue
        seen: list[str] = []
        cur: Joint | None = j
        while cur is not None and cur.name not in own and cur.mimic is not None:
            if cur.name in seen:
                cycle = seen[seen.index(cur.name):]
                own.add(min(cycle, key=order.__getitem__))
                break
            seen.append(cur.name)
            cur = by_name.get(cur.mimic.joint)
            if cur is not None and cur.type is JointType.FIXED:
                break
    return frozenset(own)
