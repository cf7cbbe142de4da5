"""lxml elements -> model objects: the general builders, with located diagnostics.

`_Parser` walks one ``<robot>`` element and builds every kind of element the
URDF spec has, in every form a file can give it, reporting each problem where it is
(file, line, element path): links, joints, transmissions and the document here, the
parts of a link in `urdfkit.parse._parts`.  Most elements of real files have one
of a few everyday shapes; `urdfkit.parse._fast` builds those first and hands
anything else to the general builders, and both give the same model and diagnostics.
"""

from __future__ import annotations

import math
import re
from typing import Any

from ..errors import did_you_mean
from ..model import (
    Actuator,
    Attrib,
    Calibration,
    Collision,
    Dynamics,
    Inertial,
    Joint,
    JointType,
    Limit,
    Link,
    Material,
    Mimic,
    Origin,
    RawElement,
    Robot,
    SafetyController,
    Transmission,
    TransmissionJoint,
    Visual,
)
from . import _fast as fast
from ._construct import _NO_ORIGIN, _Link, _Raw
from ._fast import (
    _ACTUATORS,
    _AXIS,
    _CALIB_ATTRS_T,
    _COMMENT,
    _JOINT_LETTERS,
    _JOINT_TYPES,
    _LINK_LETTERS,
    _SAFETY_ATTRS_T,
    _TRANSMISSION_LETTERS,
    layout,
)
from ._parts import _NAME_ATTRS, _PartBuilder
from ._reader import TOP_LEVEL_EXTRAS, _Fatal, _fmt, _local, has_text

__all__ = ["SUPPORTED_VERSIONS"]

#: URDF versions urdfkit reads (major, minor).
SUPPORTED_VERSIONS = ((1, 0), (1, 1), (1, 2))

_VERSION_EXACT = re.compile(r"\A(\d+)\.(\d+)\Z")
_VERSION_LOOSE = re.compile(r"\A\s*(\d+)(?:\.(\d+))?(?:\.\d+)*\s*\Z")


