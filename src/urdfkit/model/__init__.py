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

from . import _common
from ._common import Attrib
from .geometry import SHAPES, Box, Capsule, Cylinder, Geometry, Mesh, ShapeAttr, ShapeSpec, Sphere
from .joint import (
    Calibration,
    Dynamics,
    Joint,
    JointType,
    Limit,
    Mimic,
    SafetyController,
)
from .joint import independent_joints as independent_joints
from .link import Collision, Inertia, Inertial, Link, Material, Visual
from .origin import Origin
from .raw import RawElement
from .robot import Robot
from .robot import TopLevel as TopLevel
from .transmission import Actuator, Transmission, TransmissionJoint

# Short reprs (only non-default fields) for every model class but Robot and RawElement,
# which have their own.
for _cls in (Box, Capsule, Cylinder, Mesh, Sphere, Calibration, Dynamics, Joint, Limit, Mimic,
             SafetyController, Collision, Inertia, Inertial, Link, Material, Visual, Origin,
             Actuator, Transmission, TransmissionJoint):
    setattr(_cls, "__repr__", _common.short_repr)  # noqa: B010 - a method of the class
del _cls

__all__ = [
    "SHAPES",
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
    "ShapeAttr",
    "ShapeSpec",
    "Sphere",
    "Transmission",
    "TransmissionJoint",
    "Visual",
]
