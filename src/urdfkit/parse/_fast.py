"""Fast builders for the everyday shapes of URDF elements.

Real files are mostly made of a few element shapes: ``<origin xyz rpy/>``, a
``<visual>`` with an origin, one shape and a material, a joint with parent, child,
origin, axis and limit.  The builders here read such an element with one
``items()`` call and return its model object; for anything else (an unknown
attribute or child, a duplicate, a value that would need a diagnostic) they return
None and the caller uses the general builder in `urdfkit.parse._build`, which then
reads the element from scratch.

What keeps both paths equal: a builder here never reports anything itself.  The
only calls it makes that can report are the parser's number readers, made on the
same attributes in the same order as the general builder makes them, so whatever
they report is what the general builder reports first (the parser drops repeats),
and a value they could not cache cleanly sends the element to the general builder.
So does an element holding text that is not whitespace (a leaf's text, a container's
text or a child's tail; `_Reader.holders` lists them): the general builder keeps and
reports it as stray text.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from lxml import etree

from .. import model
from ..model import JointType
from ..model.geometry import GEOMETRY_TAGS
from ._construct import (
    _NO_ORIGIN,
    _Actuator,
    _Box,
    _Calibration,
    _Collision,
    _Cylinder,
    _Dynamics,
    _Inertia,
    _Inertial,
    _Joint,
    _Limit,
    _Material,
    _Mesh,
    _Mimic,
    _Origin,
    _Raw,
    _SafetyController,
    _Sphere,
    _Transmission,
    _TransmissionJoint,
    _Visual,
)
from ._reader import TOLERATED_ATTRS

if TYPE_CHECKING:
    from ._reader import _Reader

__all__ = ["inertial", "joint", "layout", "origin", "transmission", "visual"]


_ZERO3 = (0.0, 0.0, 0.0)
# The letter of each typed child in a container's ``layout`` (see model.py).
_LINK_LETTERS = {"inertial": "i", "visual": "v", "collision": "c"}
_JOINT_LETTERS = {"origin": "o", "parent": "p", "child": "h", "axis": "a", "calibration": "k",
                  "dynamics": "d", "limit": "l", "mimic": "m", "safety_controller": "s"}
_INERTIAL_LETTERS = {"origin": "o", "mass": "m", "inertia": "i"}
_VISUAL_LETTERS = {"origin": "o", "geometry": "g", "material": "m"}
_COLLISION_LETTERS = {"origin": "o", "geometry": "g"}
_GEOMETRY_LETTERS = dict.fromkeys(GEOMETRY_TAGS, "s")
_MATERIAL_LETTERS = {"color": "c", "texture": "t"}
_TRANSMISSION_LETTERS = {"type": "t", "joint": "j", "actuator": "a", "leftActuator": "a",
                         "rightActuator": "a", "mechanicalReduction": "r"}
_COMMENT = etree.Comment  # the .tag of a comment node
_FIXED = JointType.FIXED
_FLOATING = JointType.FLOATING
_NEEDS_LIMIT = (JointType.REVOLUTE, JointType.PRISMATIC)
_JOINT_TYPES = {t.value: t for t in JointType}
# What a value should be, in the words of both builders' messages.
_XYZ = "3 numbers x y z, metres"
_RPY = "3 numbers roll pitch yaw, radians"
_AXIS = "3 numbers x y z"
_INERTIA = "an inertia term, kg m^2"


def layout(el: Any, letters: dict[str, str], repeat: str = "", nodes: list[Any] | None = None,
           kept: Any = ()) -> str:
    """The order of ``el``'s children, one letter each: a typed child's from ``letters``
    (the first of each kind, or every one for the letters in ``repeat``), ``x`` for a
    kept node.  Both builders type and keep children by that rule.  ``nodes`` are the
    children with stray text where it sits (see ``_Reader.children``); the children in
    ``kept`` could not be typed and are kept as written (``x``, counted as the first)."""
    out: list[str] = []
    seen: set[str] = set()
    for c in el.getchildren() if nodes is None else nodes:
        tag = c.tag
        k = letters.get(tag) if isinstance(tag, str) else None
        if k is None or (k in seen and k not in repeat):
            out.append("x")
        elif kept and c in kept:
            seen.add(k)
            out.append("x")
        else:
            seen.add(k)
            out.append(k)
    return "".join(out)


def origin(p: _Reader, el: Any) -> model.Origin | None:
    """``<origin/>`` with xyz and/or rpy only, and no children or text."""
    if len(el) or (p.any_text and el in p.holders):
        return None
    it = el.items()
    n = len(it)
    v3 = p.v3cache
    if n == 2:
        (k0, s0), (k1, s1) = it
        if k0 == "xyz" and k1 == "rpy":
            xs, rs = s0, s1
        elif k0 == "rpy" and k1 == "xyz":
            xs, rs = s1, s0
        else:
            return None
        xyz = v3.get(xs) or p.vec3_miss(xs, el, "xyz", _XYZ)  # xyz first, as in general
        rpy = v3.get(rs) or p.vec3_miss(rs, el, "rpy", _RPY)
        if xyz is None or rpy is None:
            return None
        return _Origin(xyz, rpy, el.sourceline)
    if n == 1:
        k0, s0 = it[0]
        v = v3.get(s0)
        if k0 == "xyz":
            v = v or p.vec3_miss(s0, el, "xyz", _XYZ)
            return None if v is None else _Origin(v, _ZERO3, el.sourceline)
        if k0 == "rpy":
            v = v or p.vec3_miss(s0, el, "rpy", _RPY)
            return None if v is None else _Origin(_ZERO3, v, el.sourceline)
        return None
    if n:
        return None
    return _Origin(_ZERO3, _ZERO3, el.sourceline)


def _geometry(p: _Reader, el: Any
              ) -> tuple[Any, tuple[model.RawElement, ...], str | None] | None:
    """``<geometry>`` holding one box, cylinder, sphere or mesh, and maybe comments:
    (shape, comments, their order)."""
    if el.items() or (p.any_text and el in p.holders):
        return None
    shape_el = None
    extras: tuple[model.RawElement, ...] = ()
    for c in (kids := el.getchildren()):
        if c.tag is _COMMENT:
            extras += (_Raw(c, p.doc),)
        elif shape_el is None:
            shape_el = c
        else:
            return None
    if shape_el is None:
        return None
    shape = _shape(p, shape_el)
    if shape is None:
        return None
    return shape, extras, layout(el, _GEOMETRY_LETTERS, "", kids) if extras else None


def _shape(p: _Reader, c: Any) -> Any:
    """A box, cylinder, sphere or mesh with its usual attributes, clean and positive, and
    no children or text."""
    if len(c) or (p.any_text and c in p.holders):
        return None
    tag = c.tag
    it = c.items()
    n = len(it)
    fc = p.fcache
    if tag == "box":
        if n != 1 or it[0][0] != "size":
            return None
        s = it[0][1]
        size = p.v3cache.get(s) or p.vec3_miss(s, c, "size", _XYZ)
        if size is None or min(size) <= 0:
            return None
        return _Box(size, c.sourceline)
    if tag == "mesh":
        if n == 1:
            k0, filename = it[0]
            if k0 != "filename" or not filename:
                return None
            return _Mesh(filename, None, c.sourceline)
        if n != 2:
            return None
        (k0, s0), (k1, s1) = it
        if k0 == "filename" and k1 == "scale":
            filename, s = s0, s1
        elif k0 == "scale" and k1 == "filename":
            filename, s = s1, s0
        else:
            return None
        if not filename:
            return None
        scale = p.v3cache.get(s) or p.vec3_miss(s, c, "scale", "3 numbers sx sy sz")
        if scale is None:
            return None
        if 0.0 in scale:  # reported here, as in general
            p.bad_scale(c, scale)
        return _Mesh(filename, scale, c.sourceline)
    if tag == "cylinder":
        if n != 2:
            return None
        (k0, s0), (k1, s1) = it
        if k0 == "radius" and k1 == "length":
            rs, ls = s0, s1
        elif k0 == "length" and k1 == "radius":
            rs, ls = s1, s0
        else:
            return None
        r = fc.get(rs)
        if r is None:
            r = p.float_miss(rs, c, "radius", "radius, metres")
        ln = fc.get(ls)
        if ln is None:
            ln = p.float_miss(ls, c, "length", "length, metres")
        if r is None or ln is None or r <= 0 or ln <= 0:
            return None
        return _Cylinder(r, ln, c.sourceline)
    if tag == "sphere":
        if n != 1 or it[0][0] != "radius":
            return None
        s = it[0][1]
        r = fc.get(s)
        if r is None:
            r = p.float_miss(s, c, "radius", "radius, metres")
        if r is None or r <= 0:
            return None
        return _Sphere(r, c.sourceline)
    return None


def _rgba(p: _Reader, s: str) -> tuple[float, ...] | None:
    """Four numbers in [0, 1], else None (the general builder reports)."""
    cache = p.rgba_cache
    v = cache.get(s)
    if v is None:
        if not s.isascii() or "_" in s:
            return None
        try:
            v = tuple(map(float, s.split()))
        except ValueError:
            return None
        if len(v) != 4 or not all(0.0 <= x <= 1.0 for x in v):
            return None
        cache[s] = v
    return v


def _material(p: _Reader, el: Any) -> model.Material | None:
    """A visual's ``<material name>``, empty or with one ``<color rgba>`` in range."""
    it = el.items()
    if len(it) != 1 or it[0][0] != "name":
        return None
    if p.any_text and el in p.holders:
        return None
    kids = el.getchildren()
    if not kids:
        return _Material(it[0][1], None, el.sourceline)
    if len(kids) != 1:
        return None
    c = kids[0]
    ci = c.items()
    if c.tag != "color" or len(ci) != 1 or ci[0][0] != "rgba" or len(c) \
            or (p.any_text and c in p.holders):
        return None
    rgba = _rgba(p, ci[0][1])
    if rgba is None:
        return None
    return _Material(it[0][1], rgba, el.sourceline)


