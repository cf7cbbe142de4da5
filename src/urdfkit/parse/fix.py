"""``fix``: minimal-diff repairs of the problems whose repair is unambiguous.

Each repair edits only the text of the attribute or element the diagnostic points at
(found by line and element path in the file's own text, through the format-preserving
writer's tokenizer), so everything else stays byte-identical, and a second run finds
nothing to repair.  Problems without one right answer (a zero mesh scale, a missing
effort) are reported as left alone.
"""

from __future__ import annotations

import bisect
import math
import re
from collections.abc import Callable
from dataclasses import dataclass

from .._preserve import _Node, _Unreadable, decode, tokenize
from ..errors import BAD_ARGUMENT, BadArgumentError, Diagnostic
from ..model import Robot

__all__ = ["FIXABLE", "Repair", "fix", "fix_text"]


@dataclass(slots=True, frozen=True, kw_only=True)
class Repair:
    """One repair (or, with ``fixed`` False, a problem left alone): the diagnostic's code,
    file and line, and what was done."""

    code: str
    file: str
    line: int | None
    message: str
    fixed: bool = True

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line is not None else self.file
        return f"{where}: {'fixed' if self.fixed else 'left'} [{self.code}] {self.message}"


class _Edit:
    """The edits of one text: (start, end, replacement), applied together."""

    __slots__ = ("edits", "nl_at", "root", "text")

    def __init__(self, text: str, root: _Node) -> None:
        self.text = text
        self.root = root
        self.edits: list[tuple[int, int, str]] = []
        self.nl_at = [i for i, ch in enumerate(text) if ch == "\n"]

    def line_of(self, pos: int) -> int:
        return bisect.bisect_left(self.nl_at, pos) + 1

    def overlaps(self, s: int, e: int) -> bool:
        return any((s < e2 and s2 < e) or (s == s2 == e == e2) for s2, e2, _ in self.edits)

    def add(self, s: int, e: int, r: str) -> bool:
        if self.overlaps(s, e):
            return False
        self.edits.append((s, e, r))
        return True

    def apply(self) -> str:
        out: list[str] = []
        pos = 0
        for s, e, r in sorted(self.edits):
            out.append(self.text[pos:s])
            out.append(r)
            pos = e
        out.append(self.text[pos:])
        return "".join(out)


def _local(tag: str | None) -> str:
    return (tag or "").split(":")[-1]


def _steps(path: str) -> tuple[list[str], str | None]:
    """The element tags of a diagnostic path and its attribute (``.../axis/@xyz``)."""
    parts: list[str] = []
    cur = ""
    depth = 0
    quote = ""
    for ch in path:
        if quote:
            cur += ch
            if ch == quote:
                quote = ""
            continue
        if ch in "'\"" and depth:
            quote = ch
        elif ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == "/" and not depth:
            if cur:
                parts.append(cur)
            cur = ""
            continue
        cur += ch
    if cur:
        parts.append(cur)
    attr = parts.pop()[1:] if parts and parts[-1].startswith("@") else None
    return [p.split("[", 1)[0] for p in parts], attr


def _find(root: _Node, ed: _Edit, d: Diagnostic) -> _Node | None:
    """The element of the file that diagnostic ``d`` is about (None unless exactly one)."""
    tags, _attr = _steps(d.path)
    if not tags or d.line is None:
        return None
    found: list[_Node] = []

    def walk(node: _Node, chain: list[str]) -> None:
        here = [*chain, _local(node.tag)]
        if here == tags and ed.line_of(node.start) == d.line:
            found.append(node)
        if len(here) < len(tags):
            for c in node.children:
                if c.kind == "e":
                    walk(c, here)

    walk(root, [])
    return found[0] if len(found) == 1 else None


def _attr(text: str, node: _Node, name: str) -> tuple[int, int, str] | None:
    """(value start, value end, value) of attribute ``name`` of ``node``."""
    for n, s, e, q in node.attrs:
        if n == name:
            vs = text.index(q, text.index("=", s)) + 1
            return vs, e - 1, text[vs:e - 1]
    return None


