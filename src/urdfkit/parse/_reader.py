"""Typed readers for one document's elements: values in, located diagnostics out.

`_Reader` parses attribute text into numbers and vectors (caching clean text
per document), collects unknown attributes and child nodes, and reports every
problem with the file, the line and the element path
(``/robot/joint[@name='q2']/origin/@xyz``).  The element builders in
`urdfkit.parse._fast` and `urdfkit.parse._build` read through it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from typing import Any

import numpy as np
from lxml import etree

from ..errors import CODES, Diagnostic, close_names
from ..model import Attrib, RawElement
from ._construct import _Raw

__all__ = ["element_path"]

_XML_NS = "http://www.w3.org/XML/1998/namespace"


class _Fatal(Exception):
    """Internal: a value that cannot be represented; already reported."""


class _Text:
    """Stray text inside a typed element, standing in for a child node where it sits."""

    __slots__ = ("diag", "line", "text")
    tag = None  # matches no element name, so the builders keep it as unknown content

    def __init__(self, text: str, line: int | None, diag: Diagnostic) -> None:
        self.text = text
        self.line = line
        self.diag: Diagnostic | None = diag  # reported when a builder keeps the text


def _escape_text(text: str) -> str:
    """XML character data for ``text``, escaping only what must be (``&``, ``<``, ``]]>``),
    so that text read from a file is written back as it was."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace("]]>", "]]&gt;")


