"""Format-preserving writing: a robot's own text, with only what changed written anew.

A robot read from text keeps that text and the top-level objects the parser built
([`SourceDoc`][urdfkit.model._source.SourceDoc]).  Writing it tokenizes the text once
(a small scanner that knows comments, CDATA, processing instructions, a DOCTYPE,
quoted ``>`` in attributes, entity references, CRLF line ends, a BOM and UTF-16),
pairs each element of the robot with the parsed object it replaces (by identity, then
by name, then by position), and copies the text of every element that is the parsed
object or equal to it.  A changed element is merged three ways: the canonical text of
the parsed object and of the new one say what changed, and the change is applied to
the file's text (attributes whose value did not change keep their spelling, quotes and
order; children that did not change keep their text).  New elements go after the last
sibling of their kind, in the neighbours' indentation; removed ones take their lines
with them.
"""

from __future__ import annotations

import codecs
import difflib
import re
from collections.abc import Callable, Sequence
from typing import Any

from .model import Robot
from .model._source import SourceDoc

__all__ = ["preserve"]


# -- the tokenizer ---------------------------------------------------------------

class _Node:
    """One node of the text: an element (``e``), comment (``c``), PI (``p``) or a run of
    non-blank text (``t``), with its span; an element also has its start tag's
    attributes and its child nodes."""

    __slots__ = ("_attrs", "children", "close", "end", "head_end", "kind", "src", "start",
                 "tag")

    def __init__(self, kind: str, start: int, end: int, tag: str | None = None,
                 src: str = "") -> None:
        self.kind = kind
        self.start = start
        self.end = end
        self.tag = tag
        self.head_end = end
        self.close = end  # where the end tag starts (== end for an empty element)
        self.src = src  # the text (a reference), for the attributes read on demand
        self._attrs: list[tuple[str, int, int, str]] | None = None
        self.children: list[_Node] = []

    @property
    def attrs(self) -> list[tuple[str, int, int, str]]:
        """The start tag's attributes: (name, name start, value end, quote), read when
        first asked for (most elements are copied whole and never need them)."""
        got = self._attrs
        if got is None:
            got = self._attrs = []
            if self.kind == "e":
                base = self.start + 1 + len(self.tag or "")
                for a in _ATTR.finditer(self.src, base, self.head_end):
                    q = '"' if a.group(2) is not None else "'"
                    got.append((a.group(1), a.start(1), a.end(), q))
        return got


class _Unreadable(Exception):
    """The text is not what the scanner expects; the caller writes canonically."""


_START = re.compile(r"<([^\s/>!?]+)(?:\s+[^\s=/>]+\s*=\s*(?:\"[^\"]*\"|'[^']*'))*\s*(/?)>")
_ATTR = re.compile(r"\s+([^\s=/>]+)\s*=\s*(?:\"([^\"]*)\"|'([^']*)')")
_END = re.compile(r"</([^\s>]+)\s*>")
_CDATA_CUT = re.compile(r"<!\[CDATA\[(.*?)\]\]>", re.S)


def tokenize(text: str) -> _Node:
    """The root element of ``text`` with its subtree of nodes (well-formed XML only)."""
    n = len(text)
    i = 0
    stack: list[_Node] = []
    root: _Node | None = None
    run_start = -1  # a text run in the current element, with CDATA
    find = text.find
    while True:
        lt = find("<", i)
        if lt < 0:
            if stack:
                raise _Unreadable("unclosed element")
            break
        if stack and run_start < 0 and lt > i:
            run_start = i
        if text.startswith("<![CDATA[", lt):
            e = find("]]>", lt)
            if e < 0:
                raise _Unreadable("unclosed CDATA")
            if stack and run_start < 0:
                run_start = lt
            i = e + 3
            continue
        if stack and run_start >= 0:
            _text_run(stack[-1], text, run_start, lt)
        run_start = -1
        if text.startswith("<!--", lt):
            e = find("-->", lt + 4)
            if e < 0:
                raise _Unreadable("unclosed comment")
            node = _Node("c", lt, e + 3)
        elif text.startswith("<?", lt):
            e = find("?>", lt + 2)
            if e < 0:
                raise _Unreadable("unclosed PI")
            node = _Node("p", lt, e + 2)
        elif text.startswith("<!", lt):  # DOCTYPE, with an internal subset
            node = _Node("d", lt, _doctype_end(text, lt))
        elif text.startswith("</", lt):
            m = _END.match(text, lt)
            if m is None or not stack or stack[-1].tag != m.group(1):
                raise _Unreadable("mismatched end tag")
            el = stack.pop()
            el.close = lt
            el.end = m.end()
            i = m.end()
            continue
        else:
            m = _START.match(text, lt)
            if m is None:
                raise _Unreadable("unreadable start tag")
            el = _Node("e", lt, m.end(), m.group(1), text)
            el.head_end = m.end()
            if stack:
                stack[-1].children.append(el)
            elif root is None:
                root = el
            else:
                raise _Unreadable("two root elements")
            if not m.group(2):
                stack.append(el)
            i = m.end()
            continue
        if stack:
            stack[-1].children.append(node)
        i = node.end
        if i > n:
            raise _Unreadable("overrun")
    if root is None:
        raise _Unreadable("no root element")
    return root


