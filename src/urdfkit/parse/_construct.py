"""Positional constructors of the model's dataclasses, for the parser's builders.

A keyword call of a dataclass costs more than a positional one (CPython packs the
keywords into a dict first), and a parse builds one object per element, so the
builders make their objects through the functions generated here.

The model is frozen, so its ``__setattr__`` refuses every assignment, and going around
it costs: ``object.__setattr__`` per field about 4x a plain slot store, a pre-bound
member-descriptor ``__set__`` about 2.5x.  A generated constructor instead fills an
object of a *draft* class, a subclass of the model class that adds no slots and takes
assignments (so the same memory layout), with ordinary slot stores, then gives it the
model class by assigning ``__class__``, which CPython allows between classes of equal
layout, and checks quickest between a class and a subclass adding nothing.
"""


from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

from .. import model

__all__ = ["positional"]

_T = TypeVar("_T")


def positional(cls: type[_T], *names: str) -> Callable[..., _T]:
    """A constructor of the model dataclass ``cls`` taking the fields ``names`` (all of
    them, in declaration order, when none are named) positionally.

    A field left out gets its default, which must be a plain value (not a factory).  A
    keyword call of a class costs more (CPython packs the keywords into a dict first),
    and a parse builds one object per element.
    """
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    if any(not f.init for f in fields) or hasattr(cls, "__post_init__"):
        raise TypeError(f"{cls.__name__} needs its __init__")
    known = {f.name: f for f in fields}
    args = list(names) or list(known)
    unknown = [n for n in args if n not in known]
    if unknown or len(set(args)) != len(args):
        raise TypeError(f"{cls.__name__} has no field {unknown[0]!r}" if unknown
                        else f"a field of {cls.__name__} is named twice")
    scope: dict[str, Any] = {"new": object.__new__, "cls": cls, "draft": _draft(cls)}
    body = []
    for f in fields:
        if f.name in args:
            body.append(f"    o.{f.name} = {f.name}\n")
            continue
        if f.default is dataclasses.MISSING:
            raise TypeError(f"{cls.__name__}.{f.name} has no plain default; pass it")
        scope[f"default_{f.name}"] = f.default
        body.append(f"    o.{f.name} = default_{f.name}\n")
    src = (f"def new_{cls.__name__}({', '.join(args)}):\n    o = new(draft)\n"
           f"{''.join(body)}    o.__class__ = cls\n    return o\n")
    exec(src, scope)  # the source is built from the dataclass's own field names
    made: Callable[..., _T] = scope[f"new_{cls.__name__}"]
    return made


def _draft(cls: type[Any]) -> type[Any]:
    """A mutable subclass of the frozen slotted class ``cls`` adding no slots: its objects
    are filled with plain slot stores (its ``__setattr__`` and ``__delattr__`` are
    ``object``'s, which CPython then calls directly) and become ``cls`` objects by a
    ``__class__`` store, which CPython allows at once: the two share ``cls``'s layout."""
    slots = cls.__dict__.get("__slots__")
    if cls.__bases__ != (object,) or not isinstance(slots, tuple):
        raise TypeError(f"{cls.__name__} is not a slotted class of its own")
    # (both of object's: the frozen class's own __delattr__ would make CPython look
    # __setattr__ up on every store, as it does for a class defining either in Python)
    draft = type(f"_{cls.__name__}Draft", (cls,), {"__slots__": (),
                                                    "__setattr__": object.__setattr__,
                                                    "__delattr__": object.__delattr__})
    probe: Any = object.__new__(draft)
    probe.__class__ = cls  # raises TypeError unless the layouts are the same
    return draft


_Origin = positional(model.Origin, "xyz", "rpy", "line")
#: every field, for the general builders (a generated function takes keywords cheaply,
#: unlike the frozen class's own ``__init__``: about 1 us against 3.8 us)
_OriginAll = positional(model.Origin)
#: The origin of an element written without one (the identity pose, no line): one
#: object for all of them, as the model is immutable (thousands in a large file).
_NO_ORIGIN = _Origin((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), None)
_InertialAll = positional(model.Inertial)
_VisualAll = positional(model.Visual)
_CollisionAll = positional(model.Collision)
_Box = positional(model.Box, "size", "line")
_Cylinder = positional(model.Cylinder, "radius", "length", "line")
_Sphere = positional(model.Sphere, "radius", "line")
_Mesh = positional(model.Mesh, "filename", "scale", "line")
_Material = positional(model.Material, "name", "rgba", "line")
_Inertia = positional(model.Inertia, "ixx", "ixy", "ixz", "iyy", "iyz", "izz", "line")
_Inertial = positional(model.Inertial, "origin", "mass", "inertia", "extras", "layout", "line")
_Visual = positional(model.Visual, "name", "origin", "geometry", "material", "geometry_extras",
                     "extras", "layout", "geometry_layout", "line")
_Collision = positional(model.Collision, "name", "origin", "geometry", "geometry_extras",
                        "extras", "layout", "geometry_layout", "line")
_Limit = positional(model.Limit, "lower", "upper", "effort", "velocity", "line")
_Dynamics = positional(model.Dynamics, "damping", "friction", "extra_attrib", "line")
_Calibration = positional(model.Calibration, "rising", "falling", "reference_position",
                          "extra_attrib", "line")
_Mimic = positional(model.Mimic, "joint", "multiplier", "offset", "extra_attrib", "line")
_SafetyController = positional(model.SafetyController, "soft_lower_limit", "soft_upper_limit",
                               "k_position", "k_velocity", "extra_attrib", "line")
_Joint = positional(model.Joint, "name", "type", "parent", "child", "origin", "axis", "limit",
                    "dynamics", "calibration", "mimic", "safety_controller", "extras", "layout",
                    "line")
_Link = positional(model.Link, "name", "inertial", "visuals", "collisions", "extras",
                  "extra_attrib", "layout", "line")
_TransmissionJoint = positional(model.TransmissionJoint, "name", "hardware_interfaces", "extras",
                                "extra_attrib", "line")
_Actuator = positional(model.Actuator, "name", "mechanical_reduction", "hardware_interfaces",
                       "tag", "extras", "extra_attrib", "line")
_Transmission = positional(model.Transmission, "name", "type", "legacy", "joints", "actuators",
                           "mechanical_reduction", "extras", "extra_attrib", "layout", "line")


_RawDraft = _draft(model.RawElement)
_RawElement = model.RawElement


def _Raw(element: Any, doc: Any = None) -> model.RawElement:
    """``RawElement(element=element)`` the way the constructors above build (about 0.6x
    the cost of the class's own keyword ``__init__``): a real file keeps hundreds of
    comments and vendor elements.  ``doc`` gives the node's text with the file's
    whitespace (`urdfkit.parse._xml.SourceDocument`)."""
    o: Any = object.__new__(_RawDraft)
    o._xml = None
    o._el = element
    o._doc = doc
    o.__class__ = _RawElement
    made: model.RawElement = o
    return made