def visual(p: _Reader, el: Any, collision: bool) -> model.Visual | model.Collision | None:
    """A ``<visual>``/``<collision>`` with an optional name, origin and material."""
    it = el.items()
    if not it:
        name = None
    elif len(it) == 1 and it[0][0] == "name":
        name = it[0][1]
    else:
        return None
    if p.any_text and el in p.holders:
        return None
    org = geometry = material = None
    extras: tuple[model.RawElement, ...] = ()
    for c in (kids := el.getchildren()):
        tag = c.tag
        if tag == "origin" and org is None:
            org = origin(p, c)
            if org is None:
                return None
        elif tag == "geometry" and geometry is None:
            geometry = _geometry(p, c)
            if geometry is None:
                return None
        elif tag == "material" and material is None and not collision:
            material = _material(p, c)
            if material is None:
                return None
        elif tag is _COMMENT or (tag == "material" and collision):  # kept as unknown
            extras += (_Raw(c, p.doc),)
        else:
            return None
    if geometry is None:
        return None
    if collision:
        return _Collision(name, org or _NO_ORIGIN, geometry[0], geometry[1], extras,
                          layout(el, _COLLISION_LETTERS, "", kids) if extras else None, geometry[2],
                          el.sourceline)
    return _Visual(name, org or _NO_ORIGIN, geometry[0], material, geometry[1], extras,
                   layout(el, _VISUAL_LETTERS, "", kids) if extras else None, geometry[2], el.sourceline)