class _Parser(_PartBuilder):
    """Walks one lxml tree and builds the model, collecting diagnostics."""

    __slots__ = ()

    # -- links, joints, transmissions, the document --------------------------------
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
        inertial_seen = False
        visuals: list[Visual] = []
        collisions: list[Collision] = []
        extras: list[RawElement] = []
        kept: list[Any] = []  # children that could not be typed, kept as written
        for c in self.typed_children(el):
            tag = c.tag
            # A link's parts are not needed by the kinematics: one that cannot be typed is
            # kept as written (an error, not fatal) and the rest of the link is read on.
            if tag == "visual" or tag == "collision":
                coll = tag == "collision"
                n = len(self.diags)
                try:
                    v = fast.visual(self, c, coll) or self.visual(c, coll)
                except _Fatal:
                    extras.append(self.kept(n, c))
                    kept.append(c)
                    continue
                if coll:
                    collisions.append(v)  # type: ignore[arg-type]
                else:
                    visuals.append(v)  # type: ignore[arg-type]
            elif tag == "inertial" and not inertial_seen:
                inertial_seen = True
                n = len(self.diags)
                try:
                    inertial = fast.inertial(self, c) or self.inertial(c)
                except _Fatal:
                    extras.append(self.kept(n, c))
                    kept.append(c)
            else:
                if tag == "inertial":
                    self.first_only(c, "inertial")
                extras.append(self.raw(c))
        return _Link(name, inertial, tuple(visuals), tuple(collisions), tuple(extras),
                         self.extra_attrib(el, _NAME_ATTRS) if len(it) > 1 else (),
                         layout(el, _LINK_LETTERS, "vc", self.stray.get(el), kept)
                         if extras else None,
                         el.sourceline)

    def joint(self, el: Any) -> Joint:
        name = el.get("name")
        if name is None:
            raise self.fatal("missing-name", el, "<joint> has no name (expected name=\"...\")",
                             "name")
        if name == "":
            self.report("empty-name", el, "joint name is empty (expected a non-empty name)",
                        "name")
        # What the kinematics need (type, origin, axis, the limit of a movable joint, mimic)
        # is fatal when it cannot be read; the joint is then built with a stand-in so that
        # its other problems, and the document's, are still found (self.failed).
        tname = el.get("type")
        jtype: JointType | None = None
        if tname is None:
            self.report("missing-attribute", el, f"joint {name!r} has no type (expected "
                        "one of revolute, continuous, prismatic, fixed, floating, planar)",
                        "type")
        else:
            jtype = _JOINT_TYPES.get(tname)
            if jtype is None:
                low = _JOINT_TYPES.get(tname.strip().lower())
                if low is None:
                    self.report("unknown-joint-type", el, f"joint type {tname!r} is unknown "
                                "(expected one of revolute, continuous, prismatic, fixed, "
                                "floating, planar)" + did_you_mean(
                                    tname.strip().lower(), [t.value for t in JointType]),
                                "type")
                else:
                    self.report("joint-type-case", el, f"joint type {tname!r} is written in "
                                f"the wrong case (expected {low.value!r}); urdfdom rejects it",
                                "type")
                    jtype = low
        stand_in = jtype is None
        if jtype is None:
            self.failed = True
            jtype = JointType.FIXED
        origin: Origin | None = None
        parent: str | None = None
        child: str | None = None
        axis: tuple[float, ...] | None = None
        axis_seen = False
        axis_extra: Attrib = ()
        annex: dict[str, Any] = {}  # what <parent>, <child>, <axis> hold besides their value
        limit = dynamics = calibration = mimic = safety = None
        extras: list[RawElement] = []
        kept: list[Any] = []  # non-kinematic children that could not be typed
        tried: set[str] = set()
        for c in self.children(el):
            tag = c.tag
            if tag == "origin" and origin is None:
                try:
                    origin = self.origin(c)
                except _Fatal:
                    self.failed = True
                    origin = _NO_ORIGIN
            elif (tag == "parent" and parent is None) or (tag == "child" and child is None):
                ref = c.get("link")
                if not ref:  # absent or empty
                    self.report(f"missing-{tag}", c, f"joint {name!r}: <{tag}> has no link "
                                "(expected link=\"...\")", "link")
                    ref = ""
                if len(c.attrib) > (ref != "") or len(c) or has_text(c):
                    annex[f"{tag}_extra_attrib"] = self.extra_attrib(c, _LINK_ATTRS)
                    annex[f"{tag}_extras"] = self.kids(c)
                if tag == "parent":
                    parent = ref
                else:
                    child = ref
            elif tag == "axis" and not axis_seen:
                axis_seen = True
                try:
                    axis = self.vec(c, "xyz", 3, _AXIS)
                except _Fatal:
                    self.failed = True
                    continue
                if axis is None:
                    self.report("axis-missing-xyz", c, "<axis> has no xyz; urdfkit uses the "
                                "spec default (1, 0, 0), urdfdom uses (0, 0, 0) (expected "
                                "xyz=\"x y z\")", "xyz")
                elif jtype is not JointType.FIXED and jtype is not JointType.FLOATING:
                    n = math.hypot(*axis)  # no overflow or underflow (1e200, 1e-200)
                    if n == 0.0:
                        self.report("zero-axis", c, f"joint {name!r} has a zero axis (expected "
                                    "a unit vector)", "xyz")
                    elif abs(n - 1.0) > 1e-5:
                        self.report("non-unit-axis", c, f"axis {_fmt(axis)} has length "
                                    f"{n:.9g} (expected a unit vector; urdfkit "
                                    "normalizes it)", "xyz")
                if len(c.attrib) > (axis is not None):
                    axis_extra = self.extra_attrib(c, _XYZ_ATTRS)
                annex["axis_extras"] = self.kids(c)
            elif tag in _KEPT_IF_BAD and tag not in tried:
                # dynamics, calibration, safety_controller, and the limit of a fixed joint:
                # not needed by the kinematics, kept as written when they cannot be typed
                tried.add(tag)
                n = len(self.diags)
                try:
                    if tag == "limit":
                        limit = self.limit(c, name)
                    elif tag == "dynamics":
                        dynamics = self._dynamics(c)
                    elif tag == "calibration":
                        calibration = self._calibration(c)
                    else:
                        safety = self._safety(c)
                except _Fatal:
                    if tag == "limit" and (jtype is not JointType.FIXED or stand_in):
                        self.failed = True
                    else:
                        extras.append(self.kept(n, c))
                        kept.append(c)
            elif tag == "mimic" and mimic is None:
                target = c.get("joint")
                if target is None:
                    self.report("missing-attribute", c, f"joint {name!r}: <mimic> has no "
                                "joint (expected joint=\"name\")", "joint")
                    self.failed = True
                    target = ""
                try:
                    mult = self.num(c, "multiplier", "a multiplier")
                    off = self.num(c, "offset", "an offset, rad or m")
                except _Fatal:
                    self.failed = True
                    mult = off = None
                mimic = Mimic(joint=target, multiplier=mult, offset=off, extras=self.kids(c),
                              extra_attrib=self.extra_attrib(c, _MIMIC_ATTRS)
                              if len(c.attrib) > 1 + (mult is not None) + (off is not None)
                              else (), line=c.sourceline)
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
                     origin=origin or _NO_ORIGIN,
                     axis=axis,  # type: ignore[arg-type]
                     limit=limit, dynamics=dynamics, calibration=calibration, mimic=mimic,
                     safety_controller=safety, extras=tuple(extras),
                     extra_attrib=self.extra_attrib(el, _JOINT_ATTRS) if len(el.attrib) > 2
                     else (), axis_extra_attrib=axis_extra, line=el.sourceline,
                     layout=layout(el, _JOINT_LETTERS, "", self.stray.get(el), kept)
                     if extras else None, **annex)

    def _dynamics(self, c: Any) -> Dynamics:
        d = self.num(c, "damping", "damping")
        f = self.num(c, "friction", "friction")
        if d is None and f is None:
            self.report("empty-dynamics", c, "<dynamics> gives neither damping nor "
                        "friction; both default to 0 (urdfdom rejects this)")
        return Dynamics(damping=d, friction=f, extras=self.kids(c),
                        extra_attrib=self.extra_attrib(c, _DYN_ATTRS)
                        if len(c.attrib) > (d is not None) + (f is not None) else (),
                        line=c.sourceline)

    def _calibration(self, c: Any) -> Calibration:
        vals = [self.num(c, k, "a joint position") for k in _CALIB_ATTRS_T]
        return Calibration(rising=vals[0], falling=vals[1], reference_position=vals[2],
                           extras=self.kids(c), extra_attrib=self.extra_attrib(c, _CALIB_ATTRS),
                           line=c.sourceline)

    def _safety(self, c: Any) -> SafetyController:
        vals = [self.num(c, k, "a number") for k in _SAFETY_ATTRS_T]
        if vals[3] is None:
            self.report("safety-k-velocity", c, "<safety_controller> has no k_velocity "
                        "(expected k_velocity=\"...\"; urdfdom rejects the file)",
                        "k_velocity")
        known = 4 - vals.count(None)
        return SafetyController(soft_lower_limit=vals[0], soft_upper_limit=vals[1],
                                k_position=vals[2], k_velocity=vals[3], extras=self.kids(c),
                                extra_attrib=self.extra_attrib(c, _SAFETY_ATTRS)
                                if len(c.attrib) > known else (), line=c.sourceline)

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
        kept: list[Any] = []
        for c in self.children(el):
            tag = c.tag
            if tag == "type" and legacy_type is None and ttype is None and not len(c) \
                    and not c.attrib:
                ttype = (c.text or "").strip()
            elif tag == "joint":
                ifaces, ex = self._interfaces(c)
                joints.append(TransmissionJoint(name=c.get("name") or "", hardware_interfaces=ifaces,
                                                extras=ex, extra_attrib=self.extra_attrib(
                                                    c, _NAME_ATTRS, False), line=c.sourceline))
            elif tag in _ACTUATORS:
                ifaces, ex = self._interfaces(c, reduction=True)
                red = None
                rest = []
                for x in ex:
                    xe = x._el
                    if xe is not None and xe.tag == "mechanicalReduction" and red is None \
                            and not len(xe) and not xe.attrib and xe not in kept:
                        # a transmission is not kinematics: a bad reduction is kept as written
                        n = len(self.diags)
                        try:
                            red = self.to_float((xe.text or "").strip(), xe, None,
                                                "a mechanical reduction")
                        except _Fatal:
                            rest.append(self.kept(n, xe))
                            kept.append(xe)
                    else:
                        rest.append(x)
                actuators.append(Actuator(name=c.get("name") or "", mechanical_reduction=red,
                                          hardware_interfaces=ifaces, tag=tag,
                                          extras=tuple(rest),
                                          extra_attrib=self.extra_attrib(c, _NAME_ATTRS,
                                                                         False),
                                          line=c.sourceline))
            elif tag == "mechanicalReduction" and reduction is None and not len(c) \
                    and not c.attrib and not kept:
                n = len(self.diags)
                try:
                    reduction = self.to_float((c.text or "").strip(), c, None,
                                              "a mechanical reduction")
                except _Fatal:
                    extras.append(self.kept(n, c))
                    kept.append(c)
            else:
                extras.append(self.raw(c))
        return Transmission(name=name or "", type=ttype, legacy=legacy_type is not None,
                            joints=tuple(joints), actuators=tuple(actuators),
                            mechanical_reduction=reduction, extras=tuple(extras),
                            extra_attrib=self.extra_attrib(el, _TRANS_ATTRS, False), line=el.sourceline,
                            layout=layout(el, _TRANSMISSION_LETTERS, "ja", self.stray.get(el),
                                          kept) if extras else None)

    def _interfaces(self, el: Any, reduction: bool = False
                    ) -> tuple[tuple[str, ...], tuple[RawElement, ...]]:
        ifaces: list[str] = []
        extras: list[RawElement] = []
        for c in self.children(el):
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
        self.find_holders(root)
        holders = self.holders
        for c in self.typed_children(root):
            tag = c.tag
            if holders:
                self.enter(c)
            try:
                if tag == "link":
                    lk = self.link(c)
                    if lk.name in link_names:
                        self._duplicate("link", lk.name, c)
                        failed = True
                    link_names.add(lk.name)
                    links.append(lk)
                    layout.append("l")
                elif tag == "joint":
                    jt = fast.joint(self, c) or self.joint(c)
                    if jt.name in joint_names:
                        self._duplicate("joint", jt.name, c)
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
                    # an extension vocabulary's block (gazebo...) and a comment need no lint
                    extras.append(_Raw(c, self.doc) if tag is _COMMENT or tag in TOP_LEVEL_EXTRAS
                                  else self.raw(c))
                    layout.append("x")
            except _Fatal:
                failed = True
        # A document with a fatal problem does not load, but the robot built from what
        # could be read (with stand-ins, self.failed) is still checked as a whole.
        self.failed |= failed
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

    def _duplicate(self, kind: str, name: str, el: Any) -> None:
        """Report a second ``kind`` (link or joint) named ``name``."""
        self.report(f"duplicate-{kind}", el, f"{kind} {name!r} is defined twice (expected "
                    f"unique {kind} names)", "name")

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


_LINK_ATTRS = frozenset({"link"})

_XYZ_ATTRS = frozenset({"xyz"})
_LIMIT_ATTRS = frozenset({"lower", "upper", "effort", "velocity", "acceleration",
                          "deceleration", "jerk"})
_DYN_ATTRS = frozenset({"damping", "friction"})
_CALIB_ATTRS = frozenset(_CALIB_ATTRS_T)
_MIMIC_ATTRS = frozenset({"joint", "multiplier", "offset"})
_SAFETY_ATTRS = frozenset(_SAFETY_ATTRS_T)
_JOINT_ATTRS = frozenset({"name", "type"})
_KEPT_IF_BAD = frozenset({"limit", "dynamics", "calibration", "safety_controller"})
_JOINT_CHILDREN = frozenset({"origin", "parent", "child", "axis", "limit", "dynamics",
                             "calibration", "mimic", "safety_controller"})
_TRANS_ATTRS = frozenset({"name", "type"})
_ROBOT_ATTRS = frozenset({"name", "version"})