def _text_run(parent: _Node, text: str, start: int, end: int) -> None:
    chunk = text[start:end]
    if "<![CDATA[" in chunk:
        chunk = _CDATA_CUT.sub(lambda m: m.group(1), chunk)
    if chunk and not chunk.isspace():
        parent.children.append(_Node("t", start, end))


def _doctype_end(text: str, i: int) -> int:
    quote = ""
    depth = 0
    j = i + 2
    while j < len(text):
        ch = text[j]
        if quote:
            if ch == quote:
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        elif ch == ">" and depth <= 0:
            return j + 1
        j += 1
    raise _Unreadable("unclosed DOCTYPE")


# -- decoding ---------------------------------------------------------------------

_DECL_ENC = re.compile(rb"\A\s*<\?xml[^>]*?encoding\s*=\s*[\"']([A-Za-z0-9._-]+)[\"']")
_DECL_ENC_STR = re.compile(r"\A\s*<\?xml[^>]*?encoding\s*=\s*[\"']([A-Za-z0-9._-]+)[\"']")


def decode(data: str | bytes) -> tuple[str, str] | None:
    """The text of a document and the encoding that gives its bytes back (None when the
    bytes cannot be decoded as the document says)."""
    if isinstance(data, str):  # text given as str: its file is in the declared encoding
        ms = _DECL_ENC_STR.match(data.lstrip("\ufeff"))
        enc = ms.group(1).lower() if ms else "utf-8"
        try:
            codecs.lookup(enc)
        except LookupError:
            enc = "utf-8"
        return data, enc
    if data.startswith(b"\xef\xbb\xbf"):
        enc = "utf-8"  # the BOM stays, as U+FEFF
    elif data.startswith(b"\xff\xfe") or data.startswith(b"<\x00?\x00"):
        enc = "utf-16-le"
    elif data.startswith(b"\xfe\xff") or data.startswith(b"\x00<\x00?"):
        enc = "utf-16-be"
    else:
        m = _DECL_ENC.match(data)
        enc = m.group(1).decode("ascii").lower() if m else "utf-8"
        if enc.replace("-", "").replace("_", "") in ("utf16", "ucs2"):
            return None  # a UTF-16 declaration on 8-bit bytes: libxml2 guessed
    try:
        text = data.decode(enc)
    except (LookupError, UnicodeDecodeError):
        return None
    return text, enc


# -- canonical pieces ---------------------------------------------------------------

# The canonical writer's functions, handed over by urdfkit.write (which imports this
# module): canon(obj, kind, indent, robot) -> the element's canonical text at depth 0,
# head(robot) -> the canonical <robot ...> start tag.
Canon = Callable[[object, str, str, Robot], str]


