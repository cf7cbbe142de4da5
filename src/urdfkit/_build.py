"""lxml elements -> model objects: the general builders, with located diagnostics.

:class:`_Parser` walks one ``<robot>`` element and builds every kind of element the
URDF spec has, in every form a file can give it, reporting each problem where it is
(file, line, element path).  Most elements of real files have one of a few everyday
shapes; :mod:`urdfkit._parse_fast` builds those first and hands anything else to the
builders here, and both give the same model and diagnostics.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from typing import Any

from . import _parse_fast as fast
from ._parse_fast import (
    _ACTUATORS,
    _AXIS,
    _CALIB_ATTRS_T,
    _INERTIA,
    _INERTIA_TERMS,
    _JOINT_TYPES,
    _RPY,
    _SAFETY_ATTRS_T,
    _XYZ,
    _ZERO3,
    _only_name,
    positional,
)
from .errors import CODES, Diagnostic
from .model import (
    Actuator,
    Attrib,
    Box,
    Calibration,
    Capsule,
    Collision,
    Cylinder,
    Dynamics,
    Geometry,
    Inertia,
    Inertial,
    Joint,
    JointType,
    Limit,
    Link,
    Material,
    Mesh,
    Mimic,
    Origin,
    RawElement,
    Robot,
    SafetyController,
    Sphere,
    Transmission,
    TransmissionJoint,
    Visual,
)

__all__ = ["SUPPORTED_VERSIONS", "element_path"]

#: URDF versions urdfkit reads (major, minor).
SUPPORTED_VERSIONS = ((1, 0), (1, 1), (1, 2))

_VERSION_EXACT = re.compile(r"\A(\d+)\.(\d+)\Z")
_VERSION_LOOSE = re.compile(r"\A\s*(\d+)(?:\.(\d+))?(?:\.\d+)*\s*\Z")


_new_link = positional(Link, "name", "inertial", "visuals", "collisions", "extras",
                       "extra_attrib", "line")


class _Fatal(Exception):
    """Internal: a value that cannot be represented; already reported."""


class _Parser:
    """Walks one lxml tree and builds the model, collecting diagnostics."""

    __slots__ = ("diags", "fcache", "namespaces", "rgba_cache", "seen", "source", "v3cache",
                 "vcache", "version")

    def __init__(self, source: str) -> None:
        self.source = source
        self.diags: list[Diagnostic] = []
        self.seen: set[tuple[str, int | None, str]] = set()
        self.version = (1, 0)
        self.namespaces: dict[str, str] = {}
        # Attribute text -> parsed value, for text that parsed cleanly.  Real files repeat
        # "0 0 0" and "1" thousands of times; a dict hit is ten times cheaper than a parse.
        self.fcache: dict[str, float] = {}
        self.v3cache: dict[str, tuple[float, ...]] = {}  # 3-vectors
        self.vcache: dict[str, tuple[float, ...]] = {}  # other lengths
        self.rgba_cache: dict[str, tuple[float, ...]] = {}  # in-range colours

    # -- reporting -------------------------------------------------------------
    def report(self, code: str, el: Any, message: str, attr: str | None = None) -> None:
        line = el.sourceline if el is not None else None
        path = element_path(el, attr) if el is not None else ""
        key = (code, line, path + message)
        if key in self.seen:
            return
        self.seen.add(key)
        self.diags.append(Diagnostic(code, CODES[code].severity, message, self.source, line, path))

    def fatal(self, code: str, el: Any, message: str, attr: str | None = None) -> _Fatal:
        self.report(code, el, message, attr)
        return _Fatal()

    # -- attribute readers -----------------------------------------------------
    def req(self, el: Any, attr: str, what: str) -> str:
        v: str | None = el.get(attr)
        if v is None:
            raise self.fatal("missing-attribute", el, f"missing required attribute '{attr}' "
                             f"(expected {what})", attr)
        return v

    def num(self, el: Any, attr: str, what: str = "a number") -> float | None:
        s: str | None = el.get(attr)
        if s is None:
            return None
        v = self.fcache.get(s)
        if v is not None:
            return v
        return self._parse_float(s, el, attr, what)

    def to_float(self, s: str, el: Any, attr: str | None, what: str) -> float:
        cached = self.fcache.get(s)
        if cached is not None:
            return cached
        return self._parse_float(s, el, attr, what)

    def _parse_float(self, s: str, el: Any, attr: str | None, what: str) -> float:
        """Parse text that missed the cache; cache it when it is clean."""
        # Clean text (ASCII, no control characters such as tabs, no '_', finite) is parsed
        # and cached here; the rest goes on below, which says what is wrong with it.
        if s.isascii() and s.isprintable() and "_" not in s:
            try:
                v = float(s)
            except ValueError:
                pass
            else:
                if v - v == 0.0:  # finite: inf - inf and nan - nan are nan
                    self.fcache[s] = v
                    return v
        try:
            if not s.isascii() or "_" in s:
                raise ValueError
            v = float(s)
        except ValueError:
            raise self.fatal("bad-number", el, f"{s!r} is not a number (expected {what})",
                             attr) from None
        if "\t" in s or "\n" in s or "\r" in s:
            self.report("tab-separator", el, f"{s!r} contains a tab or newline; urdfdom "
                        "reads numbers separated by spaces only", attr)
        if not math.isfinite(v):
            self.report("non-finite", el, f"{s!r} is not finite (expected {what})", attr)
        elif "\t" not in s and "\n" not in s and "\r" not in s:
            self.fcache[s] = v  # only clean values: a cached hit reports nothing
        return v

    def vec(self, el: Any, attr: str, n: int, what: str) -> tuple[float, ...] | None:
        s: str | None = el.get(attr)
        if s is None:
            return None
        return self.vec_s(s, el, attr, n, what)

    def float_miss(self, s: str, el: Any, attr: str | None, what: str) -> float | None:
        """The value of number text that missed the cache, or None when it is not clean
        (then it has been reported, as :meth:`num` would)."""
        self._parse_float(s, el, attr, what)
        return self.fcache.get(s)

    def vec3_miss(self, s: str, el: Any, attr: str, what: str) -> tuple[float, ...] | None:
        """Like :meth:`float_miss`, for three numbers."""
        self.vec_s(s, el, attr, 3, what)
        return self.v3cache.get(s)

    def vec_s(self, s: str, el: Any, attr: str, n: int, what: str) -> tuple[float, ...]:
        """Parse the text ``s`` of attribute ``attr`` as ``n`` numbers."""
        cache = self.v3cache if n == 3 else self.vcache
        cached = cache.get(s)
        if cached is not None and len(cached) == n:
            return cached
        # Clean text is parsed and cached here, as in _parse_float; the rest goes on below.
        vals: tuple[float, ...]
        if s.isascii() and s.isprintable() and "_" not in s:
            try:
                if n == 3:  # the usual case, unpacked: faster than map()
                    x, y, z = s.split()
                    vals = (float(x), float(y), float(z))
                else:
                    vals = tuple(map(float, s.split()))
            except ValueError:
                pass
            else:
                t = sum(vals)
                if len(vals) == n and t - t == 0.0:  # all finite (a sum that overflows
                    cache[s] = vals  # goes the long way)
                    return vals
        try:
            if not s.isascii() or "_" in s:
                raise ValueError
            vals = tuple(map(float, s.split()))
        except ValueError:
            bad = next((t for t in s.split() if not _is_float(t)), s)
            raise self.fatal("bad-number", el, f"{bad!r} in {s!r} is not a number (expected "
                             f"{what})", attr) from None
        if len(vals) != n:
            raise self.fatal("bad-count", el, f"{s!r} holds {len(vals)} value"
                             f"{'' if len(vals) == 1 else 's'} (expected {what})", attr)
        if "\t" in s or "\n" in s or "\r" in s:
            self.report("tab-separator", el, f"{s!r} is separated by tabs or newlines; "
                        "urdfdom splits on spaces only and rejects it", attr)
            return vals
        if ("n" in s or "N" in s or "e" in s or "E" in s) and not all(map(math.isfinite, vals)):
            self.report("non-finite", el, f"{s!r} holds a value that is not finite (expected "
                        f"{what})", attr)
            return vals
        cache[s] = vals  # only clean values: a cached hit reports nothing
        return vals

    def extra_attrib(self, el: Any, known: frozenset[str]) -> Attrib:
        return tuple((self.qname(el, k), v) for k, v in el.attrib.items() if k not in known)

    def qname(self, el: Any, key: str) -> str:
        """``{uri}local`` -> ``prefix:local``, using the element's namespace map."""
        if not key.startswith("{"):
            return key
        uri, local = key[1:].split("}", 1)
        if uri == _XML_NS:
            return f"xml:{local}"
        for prefix, u in el.nsmap.items():
            if u == uri and prefix is not None:
                self.namespaces.setdefault(prefix, uri)
                return f"{prefix}:{local}"
        prefix = f"ns{len(self.namespaces)}"
        self.namespaces.setdefault(prefix, uri)
        return f"{prefix}:{local}"

    def raw(self, el: Any) -> RawElement:
        return RawElement(element=el)

    def kids(self, el: Any) -> tuple[RawElement, ...]:
        """The child nodes (comments, vendor tags) of an element the spec gives none,
        kept whole in its typed object."""
        return tuple(RawElement(element=c) for c in el.getchildren()) if len(el) else ()

    def first_only(self, el: Any, kind: str) -> None:
        self.report("duplicate-element", el, f"a second <{kind}> here; urdfdom and urdfkit use "
                    "the first, this one is kept as an unknown element")

    def needs_version(self, el: Any, minor: int, feature: str, attr: str | None = None) -> None:
        if self.version < (1, minor):
            self.report("version-feature", el, f"{feature} is URDF 1.{minor}, but the file "
                        f"declares version {self.version[0]}.{self.version[1]}; urdfdom ignores "
                        f"it, urdfkit keeps it (declare version=\"1.{minor}\")", attr)

    def bad_scale(self, el: Any, scale: tuple[float, ...]) -> None:
        self.report("bad-scale", el, f"scale {_fmt(scale)} has a zero factor, which flattens "
                    "the mesh (expected non-zero factors; a negative one mirrors the mesh)",
                    "scale")

    def check_inertia(self, el: Any, t: list[float]) -> None:
        _check_inertia(self, el, t)

    # -- elements --------------------------------------------------------------
    def origin(self, el: Any) -> Origin:
        xs = el.get("xyz")
        rs = el.get("rpy")
        vc = self.v3cache
        xyz = None if xs is None else vc.get(xs)
        if xs is not None and xyz is None:
            xyz = self.vec_s(xs, el, "xyz", 3, _XYZ)
        rpy = None if rs is None else vc.get(rs)
        if rs is not None and rpy is None:
            rpy = self.vec_s(rs, el, "rpy", 3, _RPY)
        n_attr = len(el.attrib)
        kids = self.kids(el)
        if n_attr == (xs is not None) + (rs is not None):  # the common case: xyz and/or rpy
            return Origin(xyz=xyz or _ZERO3, rpy=rpy or _ZERO3,  # type: ignore[arg-type]
                          extras=kids, line=el.sourceline)
        quat = el.get("quat_xyzw")
        q4: tuple[float, ...] | None = None
        n = (xyz is not None) + (rpy is not None)
        if quat is not None:
            n += 1
            q4 = self.vec(el, "quat_xyzw", 4, "4 numbers qx qy qz qw")
            self.needs_version(el, 1, "quat_xyzw", "quat_xyzw")
            if rpy is not None:
                self.report("rpy-and-quat", el, "both rpy and quat_xyzw are given; urdfdom "
                            "rejects this, urdfkit uses quat_xyzw (expected one of them)")
        extra = self.extra_attrib(el, _ORIGIN_ATTRS) if n_attr != n else ()
        return Origin(xyz=xyz or _ZERO3, rpy=rpy or _ZERO3, quat_xyzw=q4,  # type: ignore[arg-type]
                      extras=kids, extra_attrib=extra, line=el.sourceline)

    def geometry(self, el: Any, owner: Any) -> tuple[Geometry | None, list[RawElement]]:
        shape: Geometry | None = None
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if not isinstance(tag, str) or tag[0] == "{":  # comment, PI, vendor tag
                extras.append(self.raw(c))
                continue
            if shape is not None:
                self.first_only(c, "geometry shape")
                extras.append(self.raw(c))
                continue
            n_attr = len(c.attrib)
            if tag == "mesh":
                filename = c.get("filename")
                if filename is None or filename == "":
                    self.report("missing-filename", c, "<mesh> has no filename (expected "
                                "filename=\"package://... | file://... | path\")", "filename")
                    filename = filename or ""
                scale = self.vec(c, "scale", 3, "3 numbers sx sy sz")
                if scale is not None and 0.0 in scale:  # (a negative factor mirrors: fine)
                    self.bad_scale(c, scale)
                k = 1 + (scale is not None)
                shape = Mesh(filename=filename, scale=scale,  # type: ignore[arg-type]
                             extras=self.kids(c),
                             extra_attrib=self.extra_attrib(c, _MESH_ATTRS) if n_attr > k else (),
                             line=c.sourceline)
            elif tag == "box":
                size = self.vec(c, "size", 3, _XYZ)
                if size is None:
                    raise self.fatal("missing-attribute", c, "<box> has no size (expected "
                                     "size=\"x y z\", metres)", "size")
                if min(size) <= 0:
                    self.report("bad-size", c, f"box size {_fmt(size)} is zero or negative "
                                "(expected positive lengths)", "size")
                shape = Box(size=size,  # type: ignore[arg-type]
                            extras=self.kids(c),
                            extra_attrib=self.extra_attrib(c, _BOX_ATTRS) if n_attr > 1 else (),
                            line=c.sourceline)
            elif tag == "cylinder" or tag == "capsule":
                r = self.num(c, "radius", "radius, metres")
                ln = self.num(c, "length", "length, metres")
                if r is None or ln is None:
                    missing = "radius" if r is None else "length"
                    raise self.fatal("missing-attribute", c, f"<{tag}> has no {missing} "
                                     "(expected radius and length, metres)", missing)
                if r <= 0 or ln <= 0:
                    self.report("bad-size", c, f"{tag} radius {r!r}, length {ln!r}: zero or "
                                "negative (expected positive sizes)")
                extra = self.extra_attrib(c, _CYL_ATTRS) if n_attr > 2 else ()
                if tag == "cylinder":
                    shape = Cylinder(radius=r, length=ln, extras=self.kids(c), extra_attrib=extra,
                                     line=c.sourceline)
                else:
                    self.needs_version(c, 1, "<capsule>")
                    shape = Capsule(radius=r, length=ln, extras=self.kids(c), extra_attrib=extra,
                                    line=c.sourceline)
            elif tag == "sphere":
                r = self.num(c, "radius", "radius, metres")
                if r is None:
                    raise self.fatal("missing-attribute", c, "<sphere> has no radius (expected "
                                     "radius, metres)", "radius")
                if r <= 0:
                    self.report("bad-size", c, f"sphere radius {r!r} is zero or negative "
                                "(expected a positive radius)", "radius")
                shape = Sphere(radius=r, extras=self.kids(c),
                               extra_attrib=self.extra_attrib(c, _SPHERE_ATTRS) if n_attr > 1
                               else (), line=c.sourceline)
            else:
                self.report("unknown-geometry", c, f"<{_local(tag)}> is not a URDF shape "
                            "(expected box, cylinder, sphere, mesh or capsule); kept as unknown")
                extras.append(self.raw(c))
        if shape is None and all(x.tag[0] in "!{" for x in extras):
            self.report("empty-geometry", el, "<geometry> holds no shape (expected one of box, "
                        "cylinder, sphere, mesh, capsule); urdfdom drops this "
                        f"{_local(owner.tag)}")
        return shape, extras

    def color_texture(self, el: Any, extras: list[RawElement], annex: dict[str, Any]
                      ) -> tuple[Any, str | None]:
        """(rgba, texture) of a material; what <color> and <texture> hold besides the rgba
        or filename goes into ``annex`` (Material's color_* and texture_* fields)."""
        rgba: tuple[float, ...] | None = None
        texture: str | None = None
        for c in el.getchildren():
            tag = c.tag
            if tag == "color" and rgba is None:
                s = c.get("rgba")
                if s is None:
                    self.report("bad-rgba", c,
                                "<color> has no rgba (expected rgba=\"r g b a\" in [0, 1])",
                                "rgba")
                    extras.append(self.raw(c))
                    continue
                try:
                    vals = tuple(map(float, s.split())) if s.isascii() and "_" not in s \
                        else _bad()
                except ValueError:
                    raise self.fatal("bad-number", c, f"{s!r} is not a colour (expected 4 "
                                     "numbers r g b a in [0, 1])", "rgba") from None
                if len(vals) == 3:
                    self.report("bad-rgba", c, f"rgba {s!r} has 3 values (expected 4: r g b a "
                                "in [0, 1]); read with alpha 1, urdfdom makes it black", "rgba")
                    vals = (*vals, 1.0)
                elif len(vals) != 4:
                    raise self.fatal("bad-count", c, f"rgba {s!r} holds {len(vals)} values "
                                     "(expected 4: r g b a in [0, 1])", "rgba")
                if not all(0.0 <= v <= 1.0 for v in vals):
                    self.report("bad-rgba", c, f"rgba {s!r} has a value outside [0, 1] "
                                "(expected 4 numbers in [0, 1]; 0..255 colours must be "
                                "divided by 255)", "rgba")
                if len(c.attrib) > 1 or len(c):
                    annex["color_extra_attrib"] = self.extra_attrib(c, _RGBA_ATTRS)
                    annex["color_extras"] = self.kids(c)
                rgba = vals
            elif tag == "texture" and texture is None:
                fn = c.get("filename")
                if not fn:
                    self.report("empty-texture", c, "<texture> has no filename (expected "
                                "filename=\"...\"); urdfdom ignores it", "filename")
                    extras.append(self.raw(c))
                    continue
                texture = fn
                if len(c.attrib) > 1 or len(c):
                    annex["texture_extra_attrib"] = self.extra_attrib(c, _FILENAME_ATTRS)
                    annex["texture_extras"] = self.kids(c)
            else:
                extras.append(self.raw(c))
        return rgba, texture

    def material(self, el: Any, top: bool) -> Material:
        name = el.get("name")
        extras: list[RawElement] = []
        annex: dict[str, Any] = {}
        rgba, texture = self.color_texture(el, extras, annex) if len(el) else (None, None)
        if name is None and top:  # a visual's unnamed material is validate_robot's to report
            self.report("material-unnamed", el,
                        "<material> has no name (expected name=\"...\"); urdfdom rejects it",
                        "name")
        elif top and rgba is None and texture is None:
            self.report("material-empty", el, f"material {name!r} has neither <color> nor "
                        "<texture> (expected at least one)")
        extra = self.extra_attrib(el, _NAME_ATTRS) if len(el.attrib) > (name is not None) else ()
        return Material(name=name, rgba=rgba, texture=texture,
                        extras=tuple(extras), extra_attrib=extra, line=el.sourceline, **annex)

    def inertial(self, el: Any) -> Inertial:
        origin: Origin | None = None
        mass: float | None = None
        mass_extras: tuple[RawElement, ...] = ()
        mass_attrib: Attrib = ()
        inertia: Inertia | None = None
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if tag == "origin" and origin is None:
                origin = self.origin(c)
            elif tag == "mass" and mass is None:
                mass = self.num(c, "value", "a mass, kg")
                if mass is None:
                    self.report("incomplete-inertial", c, "<mass> has no value (expected "
                                "value=\"kg\")", "value")
                    mass = 0.0
                elif mass < 0:
                    self.report("bad-mass", c, f"mass {mass!r} is negative (expected >= 0 kg)",
                                "value")
                mass_attrib = self.extra_attrib(c, _VALUE_ATTRS)
                mass_extras = self.kids(c)
            elif tag == "inertia" and inertia is None:
                terms: list[float] = []
                for k in _INERTIA_TERMS:
                    v = self.num(c, k, _INERTIA)
                    if v is None:
                        self.report("incomplete-inertial", c, f"<inertia> has no {k} (expected "
                                    "all of ixx ixy ixz iyy iyz izz; urdfdom rejects the link)", k)
                        v = 0.0
                    terms.append(v)
                inertia = Inertia(ixx=terms[0], ixy=terms[1], ixz=terms[2], iyy=terms[3],
                                  iyz=terms[4], izz=terms[5], extras=self.kids(c),
                                  extra_attrib=self.extra_attrib(c, _INERTIA_ATTRS)
                                  if len(c.attrib) > 6 else (), line=c.sourceline)
                _check_inertia(self, c, terms)
            else:
                if isinstance(tag, str) and tag in ("origin", "mass", "inertia"):
                    self.first_only(c, tag)
                extras.append(self.raw(c))
        if mass is None or inertia is None:
            lacks = " and ".join(t for t, v in (("<mass>", mass), ("<inertia>", inertia))
                                 if v is None)
            self.report("incomplete-inertial", el, f"<inertial> lacks {lacks} (expected both; "
                        "urdfdom rejects it and drops the link's visuals and collisions)")
        return Inertial(origin=origin or Origin(), mass=mass or 0.0, inertia=inertia or Inertia(),
                        extras=tuple(extras), extra_attrib=self.extra_attrib(el, _NONE)
                        if len(el.attrib) else (), mass_extras=mass_extras,
                        mass_extra_attrib=mass_attrib, line=el.sourceline)

    def visual(self, el: Any, collision: bool) -> Visual | Collision:
        origin: Origin | None = None
        geometry: Geometry | None = None
        seen_geometry = False
        geometry_extras: tuple[RawElement, ...] = ()
        geometry_attrib: Attrib = ()
        material: Material | None = None
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if tag == "origin" and origin is None:
                origin = self.origin(c)
            elif tag == "geometry" and not seen_geometry:
                seen_geometry = True
                geometry, gx = self.geometry(c, el)
                geometry_extras = tuple(gx)
                if len(c.attrib):
                    geometry_attrib = self.extra_attrib(c, _NONE)
            elif tag == "material" and not collision and material is None:
                material = self.material(c, top=False)
            else:
                if tag in ("origin", "geometry") or (tag == "material" and not collision):
                    self.first_only(c, tag)
                extras.append(self.raw(c))
        if not seen_geometry:
            self.report("missing-geometry", el, f"<{el.tag}> has no <geometry> (expected one "
                        "shape); urdfdom drops it")
        name = el.get("name")
        extra = self.extra_attrib(el, _NAME_ATTRS) if len(el.attrib) > (name is not None) else ()
        if collision:
            return Collision(name=name, origin=origin or Origin(), geometry=geometry,
                             geometry_extras=geometry_extras, geometry_attrib=geometry_attrib,
                             extras=tuple(extras),
                             extra_attrib=extra, line=el.sourceline)
        return Visual(name=name, origin=origin or Origin(), geometry=geometry, material=material,
                      geometry_extras=geometry_extras, geometry_attrib=geometry_attrib,
                      extras=tuple(extras), extra_attrib=extra,
                      line=el.sourceline)

    def link(self, el: Any) -> Link:
        it = el.items()
        if len(it) == 1 and it[0][0] == "name" and it[0][1]:
            name = it[0][1]  # the usual case
        else:
            name = el.get("name")
            if name is None:
                raise self.fatal("missing-name", el, "<link> has no name (expected "
                                 "name=\"...\")", "name")
            if name == "":
                self.report("empty-name", el, "link name is empty (expected a non-empty "
                            "name)", "name")
        inertial: Inertial | None = None
        visuals: list[Visual] = []
        collisions: list[Collision] = []
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if tag == "visual":
                visuals.append(fast.visual(self, c, False)  # type: ignore[arg-type]
                               or self.visual(c, False))
            elif tag == "collision":
                collisions.append(fast.visual(self, c, True)  # type: ignore[arg-type]
                                  or self.visual(c, True))
            elif tag == "inertial" and inertial is None:
                inertial = fast.inertial(self, c) or self.inertial(c)
            else:
                if tag == "inertial":
                    self.first_only(c, "inertial")
                extras.append(self.raw(c))
        return _new_link(name, inertial, tuple(visuals), tuple(collisions), tuple(extras),
                         self.extra_attrib(el, _NAME_ATTRS) if len(it) > 1 else (),
                         el.sourceline)

    def joint(self, el: Any) -> Joint:
        name = el.get("name")
        if name is None:
            raise self.fatal("missing-name", el, "<joint> has no name (expected name=\"...\")",
                             "name")
        if name == "":
            self.report("empty-name", el, "joint name is empty (expected a non-empty name)",
                        "name")
        tname = el.get("type")
        if tname is None:
            raise self.fatal("missing-attribute", el, f"joint {name!r} has no type (expected "
                             "one of revolute, continuous, prismatic, fixed, floating, planar)",
                             "type")
        jtype = _JOINT_TYPES.get(tname)
        if jtype is None:
            low = _JOINT_TYPES.get(tname.strip().lower())
            if low is None:
                raise self.fatal("unknown-joint-type", el, f"joint type {tname!r} is unknown "
                                 "(expected one of revolute, continuous, prismatic, fixed, "
                                 "floating, planar)", "type")
            self.report("joint-type-case", el, f"joint type {tname!r} is written in the wrong "
                        f"case (expected {low.value!r}); urdfdom rejects it", "type")
            jtype = low
        origin: Origin | None = None
        parent: str | None = None
        child: str | None = None
        axis: tuple[float, ...] | None = None
        axis_seen = False
        axis_extra: Attrib = ()
        annex: dict[str, Any] = {}  # what <parent>, <child>, <axis> hold besides their value
        limit = dynamics = calibration = mimic = safety = None
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if tag == "origin" and origin is None:
                origin = self.origin(c)
            elif (tag == "parent" and parent is None) or (tag == "child" and child is None):
                ref = c.get("link")
                if not ref:  # absent or empty
                    self.report(f"missing-{tag}", c, f"joint {name!r}: <{tag}> has no link "
                                "(expected link=\"...\")", "link")
                    ref = ""
                if len(c.attrib) > (ref != "") or len(c):
                    annex[f"{tag}_extra_attrib"] = self.extra_attrib(c, _LINK_ATTRS)
                    annex[f"{tag}_extras"] = self.kids(c)
                if tag == "parent":
                    parent = ref
                else:
                    child = ref
            elif tag == "axis" and not axis_seen:
                axis_seen = True
                axis = self.vec(c, "xyz", 3, _AXIS)
                if axis is None:
                    self.report("axis-missing-xyz", c, "<axis> has no xyz; urdfkit uses the "
                                "spec default (1, 0, 0), urdfdom uses (0, 0, 0) (expected "
                                "xyz=\"x y z\")", "xyz")
                elif jtype is not JointType.FIXED and jtype is not JointType.FLOATING:
                    n2 = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]
                    if n2 == 0.0:
                        self.report("zero-axis", c, f"joint {name!r} has a zero axis (expected "
                                    "a unit vector)", "xyz")
                    elif abs(math.sqrt(n2) - 1.0) > 1e-5:
                        self.report("non-unit-axis", c, f"axis {_fmt(axis)} has length "
                                    f"{math.sqrt(n2):.9g} (expected a unit vector; urdfkit "
                                    "normalizes it)", "xyz")
                if len(c.attrib) > (axis is not None):
                    axis_extra = self.extra_attrib(c, _XYZ_ATTRS)
                annex["axis_extras"] = self.kids(c)
            elif tag == "limit" and limit is None:
                limit = self.limit(c, name)
            elif tag == "dynamics" and dynamics is None:
                d = self.num(c, "damping", "damping")
                f = self.num(c, "friction", "friction")
                if d is None and f is None:
                    self.report("empty-dynamics", c, "<dynamics> gives neither damping nor "
                                "friction; both default to 0 (urdfdom rejects this)")
                dynamics = Dynamics(damping=d, friction=f, extras=self.kids(c),
                                    extra_attrib=self.extra_attrib(c, _DYN_ATTRS)
                                    if len(c.attrib) > (d is not None) + (f is not None) else (),
                                    line=c.sourceline)
            elif tag == "calibration" and calibration is None:
                vals = [self.num(c, k, "a joint position") for k in _CALIB_ATTRS_T]
                calibration = Calibration(rising=vals[0], falling=vals[1],
                                          reference_position=vals[2], extras=self.kids(c),
                                          extra_attrib=self.extra_attrib(c, _CALIB_ATTRS),
                                          line=c.sourceline)
            elif tag == "mimic" and mimic is None:
                target = c.get("joint")
                if target is None:
                    raise self.fatal("missing-attribute", c, f"joint {name!r}: <mimic> has no "
                                     "joint (expected joint=\"name\")", "joint")
                mult = self.num(c, "multiplier", "a multiplier")
                off = self.num(c, "offset", "an offset, rad or m")
                mimic = Mimic(joint=target, multiplier=mult, offset=off, extras=self.kids(c),
                              extra_attrib=self.extra_attrib(c, _MIMIC_ATTRS)
                              if len(c.attrib) > 1 + (mult is not None) + (off is not None)
                              else (), line=c.sourceline)
            elif tag == "safety_controller" and safety is None:
                vals = [self.num(c, k, "a number") for k in _SAFETY_ATTRS_T]
                if vals[3] is None:
                    self.report("safety-k-velocity", c, "<safety_controller> has no k_velocity "
                                "(expected k_velocity=\"...\"; urdfdom rejects the file)",
                                "k_velocity")
                known = 4 - vals.count(None)
                safety = SafetyController(soft_lower_limit=vals[0], soft_upper_limit=vals[1],
                                          k_position=vals[2], k_velocity=vals[3],
                                          extras=self.kids(c),
                                          extra_attrib=self.extra_attrib(c, _SAFETY_ATTRS)
                                          if len(c.attrib) > known else (),
                                          line=c.sourceline)
            else:
                if isinstance(tag, str) and tag in _JOINT_CHILDREN:
                    self.first_only(c, tag)
                extras.append(self.raw(c))
        if parent is None:
            self.report("missing-parent", el, f"joint {name!r} has no <parent> (expected "
                        "<parent link=\"...\"/>)")
        if child is None:
            self.report("missing-child", el, f"joint {name!r} has no <child> (expected "
                        "<child link=\"...\"/>)")
        if limit is None and (jtype is JointType.REVOLUTE or jtype is JointType.PRISMATIC):
            self.report("missing-limit", el, f"{jtype.value} joint {name!r} has no <limit> "
                        "(expected <limit lower upper effort velocity/>; urdfdom rejects it)")
        return Joint(name=name, type=jtype, parent=parent or "", child=child or "",
                     origin=origin or Origin(), axis=axis,  # type: ignore[arg-type]
                     limit=limit, dynamics=dynamics, calibration=calibration, mimic=mimic,
                     safety_controller=safety, extras=tuple(extras),
                     extra_attrib=self.extra_attrib(el, _JOINT_ATTRS) if len(el.attrib) > 2
                     else (), axis_extra_attrib=axis_extra, line=el.sourceline, **annex)

    def limit(self, c: Any, jname: str) -> Limit:
        get = c.get
        lower = self.to_float(s, c, "lower", "a position") if (s := get("lower")) is not None \
            else None
        upper = self.to_float(s, c, "upper", "a position") if (s := get("upper")) is not None \
            else None
        effort = self.to_float(s, c, "effort", "an effort") if (s := get("effort")) is not None \
            else None
        velocity = self.to_float(s, c, "velocity", "a velocity") \
            if (s := get("velocity")) is not None else None
        n = (lower is not None) + (upper is not None) + (effort is not None) + \
            (velocity is not None)
        acc = dec = jerk = None
        if len(c.attrib) > n:
            acc = self.num(c, "acceleration", "an acceleration")
            dec = self.num(c, "deceleration", "a deceleration")
            jerk = self.num(c, "jerk", "a jerk")
            for k, v in (("acceleration", acc), ("deceleration", dec), ("jerk", jerk)):
                if v is not None:
                    self.needs_version(c, 2, f"<limit {k}>", k)
            extra = self.extra_attrib(c, _LIMIT_ATTRS)
        else:
            extra = ()
        if effort is None or velocity is None:
            missing = " and ".join(k for k, v in (("effort", effort), ("velocity", velocity))
                                   if v is None)
            self.report("limit-effort", c, f"joint {jname!r}: <limit> has no {missing} (urdfdom "
                        "rejects the file; expected effort=\"...\" velocity=\"...\")")
        if lower is not None and upper is not None and lower > upper:
            self.report("limit-order", c, f"joint {jname!r}: lower {lower!r} > upper {upper!r} "
                        "(expected lower <= upper)")
        if (effort is not None and effort < 0) or (velocity is not None and velocity < 0) \
                or acc is not None or dec is not None or jerk is not None:
            for k, v in (("effort", effort), ("velocity", velocity), ("acceleration", acc),
                         ("deceleration", dec), ("jerk", jerk)):
                if v is not None and v < 0:
                    self.report("bad-limit", c, f"joint {jname!r}: {k} {v!r} is negative "
                                "(expected >= 0)", k)
        return Limit(lower=lower, upper=upper, effort=effort, velocity=velocity,
                     acceleration=acc, deceleration=dec, jerk=jerk, extras=self.kids(c),
                     extra_attrib=extra, line=c.sourceline)

    def transmission(self, el: Any) -> Transmission:
        name = el.get("name")
        if name is None:
            self.report("empty-name", el, "<transmission> has no name (expected name=\"...\")",
                        "name")
        legacy_type = el.get("type")
        ttype: str | None = legacy_type
        joints: list[TransmissionJoint] = []
        actuators: list[Actuator] = []
        reduction: float | None = None
        extras: list[RawElement] = []
        for c in el.getchildren():
            tag = c.tag
            if tag == "type" and legacy_type is None and ttype is None and not len(c) \
                    and not c.attrib:
                ttype = (c.text or "").strip()
            elif tag == "joint" and _only_name(c.items()):
                ifaces, ex = self._interfaces(c)
                joints.append(TransmissionJoint(name=c.get("name") or "", hardware_interfaces=ifaces,
                                                extras=ex, line=c.sourceline))
            elif tag in _ACTUATORS and _only_name(c.items()):
                ifaces, ex = self._interfaces(c, reduction=True)
                red = None
                rest = []
                for x in ex:
                    xe = x._el
                    if xe is not None and xe.tag == "mechanicalReduction" and red is None \
                            and not len(xe) and not xe.attrib:
                        red = self.to_float((xe.text or "").strip(), xe, None,
                                            "a mechanical reduction")
                    else:
                        rest.append(x)
                actuators.append(Actuator(name=c.get("name") or "", mechanical_reduction=red,
                                          hardware_interfaces=ifaces, tag=tag,
                                          extras=tuple(rest), line=c.sourceline))
            elif tag == "mechanicalReduction" and reduction is None and not len(c) \
                    and not c.attrib:
                reduction = self.to_float((c.text or "").strip(), c, None, "a mechanical reduction")
            else:
                extras.append(self.raw(c))
        return Transmission(name=name or "", type=ttype, legacy=legacy_type is not None,
                            joints=tuple(joints), actuators=tuple(actuators),
                            mechanical_reduction=reduction, extras=tuple(extras),
                            extra_attrib=self.extra_attrib(el, _TRANS_ATTRS), line=el.sourceline)

    def _interfaces(self, el: Any, reduction: bool = False
                    ) -> tuple[tuple[str, ...], tuple[RawElement, ...]]:
        ifaces: list[str] = []
        extras: list[RawElement] = []
        for c in el.getchildren():
            if c.tag == "hardwareInterface" and not len(c) and not c.attrib:
                ifaces.append((c.text or "").strip())
            else:
                extras.append(self.raw(c))
        return tuple(ifaces), tuple(extras)

    # -- the document ------------------------------------------------------------
    def robot(self, root: Any) -> Robot:
        tag = root.tag
        if tag != "robot":
            local = _local(tag) if isinstance(tag, str) else str(tag)
            raise self.fatal("not-robot", root, f"the root element is <{local}> (expected "
                             "<robot>)")
        name = root.get("name")
        if name is None:
            self.report("unnamed-robot", root, "<robot> has no name (expected name=\"...\"; "
                        "urdfdom rejects it)", "name")
            name = ""
        version = root.get("version")
        if version is not None:
            self.version = self._version(root, version)
        materials: list[Material] = []
        links: list[Link] = []
        joints: list[Joint] = []
        transmissions: list[Transmission] = []
        extras: list[RawElement] = []
        layout: list[str] = []
        link_names: set[str] = set()
        joint_names: set[str] = set()
        material_names: set[str] = set()
        failed = False
        for c in root.getchildren():
            tag = c.tag
            try:
                if tag == "link":
                    lk = self.link(c)
                    if lk.name in link_names:
                        self.report("duplicate-link", c, f"link {lk.name!r} is defined twice "
                                    "(expected unique link names)", "name")
                        failed = True
                    link_names.add(lk.name)
                    links.append(lk)
                    layout.append("l")
                elif tag == "joint":
                    jt = fast.joint(self, c) or self.joint(c)
                    if jt.name in joint_names:
                        self.report("duplicate-joint", c, f"joint {jt.name!r} is defined twice "
                                    "(expected unique joint names)", "name")
                        failed = True
                    joint_names.add(jt.name)
                    joints.append(jt)
                    layout.append("j")
                elif tag == "material":
                    m = self.material(c, top=True)
                    if m.name is not None and m.name in material_names:
                        self.report("duplicate-material", c, f"material {m.name!r} is defined "
                                    "twice (expected unique names; the first is used)", "name")
                    if m.name is not None:
                        material_names.add(m.name)
                    materials.append(m)
                    layout.append("m")
                elif tag == "transmission":
                    transmissions.append(fast.transmission(self, c) or self.transmission(c))
                    layout.append("t")
                else:
                    if tag == "robot":
                        self.report("nested-robot", c, "a <robot> inside <robot> (expected "
                                    "links, joints, materials); kept as an unknown element")
                    extras.append(self.raw(c))
                    layout.append("x")
            except _Fatal:
                failed = True
        if failed:
            raise _Fatal()
        nsmap_d: dict[str | None, str] = dict(root.nsmap)
        for k, v in self.namespaces.items():
            nsmap_d.setdefault(k, v)
        nsmap = tuple(nsmap_d.items())
        return Robot(name=name, version=version, materials=tuple(materials), links=tuple(links),
                     joints=tuple(joints), transmissions=tuple(transmissions),
                     extras=tuple(extras),
                     extra_attrib=self.extra_attrib(root, _ROBOT_ATTRS)
                     if len(root.attrib) > (version is not None) + 1 else (),
                     namespaces=nsmap, layout="".join(layout), source=self.source,
                     line=root.sourceline)

    def _version(self, root: Any, version: str) -> tuple[int, int]:
        m = _VERSION_EXACT.match(version.lstrip())  # urdfdom skips leading blanks
        if m is None:
            loose = _VERSION_LOOSE.match(version)
            if loose is None:
                raise self.fatal("bad-version", root, f"version {version!r} is not a version "
                                 "(expected \"1.0\", \"1.1\" or \"1.2\")", "version")
            self.report("bad-version", root, f"version {version!r} is not of the form "
                        "<int>.<int> (expected \"1.0\", \"1.1\" or \"1.2\"); urdfdom rejects it",
                        "version")
            ver = (int(loose.group(1)), int(loose.group(2) or 0))
        else:
            ver = (int(m.group(1)), int(m.group(2)))
        if ver not in SUPPORTED_VERSIONS:
            raise self.fatal("unsupported-version", root, f"URDF version {version!r} is not "
                             "supported (expected 1.0, 1.1 or 1.2)", "version")
        return ver


