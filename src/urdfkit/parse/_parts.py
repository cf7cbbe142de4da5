"""lxml elements -> model objects for the parts of a link: the general builders.

`_PartBuilder` builds origins, geometry, materials, inertials, visuals and
collisions in every form a file can give them, reporting each problem where it is.
`urdfkit.parse._fast` builds their everyday shapes first; `urdfkit.parse._build`
adds links, joints, transmissions and the document on top of this class.
"""

from __future__ import annotations

from typing import Any

from ..model import (
    Attrib,
    Collision,
    Geometry,
    Inertia,
    Inertial,
    Material,
    Mesh,
    Origin,
    RawElement,
    Visual,
)
from ..model.geometry import GEOMETRY_TAGS, SHAPES, ShapeSpec
from ._construct import _NO_ORIGIN, _CollisionAll, _InertialAll, _OriginAll, _VisualAll
from ._fast import (
    _COLLISION_LETTERS,
    _GEOMETRY_LETTERS,
    _INERTIA,
    _INERTIA_TERMS,
    _INERTIAL_LETTERS,
    _MATERIAL_LETTERS,
    _RPY,
    _VISUAL_LETTERS,
    _XYZ,
    _ZERO3,
    layout,
)
from ._reader import _bad, _fmt, _local, _Reader, has_text

__all__: list[str] = []


