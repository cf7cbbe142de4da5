"""A hardened lxml front end: bytes in, an lxml element tree (or located diagnostics) out.

The parser never resolves entities, never loads a DTD and never touches the
network.  Documents that declare entities are refused, so neither an XXE file nor
a billion-laughs bomb gets anywhere.  libxml2's own limits (depth, text size)
stay on.  Undeclared namespace prefixes, which C++ parsers accept, are declared
and the document parsed again, with a warning.
"""

from __future__ import annotations

import re
import threading
from typing import Any

from lxml import etree

from ..errors import Diagnostic, Severity

#: Default limit on a document's size in bytes (64 MiB); the largest real URDFs are a few MB.
MAX_BYTES = 64 * 1024 * 1024

_UNDECLARED_NS = "urn:urdfkit:undeclared:"
_PREFIX_ERR = re.compile(r"Namespace prefix (\S+) (?:for \S+ )?on \S+ is not defined")
_DECL_VERSION = re.compile(rb"\A(\xef\xbb\xbf)?(\s*<\?xml\s+version\s*=\s*)([\"'])[^\"']*\3")
_DECL_ENC = re.compile(rb"^\s*<\?xml[^>]*?encoding\s*=\s*[\"']([A-Za-z0-9._-]+)[\"']")
_ROOT_START = re.compile(r"<(?![?!])([A-Za-z_][\w.-]*:)?[A-Za-z_][\w.-]*")


class _NoFetch(etree.Resolver):
    """Answers every external DTD or entity with empty text: nothing is ever opened.

    ``load_dtd=False`` and ``no_network=True`` alone still let libxml2 open local files
    named by ``<!DOCTYPE r SYSTEM "...">`` or an external parameter entity.
    """

    def resolve(self, system_url: str, public_id: str,  # type: ignore[override]
                context: object) -> object:
        return self.resolve_string("", context, base_url=None)


_local = threading.local()


def _parser(keep_blanks: bool = False) -> etree.XMLParser:
    """This thread's parser.  A parser is reused, as lxml's default one is: a new one
    starts a new libxml2 context and name dictionary.  lxml parsers are not
    thread-safe, hence one per thread.

    The builders read a tree without the whitespace between elements (libxml2 then
    makes a third fewer nodes, and a child's ``tail`` is None instead of a string to
    test); kept nodes are written from a second, whitespace-keeping parse
    ([`SourceDocument`][urdfkit.parse._xml.SourceDocument]), made only when needed.
    """
    name = "keeping" if keep_blanks else "parser"
    parser: etree.XMLParser | None = getattr(_local, name, None)
    if parser is None:
        parser = _make_parser(keep_blanks)
        setattr(_local, name, parser)
    return parser


def _make_parser(keep_blanks: bool) -> etree.XMLParser:
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_blank_text=not keep_blanks,
        remove_comments=False,
        remove_pis=False,
        strip_cdata=True,
        collect_ids=False,
    )
    parser.resolvers.add(_NoFetch())
    return parser


class SourceDocument:
    """The bytes a tree was parsed from, for writing kept nodes exactly as the file has
    them: the builders' tree lacks the whitespace between elements, so the first kept
    node to be written parses the bytes once more, keeping it, and takes its own copy
    from there (the node at the same place in document order)."""

    __slots__ = ("_data", "_index", "_nodes", "_root")

    def __init__(self, data: bytes, root: etree._Element) -> None:
        self._data = data
        self._root = root
        self._index: dict[Any, int] | None = None
        self._nodes: list[Any] = []

    @property
    def root(self) -> etree._Element:
        """The root element of the builders' tree."""
        return self._root

    def original(self, el: Any) -> Any:
        """``el`` (a node of the builders' tree) as the whitespace-keeping parse has it."""
        index = self._index
        if index is None:
            full = etree.fromstring(self._data, _parser(keep_blanks=True))
            nodes = _document_nodes(full)
            mine = _document_nodes(self._root)
            if len(nodes) != len(mine):  # cannot happen: only blank text differs
                return el
            self._nodes = nodes
            self._index = index = {n: i for i, n in enumerate(mine)}
        i = index.get(el)
        return el if i is None else self._nodes[i]