def _attr_span(text: str, node: _Node, name: str) -> tuple[int, int] | None:
    """The span of `` name="value"`` (with the blanks before it)."""
    for n, s, e, _q in node.attrs:
        if n == name:
            ws = s
            while text[ws - 1] in " \t\r\n":
                ws -= 1
            return ws, e
    return None


def _add_attr(ed: _Edit, node: _Node, name: str, value: str) -> bool:
    q = node.attrs[-1][3] if node.attrs else '"'
    at = node.attrs[-1][2] if node.attrs else node.start + 1 + len(node.tag or "")
    return ed.add(at, at, f" {name}={q}{value}{q}")


def _remove_node(ed: _Edit, node: _Node) -> bool:
    text = ed.text
    ls = text.rfind("\n", 0, node.start) + 1
    j = node.end
    while j < len(text) and text[j] in " \t":
        j += 1
    if text[ls:node.start].strip() == "" and (j == len(text) or text[j] in "\r\n"):
        j += 2 if text.startswith("\r\n", j) else (1 if j < len(text) else 0)
        return ed.add(ls, j, "")
    return ed.add(node.start, node.end, "")


def _fmt(x: float) -> str:
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def _numbers(value: str) -> list[float] | None:
    try:
        return [float(t) for t in value.split()]
    except ValueError:
        return None


_Fixer = Callable[[_Edit, _Node, Diagnostic, str | None], str | None]