def _bad() -> tuple[float, ...]:
    raise ValueError


def _is_float(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return t.isascii() and "_" not in t


def _fmt(v: Iterable[float]) -> str:
    return "(" + ", ".join(repr(x) for x in v) + ")"


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if tag.startswith("{") else tag


def _check_inertia(p: _Parser, el: Any, t: list[float]) -> None:
    what = _inertia_problem(t)
    if what is not None:
        p.report("bad-inertia", el, f"inertia (ixx ixy ixz iyy iyz izz) = {_fmt(t)} {what} "
                 "(expected a physical inertia matrix)")


def _inertia_problem(t: list[float]) -> str | None:
    """What is unphysical about the inertia terms ``t`` (ixx ixy ixz iyy iyz izz), or None."""
    ixx, ixy, ixz, iyy, iyz, izz = t
    if ixy == 0.0 and ixz == 0.0 and iyz == 0.0 and ixx >= 0.0 and iyy >= 0.0 and izz >= 0.0 \
            and ixx + iyy >= izz and ixx + izz >= iyy and iyy + izz >= ixx:
        return None  # diagonal and physical: the common case
    if ixx >= 0.0 and iyy >= 0.0 and izz >= 0.0 and ixx * iyy >= ixy * ixy \
            and ixx * izz >= ixz * ixz and iyy * izz >= iyz * iyz \
            and ixx * (iyy * izz - iyz * iyz) - ixy * (ixy * izz - iyz * ixz) \
            + ixz * (ixy * iyz - iyy * ixz) >= 0.0 \
            and ixx + iyy >= izz and ixx + izz >= iyy and iyy + izz >= ixx:
        return None  # physical with no tolerance needed (NaN fails these and goes on)
    scale = max(abs(ixx), abs(ixy), abs(ixz), abs(iyy), abs(iyz), abs(izz))
    if scale < 1e-15 or not math.isfinite(scale):
        return None  # all terms are zero (or round-off noise): nothing physical to check
    # Work on the matrix scaled to unit size, with a tolerance for values written to
    # about six significant digits.
    k = 1.0 / scale
    ixx *= k
    ixy *= k
    ixz *= k
    iyy *= k
    iyz *= k
    izz *= k
    eps = 1e-6
    bad = (ixx < -eps or iyy < -eps or izz < -eps or ixx * iyy - ixy * ixy < -eps
           or ixx * izz - ixz * ixz < -eps or iyy * izz - iyz * iyz < -eps
           or ixx * (iyy * izz - iyz * iyz) - ixy * (ixy * izz - iyz * ixz)
           + ixz * (ixy * iyz - iyy * ixz) < -eps)
    tri = (ixx + iyy < izz - eps) or (ixx + izz < iyy - eps) or (iyy + izz < ixx - eps)
    if bad:
        return "is not positive semi-definite"
    return "breaks the triangle inequality" if tri else None


def element_path(el: Any, attr: str | None = None) -> str:
    """The element path of an lxml element, e.g. ``/robot/joint[@name='q2']/origin/@xyz``."""
    parts: list[str] = []
    cur = el
    while cur is not None:
        tag = cur.tag
        if isinstance(tag, str):
            t = _local(tag)
            name = cur.get("name")
            parts.append(f"{t}[@name={name!r}]" if name is not None and t != "robot" else t)
        else:
            parts.append("comment()")
        cur = cur.getparent()
    path = "/" + "/".join(reversed(parts))
    return f"{path}/@{attr}" if attr else path


_XML_NS = "http://www.w3.org/XML/1998/namespace"
_ORIGIN_ATTRS = frozenset({"xyz", "rpy", "quat_xyzw"})
_MESH_ATTRS = frozenset({"filename", "scale"})
_BOX_ATTRS = frozenset({"size"})
_CYL_ATTRS = frozenset({"radius", "length"})
_SPHERE_ATTRS = frozenset({"radius"})
_NAME_ATTRS = frozenset({"name"})
_VALUE_ATTRS = frozenset({"value"})
_LINK_ATTRS = frozenset({"link"})
_RGBA_ATTRS = frozenset({"rgba"})
_FILENAME_ATTRS = frozenset({"filename"})
_NONE: frozenset[str] = frozenset()
_XYZ_ATTRS = frozenset({"xyz"})
_INERTIA_ATTRS = frozenset(_INERTIA_TERMS)
_LIMIT_ATTRS = frozenset({"lower", "upper", "effort", "velocity", "acceleration",
                          "deceleration", "jerk"})
_DYN_ATTRS = frozenset({"damping", "friction"})
_CALIB_ATTRS = frozenset(_CALIB_ATTRS_T)
_MIMIC_ATTRS = frozenset({"joint", "multiplier", "offset"})
_SAFETY_ATTRS = frozenset(_SAFETY_ATTRS_T)
_JOINT_ATTRS = frozenset({"name", "type"})
_JOINT_CHILDREN = frozenset({"origin", "parent", "child", "axis", "limit", "dynamics",
                             "calibration", "mimic", "safety_controller"})
_TRANS_ATTRS = frozenset({"name", "type"})
_ROBOT_ATTRS = frozenset({"name", "version"})