def _document_nodes(root: etree._Element) -> list[Any]:
    """Every element, comment and PI of ``root``'s document, in document order."""
    before = list(root.itersiblings(preceding=True))
    before.reverse()
    return [*before, *root.iter(), *root.itersiblings()]


def _diag(code: str, message: str, source: str, line: int | None,
          severity: Severity = Severity.ERROR) -> Diagnostic:
    return Diagnostic(code, severity, message, source, line, "")


def parse_xml(data: bytes, source: str, *, max_bytes: int = MAX_BYTES
              ) -> tuple[SourceDocument | None, list[Diagnostic]]:
    """Parse ``data`` into an lxml element tree without blank text between elements.

    Returns the document (None when it cannot be parsed; its root element is
    ``doc.root``) and the diagnostics met on the way.  Never raises for bad input.
    """
    diags: list[Diagnostic] = []
    if len(data) > max_bytes:
        diags.append(_diag("xml-limit", f"the document is {len(data)} bytes, more than the "
                           f"limit of {max_bytes} bytes (raise it with max_bytes=)", source, None))
        return None, diags
    if len(data) < 4096 and not data.strip():
        diags.append(_diag("xml-syntax", "the document is empty; expected a <robot> element",
                           source, 1))
        return None, diags
    parser = _parser()
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as err:
        # The parser's own log: the exception's log also holds earlier documents' errors.
        if any(e.message.startswith("Unsupported version") for e in parser.error_log):
            return _reparse_as_xml_1_0(data, source, max_bytes, err)
        prefixes = _undeclared_prefixes(err, list(parser.error_log))
        if not prefixes:
            diags.append(_syntax_diag(err, source))
            return None, diags
        fixed = _declare_prefixes(data, prefixes)
        if fixed is None:
            diags.append(_syntax_diag(err, source))
            return None, diags
        data = fixed
        try:
            root = etree.fromstring(fixed, parser)
        except etree.XMLSyntaxError as err2:
            diags.append(_syntax_diag(err2, source))
            return None, diags
        line = err.lineno if err.lineno else None
        for p in prefixes:
            diags.append(_diag(
                "undeclared-prefix",
                f"namespace prefix '{p}' is used but never declared; declared it as "
                f"'{_UNDECLARED_NS}{p}' to read the file (expected xmlns:{p}=\"...\" on <robot>)",
                source, line, Severity.WARNING))
    except (ValueError, MemoryError, RecursionError) as err:  # encoding trouble, lxml limits
        diags.append(_diag("xml-syntax", f"cannot read the document: {err}", source, None))
        return None, diags
    docinfo: Any = root.getroottree().docinfo
    if docinfo.internalDTD is not None or docinfo.system_url or docinfo.public_id:
        dtd: Any = docinfo.internalDTD
        has_entities = dtd is not None and any(True for _ in dtd.iterentities())
        if has_entities or docinfo.system_url or docinfo.public_id:
            what = "entities" if has_entities else "an external DTD"
            diags.append(_diag(
                "xml-entity",
                f"the document declares {what} in a <!DOCTYPE>; urdfkit does not expand "
                "entities or load DTDs (expected a plain URDF document)", source, 1))
            return None, diags
    return SourceDocument(data, root), diags


