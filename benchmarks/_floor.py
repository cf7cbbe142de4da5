"""A lower bound for a model builder on lxml's Python API (the ``lxml+objects`` column).

:func:`build` parses a file and builds the same model objects ``urdfkit.load`` builds
for links, joints and top-level materials (origins, shapes, inertias, limits, ...),
with the constructors urdfkit's parser uses, but checks nothing: no diagnostics,
no unknown content kept, no fallback for unusual shapes, no whole-document checks,
numbers parsed with ``float`` through a per-document cache.  It is not a parser (bad
input gives wrong objects or a KeyError); it measures what the objects alone cost,
so the distance between it and ``urdfkit`` is what the checking costs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from lxml import etree

from urdfkit import model
from urdfkit.parse._construct import (  # the constructors urdfkit's parser uses
    _Box,
    _Calibration,
    _Collision,
    _Cylinder,
    _Dynamics,
    _Inertia,
    _Inertial,
    _Joint,
    _Limit,
    _Link,
    _Material,
    _Mesh,
    _Mimic,
    _Origin,
    _SafetyController,
    _Sphere,
    _Visual,
)

_TYPES = {t.value: t for t in model.JointType}
_ZERO = (0.0, 0.0, 0.0)


def build(path: Path) -> tuple[list[Any], list[Any], list[Any]]:
    """(links, joints, materials) of the file at ``path``, unchecked."""
    root = etree.parse(str(path)).getroot()
    fcache: dict[str, float] = {}
    vcache: dict[str, tuple[float, ...]] = {}

    def num(s: str | None) -> float | None:
        if s is None:
            return None
        v = fcache.get(s)
        if v is None:
            v = fcache[s] = float(s)
        return v

    def vec(s: str | None) -> tuple[float, ...]:
        if s is None:
            return _ZERO
        v = vcache.get(s)
        if v is None:
            v = vcache[s] = tuple(map(float, s.split()))
        return v

    def origin(el: Any) -> Any:
        d = dict(el.items())
        return _Origin(vec(d.get("xyz")), vec(d.get("rpy")), el.sourceline)

    def material(el: Any) -> Any:
        rgba = None
        for c in el.getchildren():
            if c.tag == "color":
                rgba = vec(c.get("rgba"))
        return _Material(el.get("name"), rgba, el.sourceline)

    def shape(g: Any) -> Any:
        for s in g.getchildren():
            tag, d, line = s.tag, dict(s.items()), s.sourceline
            if tag == "mesh":
                sc = d.get("scale")
                return _Mesh(d["filename"], None if sc is None else vec(sc), line)
            if tag == "box":
                return _Box(vec(d["size"]), line)
            if tag == "cylinder":
                return _Cylinder(num(d["radius"]), num(d["length"]), line)
            if tag == "sphere":
                return _Sphere(num(d["radius"]), line)
        return None

    def link(el: Any) -> Any:
        visuals, collisions, inertial = [], [], None
        for c in el.getchildren():
            tag = c.tag
            if tag == "visual" or tag == "collision":
                org = geo = mat = None
                for cc in c.getchildren():
                    t = cc.tag
                    if t == "origin":
                        org = origin(cc)
                    elif t == "geometry":
                        geo = shape(cc)
                    elif t == "material":
                        mat = material(cc)
                if tag == "visual":
                    visuals.append(_Visual(c.get("name"), org, geo, mat, (), (), None, None,
                                           c.sourceline))
                else:
                    collisions.append(_Collision(c.get("name"), org, geo, (), (), None, None,
                                                 c.sourceline))
            elif tag == "inertial":
                org = mass = inertia = None
                for cc in c.getchildren():
                    t = cc.tag
                    if t == "origin":
                        org = origin(cc)
                    elif t == "mass":
                        mass = num(cc.get("value"))
                    elif t == "inertia":
                        d = dict(cc.items())
                        inertia = _Inertia(num(d["ixx"]), num(d["ixy"]), num(d["ixz"]),
                                           num(d["iyy"]), num(d["iyz"]), num(d["izz"]),
                                           cc.sourceline)
                inertial = _Inertial(org, mass, inertia, (), None, c.sourceline)
        return _Link(el.get("name"), inertial, tuple(visuals), tuple(collisions), (), (), None,
                     el.sourceline)

    def joint(el: Any) -> Any:
        org = parent = child = axis = limit = dyn = cal = mimic = safety = None
        for c in el.getchildren():
            tag = c.tag
            if tag == "origin":
                org = origin(c)
            elif tag == "parent":
                parent = c.get("link")
            elif tag == "child":
                child = c.get("link")
            elif tag == "axis":
                axis = vec(c.get("xyz"))
            else:
                d = dict(c.items())
                g = d.get
                if tag == "limit":
                    limit = _Limit(num(g("lower")), num(g("upper")), num(g("effort")),
                                   num(g("velocity")), c.sourceline)
                elif tag == "dynamics":
                    dyn = _Dynamics(num(g("damping")), num(g("friction")), (), c.sourceline)
                elif tag == "calibration":
                    cal = _Calibration(num(g("rising")), num(g("falling")),
                                       num(g("reference_position")), (), c.sourceline)
                elif tag == "mimic":
                    mimic = _Mimic(d["joint"], num(g("multiplier")), num(g("offset")), (),
                                   c.sourceline)
                elif tag == "safety_controller":
                    safety = _SafetyController(num(g("soft_lower_limit")),
                                               num(g("soft_upper_limit")), num(g("k_position")),
                                               num(g("k_velocity")), (), c.sourceline)
        return _Joint(el.get("name"), _TYPES[el.get("type")], parent, child, org, axis, limit,
                      dyn, cal, mimic, safety, (), None, el.sourceline)

    links, joints, materials = [], [], []
    for el in root.getchildren():
        tag = el.tag
        if tag == "link":
            links.append(link(el))
        elif tag == "joint":
            joints.append(joint(el))
        elif tag == "material":
            materials.append(material(el))
    return links, joints, materials
