"""[`Robot`][urdfkit.model.Robot] -> URDF text: ``dumps`` and ``dump``.

The writer is lossless: every typed element is written back with exactly the
attributes the model holds, floats are written with `repr` (so they read
back bit-identical), unknown elements and comments go back verbatim, and the
top-level document order recorded at load time is kept.  Reading what
``dumps`` writes gives a model equal to the one written.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from typing import Literal

from ._fileio import write_atomic
from ._preserve import preserve
from ._xmltext import check_xml_chars
from .errors import BAD_ARGUMENT, BadArgumentError
from .model import (
    Actuator,
    Attrib,
    Calibration,
    Collision,
    Dynamics,
    Geometry,
    Inertial,
    Joint,
    Limit,
    Link,
    Material,
    Mesh,
    Mimic,
    Origin,
    RawElement,
    Robot,
    SafetyController,
    Transmission,
    Visual,
)
from .model._services import provide, service
from .model.geometry import SHAPES

__all__ = ["dump", "dumps", "format_float"]

_ESC = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;",
                      "\t": "&#9;", "\n": "&#10;", "\r": "&#13;"})
_TEXT_ESC = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;"})


def format_float(x: float) -> str:
    """Shortest text that reads back as exactly ``x`` (``repr``, with ``1.0`` as ``1``)."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def _nums(v: Iterable[float]) -> str:
    return " ".join(format_float(x) for x in v)


def _attr(name: str, value: str) -> str:
    return f' {name}="{value.translate(_ESC)}"'


def _extra(attrib: Attrib) -> str:
    if not attrib:  # the usual case
        return ""
    return "".join(_attr(k, v) for k, v in attrib)