class _PartBuilder(_Reader):
    """The general builders of a link's parts (and of the origins joints share)."""

    __slots__ = ()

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
            return _OriginAll(xyz=xyz or _ZERO3, rpy=rpy or _ZERO3, quat_xyzw=None,
                              extras=kids, extra_attrib=(), line=el.sourceline)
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
        return _OriginAll(xyz=xyz or _ZERO3, rpy=rpy or _ZERO3, quat_xyzw=q4, extras=kids,
                          extra_attrib=extra, line=el.sourceline)

    def geometry(self, el: Any, owner: Any) -> tuple[Geometry | None, list[RawElement]]:
        shape: Geometry | None = None
        extras: list[RawElement] = []
        for c in self.children(el):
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
            elif tag in SHAPES:
                shape = self.shape(c, SHAPES[tag], n_attr)
            else:
                self.report("unknown-geometry", c, f"<{_local(tag)}> is not a URDF shape "
                            f"(expected one of {', '.join(GEOMETRY_TAGS)}); kept as unknown")
                extras.append(self.raw(c))
        if shape is None and all(x.tag[0] in "!{" for x in extras):
            self.report("empty-geometry", el, "<geometry> holds no shape (expected one of "
                        f"{', '.join(GEOMETRY_TAGS)}); urdfdom drops this {_local(owner.tag)}")
        return shape, extras

    def shape(self, c: Any, spec: ShapeSpec, n_attr: int) -> Geometry:
        """A primitive shape read through its entry in the shape table: every attribute
        required (fatal when missing), positive (``bad-size`` otherwise)."""
        values: dict[str, Any] = {}
        for a in spec.attrs:
            v: Any = self.vec(c, a.name, 3, a.what) if a.count == 3 else self.num(c, a.name, a.what)
            if v is None:
                raise self.fatal("missing-attribute", c, f"<{spec.tag}> has no {a.name} "
                                 f"(expected {spec.expected})", a.name)
            if (min(v) if a.count == 3 else v) <= 0:
                shown = _fmt(v) if a.count == 3 else repr(v)
                self.report("bad-size", c, f"{spec.tag} {a.name} {shown} is zero or negative "
                            f"(expected {a.positive})", a.name)
            values[a.name] = v
        if spec.since_minor:
            self.needs_version(c, spec.since_minor, f"<{spec.tag}>")
        extra = (self.extra_attrib(c, frozenset(a.name for a in spec.attrs))
                 if n_attr > len(spec.attrs) else ())
        made: Geometry = spec.cls(**values, extras=self.kids(c), extra_attrib=extra,
                                  line=c.sourceline)
        return made

    def color_texture(self, el: Any, extras: list[RawElement], annex: dict[str, Any],
                      kept: list[Any]) -> tuple[Any, str | None]:
        """(rgba, texture) of a material; what <color> and <texture> hold besides the rgba
        or filename goes into ``annex`` (Material's color_* and texture_* fields)."""
        rgba: tuple[float, ...] | None = None
        texture: str | None = None
        for c in self.children(el):
            tag = c.tag
            if tag == "color" and rgba is None:
                s = c.get("rgba")
                if s is None:
                    self.report("bad-rgba", c,
                                "<color> has no rgba (expected rgba=\"r g b a\" in [0, 1])",
                                "rgba")
                    extras.append(self.raw(c))
                    kept.append(c)
                    continue
                # A colour is not kinematics: one that cannot be read is kept as written.
                n = len(self.diags)
                try:
                    vals = tuple(map(float, s.split())) if s.isascii() and "_" not in s \
                        else _bad()
                except ValueError:
                    self.report("bad-number", c, f"{s!r} is not a colour (expected 4 "
                                "numbers r g b a in [0, 1])", "rgba")
                    extras.append(self.kept(n, c))
                    kept.append(c)
                    continue
                if len(vals) == 3:
                    self.report("bad-rgba", c, f"rgba {s!r} has 3 values (expected 4: r g b a "
                                "in [0, 1]); read with alpha 1, urdfdom makes it black", "rgba")
                    vals = (*vals, 1.0)
                elif len(vals) != 4:
                    self.report("bad-count", c, f"rgba {s!r} holds {len(vals)} values "
                                "(expected 4: r g b a in [0, 1])", "rgba")
                    extras.append(self.kept(n, c))
                    kept.append(c)
                    continue
                if not all(0.0 <= v <= 1.0 for v in vals):
                    self.report("bad-rgba", c, f"rgba {s!r} has a value outside [0, 1] "
                                "(expected 4 numbers in [0, 1]; 0..255 colours must be "
                                "divided by 255)", "rgba")
                if len(c.attrib) > 1 or len(c) or has_text(c):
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
                if len(c.attrib) > 1 or len(c) or has_text(c):
                    annex["texture_extra_attrib"] = self.extra_attrib(c, _FILENAME_ATTRS)
                    annex["texture_extras"] = self.kids(c)
            else:
                extras.append(self.raw(c))
        return rgba, texture

    def material(self, el: Any, top: bool) -> Material:
        name = el.get("name")
        extras: list[RawElement] = []
        annex: dict[str, Any] = {}
        kept: list[Any] = []
        rgba, texture = self.color_texture(el, extras, annex, kept) \
            if len(el) or has_text(el) else (None, None)
        if name is None and top:  # a visual's unnamed material is validate_robot's to report
            self.report("material-unnamed", el,
                        "<material> has no name (expected name=\"...\"); urdfdom rejects it",
                        "name")
        elif top and rgba is None and texture is None:
            self.report("material-empty", el, f"material {name!r} has neither <color> nor "
                        "<texture> (expected at least one)")
        extra = self.extra_attrib(el, _NAME_ATTRS) if len(el.attrib) > (name is not None) else ()
        return Material(name=name, rgba=rgba, texture=texture,
                        extras=tuple(extras), extra_attrib=extra, line=el.sourceline,
                        layout=layout(el, _MATERIAL_LETTERS, "", self.stray.get(el), kept)
                        if extras else None, **annex)

    def inertial(self, el: Any) -> Inertial:
        origin: Origin | None = None
        mass: float | None = None
        mass_extras: tuple[RawElement, ...] = ()
        mass_attrib: Attrib = ()
        inertia: Inertia | None = None
        extras: list[RawElement] = []
        for c in self.children(el):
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
                self.check_inertia(c, terms)
            else:
                if isinstance(tag, str) and tag in ("origin", "mass", "inertia"):
                    self.first_only(c, tag)
                extras.append(self.raw(c))
        if mass is None or inertia is None:
            lacks = " and ".join(t for t, v in (("<mass>", mass), ("<inertia>", inertia))
                                 if v is None)
            self.report("incomplete-inertial", el, f"<inertial> lacks {lacks} (expected both; "
                        "urdfdom rejects it and drops the link's visuals and collisions)")
        if mass is None:  # (not `mass or 0.0`, which would turn a -0.0 mass into +0.0)
            mass = 0.0
        return _InertialAll(origin=origin or _NO_ORIGIN, mass=mass,
                            inertia=inertia or Inertia(),
                            extras=tuple(extras), extra_attrib=self.extra_attrib(el, _NONE)
                            if len(el.attrib) else (), mass_extras=mass_extras,
                            mass_extra_attrib=mass_attrib, line=el.sourceline,
                            layout=layout(el, _INERTIAL_LETTERS, "", self.stray.get(el))
                            if extras else None)

    def visual(self, el: Any, collision: bool) -> Visual | Collision:
        origin: Origin | None = None
        geometry: Geometry | None = None
        seen_geometry = False
        geometry_extras: tuple[RawElement, ...] = ()
        geometry_attrib: Attrib = ()
        geometry_layout: str | None = None
        material: Material | None = None
        extras: list[RawElement] = []
        for c in self.children(el):
            tag = c.tag
            if tag == "origin" and origin is None:
                origin = self.origin(c)
            elif tag == "geometry" and not seen_geometry:
                seen_geometry = True
                geometry, gx = self.geometry(c, el)
                geometry_extras = tuple(gx)
                if gx:
                    geometry_layout = layout(c, _GEOMETRY_LETTERS, "", self.stray.get(c))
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
        order = layout(el, _COLLISION_LETTERS if collision else _VISUAL_LETTERS, "",
                       self.stray.get(el)) if extras else None
        if collision:
            return _CollisionAll(name=name, origin=origin or _NO_ORIGIN,
                                 geometry=geometry,
                                 geometry_extras=geometry_extras, geometry_attrib=geometry_attrib,
                                 extras=tuple(extras), extra_attrib=extra, line=el.sourceline,
                                 layout=order, geometry_layout=geometry_layout)
        return _VisualAll(name=name, origin=origin or _NO_ORIGIN,
                          geometry=geometry, material=material,
                          geometry_extras=geometry_extras, geometry_attrib=geometry_attrib,
                          extras=tuple(extras), extra_attrib=extra, line=el.sourceline,
                          layout=order, geometry_layout=geometry_layout)


_ORIGIN_ATTRS = frozenset({"xyz", "rpy", "quat_xyzw"})
_MESH_ATTRS = frozenset({"filename", "scale"})
_NAME_ATTRS = frozenset({"name"})
_VALUE_ATTRS = frozenset({"value"})
_RGBA_ATTRS = frozenset({"rgba"})
_FILENAME_ATTRS = frozenset({"filename"})
_INERTIA_ATTRS = frozenset(_INERTIA_TERMS)
_NONE: frozenset[str] = frozenset()