class _Out:
    """Edits of the source text: (start, end, replacement), applied at the end."""

    __slots__ = ("edits", "nl", "quote", "text", "unit")

    def __init__(self, text: str, unit: str, nl: str, quote: str = '"') -> None:
        self.text = text
        self.unit = unit
        self.nl = nl
        self.quote = quote
        self.edits: list[tuple[int, int, str]] = []

    def apply(self) -> str:
        parts: list[str] = []
        pos = 0
        for s, e, r in sorted(self.edits, key=lambda x: (x[0], x[1])):
            if s < pos:
                raise _Unreadable("overlapping edits")
            parts.append(self.text[pos:s])
            parts.append(r)
            pos = e
        parts.append(self.text[pos:])
        return "".join(parts)

    def indent_at(self, node: _Node) -> str | None:
        """The blank text before ``node`` on its line (None when other text precedes it)."""
        ls = self.text.rfind("\n", 0, node.start) + 1
        lead = self.text[ls:node.start]
        return lead if lead.strip() == "" else None

    def remove(self, node: _Node) -> None:
        """Delete ``node``; with its line when nothing else is on it."""
        text = self.text
        ls = text.rfind("\n", 0, node.start) + 1
        j = node.end
        while j < len(text) and text[j] in " \t":
            j += 1
        if text[ls:node.start].strip() == "" and (j == len(text) or text[j] in "\r\n"):
            if text.startswith("\r\n", j):
                j += 2
            elif j < len(text):
                j += 1
            self.edits.append((ls, j, ""))
        else:
            self.edits.append((node.start, node.end, ""))

    def reindent(self, canon: str, lead: str) -> str:
        """Canonical text (lines at depth 0) placed at indentation ``lead``, in the file's
        quotes and line ends."""
        lines = _requote_all(canon, self.quote).split("\n")
        return (self.nl + lead).join(lines)


def _requote_all(canon: str, quote: str) -> str:
    """Canonical text with its attributes in ``quote`` (the file's usual quote)."""
    if quote == '"' or "=" not in canon:
        return canon
    try:
        root = tokenize(canon)
    except _Unreadable:
        return canon  # a comment or text: no attributes
    edits: list[tuple[int, int, str]] = []
    stack = [root]
    while stack:
        node = stack.pop()
        for _name, s, e, q in node.attrs:
            if q == '"':
                vs = canon.index('"', canon.index("=", s))
                edits.append((vs, e, quote + _requote(canon[vs + 1:e - 1], quote) + quote))
        stack.extend(c for c in node.children if c.kind == "e")
    out = []
    pos = 0
    for s, e, r in sorted(edits):
        out.append(canon[pos:s])
        out.append(r)
        pos = e
    out.append(canon[pos:])
    return "".join(out)


def _file_quote(text: str, root: _Node) -> str:
    """The quote most attributes of the robot's first elements use."""
    counts = {'"': 0, "'": 0}
    for c in root.children[:20]:
        for a in c.attrs:
            counts[a[3]] += 1
    return "'" if counts["'"] > counts['"'] else '"'


def _indent_unit(text: str, root: _Node) -> str:
    """The file's indentation step: a first-level element's child's indentation minus its own."""
    probe = _Out(text, "  ", "\n")
    for c in root.children:
        if c.kind != "e" or not c.children:
            continue
        outer = probe.indent_at(c)
        inner = probe.indent_at(c.children[0])
        if outer is not None and inner is not None and inner.startswith(outer) \
                and len(inner) > len(outer):
            return inner[len(outer):]
    return "  "


def _child_indent(out: _Out, parent: _Node, parent_lead: str) -> str:
    for c in parent.children:
        lead = out.indent_at(c)
        if lead is not None:
            return lead
    return parent_lead + out.unit


# -- three-way merge of one element --------------------------------------------------

def _attr_map(text: str, node: _Node) -> dict[str, str]:
    out: dict[str, str] = {}
    for name, _s, e, q in node.attrs:
        vs = text.index(q, text.index("=", _s)) + 1
        out[name] = text[vs:e - 1]
    return out


def _requote(value: str, quote: str) -> str:
    """Canonical attribute text (double-quoted escapes) for a ``quote``-quoted value."""
    if quote == "'":
        return value.replace("&quot;", '"').replace("'", "&apos;")
    return value