class _Writer:
    __slots__ = ("indent", "out", "root_ns")

    def __init__(self, indent: str, root_ns: dict[str, str]) -> None:
        self.out: list[str] = []
        self.indent = indent
        self.root_ns = root_ns

    def line(self, depth: int, text: str) -> None:
        self.out.append(self.indent * depth + text)

    def top(self, depth: int, kind: str, obj: object) -> None:
        """One top-level element of kind ``m`` (material), ``l``, ``j``, ``t`` or ``x``."""
        if kind == "m":
            self.material(depth, obj)  # type: ignore[arg-type]
        elif kind == "l":
            self.link(depth, obj)  # type: ignore[arg-type]
        elif kind == "j":
            self.joint(depth, obj)  # type: ignore[arg-type]
        elif kind == "t":
            self.transmission(depth, obj)  # type: ignore[arg-type]
        else:
            self.raw(depth, obj)  # type: ignore[arg-type]

    def raw(self, depth: int, x: RawElement) -> None:
        text = x.xml
        if self.root_ns and text.startswith("<") and not text.startswith(("<!", "<?")):
            end = text.find(">")
            head, rest = text[:end], text[end:]
            for prefix, uri in self.root_ns.items():
                head = head.replace(f' xmlns:{prefix}="{uri}"', "")
            text = head + rest
        self.line(depth, text)

    def raws(self, depth: int, xs: Iterable[RawElement]) -> None:
        for x in xs:
            self.raw(depth, x)

    def kept(self, depth: int, chunks: list[tuple[str, list[str]]] | None,
             extras: tuple[RawElement, ...], layout: str | None) -> None:
        """Add the kept nodes ``extras`` to the children in ``chunks`` and write them all
        (``chunks`` is None when the element has no recorded order: written as they come)."""
        if chunks is None:
            self.raws(depth, extras)
            return
        start = len(self.out)
        for x in extras:
            self.raw(depth, x)
            self.put(chunks, "x", start)
        self.place(chunks, layout)

    def put(self, chunks: list[tuple[str, list[str]]] | None, letter: str, start: int) -> None:
        """Move what was written since ``start`` into ``chunks``, as one child ``letter``."""
        if chunks is not None and len(self.out) > start:
            chunks.append((letter, self.out[start:]))
            del self.out[start:]

    def place(self, chunks: list[tuple[str, list[str]]], layout: str | None) -> None:
        """Write the children in ``chunks`` in the file's order ``layout`` when it still
        describes them (one letter per child), else in the order they were written."""
        if layout is not None and sorted(layout) == sorted(k for k, _ in chunks):
            queues: dict[str, list[list[str]]] = {}
            for k, lines in reversed(chunks):
                queues.setdefault(k, []).append(lines)
            for k in layout:
                self.out.extend(queues[k].pop())
            return
        for _, lines in chunks:
            self.out.extend(lines)

    def leaf(self, depth: int, tag: str, attrs: str, kids: tuple[RawElement, ...]) -> None:
        """``<tag attrs/>``, or with the child nodes the model kept for it."""
        if not kids:
            self.out.append(f"{self.indent * depth}<{tag}{attrs}/>")
            return
        self.line(depth, f"<{tag}{attrs}>")
        self.raws(depth + 1, kids)
        self.line(depth, f"</{tag}>")

    def origin(self, depth: int, o: Origin, tag: str = "origin") -> None:
        # An identity origin the file did not write (no line) is the default: omit it.
        if o.line is None and not o.extra_attrib and o.quat_xyzw is None and not o.extras \
                and all(v == 0.0 and math.copysign(1.0, v) > 0 for v in (*o.xyz, *o.rpy)):
            return
        nonzero = any(v != 0.0 or math.copysign(1.0, v) < 0 for v in o.rpy)  # -0.0 counts
        rot = _attr("rpy", _nums(o.rpy)) if nonzero else ""
        if o.quat_xyzw is not None:  # both when the file gave both (rpy-and-quat)
            rot += _attr("quat_xyzw", _nums(o.quat_xyzw))
        self.leaf(depth, tag, f"{_attr('xyz', _nums(o.xyz))}{rot}{_extra(o.extra_attrib)}",
                  o.extras)

    def geometry(self, depth: int, g: Geometry | None, extras: tuple[RawElement, ...],
                 attrib: Attrib = (), layout: str | None = None) -> None:
        if g is None and not extras and not attrib:
            return
        self.line(depth, f"<geometry{_extra(attrib)}>")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if layout is None else []
        start = len(self.out)
        spec = next((s for s in SHAPES.values() if type(g) is s.cls), None)
        if spec is not None:
            attrs = "".join(_attr(a.name, _nums(getattr(g, a.name)) if a.count == 3
                                  else format_float(getattr(g, a.name))) for a in spec.attrs)
            self.leaf(d, spec.tag, f"{attrs}{_extra(g.extra_attrib)}", g.extras)  # type: ignore[union-attr]
        elif isinstance(g, Mesh):
            scale = _attr("scale", _nums(g.scale)) if g.scale is not None else ""
            self.leaf(d, "mesh", f"{_attr('filename', g.filename)}{scale}"
                                 f"{_extra(g.extra_attrib)}", g.extras)
        self.put(chunks, "s", start)
        self.kept(d, chunks, extras, layout)
        self.line(depth, "</geometry>")

    def material(self, depth: int, m: Material) -> None:
        name = _attr("name", m.name) if m.name is not None else ""
        head = f"<material{name}{_extra(m.extra_attrib)}"
        if m.rgba is None and m.texture is None and not m.extras:
            self.line(depth, head + "/>")
            return
        self.line(depth, head + ">")
        chunks: list[tuple[str, list[str]]] | None = None if m.layout is None else []
        start = len(self.out)
        if m.rgba is not None:
            self.leaf(depth + 1, "color", f"{_attr('rgba', _nums(m.rgba))}"
                                          f"{_extra(m.color_extra_attrib)}", m.color_extras)
            self.put(chunks, "c", start)
        if m.texture is not None:
            self.leaf(depth + 1, "texture", f"{_attr('filename', m.texture)}"
                                            f"{_extra(m.texture_extra_attrib)}", m.texture_extras)
            self.put(chunks, "t", start)
        self.kept(depth + 1, chunks, m.extras, m.layout)
        self.line(depth, "</material>")

    def inertial(self, depth: int, i: Inertial) -> None:
        self.line(depth, f"<inertial{_extra(i.extra_attrib)}>")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if i.layout is None else []
        start = len(self.out)
        self.origin(d, i.origin)
        self.put(chunks, "o", start)
        self.leaf(d, "mass", f"{_attr('value', format_float(i.mass))}"
                             f"{_extra(i.mass_extra_attrib)}", i.mass_extras)
        self.put(chunks, "m", start)
        n = i.inertia
        terms = "".join(_attr(k, format_float(getattr(n, k)))
                        for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        self.leaf(d, "inertia", f"{terms}{_extra(n.extra_attrib)}", n.extras)
        self.put(chunks, "i", start)
        self.kept(d, chunks, i.extras, i.layout)
        self.line(depth, "</inertial>")

    def visual(self, depth: int, v: Visual | Collision) -> None:
        tag = "visual" if isinstance(v, Visual) else "collision"
        name = _attr("name", v.name) if v.name is not None else ""
        self.line(depth, f"<{tag}{name}{_extra(v.extra_attrib)}>")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if v.layout is None else []
        start = len(self.out)
        self.origin(d, v.origin)
        self.put(chunks, "o", start)
        if v.geometry is None and not v.geometry_extras and any(x.tag == "geometry"
                                                                 for x in v.extras):
            # the first <geometry> was empty; the extra one stays second
            self.line(d, f"<geometry{_extra(v.geometry_attrib)}/>")
        else:
            self.geometry(d, v.geometry, v.geometry_extras, v.geometry_attrib, v.geometry_layout)
        self.put(chunks, "g", start)
        if isinstance(v, Visual) and v.material is not None:
            self.material(d, v.material)
            self.put(chunks, "m", start)
        self.kept(d, chunks, v.extras, v.layout)
        self.line(depth, f"</{tag}>")

    def link(self, depth: int, lk: Link) -> None:
        head = f"<link{_attr('name', lk.name)}{_extra(lk.extra_attrib)}"
        if lk.inertial is None and not lk.visuals and not lk.collisions and not lk.extras:
            self.line(depth, head + "/>")
            return
        self.line(depth, head + ">")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if lk.layout is None else []
        start = len(self.out)
        if lk.inertial is not None:
            self.inertial(d, lk.inertial)
            self.put(chunks, "i", start)
        for v in lk.visuals:
            self.visual(d, v)
            self.put(chunks, "v", start)
        for c in lk.collisions:
            self.visual(d, c)
            self.put(chunks, "c", start)
        self.kept(d, chunks, lk.extras, lk.layout)
        self.line(depth, "</link>")

    def joint(self, depth: int, j: Joint) -> None:
        self.line(depth, f"<joint{_attr('name', j.name)}{_attr('type', j.type.value)}"
                         f"{_extra(j.extra_attrib)}>")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if j.layout is None else []
        start = len(self.out)
        self.origin(d, j.origin)
        self.put(chunks, "o", start)
        for role, letter, link, attrib, kids in (
                ("parent", "p", j.parent, j.parent_extra_attrib, j.parent_extras),
                ("child", "h", j.child, j.child_extra_attrib, j.child_extras)):
            if link or attrib or kids:
                ref = _attr("link", link) if link else ""
                self.leaf(d, role, f"{ref}{_extra(attrib)}", kids)
            elif any(x.tag == role for x in j.extras):  # keep the unusable first one first
                self.line(d, f"<{role}/>")
            self.put(chunks, letter, start)
        if j.axis is not None or j.axis_extra_attrib or j.axis_extras \
                or any(x.tag == "axis" for x in j.extras):
            xyz = _attr("xyz", _nums(j.axis)) if j.axis is not None else ""
            self.leaf(d, "axis", f"{xyz}{_extra(j.axis_extra_attrib)}", j.axis_extras)
            self.put(chunks, "a", start)
        parts: tuple[tuple[str, str, Calibration | Dynamics | Limit | Mimic | SafetyController
                           | None, tuple[str, ...]], ...] = (
            ("calibration", "k", j.calibration, _CALIB), ("dynamics", "d", j.dynamics, _DYN),
            ("limit", "l", j.limit, _LIMIT), ("mimic", "m", j.mimic, _MIMIC),
            ("safety_controller", "s", j.safety_controller, _SAFETY))
        for tag, letter, part, names in parts:
            if part is not None:
                target = _attr("joint", part.joint) if isinstance(part, Mimic) else ""
                self.leaf(d, tag, f"{target}{_opt(part, names)}{_extra(part.extra_attrib)}",
                          part.extras)
                self.put(chunks, letter, start)
        self.kept(d, chunks, j.extras, j.layout)
        self.line(depth, "</joint>")

    def transmission(self, depth: int, t: Transmission) -> None:
        ttype = _attr("type", t.type) if t.legacy and t.type is not None else ""
        self.line(depth, f"<transmission{_attr('name', t.name)}{ttype}{_extra(t.extra_attrib)}>")
        d = depth + 1
        chunks: list[tuple[str, list[str]]] | None = None if t.layout is None else []
        start = len(self.out)
        if not t.legacy and t.type is not None:
            self.line(d, f"<type>{t.type.translate(_TEXT_ESC)}</type>")
            self.put(chunks, "t", start)
        for tj in t.joints:
            self._interfaced(d, "joint", tj.name, tj.hardware_interfaces, None, tj.extras,
                             tj.extra_attrib)
            self.put(chunks, "j", start)
        for a in t.actuators:
            self._actuator(d, a)
            self.put(chunks, "a", start)
        if t.mechanical_reduction is not None:
            self.line(d, f"<mechanicalReduction>{format_float(t.mechanical_reduction)}"
                         "</mechanicalReduction>")
            self.put(chunks, "r", start)
        self.kept(d, chunks, t.extras, t.layout)
        self.line(depth, "</transmission>")

    def _actuator(self, depth: int, a: Actuator) -> None:
        self._interfaced(depth, a.tag, a.name, a.hardware_interfaces, a.mechanical_reduction,
                         a.extras, a.extra_attrib)

    def _interfaced(self, depth: int, tag: str, name: str, ifaces: tuple[str, ...],
                    reduction: float | None, extras: tuple[RawElement, ...],
                    attrib: Attrib) -> None:
        head = f"<{tag}{_attr('name', name)}{_extra(attrib)}"
        if not ifaces and reduction is None and not extras:
            self.line(depth, head + "/>")
            return
        self.line(depth, head + ">")
        for h in ifaces:
            self.line(depth + 1, f"<hardwareInterface>{h.translate(_TEXT_ESC)}</hardwareInterface>")
        if reduction is not None:
            self.line(depth + 1, f"<mechanicalReduction>{format_float(reduction)}"
                                 "</mechanicalReduction>")
        self.raws(depth + 1, extras)
        self.line(depth, f"</{tag}>")


_CALIB = ("rising", "falling", "reference_position")
_DYN = ("damping", "friction")
_LIMIT = ("lower", "upper", "effort", "velocity", "acceleration", "deceleration", "jerk")
_MIMIC = ("multiplier", "offset")
_SAFETY = ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity")


def _opt(obj: object, names: tuple[str, ...]) -> str:
    parts = []
    for k in names:
        v = getattr(obj, k)
        if v is not None:
            parts.append(_attr(k, format_float(v)))
    return "".join(parts)


_LAYOUT_OK = re.compile(r"\A[mljtx]*\Z")


def _ordered(robot: Robot) -> list[tuple[str, object]]:
    groups: dict[str, tuple[object, ...]] = {
        "m": robot.materials, "l": robot.links, "j": robot.joints, "t": robot.transmissions,
        "x": robot.extras}
    layout = robot.layout
    if layout is not None and _LAYOUT_OK.match(layout) and all(
            layout.count(k) == len(v) for k, v in groups.items()):
        pos = dict.fromkeys(groups, 0)
        out = []
        for k in layout:
            out.append((k, groups[k][pos[k]]))
            pos[k] += 1
        return out
    return [(k, item) for k in "mljtx" for item in groups[k]]


def _robot_head(robot: Robot) -> str:
    """The ``<robot ...>`` start tag of the canonical style."""
    ns = "".join(_attr("xmlns" if k is None else f"xmlns:{k}", v) for k, v in robot.namespaces)
    version = _attr("version", robot.version) if robot.version is not None else ""
    name = _attr("name", robot.name) if robot.name is not None else ""
    return f"<robot{name}{version}{ns}{_extra(robot.extra_attrib)}>"


def _canon(obj: object, kind: str, indent: str, robot: Robot) -> str:
    """One top-level element (kind ``m``, ``l``, ``j``, ``t`` or ``x``) in the canonical
    style, at depth 0: what the format-preserving writer merges into the file's text."""
    w = _Writer(indent, {k: v for k, v in robot.namespaces if k is not None})
    w.top(0, kind, obj)
    return "\n".join(w.out)


Style = Literal["preserve", "canonical"]
_STYLES = ("preserve", "canonical")


def _render(robot: Robot, style: Style = "preserve", indent: str = "  ",
            xml_declaration: bool = True) -> tuple[str, str]:
    """The text and the encoding its file should have."""
    if style not in _STYLES:
        raise BadArgumentError(f"style {style!r} is not a writer style (expected "
                               "'preserve' or 'canonical')", code=BAD_ARGUMENT)
    if style == "preserve" and robot._doc is not None:
        kept = preserve(robot, _canon, _robot_head)
        # What was merged is read back before it is trusted (the canonical text is the
        # fallback), so an edit can never be written as something else.
        if kept is not None and (not kept[2] or service("reads_back")(kept[0], robot)):
            return kept[0], kept[1]
    return _canonical(robot, indent, xml_declaration), "utf-8"


def _canonical(robot: Robot, indent: str, xml_declaration: bool) -> str:
    root_ns = {k: v for k, v in robot.namespaces if k is not None}
    w = _Writer(indent, root_ns)
    if xml_declaration:
        w.out.append('<?xml version="1.0" encoding="utf-8"?>')
    w.out.append(_robot_head(robot))
    for kind, item in _ordered(robot):
        w.top(1, kind, item)
    w.out.append("</robot>")
    text = "\n".join(w.out) + "\n"
    check_xml_chars(text, f"robot {robot.name!r}")
    return text


def dumps(robot: Robot, *, style: Style = "preserve", indent: str = "  ",
          xml_declaration: bool = True) -> str:
    """The robot as URDF text.

    With ``style="preserve"`` (the default) a robot read from text is written over that
    text: an unedited robot gives the file back exactly (declaration, comments, blank
    lines, attribute order, quotes, number spelling, line ends), and after edits only
    the edited elements change (see docs/writing.md).  A robot built in code, and
    ``style="canonical"``, are written in the normalized style: ``indent`` per level,
    links before joints, numbers as ``repr`` writes them.

    Args:
        robot: The model to write.
        style: ``"preserve"`` or ``"canonical"``.
        indent: The indentation of one nesting level (canonical style).
        xml_declaration: Start with ``<?xml version="1.0" encoding="utf-8"?>``
            (canonical style).

    Raises:
        BadArgumentError: ``xml-char``: a name or text holds a character XML 1.0 cannot
            hold (a control character, U+FFFE, U+FFFF, a lone surrogate).
    """
    return _render(robot, style, indent, xml_declaration)[0]


def dump(robot: Robot, path: str | os.PathLike[str], **kwargs: object) -> None:
    """Write the robot as a URDF file at ``path`` (see [`dumps`][urdfkit.write.dumps]): UTF-8,
    or the encoding of the file a preserved robot was read from.

    The file is replaced atomically (a temporary file in the same folder, renamed over
    it), so a failure leaves what was there.

    Raises:
        BadArgumentError: ``xml-char``, a name or text XML cannot hold; nothing is written.
        WriteError: ``write-failed`` (also an ``OSError``), or ``unencodable``; the file
            is as it was.
    """
    text, encoding = _render(robot, **kwargs)  # type: ignore[arg-type]
    if encoding.replace("-", "").lower() == "utf8":
        write_atomic(path, text)  # strict: a lone surrogate is refused, coded
    else:  # a preserved Latin-1 or UTF-16 file: what it cannot hold as character references
        write_atomic(path, text.encode(encoding, "xmlcharrefreplace"))


# The Robot method of the same name calls this (urdfkit.model._services).
provide("dumps", dumps)
