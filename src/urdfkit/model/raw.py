"""What urdfkit does not type, kept verbatim: `RawElement`."""

from __future__ import annotations

from dataclasses import FrozenInstanceError
from typing import TYPE_CHECKING, Any, Protocol

from ..errors import BAD_ARGUMENT_TYPE, BadArgumentTypeError

if TYPE_CHECKING:
    from lxml import etree

__all__ = ["RawElement"]


class _Original(Protocol):
    """Where a parsed node's text with the file's whitespace comes from: the parser
    reads a tree without blank text between elements (`urdfkit.parse._xml.SourceDocument`)."""

    def original(self, el: Any) -> Any: ...


class RawElement:
    """An XML node urdfkit does not type, kept verbatim: an element, comment or PI.

    ``xml`` is its serialization (without tail text); two raw elements are equal when
    their serializations are.  The lxml element is built on demand by
    [`element`][urdfkit.model.RawElement.element], so keeping unknown content costs almost nothing at
    load time. Like the rest of the model it is immutable, and it pickles as its XML text (the
    source line is not kept).
    """

    __slots__ = ("_doc", "_el", "_xml")
    _doc: _Original | None
    _el: etree._Element | None
    _xml: str | None

    def __init__(self, xml: str | None = None, *, element: etree._Element | None = None) -> None:
        if xml is None and element is None:
            raise BadArgumentTypeError("RawElement needs xml text or an lxml element",
                                       code=BAD_ARGUMENT_TYPE)
        _set_xml(self, xml)  # the slots' own setters: object.__setattr__ costs twice as much
        _set_el(self, element)
        _set_doc(self, None)

    def __setattr__(self, name: str, value: object) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")

    def __reduce__(self) -> tuple[type[RawElement], tuple[str]]:
        return (RawElement, (self.xml,))

    def __copy__(self) -> RawElement:
        return self  # immutable

    def __deepcopy__(self, memo: dict[int, object]) -> RawElement:
        return self

    @property
    def xml(self) -> str:
        """The node's XML text."""
        text = self._xml
        if text is None:
            from lxml import etree

            text = etree.tostring(self._source(), encoding="unicode", with_tail=False)
            _set_xml(self, text)  # a cache of what _el already says
        return text

    def _source(self) -> etree._Element:
        """The lxml node as the file has it, whitespace included."""
        el = self._el
        assert el is not None
        doc = self._doc
        return el if doc is None else doc.original(el)

    def element(self) -> etree._Element:
        """A fresh lxml copy of the node (changing it does not change the model)."""
        from copy import deepcopy

        from lxml import etree

        if self._el is not None:
            return deepcopy(self._source())
        text = self.xml
        if text.startswith(("<!--", "<?")):  # a comment or PI is no document on its own
            return etree.fromstring(f"<_>{text}</_>")[0]
        return etree.fromstring(text)

    @property
    def tag(self) -> str:
        """The element's qualified tag (``{ns}local``), or ``"!comment"``/``"!pi"``
        (``"!text"`` for text kept where the file had it)."""
        if self._el is None and not self.xml.lstrip().startswith("<"):
            return "!text"
        el = self._el if self._el is not None else self.element()
        tag = el.tag
        if isinstance(tag, str):
            return tag
        from lxml import etree

        return "!comment" if isinstance(el, etree._Comment) else "!pi"

    @property
    def attrib(self) -> dict[str, str]:
        """The element's attributes (a copy)."""
        if self._el is None and not self.xml.lstrip().startswith("<"):
            return {}  # text
        el = self._el if self._el is not None else self.element()
        if not isinstance(el.tag, str):
            return {}
        return {str(k): str(v) for k, v in el.attrib.items()}

    @property
    def line(self) -> int | None:
        """The node's line in the file it was read from (None when built in code)."""
        line = self._el.sourceline if self._el is not None else None
        return line if isinstance(line, int) else None

    def get(self, key: str, default: str | None = None) -> str | None:
        """One attribute of the element, like ``lxml``'s ``get``."""
        el = self._el
        if el is not None and isinstance(el.tag, str):
            value: str | None = el.get(key, default)
            return value
        return self.attrib.get(key, default)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RawElement):
            return NotImplemented
        return self.xml == other.xml

    def __hash__(self) -> int:
        return hash(self.xml)

    def __repr__(self) -> str:
        text = self.xml
        return f"RawElement({text[:60] + '...' if len(text) > 60 else text!r})"


_set_xml: Any = RawElement.__dict__["_xml"].__set__


_set_el: Any = RawElement.__dict__["_el"].__set__


_set_doc: Any = RawElement.__dict__["_doc"].__set__