def inertial(p: _Reader, el: Any) -> model.Inertial | None:
    """``<inertial>`` with an optional origin, a mass and a physical inertia."""
    if el.items() or (p.any_text and el in p.holders):
        return None
    org = mass = inertia = None
    extras: tuple[model.RawElement, ...] = ()
    fc = p.fcache
    for c in (kids := el.getchildren()):
        tag = c.tag
        if tag is _COMMENT:
            extras += (_Raw(c, p.doc),)
        elif tag == "origin" and org is None:
            org = origin(p, c)
            if org is None:
                return None
        elif tag == "mass" and mass is None:
            it = c.items()
            if len(it) != 1 or it[0][0] != "value" or len(c) or (p.any_text and c in p.holders):
                return None
            s = it[0][1]
            mass = fc.get(s)
            if mass is None:
                mass = p.float_miss(s, c, "value", "a mass, kg")
            if mass is None or mass < 0:
                return None
        elif tag == "inertia" and inertia is None:
            it = c.items()
            if len(it) != 6 or len(c) or (p.any_text and c in p.holders):
                return None
            (k0, s0), (k1, s1), (k2, s2), (k3, s3), (k4, s4), (k5, s5) = it
            if k0 == "ixx" and k1 == "ixy" and k2 == "ixz" and k3 == "iyy" and k4 == "iyz" \
                    and k5 == "izz":  # the usual order
                t: list[Any] = [fc.get(s0), fc.get(s1), fc.get(s2), fc.get(s3), fc.get(s4),
                                fc.get(s5)]
                if None in t:
                    for i, (k, s) in enumerate(it):  # misses in the general builder's order
                        if t[i] is None:
                            t[i] = p.float_miss(s, c, k, _INERTIA)
                            if t[i] is None:
                                return None
            else:
                got = _inertia_terms(p, c, dict(it))
                if got is None:
                    return None
                t = got
            ixx, ixy, ixz, iyy, iyz, izz = t
            inertia = _Inertia(ixx, ixy, ixz, iyy, iyz, izz, c.sourceline)
            if not (ixy == 0.0 and ixz == 0.0 and iyz == 0.0 and ixx >= 0.0 and iyy >= 0.0
                    and izz >= 0.0 and ixx + iyy >= izz and ixx + izz >= iyy
                    and iyy + izz >= ixx):
                p.check_inertia(c, t)  # reports here, as the general builder does
        else:
            return None
    if mass is None or inertia is None:
        return None
    # mass as read: `mass or 0.0` would turn a -0.0 mass into +0.0
    return _Inertial(org or _NO_ORIGIN, mass, inertia, extras,
                     layout(el, _INERTIAL_LETTERS, "", kids) if extras else None, el.sourceline)