def _fix_rgba(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    got = _attr(ed.text, node, "rgba")
    if got is None:
        return None
    s, e, value = got
    vals = _numbers(value)
    if vals is None:
        return None
    if len(vals) == 3 and all(0.0 <= v <= 1.0 for v in vals):
        new = value.rstrip() + " 1"
        return f"rgba {value!r} -> {new!r} (alpha 1, as urdfkit reads it)" \
            if ed.add(s, e, new) else None
    if len(vals) == 4 and max(vals) > 1.0 and all(0.0 <= v <= 255.0 for v in vals):
        new = " ".join(_fmt(round(v / 255.0, 6)) for v in vals)
        return f"rgba {value!r} -> {new!r} (0..255 divided by 255)" \
            if ed.add(s, e, new) else None
    return None


def _fix_type_case(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    got = _attr(ed.text, node, "type")
    if got is None:
        return None
    s, e, value = got
    new = value.strip().lower()
    return f"type {value!r} -> {new!r}" if ed.add(s, e, new) else None


def _fix_limit_order(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    lo, hi = _attr(ed.text, node, "lower"), _attr(ed.text, node, "upper")
    if lo is None or hi is None:
        return None
    if not (ed.add(lo[0], lo[1], hi[2]) and ed.add(hi[0], hi[1], lo[2])):
        return None
    return f"lower {lo[2]!r} and upper {hi[2]!r} swapped"


def _fix_axis(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    got = _attr(ed.text, node, "xyz")
    if got is None:
        return None
    s, e, value = got
    vals = _numbers(value)
    if vals is None or len(vals) != 3:
        return None
    n = math.sqrt(sum(v * v for v in vals))
    if not (n > 0.0 and math.isfinite(n)):
        return None
    new = " ".join(_fmt(v / n) for v in vals)
    return f"axis {value!r} -> {new!r} (normalized)" if ed.add(s, e, new) else None


def _fix_axis_xyz(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    if _attr(ed.text, node, "xyz") is not None:
        return None
    return 'xyz="1 0 0" written out (the spec default urdfkit reads; urdfdom reads 0 0 0)' \
        if _add_attr(ed, node, "xyz", "1 0 0") else None


# Elements that may appear more than once in their parent.
_MANY = frozenset({("robot", "link"), ("robot", "joint"), ("robot", "material"),
                   ("robot", "transmission"), ("link", "visual"), ("link", "collision")})

_MEANT_TAG = re.compile(r"did you mean <([^>]+)>\?")
_MEANT_ATTR = re.compile(r"did you mean '([^']+)'\?")


def _fix_unknown_element(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None
                         ) -> str | None:
    m = _MEANT_TAG.search(d.message)
    if m is None or node.tag is None:
        return None
    meant = m.group(1)
    parent = _parent_of(ed, node)
    if parent is None:
        return None
    if (_local(parent.tag), meant) not in _MANY and any(
            c.kind == "e" and c.tag == meant for c in parent.children):
        return None  # the right element is there already: renaming would duplicate it
    old = node.tag
    start = node.start + 1
    if not ed.add(start, start + len(old), meant):
        return None
    if node.close != node.end:  # <orgin ...>...</orgin>
        ed.add(node.close + 2, node.close + 2 + len(old), meant)
    return f"<{old}> -> <{meant}>"


def _fix_unknown_attribute(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None
                           ) -> str | None:
    m = _MEANT_ATTR.search(d.message)
    if m is None or attr is None:
        return None
    meant = m.group(1)
    if _attr(ed.text, node, meant) is not None:
        return None  # the right attribute is there already
    for n, s, _e, _q in node.attrs:
        if n == attr:
            return f"{attr}= -> {meant}=" if ed.add(s, s + len(n), meant) else None
    return None


_LOOSE = re.compile(r"\A\s*(\d+)(?:\.(\d+))?(?:\.\d+)*\s*\Z")


def _fix_version(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    got = _attr(ed.text, node, "version")
    if got is None:
        return None
    s, e, value = got
    m = _LOOSE.match(value)
    if m is None:
        return None
    new = f"{int(m.group(1))}.{int(m.group(2) or 0)}"
    return f"version {value!r} -> {new!r}" if ed.add(s, e, new) else None


def _fix_remove(what: str) -> _Fixer:
    def fixer(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
        return f"{what} removed" if _remove_node(ed, node) else None
    return fixer


_CHAR_REF = re.compile(r"&#(?:9|10|13|x9|xA|xa|xD|xd);|[\t\n\r]")


def _fix_tabs(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    if attr is None:
        return None
    got = _attr(ed.text, node, attr)
    if got is None:
        return None
    s, e, value = got
    new = _CHAR_REF.sub(" ", value)
    if new == value:
        return None
    return f"{attr} {value!r} -> {new!r} (separated by spaces)" if ed.add(s, e, new) else None


def _fix_rpy_and_quat(ed: _Edit, node: _Node, d: Diagnostic, attr: str | None) -> str | None:
    span = _attr_span(ed.text, node, "rpy")
    if span is None or _attr(ed.text, node, "quat_xyzw") is None:
        return None
    return "rpy removed (quat_xyzw is what is used)" if ed.add(*span, "") else None


def _parent_of(ed: _Edit, node: _Node) -> _Node | None:
    stack = [ed.root]
    while stack:
        cur = stack.pop()
        if any(c is node for c in cur.children):
            return cur
        stack.extend(c for c in cur.children if c.kind == "e")
    return None


#: The codes `fix` repairs, with what it does.
FIXABLE: dict[str, str] = {
    "bad-rgba": "a 3-value rgba gets alpha 1; a 0..255 colour is divided by 255",
    "joint-type-case": "the joint type in lower case",
    "limit-order": "lower and upper swapped",
    "non-unit-axis": "the axis normalized",
    "axis-missing-xyz": "xyz=\"1 0 0\", the default urdfkit reads, written out",
    "unknown-element": "a misspelled tag renamed to the suggestion (when that is not "
                       "there already)",
    "unknown-attribute": "a misspelled attribute renamed to the suggestion (when that is "
                         "not there already)",
    "bad-version": "a loose version (1, 1.0.0) as <int>.<int>",
    "xml-version": "the XML declaration's version as 1.0",
    "empty-dynamics": "the empty <dynamics/> (both values default to 0) removed",
    "empty-texture": "the <texture> without a filename (ignored) removed",
    "tab-separator": "tab and newline character references between numbers as spaces",
    "rpy-and-quat": "rpy removed where quat_xyzw is given (quat_xyzw is used)",
    "mimic-self": "a joint's <mimic> of itself (it moves on its own) removed",
}

_FIXERS: dict[str, _Fixer] = {
    "bad-rgba": _fix_rgba,
    "joint-type-case": _fix_type_case,
    "limit-order": _fix_limit_order,
    "non-unit-axis": _fix_axis,
    "axis-missing-xyz": _fix_axis_xyz,
    "unknown-element": _fix_unknown_element,
    "unknown-attribute": _fix_unknown_attribute,
    "bad-version": _fix_version,
    "empty-dynamics": _fix_remove("<dynamics/>"),
    "empty-texture": _fix_remove("<texture>"),
    "tab-separator": _fix_tabs,
    "rpy-and-quat": _fix_rpy_and_quat,
    "mimic-self": _fix_remove("<mimic>"),
}

# Reported as left alone: a problem whose repair would be a guess.
_LEFT = {"bad-scale": "a zero mesh scale factor has no one right value"}

_XML_DECL_VERSION = re.compile(r"\A(\ufeff?\s*<\?xml\s+version\s*=\s*)([\"'])([^\"']*)\2")


def fix_text(text: str | bytes, diagnostics: tuple[Diagnostic, ...] | list[Diagnostic],
             source: str = "<string>") -> tuple[str, str, list[Repair]]:
    """Repair ``text`` (a document and the diagnostics its parse gave): the repaired text,
    its encoding and the repairs (with the problems left alone)."""
    dec = decode(text)
    if dec is None:
        raise BadArgumentError(f"{source}: the text cannot be decoded as it declares, so it "
                               "cannot be repaired in place", code=BAD_ARGUMENT)
    body, encoding = dec
    try:
        root = tokenize(body)
    except _Unreadable as err:
        raise BadArgumentError(f"{source}: the text cannot be repaired in place ({err})",
                               code=BAD_ARGUMENT) from None
    ed = _Edit(body, root)
    repairs: list[Repair] = []
    for d in diagnostics:
        if d.code == "xml-version":
            m = _XML_DECL_VERSION.match(body)
            if m is not None and ed.add(m.start(3), m.end(3), "1.0"):
                repairs.append(Repair(code=d.code, file=source, line=d.line,
                                      message=f"XML version {m.group(3)!r} -> '1.0'"))
            continue
        if d.code in _LEFT:
            repairs.append(Repair(code=d.code, file=source, line=d.line, fixed=False,
                                  message=f"{d.message} ({_LEFT[d.code]})"))
            continue
        fixer = _FIXERS.get(d.code)
        if fixer is None:
            continue
        node = _find(root, ed, d)
        if node is None:
            continue
        done = fixer(ed, node, d, _steps(d.path)[1])
        if done is not None:
            repairs.append(Repair(code=d.code, file=source, line=d.line, message=done))
    return ed.apply(), encoding, repairs


def fix(robot: Robot) -> tuple[Robot, tuple[Repair, ...]]:
    """The robot with its text repaired (see [`fix_text`][urdfkit.parse.fix.fix_text]) and
    the repairs.  The robot must be one read from text and not edited since (the repairs
    are made to that text, located by its diagnostics' lines)."""
    from . import _parse_bytes, _settle

    doc = robot._doc
    if doc is None:
        return robot, ()
    (materials, links, joints, transmissions, extras, *_rest) = doc.top
    if not (robot.materials is materials and robot.links is links and robot.joints is joints
            and robot.transmissions is transmissions and robot.extras is extras):
        raise BadArgumentError("fix repairs the text a robot was read from; this robot has "
                               "been edited since (fix the file first, then edit)",
                               code=BAD_ARGUMENT)
    source = robot.source or "<string>"
    text, encoding, repairs = fix_text(doc.data, robot.diagnostics, source)
    if not any(r.fixed for r in repairs):
        return robot, tuple(repairs)
    data = text.encode(encoding, "xmlcharrefreplace")
    fixed, _diags = _parse_bytes(data, source, max(len(text) * 4, 1 << 20),
                                 text if isinstance(doc.data, str) else text.encode(encoding))
    if fixed is None:  # never expected: every repair keeps the document readable
        raise BadArgumentError(f"{source}: the repaired text does not load", code=BAD_ARGUMENT)
    _settle(fixed, source=robot.source, packages=robot.packages,
            display_source=robot.display_source)
    return fixed, tuple(repairs)