def _reparse_as_xml_1_0(data: bytes, source: str, max_bytes: int, err: etree.XMLSyntaxError
                        ) -> tuple[SourceDocument | None, list[Diagnostic]]:
    """Read a document whose declaration names an unknown XML version (``0.0``) as 1.0."""
    m = _DECL_VERSION.match(data)
    if m is None:
        return None, [_syntax_diag(err, source)]
    version = data[m.end(3):m.end() - 1].decode("ascii", "replace")
    doc, diags = parse_xml(data[:m.end(3)] + b"1.0" + data[m.end() - 1:], source,
                           max_bytes=max_bytes)
    warn = _diag("xml-version", f"the XML declaration names version {version!r}; read as "
                 "XML 1.0 (expected <?xml version=\"1.0\"?>)", source, 1, Severity.WARNING)
    return doc, [warn, *diags]


def _syntax_diag(err: etree.XMLSyntaxError, source: str) -> Diagnostic:
    msg = str(err.msg if getattr(err, "msg", None) else err)
    msg = re.sub(r",? line \d+, column \d+\s*$", "", msg).strip()
    lower = msg.lower()
    code = "xml-limit" if ("excessive depth" in lower or "huge" in lower
                           or "amplification" in lower) else "xml-syntax"
    if "external entity" in lower:
        code = "xml-entity"
    col = f" (column {err.position[1]})" if err.position and err.position[1] else ""
    line = err.lineno if err.lineno else None
    return _diag(code, f"malformed XML: {_opened(msg)}{msg}{col}", source, line)


_MISMATCH = re.compile(r"Opening and ending tag mismatch: (\S+) line (\d+) and (\S+)")
_PREMATURE = re.compile(r"Premature end of data in tag (\S+) line (\d+)")


def _opened(msg: str) -> str:
    """For an element left open, where it was opened, in words, before libxml2's own
    message (which is located where the problem was noticed, often much later)."""
    m = _MISMATCH.search(msg)
    if m is not None and m.group(2) != "0":
        return (f"<{m.group(1)}> opened on line {m.group(2)} is not closed before "
                f"</{m.group(3)}> (expected </{m.group(1)}> first); libxml2 says: ")
    m = _PREMATURE.search(msg)
    if m is not None and m.group(2) != "0":
        return (f"<{m.group(1)}> opened on line {m.group(2)} is never closed (the document "
                f"ends first; expected </{m.group(1)}>); libxml2 says: ")
    return ""


def _undeclared_prefixes(err: etree.XMLSyntaxError, entries: list[etree._LogEntry]
                         ) -> list[str]:
    found: list[str] = []
    texts = [e.message for e in entries] or [str(err)]
    for text in texts:
        m = _PREFIX_ERR.search(text)
        if m and m.group(1) not in found:
            found.append(m.group(1))
    if not found:
        return []
    # Only recover when every error is an undeclared prefix (or its consequences).
    for e in entries:
        if e.type_name not in ("NS_ERR_UNDEFINED_NAMESPACE",) and "Namespace prefix" not in e.message:
            return []
    return found


def _declare_prefixes(data: bytes, prefixes: list[str]) -> bytes | None:
    """Insert ``xmlns:p`` declarations into the root start tag; None if it cannot."""
    text: str
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        text = data.decode("utf-16")
    else:
        m = _DECL_ENC.match(data)
        enc = m.group(1).decode("ascii") if m else "utf-8"
        try:
            text = data.decode(enc)
        except (LookupError, UnicodeDecodeError):
            return None
    text = text.lstrip("\ufeff")
    # Drop the XML declaration (its encoding no longer applies); keep the line count.
    if text.startswith("<?xml"):
        end = text.find("?>")
        if end < 0:
            return None
        text = text[end + 2:]
    pos = 0
    while True:
        m2 = _ROOT_START.search(text, pos)
        if m2 is None:
            return None
        before = text[:m2.start()]
        # Skip matches inside comments.
        if before.count("<!--") > before.count("-->"):
            pos = m2.end()
            continue
        break
    decl = "".join(f' xmlns:{p}="{_UNDECLARED_NS}{p}"' for p in prefixes)
    text = text[:m2.end()] + decl + text[m2.end():]
    return text.encode("utf-8")