_INERTIA_TERMS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _inertia_terms(p: _Reader, c: Any, d: dict[str, str]) -> list[float] | None:
    """The six terms in the general builder's order, or None if one is absent or not clean."""
    fc = p.fcache
    t: list[float] = []
    for k in _INERTIA_TERMS:
        s = d.get(k)
        if s is None:
            return None
        v = fc.get(s)
        if v is None:
            v = p.float_miss(s, c, k, _INERTIA)
            if v is None:
                return None
        t.append(v)
    return t
_LIMIT_ORDER = (("lower", "a position"), ("upper", "a position"), ("effort", "an effort"),
                ("velocity", "a velocity"))


def _limit(p: _Reader, el: Any) -> model.Limit | None:
    """``<limit>`` with effort, velocity and optional lower/upper, all clean."""
    ls = us = es = vs = None
    for k, s in el.items():
        if k == "lower":
            ls = s
        elif k == "upper":
            us = s
        elif k == "effort":
            es = s
        elif k == "velocity":
            vs = s
        else:
            return None  # URDF 1.2's acceleration, deceleration, jerk go the general way
    if es is None or vs is None or len(el) or (p.any_text and el in p.holders):
        return None
    fc = p.fcache
    lower = None if ls is None else fc.get(ls)
    upper = None if us is None else fc.get(us)
    effort = fc.get(es)
    velocity = fc.get(vs)
    if (lower is None and ls is not None) or (upper is None and us is not None) \
            or effort is None or velocity is None:
        # A miss: parse in the general builder's order.
        vals: list[float | None] = []
        for s, (k, what) in zip((ls, us, es, vs), _LIMIT_ORDER, strict=True):
            v = None
            if s is not None:
                v = fc.get(s)
                if v is None:
                    v = p.float_miss(s, el, k, what)
                    if v is None:
                        return None
            vals.append(v)
        lower, upper, effort, velocity = vals
        assert effort is not None and velocity is not None
    if effort < 0 or velocity < 0 or (lower is not None and upper is not None
                                      and lower > upper):
        return None
    return _Limit(lower, upper, effort, velocity, el.sourceline)


def _extra(d: dict[str, str], tag: str) -> tuple[tuple[str, str], ...] | None:
    """Attributes left over, in file order; None for a namespaced one (the general
    builder names its prefix) and for an unknown one that the lint reports (the general
    builder does), unless a vendor vocabulary URDF tolerates."""
    for k in d:
        if k[0] == "{" or (tag, k) not in TOLERATED_ATTRS:
            return None
    return tuple(d.items())