def _merge_head(out: _Out, src: _Node, new_t: str, new: _Node, old_t: str, old: _Node) -> None:
    """Edit the start tag of ``src`` so it says what the canonical ``new`` says, keeping
    the spelling of every attribute the canonical ``old`` and ``new`` agree on."""
    text = out.text
    ax = _attr_map(new_t, new)
    ao = _attr_map(old_t, old)
    seen: set[str] = set()
    last_end = src.start + 1 + len(src.tag or "")
    for name, s, e, q in src.attrs:
        seen.add(name)
        last_end = e
        if name in ax:
            if ao.get(name) == ax[name]:
                continue
            vs = text.index(q, text.index("=", s)) + 1
            out.edits.append((vs, e - 1, _requote(ax[name], q)))
        elif name in ao:  # gone: with the blank before it
            ws = s
            while ws > 0 and text[ws - 1] in " \t\r\n":
                ws -= 1
            out.edits.append((ws, e, ""))
    quote = src.attrs[-1][3] if src.attrs else '"'
    added = "".join(f" {k}={quote}{_requote(v, quote)}{quote}" for k, v in ax.items()
                    if k not in seen and ao.get(k) != v)
    if added:
        out.edits.append((last_end, last_end, added))


def _key(text: str, node: _Node) -> str:
    return text[node.start:node.end]


def merge(out: _Out, src: _Node, new_t: str, new: _Node, old_t: str, old: _Node,
          lead: str) -> None:
    """Edit ``src`` (an element of the file at indentation ``lead``) from what the
    canonical text of the parsed object (``old``) to that of the new one (``new``) changes."""
    if _key(new_t, new) == _key(old_t, old):
        return
    if not (src.kind == new.kind == old.kind == "e" and src.tag == new.tag == old.tag):
        _replace(out, src, _key(new_t, new), lead)
        return
    # The canonical children of the old object and the file's: the k-th of a tag is the
    # k-th of that tag (the file may order the kinds differently when it has no extras).
    where: dict[tuple[str | None, int], _Node] = {}
    counts: dict[str | None, int] = {}
    for c in src.children:
        t = c.tag if c.kind == "e" else "!" + c.kind
        where[(t, counts.get(t, 0))] = c
        counts[t] = counts.get(t, 0) + 1
    olds: list[_Node] = []
    counts2: dict[str | None, int] = {}
    for c in old.children:
        t = c.tag if c.kind == "e" else "!" + c.kind
        k = counts2.get(t, 0)
        counts2[t] = k + 1
        found = where.get((t, k))
        if found is None:
            _replace(out, src, _key(new_t, new), lead)
            return
        olds.append(found)
    if counts2 != counts:
        _replace(out, src, _key(new_t, new), lead)
        return
    empty_src = src.close == src.end and src.head_end == src.end  # <x .../>
    if empty_src and new.children:
        _replace(out, src, _key(new_t, new), lead)
        return
    _merge_head(out, src, new_t, new, old_t, old)
    if not new.children and not old.children:
        return
    ko = [_key(old_t, c) for c in old.children]
    kn = [_key(new_t, c) for c in new.children]
    inner = _child_indent(out, src, lead)
    sm = difflib.SequenceMatcher(None, ko, kn, autojunk=False)
    for op, i1, i2, j1, j2 in sm.get_opcodes():
        if op == "equal":
            continue
        if op == "replace" and i2 - i1 == j2 - j1:
            for a, b in zip(range(i1, i2), range(j1, j2), strict=True):
                merge(out, olds[a], new_t, new.children[b], old_t, old.children[a],
                      out.indent_at(olds[a]) or inner)
            continue
        for a in range(i1, i2):
            out.remove(olds[a])
        if j2 > j1:
            added = "".join(out.nl + inner + out.reindent(_key(new_t, new.children[b]), inner)
                            for b in range(j1, j2))
            if i1 > 0:
                at = olds[i1 - 1].end
            elif olds:
                # before the first of the file's children: on a line of its own
                first = min(olds, key=lambda c: c.start)
                at = first.start
                lead_first = out.indent_at(first)
                if lead_first is not None:
                    at = first.start - len(lead_first)
                    while at > 0 and out.text[at - 1] in "\r\n":
                        at -= 1
            else:
                at = src.head_end
            out.edits.append((at, at, added))


def _replace(out: _Out, src: _Node, canon: str, lead: str) -> None:
    out.edits.append((src.start, src.end, out.reindent(canon, lead)))