class _Reader:
    """Reads the values of one document's elements, reporting each problem where it is.

    The element builders (`urdfkit.parse._build._Parser` and the fast ones in
    `urdfkit.parse._fast`) read every number, vector and unknown attribute
    through it; it keeps the diagnostics, in order and without repeats, and the
    per-document caches of number text.
    """

    __slots__ = ("any_text", "diags", "doc", "failed", "fcache", "holders", "linted",
                 "namespaces", "rgba_cache", "seen", "source", "stray", "text_tops", "v3cache",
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
        # A joint built with a stand-in for a value the kinematics need (already reported):
        # the document does not load, but its other problems are still looked for.
        self.failed = False
        # Typed elements holding stray text -> their children with the text where it sits
        # (the fast builders leave such elements to the general ones, which fill this).
        self.stray: dict[Any, list[Any]] = {}
        # The elements of URDF's typed content (the root, and links, joints and materials
        # with all they hold) that hold text besides whitespace, found in one search of the
        # document (`find_holders`), so that no element's text is looked at one by one.
        self.holders: frozenset[Any] = frozenset()
        # Whether the element being built may hold any of `holders` (a typical file has
        # none, a few files some in one link): the fast builders test this flag first,
        # which costs a third of a set lookup.
        self.any_text = False
        self.text_tops: frozenset[Any] = frozenset()  # root children holding `holders`
        # The parsed document (`urdfkit.parse._xml.SourceDocument`) kept nodes are
        # written from; None for an element tree built elsewhere.
        self.doc: Any = None
        # (element, unknown name) already linted: only the first of each is reported, so
        # a vendor vocabulary repeated on every joint gives one warning, not hundreds
        self.linted: set[tuple[str, str]] = set()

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

    def unreport(self, n: int) -> None:
        """Forget the diagnostics reported since there were ``n`` (a fast builder's
        attempt; the general builder reports them again, in its own context)."""
        for d in self.diags[n:]:
            self.seen.discard((d.code, d.line, d.path + d.message))
        del self.diags[n:]

    def kept(self, n: int, el: Any) -> RawElement:
        """Element ``el`` could not be typed and is kept as written: the fatal diagnostics
        reported since there were ``n`` become non-fatal errors that say so.  Only for
        elements the kinematic structure does not need (see docs/errors.md)."""
        what = _local(el.tag) if isinstance(el.tag, str) else "node"
        for i in range(n, len(self.diags)):
            d = self.diags[i]
            if d.fatal:
                self.diags[i] = dataclasses.replace(
                    d, kept=True, message=f"{d.message}; this <{what}> is kept as written, "
                    "untyped")
        return _Raw(el, self.doc)

    # -- attribute readers -----------------------------------------------------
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
        (then it has been reported, as `num` would, unless it is no number at all:
        that the general builder reports, as fatal or as kept by where it is)."""
        n = len(self.diags)
        try:
            self._parse_float(s, el, attr, what)
        except _Fatal:
            self.unreport(n)
            return None
        return self.fcache.get(s)

    def vec3_miss(self, s: str, el: Any, attr: str, what: str) -> tuple[float, ...] | None:
        """Like `float_miss`, for three numbers."""
        n = len(self.diags)
        try:
            self.vec_s(s, el, attr, 3, what)
        except _Fatal:
            self.unreport(n)
            return None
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
                if n == 3:  # the usual case, unpacked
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

    def extra_attrib(self, el: Any, known: frozenset[str], lint: bool = True) -> Attrib:
        """The attributes of ``el`` not in ``known``, kept as written; a plain (not
        namespaced) one is reported as ``unknown-attribute`` unless ``lint`` is off
        (transmission contents: a vocabulary of their own)."""
        out = tuple((self.qname(el, k), v) for k, v in el.attrib.items() if k not in known)
        if lint:
            for k, _v in out:
                if ":" not in k:
                    self.unknown_attribute(el, k, known)
        return out

    def unknown_attribute(self, el: Any, key: str, known: frozenset[str]) -> None:
        tag = _local(el.tag)
        if (tag, key) in TOLERATED_ATTRS or (tag, "@" + key) in self.linted:
            return
        self.linted.add((tag, "@" + key))
        hint = close_names(key, sorted(known), 1)
        expected = f"expected {_one_of(known)}" if known else "it takes no attributes"
        self.report("unknown-attribute", el, f"<{tag}> has no attribute {key!r}"
                    f"{f'; did you mean {hint[0]!r}?' if hint else ''} ({expected}; kept "
                    "and written back, but URDF ignores it; further ones like it are not "
                    "reported)", key)

    def lint_element(self, el: Any, tag: str) -> None:
        """Report a plain element that the URDF element holding it does not know
        (``unknown-element``, with a did-you-mean); called only for content the builders
        keep as unknown, so the known path pays nothing."""
        parent = el.getparent()
        if parent is None:
            return
        known = _KNOWN_CHILDREN.get(parent.tag)
        if known is None or tag in known:
            return  # not a URDF element's child (gazebo, transmission...), or a repeat
        up = parent.getparent()
        while up is not None:  # inside an extension vocabulary: not URDF's business
            ut = up.tag
            if not isinstance(ut, str) or ut[0] == "{" or ut in _OPAQUE:
                return
            up = up.getparent()
        if parent.tag == "robot" and (tag in TOP_LEVEL_EXTRAS or tag == "robot"):
            return  # an extension vocabulary; a nested <robot> has a code of its own
        ptag = parent.tag
        if (ptag, tag) in self.linted:
            return
        self.linted.add((ptag, tag))
        pool = known if known else _ALL_TAGS
        hint = close_names(tag, sorted(pool), 1)
        expected = f"expected {_one_of(known)}" if known else "it holds no elements"
        self.report("unknown-element", el, f"<{ptag}> holds an unknown element <{tag}>"
                    f"{f'; did you mean <{hint[0]}>?' if hint else ''} ({expected}; kept "
                    "and written back, but URDF ignores it; further ones like it are not "
                    "reported)")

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
        if type(el) is _Text:
            self.flush_stray(el)  # reported here, in document order
            return RawElement(_escape_text(el.text))
        tag = el.tag
        if type(tag) is str and tag[0] != "{":  # not a comment, PI or namespaced tag
            self.lint_element(el, tag)
        return _Raw(el, self.doc)

    def kids(self, el: Any) -> tuple[RawElement, ...]:
        """The child nodes (comments, vendor tags, stray text) of an element the spec
        gives none, kept whole in its typed object."""
        if not len(el) and not has_text(el):
            return ()
        return tuple(self.raw(c) for c in self.children(el))

    def find_holders(self, root: Any) -> None:
        """Fill `holders` for the document of ``root`` (it keeps those elements alive, so
        lxml hands out the very same objects for them while the parse runs)."""
        found: Any = _TEXT_HOLDERS(root)  # a list of elements, for this expression
        self.holders = frozenset(found)
        self.any_text = bool(found)
        tops = set()  # the root's children holding them
        for el in found:
            up = el.getparent()
            while up is not None and up is not root:
                el, up = up, up.getparent()
            if up is root:
                tops.add(el)
        self.text_tops = frozenset(tops)

    def enter(self, top: Any) -> None:
        """Start on the root's child ``top``: `any_text` says whether it holds any of
        `holders`, so the builders of its content test the flag alone when it does not."""
        self.any_text = top in self.text_tops

    def typed_children(self, el: Any) -> list[Any]:
        """`children` of the root or an element inside a link, joint or material, whose
        text `holders` already knows."""
        return self.children(el) if self.any_text and el in self.holders \
            else el.getchildren()

    def children(self, el: Any) -> list[Any]:
        """``el``'s child nodes, with its stray text (if any) where it sits: text in an
        element that holds only elements (whitespace is layout, not text)."""
        kids = el.getchildren()
        t = el.text
        if t is None or t.isspace():
            for c in kids:
                t = c.tail
                if t is not None and not t.isspace():
                    break
            else:
                return kids  # type: ignore[no-any-return]
        out: list[Any] = []
        items = [None, *kids]
        where = element_path(el)
        for i, prev in enumerate(items):
            if prev is not None:
                out.append(prev)
            t = el.text if prev is None else prev.tail
            if t is None or t.isspace():
                continue
            line = _text_line(el, self.original(prev), items[i + 1] if i + 1 < len(items) else None, t)
            shown = t.strip()
            if len(shown) > 40:
                shown = shown[:37] + "..."
            out.append(_Text(t.strip(), line, Diagnostic(
                "stray-text", CODES["stray-text"].severity,
                f"text {shown!r} inside <{_local(el.tag)}>, which holds only elements "
                "(expected elements or whitespace; a leftover of editing?); kept and "
                "written back in place", self.source, line, where + "/text()")))
        self.stray[el] = out
        return out

    def original(self, el: Any) -> Any:
        """``el`` with the document's whitespace (see `SourceDocument`)."""
        return el if el is None or self.doc is None else self.doc.original(el)

    def flush_stray(self, text: _Text) -> None:
        """Report the stray ``text`` once, when a builder keeps it (in document order)."""
        d = text.diag
        if d is None:
            return
        text.diag = None
        key = (d.code, d.line, d.path + d.message)
        if key not in self.seen:
            self.seen.add(key)
            self.diags.append(d)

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
        """Report inertia terms ``t`` (ixx ixy ixz iyy iyz izz) that are not physical."""
        what = _inertia_problem(t)
        if what is not None:
            self.report("bad-inertia", el, f"inertia (ixx ixy ixz iyy iyz izz) = {_fmt(t)} "
                        f"{what}")


#: Top-level elements of extension vocabularies that urdfkit keeps without a warning
#: (docs/loading.md lists them).
TOP_LEVEL_EXTRAS = frozenset({"gazebo", "ros2_control", "sensor", "mujoco", "klampt", "drake",
                              "plugin", "group", "group_state"})

_OPAQUE = frozenset({"gazebo", "transmission", "ros2_control", "sensor"} | TOP_LEVEL_EXTRAS)

_LEAVES: frozenset[str] = frozenset()

#: Plain attributes the lint does not report: PR2's <link type=...> (in the URDF wiki), and
#: the vendor vocabularies of example-robot-data's robots: Franka's <dynamics D K mu_coulomb
#: mu_viscous> and ANYbotics' <limit command_effort current gear_velocity>.
TOLERATED_ATTRS = frozenset({
    ("link", "type"), ("dynamics", "D"), ("dynamics", "K"), ("dynamics", "mu_coulomb"),
    ("dynamics", "mu_viscous"), ("limit", "command_effort"), ("limit", "current"),
    ("limit", "gear_velocity")})

# The child elements each URDF element knows (a geometry's unknown shape has its own code).
_KNOWN_CHILDREN: dict[str, frozenset[str]] = {
    "robot": frozenset({"link", "joint", "material", "transmission"}),
    # and what the wiki (collision_checking, self_collision_checking) and PyBullet (contact)
    # put in a link
    "link": frozenset({"inertial", "visual", "collision", "contact", "collision_checking",
                       "self_collision_checking"}),
    "joint": frozenset({"origin", "parent", "child", "axis", "limit", "dynamics", "calibration",
                        "mimic", "safety_controller"}),
    "inertial": frozenset({"origin", "mass", "inertia"}),
    # a <material> in a <collision> is a common exporter habit that means nothing: kept quietly
    "visual": frozenset({"origin", "geometry", "material"}),
    "collision": frozenset({"origin", "geometry", "material", "verbose"}),  # verbose: wiki
    "material": frozenset({"color", "texture"}),
    **{t: _LEAVES for t in ("origin", "parent", "child", "axis", "limit", "dynamics",
                            "calibration", "mimic", "safety_controller", "mass", "inertia",
                            "color", "texture", "box", "cylinder", "sphere", "mesh", "capsule")},
}

_ALL_TAGS = frozenset().union(*_KNOWN_CHILDREN.values())


def _one_of(names: frozenset[str]) -> str:
    return "one of " + ", ".join(sorted(names)) if len(names) > 1 else next(iter(names))


#: The elements holding a text node besides whitespace, directly in the root or anywhere
#: in its links, joints and materials (the content the typed builders read).  XPath's
#: whitespace is XML's: text of other Unicode spaces is found and judged by the builder.
_TEXT_HOLDERS = etree.XPath("(text() | link//text() | joint//text() | material//text())"
                            "[normalize-space()]/..")


def has_text(el: Any) -> bool:
    """Whether ``el`` holds text besides whitespace (before its first child)."""
    t = el.text
    return t is not None and not t.isspace()


def _text_line(container: Any, prev: Any, nxt: Any, text: str) -> int | None:
    """The line where the stray ``text`` (after child ``prev``, or first in ``container``
    when ``prev`` is None; before child ``nxt``) begins."""
    lead = len(text) - len(text.lstrip())
    trail = len(text) - len(text.rstrip())
    if nxt is not None and isinstance(nxt.sourceline, int):
        # counted back from the next child: the text ends where that child begins
        return nxt.sourceline - text[len(text) - trail:].count("\n") \
            - text[lead:len(text) - trail].count("\n")
    if prev is not None and isinstance(prev.sourceline, int):
        from lxml import etree

        own = etree.tostring(prev, encoding="unicode", with_tail=False).count("\n")
        return prev.sourceline + own + text[:lead].count("\n")
    line = container.sourceline
    return line + text[:lead].count("\n") if isinstance(line, int) else None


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


#: Relative tolerance of the inertia check: terms written to six significant digits
#: are off by up to 5e-7 of themselves, which moves the principal moments (and their
#: sums) by a few 1e-6 of the largest; the smallest real violation in
#: example-robot-data is 1.8e-3.
_INERTIA_RTOL = 1e-5


def _inertia_problem(t: list[float]) -> str | None:
    """What is unphysical about the inertia terms ``t`` (ixx ixy ixz iyy iyz izz), or None.

    A physical inertia is positive semi-definite and its principal moments (the
    eigenvalues, in any frame) obey the triangle inequality, which holds exactly when
    B = trace/2 - I is positive semi-definite.  That one condition is enough: if every
    moment is at most the sum of the other two, adding two of those inequalities shows
    the third moment is >= 0.  So B's principal minors are checked exactly first (the
    common case needs no eigenvalues); a matrix that fails is judged on its
    eigenvalues, with a tolerance relative to its scale.
    """
    ixx, ixy, ixz, iyy, iyz, izz = t
    if ixy == 0.0 and ixz == 0.0 and iyz == 0.0 and ixx >= 0.0 and iyy >= 0.0 and izz >= 0.0 \
            and ixx + iyy >= izz and ixx + izz >= iyy and iyy + izz >= ixx:
        return None  # diagonal and physical: the common case
    h = 0.5 * (ixx + iyy + izz)
    a = h - ixx
    d = h - iyy
    f = h - izz
    # B = [[a -ixy -ixz] [-ixy d -iyz] [-ixz -iyz f]]; its minors (NaN fails them and goes on)
    if a >= 0.0 and d >= 0.0 and f >= 0.0 and a * d >= ixy * ixy and a * f >= ixz * ixz \
            and d * f >= iyz * iyz and a * (d * f - iyz * iyz) - ixy * (ixy * f + iyz * ixz) \
            - ixz * (ixy * iyz + d * ixz) >= 0.0:
        return None  # physical with no tolerance needed
    scale = max(abs(ixx), abs(ixy), abs(ixz), abs(iyy), abs(iyz), abs(izz))
    if scale < 1e-15 or not math.isfinite(scale):
        return None  # all terms are zero (or round-off noise): nothing physical to check
    M = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    lam = np.linalg.eigvalsh(M)            # ascending
    tol = _INERTIA_RTOL * float(np.abs(lam).max())
    # (shown as 0: eigenvalues of round-off size, as in a rank-one placeholder tensor)
    m = tuple(float(x) if abs(x) > 1e-12 * tol / _INERTIA_RTOL else 0.0 for x in lam)
    moments = f"principal moments {', '.join(f'{x:.6g}' for x in m)} kg m^2"
    if m[0] < -tol:
        return (f"is not positive semi-definite: its {moments} include {m[0]:.6g} < 0 "
                "(expected every principal moment >= 0)")
    if m[0] + m[1] < m[2] - tol:
        return (f"breaks the triangle inequality: of its {moments}, {m[0]:.6g} + {m[1]:.6g} "
                f"= {m[0] + m[1]:.6g} < {m[2]:.6g} (expected each moment at most the sum "
                "of the other two)")
    return None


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