def _dynamics(p: _Reader, el: Any) -> model.Dynamics | None:
    """``<dynamics>`` with damping and/or friction, clean."""
    if len(el) or (p.any_text and el in p.holders):
        return None
    d = dict(el.items())
    ds = d.pop("damping", None)
    fs = d.pop("friction", None)
    if ds is None and fs is None:
        return None
    extra = _extra(d, "dynamics") if d else ()
    if extra is None:
        return None
    fc = p.fcache
    damping = friction = None
    if ds is not None:
        damping = fc.get(ds)
        if damping is None:
            damping = p.float_miss(ds, el, "damping", "damping")
            if damping is None:
                return None
    if fs is not None:
        friction = fc.get(fs)
        if friction is None:
            friction = p.float_miss(fs, el, "friction", "friction")
            if friction is None:
                return None
    return _Dynamics(damping, friction, extra, el.sourceline)


def joint(p: _Reader, el: Any) -> model.Joint | None:
    """A joint with name and type, and parent, child, origin, axis, limit, dynamics."""
    it = el.items()
    if len(it) != 2:
        return None
    (k0, s0), (k1, s1) = it
    if k0 == "name" and k1 == "type":
        name, tname = s0, s1
    elif k0 == "type" and k1 == "name":
        name, tname = s1, s0
    else:
        return None
    jtype = _JOINT_TYPES.get(tname)
    if jtype is None or not name or (p.any_text and el in p.holders):
        return None
    org = parent = child = axis = limit = dynamics = calibration = mimic = safety = None
    extras: tuple[model.RawElement, ...] = ()
    for c in (kids := el.getchildren()):
        tag = c.tag
        if tag is _COMMENT:
            extras += (_Raw(c, p.doc),)
        elif tag == "origin" and org is None:
            org = origin(p, c)
            if org is None:
                return None
        elif (tag == "parent" and parent is None) or (tag == "child" and child is None):
            ci = c.items()
            if len(ci) != 1 or ci[0][0] != "link" or not ci[0][1] or len(c) \
                    or (p.any_text and c in p.holders):
                return None
            if tag == "parent":
                parent = ci[0][1]
            else:
                child = ci[0][1]
        elif tag == "axis" and axis is None:
            ci = c.items()
            if len(ci) != 1 or ci[0][0] != "xyz" or len(c) or (p.any_text and c in p.holders):
                return None
            s = ci[0][1]
            axis = p.v3cache.get(s) or p.vec3_miss(s, c, "xyz", _AXIS)
            if axis is None:
                return None
            if jtype is not _FIXED and jtype is not _FLOATING:
                n2 = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]
                if not 0.99999 < n2 < 1.00001:  # inside the general builder's 1e-5 band
                    return None
        elif tag == "limit" and limit is None:
            limit = _limit(p, c)
            if limit is None:
                return None
        elif tag == "dynamics" and dynamics is None:
            dynamics = _dynamics(p, c)
            if dynamics is None:
                return None
        elif tag == "calibration" and calibration is None:
            d = dict(c.items())
            vals = _floats(p, c, d, _CALIBRATION)
            extra = _extra(d, "calibration") if d else ()
            if vals is None or extra is None or len(c) or (p.any_text and c in p.holders):
                return None
            calibration = _Calibration(*vals, extra, c.sourceline)
        elif tag == "safety_controller" and safety is None:
            d = dict(c.items())
            vals = _floats(p, c, d, _SAFETY)
            extra = _extra(d, "safety_controller") if d else ()
            if vals is None or vals[3] is None or extra is None or len(c) \
                    or (p.any_text and c in p.holders):
                return None
            safety = _SafetyController(*vals, extra, c.sourceline)
        elif tag == "mimic" and mimic is None:
            mimic = _mimic(p, c)
            if mimic is None:
                return None
        else:
            return None
    if parent is None or child is None or (limit is None and jtype in _NEEDS_LIMIT):
        return None
    return _Joint(name, jtype, parent, child, org or _NO_ORIGIN, axis, limit, dynamics,
                  calibration, mimic, safety, extras,
                  layout(el, _JOINT_LETTERS, "", kids) if extras else None, el.sourceline)


_CALIB_ATTRS_T = ("rising", "falling", "reference_position")
_SAFETY_ATTRS_T = ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity")
_CALIBRATION = tuple((k, "a joint position") for k in _CALIB_ATTRS_T)
_SAFETY = tuple((k, "a number") for k in _SAFETY_ATTRS_T)
_MIMIC = (("multiplier", "a multiplier"), ("offset", "an offset, rad or m"))