# -- the document --------------------------------------------------------------------

_KIND_TAG = {"m": "material", "l": "link", "j": "joint", "t": "transmission"}


def _parsed(doc: SourceDoc) -> tuple[str, str, _Node] | None:
    got = doc.parsed
    if got is None:
        dec = decode(doc.data)
        if dec is None:
            got = False
        else:
            try:
                got = (dec[0], dec[1], tokenize(dec[0]))
            except _Unreadable:
                got = False
        doc.parsed = got
    return got or None


def _align(new: Sequence[Any], old: Sequence[Any], key: Callable[[Any], object]) -> list[int | None]:
    """For each new item, the index of the parsed item it stands for (None: a new item):
    by identity, then by key (name), then by place between paired neighbours; kept in
    document order (an item moved before a paired one counts as new)."""
    pos = {id(o): i for i, o in enumerate(old)}
    m: list[int | None] = []
    used: set[int] = set()
    for x in new:
        i = pos.get(id(x))
        if i is not None and i not in used:
            used.add(i)
            m.append(i)
        else:
            m.append(None)
    if None in m:
        by_key: dict[object, list[int]] = {}
        for i, o in enumerate(old):
            if i not in used:
                by_key.setdefault(key(o), []).append(i)
        for k, x in enumerate(new):
            if m[k] is None:
                cand = by_key.get(key(x))
                if cand:
                    i = cand.pop(0)
                    used.add(i)
                    m[k] = i
    # in order: greedy, keeping an increasing run
    last = -1
    for k, i in enumerate(m):
        if i is not None:
            if i < last:
                used.discard(i)
                m[k] = None
            else:
                last = i
    if None in m:  # positional: unpaired new items between paired ones take unpaired old ones
        k = 0
        while k < len(m):
            if m[k] is not None:
                k += 1
                continue
            e = k
            while e < len(m) and m[e] is None:
                e += 1
            lo = m[k - 1] if k > 0 else -1
            hi = m[e] if e < len(m) else len(old)
            assert lo is not None and hi is not None  # the neighbours of a run are paired
            free = [i for i in range(lo + 1, hi) if i not in used]
            for a, i in zip(range(k, e), free, strict=False):
                if type(new[a]) is type(old[i]):
                    m[a] = i
                    used.add(i)
            k = e
    return m


def preserve(robot: Robot, canon: Canon, head: Callable[[Robot], str]
             ) -> tuple[str, str, bool] | None:
    """The robot written over the text it was read from, that text's encoding, and
    whether anything was merged (False: the text as it was); None when the robot has no
    text (or the text cannot be reused): write canonically."""
    doc = robot._doc
    if doc is None:
        return None
    (materials, links, joints, transmissions, extras, _layout, name, version, extra_attrib,
     namespaces) = doc.top
    if (robot.materials is materials and robot.links is links and robot.joints is joints
            and robot.transmissions is transmissions and robot.extras is extras
            and robot.name == name and robot.version == version
            and robot.extra_attrib == extra_attrib and robot.namespaces == namespaces):
        dec = decode(doc.data)  # unedited: the text as it is, nothing to tokenize
        return (dec[0], dec[1], False) if dec is not None else None
    parsed = _parsed(doc)
    if parsed is None:
        return None
    text, enc, root = parsed
    try:
        return _splice(robot, canon, head, text, root), enc, True
    except _Unreadable:
        return None