def _floats(p: _Reader, el: Any, d: dict[str, str], names: tuple[tuple[str, str], ...]
            ) -> list[float | None] | None:
    """Take the optional numbers ``names`` ((name, what) pairs) out of ``el``'s attributes
    ``d``, in that order, None where absent; None when a value is not clean."""
    fc = p.fcache
    out: list[float | None] = []
    for k, what in names:
        s = d.pop(k, None)
        if s is None:
            out.append(None)
            continue
        v = fc.get(s)
        if v is None:
            v = p.float_miss(s, el, k, what)
            if v is None:
                return None
        out.append(v)
    return out


def _mimic(p: _Reader, el: Any) -> model.Mimic | None:
    """``<mimic joint multiplier offset/>``, clean."""
    if len(el) or (p.any_text and el in p.holders):
        return None
    d = dict(el.items())
    target = d.pop("joint", None)
    if target is None:
        return None
    vals = _floats(p, el, d, _MIMIC)
    extra = _extra(d, "mimic") if d else ()
    if vals is None or extra is None:
        return None
    return _Mimic(target, vals[0], vals[1], extra, el.sourceline)


_ACTUATORS = ("actuator", "leftActuator", "rightActuator")


def _text_only(c: Any) -> bool:
    """True for an element with text but no attributes or children."""
    return not len(c) and not c.items()


def transmission(p: _Reader, el: Any) -> model.Transmission | None:
    """A ROS-style transmission: ``<type>``, joints and actuators with hardware
    interfaces and mechanical reductions, and comments."""
    it = el.items()
    if len(it) != 1 or it[0][0] != "name" or ((t := el.text) is not None and not t.isspace()):
        return None
    ttype = reduction = None
    joints: list[model.TransmissionJoint] = []
    actuators: list[model.Actuator] = []
    extras: tuple[model.RawElement, ...] = ()
    for c in (kids := el.getchildren()):
        if (t := c.tail) is not None and not t.isspace():
            return None
        tag = c.tag
        if tag is _COMMENT:
            extras += (_Raw(c, p.doc),)
        elif tag == "type" and ttype is None and _text_only(c):
            ttype = (c.text or "").strip()
        elif tag == "joint" or tag in _ACTUATORS:
            ci = c.items()
            if not _only_name(ci) or ((t := c.text) is not None and not t.isspace()):
                return None  # other attributes (the general builder keeps them), or text
            ifaces: list[str] = []
            red = None
            rest: tuple[model.RawElement, ...] = ()
            for x in c.getchildren():
                if (t := x.tail) is not None and not t.isspace():
                    return None
                xt = x.tag
                if xt == "hardwareInterface" and _text_only(x):
                    ifaces.append((x.text or "").strip())
                elif xt == "mechanicalReduction" and red is None and tag != "joint" \
                        and _text_only(x):
                    red = _text_float(p, x)
                    if red is None:
                        return None
                else:  # kept as unknown, like <offset>
                    rest += (_Raw(x, p.doc),)
            name = ci[0][1] if ci else ""
            if tag == "joint":
                joints.append(_TransmissionJoint(name, tuple(ifaces), rest, (), c.sourceline))
            else:
                actuators.append(_Actuator(name, red, tuple(ifaces), tag, rest, (),
                                           c.sourceline))
        elif tag == "mechanicalReduction" and reduction is None and _text_only(c):
            reduction = _text_float(p, c)
            if reduction is None:
                return None
        else:  # kept as unknown
            extras += (_Raw(c, p.doc),)
    return _Transmission(it[0][1], ttype, False, tuple(joints), tuple(actuators), reduction,
                         extras, (), layout(el, _TRANSMISSION_LETTERS, "ja", kids) if extras else None,
                         el.sourceline)


def _only_name(items: list[tuple[str, str]]) -> bool:
    return not items or (len(items) == 1 and items[0][0] == "name")


def _text_float(p: _Reader, c: Any) -> float | None:
    s = (c.text or "").strip()
    v = p.fcache.get(s)
    return p.float_miss(s, c, None, "a mechanical reduction") if v is None else v