def _splice(robot: Robot, canon: Canon, head: Callable[[Robot], str], text: str,
            root: _Node) -> str:
    doc = robot._doc
    assert doc is not None
    (materials, links, joints, transmissions, extras, layout, name, version, extra_attrib,
     namespaces) = doc.top
    groups_old = {"m": materials, "l": links, "j": joints, "t": transmissions, "x": extras}
    if layout is None or len(layout) != len(root.children):
        raise _Unreadable("the layout does not describe the text")
    # the file's node of each parsed object
    nodes: dict[str, list[_Node]] = {k: [] for k in groups_old}
    for letter, node in zip(layout, root.children, strict=True):
        want = _KIND_TAG.get(letter)
        if want is not None and (node.kind != "e" or node.tag != want):
            raise _Unreadable("the layout does not describe the text")
        nodes[letter].append(node)
    if any(len(nodes[k]) != len(v) for k, v in groups_old.items()):
        raise _Unreadable("the layout does not describe the text")
    nl = "\r\n" if "\r\n" in text else "\n"
    out = _Out(text, _indent_unit(text, root), nl, _file_quote(text, root))
    root_lead = out.indent_at(root) or ""
    lead = _child_indent(out, root, root_lead)
    # the robot's start tag
    if (robot.name, robot.version, robot.extra_attrib, robot.namespaces) != \
            (name, version, extra_attrib, namespaces):
        old_head = _robot_head_node(doc_robot_head(doc, head))
        new_head_t = head(robot)
        new_head = _robot_head_node(new_head_t)
        _merge_head(out, root, new_head_t, new_head[1], old_head[0], old_head[1])
    groups_new = {"m": robot.materials, "l": robot.links, "j": robot.joints,
                  "t": robot.transmissions, "x": robot.extras}
    placed_end: dict[str, int] = {}  # kind -> end of its last node in the text
    for letter, node in zip(layout, root.children, strict=True):
        placed_end[letter] = node.end
    for letter in "mljtx":
        new, old, kind_nodes = groups_new[letter], groups_old[letter], nodes[letter]
        key: Callable[[Any], object]
        if letter == "x":
            def key(o: Any) -> object:
                return o.xml
        else:
            def key(o: Any) -> object:
                return ("name", o.name)
        m = _align(new, old, key)
        paired = set(i for i in m if i is not None)
        for n_i, node in enumerate(kind_nodes):
            if n_i not in paired:
                out.remove(node)
        pending: list[Any] = []
        anchor: _Node | None = None
        for k, x in enumerate(new):
            i = m[k]
            if i is None:
                pending.append(x)
                continue
            node = kind_nodes[i]
            if pending:
                _insert_before(out, node, pending, letter, canon, robot, lead)
                pending = []
            anchor = node
            o = old[i]
            if x is not o and x != o:
                node_lead = out.indent_at(node) or lead
                nt = canon(x, letter, out.unit, robot)
                ot = canon(o, letter, out.unit, robot)
                try:
                    merge(out, node, nt, tokenize(nt), ot, tokenize(ot), node_lead)
                except _Unreadable:
                    _replace(out, node, nt, node_lead)
        if pending:
            at = anchor.end if anchor is not None else _kind_anchor(letter, root, placed_end)
            added = "".join(out.nl + lead + out.reindent(canon(x, letter, out.unit, robot), lead)
                            for x in pending)
            out.edits.append((at, at, added))
    return out.apply()


def _insert_before(out: _Out, node: _Node, items: list[Any], letter: str, canon: Canon,
                   robot: Robot, lead: str) -> None:
    node_lead = out.indent_at(node)
    if node_lead is None:
        at = node.start
        added = "".join(out.reindent(canon(x, letter, out.unit, robot), lead) + " "
                        for x in items)
    else:
        at = node.start - len(node_lead)
        added = "".join(node_lead + out.reindent(canon(x, letter, out.unit, robot), node_lead)
                        + out.nl for x in items)
    out.edits.append((at, at, added))


def _kind_anchor(letter: str, root: _Node, placed_end: dict[str, int]) -> int:
    """Where new elements of a kind the file has none of go: after the last element of
    an earlier kind (in the order materials, links, joints, transmissions, others), or
    after the robot's last child."""
    order = "mljtx"
    for earlier in reversed(order[:order.index(letter)]):
        if earlier in placed_end:
            return placed_end[earlier]
    if root.children:
        return root.children[-1].end
    return root.head_end


def doc_robot_head(doc: SourceDoc, head: Callable[[Robot], str]) -> str:
    (_m, _l, _j, _t, _x, _lay, name, version, extra_attrib, namespaces) = doc.top
    return head(Robot(name=name, version=version, extra_attrib=extra_attrib,
                      namespaces=namespaces))


def _robot_head_node(head_text: str) -> tuple[str, _Node]:
    closed = head_text + "</robot>"
    return closed, tokenize(closed)
